//! The broadphase reports exactly the pairs whose grown boxes overlap (brute force), keeps
//! doing so as poses change, and never misses a pair closer than its margin.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a failed unwrap is a failed test"
)]

mod common;

use common::Rng;
use nalgebra::Isometry3;
use ry_geo::{pair_distance, Broadphase, Collider, ShapeKind};

fn brute_force(bp: &Broadphase, ids: &[usize], groups: &[Option<u32>]) -> Vec<(usize, usize)> {
    let mut pairs = Vec::new();
    for i in 0..bp.len() {
        for j in i + 1..bp.len() {
            if groups[i].is_some() && groups[i] == groups[j] {
                continue;
            }
            let (a0, a1) = bp.world_aabb(i).unwrap();
            let (b0, b1) = bp.world_aabb(j).unwrap();
            if (0..3).all(|k| a0[k] <= b1[k] && b0[k] <= a1[k]) {
                let (x, y) = (ids[i], ids[j]);
                pairs.push((x.min(y), x.max(y)));
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

fn random_collider(rng: &mut Rng) -> Collider {
    let s = |rng: &mut Rng| rng.uniform(0.02, 0.3);
    match rng.next_u64() % 4 {
        0 => Collider::new(ShapeKind::Box, &[s(rng), s(rng), s(rng)], None),
        1 => Collider::new(ShapeKind::Sphere, &[s(rng) / 2.0], None),
        2 => Collider::new(ShapeKind::Capsule, &[s(rng), s(rng) / 4.0], None),
        _ => Collider::new(ShapeKind::Cylinder, &[s(rng), s(rng) / 2.0], None),
    }
    .unwrap()
}

#[test]
fn matches_brute_force_while_moving() {
    let mut rng = Rng::new(31);
    let n = 150;
    let colliders: Vec<Collider> = (0..n).map(|_| random_collider(&mut rng)).collect();
    // Ids deliberately not in slot order.
    let ids: Vec<usize> = (0..n).map(|i| (i * 37) % n + 1000).collect();
    let groups: Vec<Option<u32>> = (0..n).map(|i| if i % 10 == 0 { Some(1) } else { None }).collect();
    let mut poses: Vec<Isometry3<f64>> = (0..n).map(|_| rng.pose(1.0)).collect();
    let mut bp = Broadphase::new(0.05);
    for i in 0..n {
        assert_eq!(bp.push(ids[i], &colliders[i], &poses[i], groups[i]), i);
    }
    for step in 0..20 {
        let mut got = bp.candidate_pairs().to_vec();
        got.sort_unstable();
        let expected = brute_force(&bp, &ids, &groups);
        assert_eq!(got, expected, "step {step}");
        assert!(!expected.is_empty());
        // Every pair closer than the margin is a candidate (checked on a few steps: slow in debug).
        for i in (0..n).filter(|_| step % 5 == 0) {
            for j in i + 1..n {
                if groups[i].is_some() && groups[i] == groups[j] {
                    continue;
                }
                let d = pair_distance(&colliders[i], &poses[i], &colliders[j], &poses[j]).distance;
                if d < bp.margin() {
                    let key = (ids[i].min(ids[j]), ids[i].max(ids[j]));
                    assert!(
                        got.binary_search(&key).is_ok(),
                        "step {step}: missed {key:?} at distance {d}"
                    );
                }
            }
        }
        // Small coherent motions through both update paths.
        for pose in &mut poses {
            *pose = Isometry3::new(rng.vector(0.05), rng.vector(0.1)) * *pose;
        }
        if step % 2 == 0 {
            bp.update_poses(|slot, _id| poses[slot]);
        } else {
            for (slot, pose) in poses.iter().enumerate() {
                bp.set_pose(slot, pose).unwrap();
            }
        }
    }
}

#[test]
fn matches_brute_force_when_some_boxes_move() {
    // The incremental path: a few boxes move (sometimes far), the rest rest; now and then
    // everything moves (the full path) and the two alternate.
    let mut rng = Rng::new(77);
    let n = 120;
    let colliders: Vec<Collider> = (0..n).map(|_| random_collider(&mut rng)).collect();
    let ids: Vec<usize> = (0..n).map(|i| (i * 53) % n).collect();
    let groups: Vec<Option<u32>> = (0..n).map(|i| if i % 7 == 0 { Some(2) } else { None }).collect();
    let mut poses: Vec<Isometry3<f64>> = (0..n).map(|_| rng.pose(0.8)).collect();
    let mut bp = Broadphase::new(0.02);
    for i in 0..n {
        bp.push(ids[i], &colliders[i], &poses[i], groups[i]);
    }
    for step in 0..60 {
        let mut got = bp.candidate_pairs().to_vec();
        got.sort_unstable();
        assert_eq!(got, brute_force(&bp, &ids, &groups), "step {step}");
        let movers = if step % 9 == 8 { n } else { 1 + step % 12 };
        for k in 0..movers {
            let slot = (k * 31 + step * 17) % n;
            poses[slot] = if step % 3 == 0 {
                rng.pose(0.8)
            } else {
                Isometry3::new(rng.vector(0.05), rng.vector(0.2)) * poses[slot]
            };
            bp.set_pose(slot, &poses[slot]).unwrap();
        }
    }
}

#[test]
fn margin_and_exact_boxes() {
    // Spheres 0.2 apart (surface to surface): reported only with a margin >= 0.2.
    let ball = Collider::new(ShapeKind::Sphere, &[0.1], None).unwrap();
    let poses = [
        Isometry3::translation(0.0, 0.0, 0.0),
        Isometry3::translation(0.4, 0.0, 0.0),
    ];
    let items = |_| [(0usize, &ball, poses[0]), (1, &ball, poses[1])];
    assert!(Broadphase::from_colliders(items(()), 0.19)
        .candidate_pairs()
        .is_empty());
    assert_eq!(
        Broadphase::from_colliders(items(()), 0.2).candidate_pairs(),
        &[(0, 1)]
    );
    // A rotated capsule's box is exact: segment extents plus the radius.
    let capsule = Collider::new(ShapeKind::Capsule, &[1.0, 0.1], None).unwrap();
    let mut bp = Broadphase::new(0.0);
    let tilted = Isometry3::new(
        nalgebra::Vector3::zeros(),
        nalgebra::Vector3::y() * std::f64::consts::FRAC_PI_2,
    );
    bp.push(0, &capsule, &tilted, None);
    let (lo, hi) = bp.world_aabb(0).unwrap();
    assert!(
        (hi.x - 0.6).abs() < 1e-12 && (lo.x + 0.6).abs() < 1e-12,
        "{lo:?} {hi:?}"
    );
    assert!((hi.z - 0.1).abs() < 1e-12, "{hi:?}");
    assert!(matches!(
        bp.set_pose(3, &tilted),
        Err(ry_geo::GeoError::UnknownSlot { slot: 3, len: 1 })
    ));
}
