//! Invariance under a common rigid motion, symmetry under swapping, and an independent
//! reference for box pairs (exact polytope distance and SAT penetration depth).

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a failed unwrap is a failed test"
)]

mod common;

use common::{assert_close, assert_consistent, Rng};
use nalgebra::{Isometry3, Point3, Vector3};
use ry_geo::{pair_distance, Collider, Mesh, ShapeKind};

fn zoo() -> Vec<(&'static str, Collider)> {
    let tetra = Mesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(0.3, 0.0, 0.0),
            Point3::new(0.0, 0.2, 0.0),
            Point3::new(0.0, 0.0, 0.25),
        ],
        vec![],
    )
    .unwrap();
    let n = |kind, size: &[f64]| Collider::new(kind, size, None).unwrap();
    vec![
        ("sphere", n(ShapeKind::Sphere, &[0.1])),
        ("capsule", n(ShapeKind::Capsule, &[0.3, 0.05])),
        ("box", n(ShapeKind::Box, &[0.3, 0.2, 0.1])),
        ("ssBox", n(ShapeKind::SsBox, &[0.3, 0.2, 0.15, 0.03])),
        ("cylinder", n(ShapeKind::Cylinder, &[0.3, 0.08])),
        ("ssCylinder", n(ShapeKind::SsCylinder, &[0.3, 0.1, 0.02])),
        (
            "ssBoxElip",
            n(ShapeKind::SsBoxElip, &[0.3, 0.2, 0.1, 0.02, 0.03, 0.04, 0.01]),
        ),
        ("quad", n(ShapeKind::Quad, &[0.3, 0.2])),
        ("marker", Collider::point()),
        ("mesh", Collider::new(ShapeKind::Mesh, &[], Some(&tetra)).unwrap()),
        (
            "ssCvx",
            Collider::new(ShapeKind::SsCvx, &[0.02], Some(&tetra)).unwrap(),
        ),
    ]
}

#[test]
fn common_rigid_motion_and_swap() {
    let shapes = zoo();
    let mut rng = Rng::new(2024);
    let mut penetrating = 0;
    let mut cases = 0;
    for (name_a, a) in &shapes {
        for (name_b, b) in &shapes {
            for k in 0..40 {
                let what = format!("{name_a} vs {name_b}, case {k}");
                let pa = rng.pose(0.2);
                let pb = rng.pose(0.2);
                let r = pair_distance(a, &pa, b, &pb);
                assert_consistent(&r, 1e-7, &what);
                cases += 1;
                if r.distance < 0.0 {
                    penetrating += 1;
                }

                let motion = rng.pose(2.0);
                let m = pair_distance(a, &(motion * pa), b, &(motion * pb));
                assert_close(m.distance, r.distance, 1e-8, &format!("{what}: moved distance"));
                // Witness points and normals are only unique when the optimum is; compare
                // them where the result is well away from ties (most random cases).
                let moved_normal = motion.rotation * r.normal;
                if (m.normal - moved_normal).norm() > 1e-5 {
                    assert_alternative_optimum(a, &(motion * pa), b, &(motion * pb), &m, &what);
                } else {
                    assert!(
                        (m.p1 - motion * r.p1).norm() < 1e-5,
                        "{what}: moved p1 {m:?} vs {r:?}"
                    );
                }

                let s = pair_distance(b, &pb, a, &pa);
                assert_close(s.distance, r.distance, 1e-8, &format!("{what}: swapped distance"));
                if (s.normal + r.normal).norm() > 1e-5 {
                    assert_alternative_optimum(b, &pb, a, &pa, &s, &what);
                }
            }
        }
    }
    // The random poses must exercise both regimes.
    assert!(
        penetrating > cases / 5 && penetrating < cases * 4 / 5,
        "{penetrating} of {cases}"
    );
}

/// A result whose normal differs from the expected one is still right if it attains the
/// distance: the support gap along its normal equals the reported distance.
fn assert_alternative_optimum(
    a: &Collider,
    pa: &Isometry3<f64>,
    b: &Collider,
    pb: &Isometry3<f64>,
    r: &ry_geo::PairDistance,
    what: &str,
) {
    let n = r.normal;
    let low_a = pa * a.local_support_point(&(pa.inverse_transform_vector(&-n)));
    let high_b = pb * b.local_support_point(&pb.inverse_transform_vector(&n));
    let gap = (low_a - high_b).dot(&n);
    assert!(
        (gap - r.distance).abs() < 1e-6,
        "{what}: normal {n:?} gives gap {gap}, distance {}",
        r.distance
    );
}

fn box_vertices(half: &Vector3<f64>, pose: &Isometry3<f64>) -> Vec<Point3<f64>> {
    let mut v = Vec::new();
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                v.push(pose * Point3::new(sx * half.x, sy * half.y, sz * half.z));
            }
        }
    }
    v
}

fn box_edges(half: &Vector3<f64>, pose: &Isometry3<f64>) -> Vec<(Point3<f64>, Point3<f64>)> {
    let v = box_vertices(half, pose);
    let mut edges = Vec::new();
    for i in 0..8usize {
        for bit in [1usize, 2, 4] {
            if i & bit == 0 {
                edges.push((v[i], v[i | bit]));
            }
        }
    }
    edges
}

fn point_box_distance(p: &Point3<f64>, half: &Vector3<f64>, pose: &Isometry3<f64>) -> f64 {
    let q = pose.inverse_transform_point(p);
    let c = Point3::new(
        q.x.clamp(-half.x, half.x),
        q.y.clamp(-half.y, half.y),
        q.z.clamp(-half.z, half.z),
    );
    (q - c).norm()
}

/// Segment-segment distance as the minimum of the convex quadratic |a(s) − b(t)|² over
/// [0, 1]²: the interior stationary point if it is feasible, else the best point on one of the
/// four sides (each a clamped 1-D minimisation). Independent of the library's closed form.
fn segment_distance(a: (Point3<f64>, Point3<f64>), b: (Point3<f64>, Point3<f64>)) -> f64 {
    let (u, v, w) = (a.1 - a.0, b.1 - b.0, a.0 - b.0);
    let at = |s: f64, t: f64| (w + u * s - v * t).norm();
    let (uu, uv, vv, uw, vw) = (u.dot(&u), u.dot(&v), v.dot(&v), u.dot(&w), v.dot(&w));
    let mut best = f64::INFINITY;
    let det = uu * vv - uv * uv;
    if det > 1e-14 {
        let s = (uv * vw - vv * uw) / det;
        let t = (uu * vw - uv * uw) / det;
        if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
            best = at(s, t);
        }
    }
    for fixed in [0.0, 1.0] {
        // s fixed: minimise over t; t fixed: minimise over s.
        let t = ((vw + uv * fixed) / vv).clamp(0.0, 1.0);
        best = best.min(at(fixed, t));
        let s = ((uv * fixed - uw) / uu).clamp(0.0, 1.0);
        best = best.min(at(s, fixed));
    }
    best
}

/// Penetration depth of two boxes by the separating axis theorem over the 15 axes.
fn sat_depth(ha: &Vector3<f64>, pa: &Isometry3<f64>, hb: &Vector3<f64>, pb: &Isometry3<f64>) -> f64 {
    let axes_a: Vec<Vector3<f64>> = (0..3).map(|i| pa.rotation * Vector3::ith(i, 1.0)).collect();
    let axes_b: Vec<Vector3<f64>> = (0..3).map(|i| pb.rotation * Vector3::ith(i, 1.0)).collect();
    let mut axes: Vec<Vector3<f64>> = axes_a.iter().chain(axes_b.iter()).copied().collect();
    for u in &axes_a {
        for v in &axes_b {
            if let Some(c) = u.cross(v).try_normalize(1e-9) {
                axes.push(c);
            }
        }
    }
    let va = box_vertices(ha, pa);
    let vb = box_vertices(hb, pb);
    let mut depth = f64::INFINITY;
    for n in axes {
        let (mina, maxa) = va.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.coords.dot(&n)), hi.max(p.coords.dot(&n)))
        });
        let (minb, maxb) = vb.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.coords.dot(&n)), hi.max(p.coords.dot(&n)))
        });
        depth = depth.min((maxa - minb).min(maxb - mina));
    }
    depth
}

#[test]
fn box_box_against_independent_reference() {
    let mut rng = Rng::new(99);
    let mut separated = 0;
    let mut penetrating = 0;
    for i in 0..400 {
        let ha = Vector3::new(
            rng.uniform(0.05, 0.3),
            rng.uniform(0.05, 0.3),
            rng.uniform(0.05, 0.3),
        );
        let hb = Vector3::new(
            rng.uniform(0.05, 0.3),
            rng.uniform(0.05, 0.3),
            rng.uniform(0.05, 0.3),
        );
        let pa = rng.pose(0.3);
        let pb = rng.pose(0.3);
        let a = Collider::new(ShapeKind::Box, &[2.0 * ha.x, 2.0 * ha.y, 2.0 * ha.z], None).unwrap();
        let b = Collider::new(ShapeKind::Box, &[2.0 * hb.x, 2.0 * hb.y, 2.0 * hb.z], None).unwrap();
        let r = pair_distance(&a, &pa, &b, &pb);
        assert_consistent(&r, 1e-7, &format!("case {i}"));
        let depth = sat_depth(&ha, &pa, &hb, &pb);
        if depth > 0.0 {
            penetrating += 1;
            assert_close(r.distance, -depth, 1e-8, &format!("case {i}: penetration depth"));
        } else {
            separated += 1;
            // Closest features of separated polytopes: a vertex against the other solid, or
            // two edges.
            let mut d = f64::INFINITY;
            for v in box_vertices(&ha, &pa) {
                d = d.min(point_box_distance(&v, &hb, &pb));
            }
            for v in box_vertices(&hb, &pb) {
                d = d.min(point_box_distance(&v, &ha, &pa));
            }
            for ea in box_edges(&ha, &pa) {
                for eb in box_edges(&hb, &pb) {
                    d = d.min(segment_distance(ea, eb));
                }
            }
            assert_close(r.distance, d, 1e-8, &format!("case {i}: separation"));
        }
    }
    assert!(
        separated > 50 && penetrating > 50,
        "{separated} separated, {penetrating} penetrating"
    );
}
