//! The sparse KOMO Jacobian against central finite differences of φ (`ry_optim::check_jacobian`,
//! step 1e-6), for objectives of order 0, 1 and 2 on pose-type features and for `angularVel`
//! (order 1), at random paths: on the Panda (`models/panda/panda.g`) and on a small chain
//! with a hinge, a quatBall and a free joint. Plus the quaternion sign alignment before
//! differencing (behaviour.md §F4) and the closed-form angular velocity of a hinge.
//!
//! Quaternion joint coordinates are differentiated as raw (unnormalized) coordinates, as
//! ry_kin's feature Jacobians are; the random paths put them on the unit sphere.

#![allow(
    clippy::expect_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failed expect is a failed test"
)]

use ry_kin::features::{FeatureSymbol as FS, Scale};
use ry_kin::Config;
use ry_komo::{Komo, KomoNlp};
use ry_optim::{check_jacobian, Nlp, ObjectiveType as OT, SparseJacobian};
use ry_rand::SplitMix64;
use ry_testutil::model;

/// Absolute FD tolerance: central differences with h = 1e-6 have truncation error
/// ~h²·|φ'''| ≈ 1e-12·(1/τ^order) and round-off ~1e-16·|φ|/h; velocities and
/// accelerations multiply by 1/τ and 1/τ² (τ = 1/3 here), so 1e-5 leaves a wide margin
/// while a wrong sign or a missing block is O(1).
const FD_TOL: f64 = 1e-5;

/// Hinge, quatBall and free joint; offsets by plain frames (no `_origin` frames).
const CHAIN: &str = "
base: {}
j1 (base): { joint: hingeY, limits: [-2, 2] }
l1 (j1): { Q: [0, 0, .3], shape: capsule, size: [.3, .04] }
j2 (l1): { joint: quatBall }
l2 (j2): { Q: [.1, 0, .25] }
tip (l2): { Q: [0, .05, .1], shape: sphere, size: [.03] }
obj (base): { joint: free }
objTip (obj): { Q: [.1, -.2, .05], shape: box, size: [.1, .1, .1] }
";

fn panda() -> Config {
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").expect("panda loads");
    c
}

fn chain() -> Config {
    let mut c = Config::new();
    c.add_str(CHAIN, None, "").expect("chain parses");
    c
}

/// A random joint vector: inside the limits (±2 where unlimited), unit quaternions.
fn random_q(c: &Config, rng: &mut SplitMix64) -> Vec<f64> {
    let (lo, hi) = c.joint_limits();
    let mut q: Vec<f64> = (0..c.joint_dim())
        .map(|i| {
            if lo[i] < hi[i] {
                rng.uniform(lo[i] + 0.05, hi[i] - 0.05)
            } else {
                rng.uniform(-2.0, 2.0)
            }
        })
        .collect();
    let layout = c.layout();
    for &f in &layout.active {
        let Some(j) = &c.frames()[f].joint else { continue };
        let (Some(col), Some(off)) = (layout.q_index[f], j.kind.quaternion_offset()) else {
            continue;
        };
        let s = col + off;
        let quat: Vec<f64> = (0..4).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let norm = quat.iter().map(|v| v * v).sum::<f64>().sqrt();
        for k in 0..4 {
            q[s + k] = quat[k] / norm;
        }
    }
    q
}

/// The prefix stays at the configuration's state; the T optimized slices get random q.
fn random_path(k: &Komo, c: &Config, rng: &mut SplitMix64) -> Vec<f64> {
    (0..k.t()).flat_map(|_| random_q(c, rng)).collect()
}

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_string()).collect()
}

/// Order 0, 1, 2 of every (symbol, frames) plus angularVel at order 1, on a KOMO(C, 1, S, 2)
/// (T = S slices; with S = 2 the acceleration at t = 1 still spans prefix and path).
fn objectives_on(c: &Config, slices: usize, one: &str, two: [&str; 2]) -> Komo {
    let mut k = Komo::new(c, 1.0, slices, 2, false, 1.0).expect("komo");
    let singles = [FS::Position, FS::Quaternion, FS::Pose, FS::VectorZ];
    let pairs = [
        FS::PositionDiff,
        FS::ScalarProductXZ,
        FS::QuaternionDiff,
        FS::PoseRel,
    ];
    for order in 0..=2 {
        for s in singles {
            k.add_objective(&[], s, &names(&[one]), OT::Sos, Scale::None, vec![], Some(order))
                .unwrap_or_else(|e| panic!("{s:?} order {order}: {e}"));
        }
        for s in pairs {
            k.add_objective(&[], s, &names(&two), OT::Eq, Scale::None, vec![], Some(order))
                .unwrap_or_else(|e| panic!("{s:?} order {order}: {e}"));
        }
    }
    k.add_objective(
        &[],
        FS::AngularVel,
        &names(&[one]),
        OT::Sos,
        Scale::None,
        vec![],
        Some(1),
    )
    .expect("angularVel");
    // A scaled and targeted objective: the scale multiplies after the target.
    k.add_objective(
        &[0.5, 1.0],
        FS::Position,
        &names(&[one]),
        OT::Ineq,
        Scale::Vector(vec![2.0, -1.0, 0.5]),
        vec![0.1, 0.2, 0.3],
        Some(1),
    )
    .expect("scaled");
    k.add_control_objective(&[], 2, 1.0, vec![], 0, 0).expect("acc");
    k
}

fn check_random_paths(c: &mut Config, k: &mut Komo, seed: u64, paths: usize) {
    let mut rng = SplitMix64::new(seed);
    for p in 0..paths {
        // A random prefix too: the prefix columns are absent, but its values enter φ.
        let q_prefix = random_q(c, &mut rng);
        c.set_joint_state(&q_prefix).expect("prefix q");
        for t in -(k.k_order() as i64)..0 {
            k.slice_mut(t)
                .expect("prefix")
                .set_joint_state(&q_prefix)
                .expect("prefix q");
        }
        let x = random_path(k, c, &mut rng);
        let mut nlp = KomoNlp::new(k);
        let r = check_jacobian(&mut nlp, &x, FD_TOL).expect("evaluates");
        let name = k.feature_names().get(r.row).cloned().unwrap_or_default();
        assert!(
            r.passed,
            "path {p}: row {} ({name}) col {}: analytic {} vs numeric {} (error {})",
            r.row, r.col, r.analytic, r.numeric, r.max_error
        );
    }
}

#[test]
fn panda_jacobian_matches_finite_differences() {
    let mut c = panda();
    let mut k = objectives_on(&c, 3, "gripper", ["gripper", "panda_joint4"]);
    assert_eq!(k.n(), 7);
    check_random_paths(&mut c, &mut k, 7, 2);
}

#[test]
fn chain_with_quat_ball_and_free_joint_jacobian_matches_finite_differences() {
    let mut c = chain();
    assert_eq!(c.joint_dim(), 1 + 4 + 7);
    let mut k = objectives_on(&c, 2, "tip", ["tip", "objTip"]);
    check_random_paths(&mut c, &mut k, 11, 2);
    // The free body alone, as a single frame and relative to the chain.
    let mut k = objectives_on(&c, 2, "objTip", ["objTip", "l1"]);
    check_random_paths(&mut c, &mut k, 12, 1);
}

#[test]
fn jacobian_columns_of_a_velocity_only_touch_its_two_slices() {
    let c = panda();
    let mut k = Komo::new(&c, 1.0, 4, 2, false, 1.0).expect("komo");
    k.add_objective(
        &[0.75],
        FS::Position,
        &names(&["gripper"]),
        OT::Sos,
        Scale::None,
        vec![],
        Some(1),
    )
    .expect("vel");
    assert_eq!(k.objectives()[0].steps, vec![2]);
    let mut rng = SplitMix64::new(3);
    let x = random_path(&k, &c, &mut rng);
    let mut nlp = KomoNlp::new(&mut k);
    let mut phi = Vec::new();
    let mut jac = SparseJacobian::default();
    nlp.evaluate(&x, &mut phi, &mut jac).expect("evaluates");
    assert_eq!(phi.len(), 3);
    // slices 1 and 2 are columns 7…20
    assert!(
        jac.triplets.iter().all(|&(_, col, _)| (7..21).contains(&col)),
        "{:?}",
        jac.triplets
    );
    assert!(
        jac.triplets.iter().any(|&(_, col, _)| col < 14) && jac.triplets.iter().any(|&(_, col, _)| col >= 14)
    );
}

/// A hinge about x with limits beyond ±π: its quaternion changes sign between θ = 3 and
/// θ = −3 although the rotations differ by only Δ = 2π − 6. Objectives of order ≥ 1 on
/// quaternions align each older quaternion with the next newer one before differencing, so
/// the differences are those of the continuous half-angle curve u(b) = (cos b, sin b),
/// b = θ/2 unwrapped: |φ_vel|·τ = |u(b_t) − u(b_{t−1})| = 2·sin(Δ/4), not ≈ 2.
#[test]
fn quaternion_sign_is_aligned_before_differencing() {
    // b sits on the hinge axis, so its position does not move.
    let scene = "base: {}\nh (base): { joint: hingeX, limits: [-4, 4] }\nb (h): { Q: [.2, 0, 0] }\n";
    let mut c = Config::new();
    c.add_str(scene, None, "").expect("scene");
    c.set_joint_state(&[3.0]).expect("q");
    let mut k = Komo::new(&c, 1.0, 2, 2, false, 1.0).expect("komo");
    let tau = k.tau();
    k.add_objective(
        &[],
        FS::Quaternion,
        &names(&["b"]),
        OT::Sos,
        Scale::None,
        vec![],
        Some(1),
    )
    .expect("quat vel");
    k.add_objective(
        &[],
        FS::Pose,
        &names(&["b"]),
        OT::Sos,
        Scale::None,
        vec![],
        Some(1),
    )
    .expect("pose vel");
    k.add_objective(
        &[],
        FS::Quaternion,
        &names(&["b"]),
        OT::Sos,
        Scale::None,
        vec![],
        Some(2),
    )
    .expect("quat acc");
    // prefix θ = 3, 3; slice 0: θ = −3; slice 1: θ = −2.9
    let x = [-3.0, -2.9];
    let mut nlp = KomoNlp::new(&mut k);
    let mut phi = Vec::new();
    let mut jac = SparseJacobian::default();
    nlp.evaluate(&x, &mut phi, &mut jac).expect("evaluates");
    assert_eq!(phi.len(), 2 * 4 + 2 * 7 + 2 * 4);
    let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
    // Unwrapped half-angles of θ = 3 (as 3 − 2π), −3, −2.9.
    let u = |b: f64| [b.cos(), b.sin()];
    let (bp, b0, b1) = ((3.0 - 2.0 * std::f64::consts::PI) / 2.0, -1.5, -1.45);
    let d1 = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let vel0 = d1(u(b0), u(bp)) / tau;
    let vel1 = d1(u(b1), u(b0)) / tau;
    let acc1 = {
        let (a, m, z) = (u(b1), u(b0), u(bp));
        ((a[0] - 2.0 * m[0] + z[0]).powi(2) + (a[1] - 2.0 * m[1] + z[1]).powi(2)).sqrt() / (tau * tau)
    };
    let close = |g: f64, w: f64, what: &str, v: &[f64]| {
        assert!((g - w).abs() < 1e-9, "{what}: |φ| = {g}, expected {w} ({v:?})")
    };
    close(norm(&phi[0..4]), vel0, "quaternion vel t=0", &phi[0..4]);
    close(norm(&phi[4..8]), vel1, "quaternion vel t=1", &phi[4..8]);
    close(norm(&phi[8..11]), 0.0, "pose vel t=0, position", &phi[8..15]);
    close(norm(&phi[11..15]), vel0, "pose vel t=0, quaternion", &phi[8..15]);
    close(norm(&phi[18..22]), vel1, "pose vel t=1, quaternion", &phi[15..22]);
    // acc t=0 spans θ = 3, 3, −3: |u(b0) − u(bp)|/τ²; t=1 spans 3, −3, −2.9.
    close(norm(&phi[22..26]), vel0 / tau, "quaternion acc t=0", &phi[22..26]);
    close(norm(&phi[26..30]), acc1, "quaternion acc t=1", &phi[26..30]);
    // And the Jacobian stays consistent with the aligned differences.
    let r = check_jacobian(&mut nlp, &x, FD_TOL).expect("check");
    assert!(r.passed, "{r:?}");
}

/// angularVel of a hinge about x from θ0 to θ1 in one step: with w = 2·vec((q1 − q0) ⊗ q0*)/τ,
/// w = 2·sin(Δθ/2)/τ · x̂ (the first-order approximation of the angular velocity Δθ/τ).
#[test]
fn angular_velocity_of_a_hinge_in_closed_form() {
    let scene = "base: {}\nh (base): { joint: hingeX, limits: [-4, 4] }\nb (h): { Q: [0, .1, .2] }\n";
    let mut c = Config::new();
    c.add_str(scene, None, "").expect("scene");
    c.set_joint_state(&[0.1]).expect("q");
    let mut k = Komo::new(&c, 1.0, 2, 1, false, 1.0).expect("komo");
    k.add_objective(
        &[],
        FS::AngularVel,
        &names(&["b"]),
        OT::Sos,
        Scale::None,
        vec![],
        Some(1),
    )
    .expect("angularVel");
    let x = [0.3, 0.2];
    let mut nlp = KomoNlp::new(&mut k);
    let mut phi = Vec::new();
    let mut jac = SparseJacobian::default();
    nlp.evaluate(&x, &mut phi, &mut jac).expect("evaluates");
    let tau = 0.5;
    let w = |d: f64| 2.0 * (d / 2.0).sin() / tau;
    let want = [w(0.2), 0.0, 0.0, w(-0.1), 0.0, 0.0];
    for (i, (g, e)) in phi.iter().zip(want).enumerate() {
        assert!(
            (g - e).abs() < 1e-9,
            "angularVel[{i}] = {g}, expected {e} ({phi:?})"
        );
    }
}

#[test]
fn angular_vel_at_order_zero_is_rejected() {
    let c = chain();
    let mut k = Komo::new(&c, 1.0, 2, 1, false, 1.0).expect("komo");
    assert!(k
        .add_objective(
            &[],
            FS::AngularVel,
            &names(&["tip"]),
            OT::Sos,
            Scale::None,
            vec![],
            Some(0)
        )
        .is_err());
    // order −1 means the feature's own minimum order (1)
    let i = k
        .add_objective(
            &[],
            FS::AngularVel,
            &names(&["tip"]),
            OT::Sos,
            Scale::None,
            vec![],
            None,
        )
        .expect("default order");
    assert_eq!(k.objectives()[i].order, 1);
}

/// The prefix is the initial configuration, so with q constant over the path every
/// velocity and acceleration vanishes and φ of order 0 equals the configuration's feature.
#[test]
fn constant_path_has_zero_derivatives() {
    let mut c = chain();
    let mut rng = SplitMix64::new(5);
    let q = random_q(&c, &mut rng);
    c.set_joint_state(&q).expect("q");
    let mut k = Komo::new(&c, 1.0, 3, 2, false, 1.0).expect("komo");
    for order in 1..=2 {
        for s in [FS::Position, FS::Quaternion, FS::Pose, FS::VectorZ] {
            k.add_objective(
                &[],
                s,
                &names(&["tip"]),
                OT::Sos,
                Scale::None,
                vec![],
                Some(order),
            )
            .expect("objective");
        }
        k.add_objective(
            &[],
            FS::PositionDiff,
            &names(&["tip", "objTip"]),
            OT::Sos,
            Scale::None,
            vec![],
            Some(order),
        )
        .expect("objective");
    }
    k.add_objective(
        &[],
        FS::AngularVel,
        &names(&["tip"]),
        OT::Sos,
        Scale::None,
        vec![],
        Some(1),
    )
    .expect("angularVel");
    k.add_control_objective(&[], 1, 1.0, vec![], 0, 0).expect("vel");
    k.add_control_objective(&[], 2, 1.0, vec![], 0, 0).expect("acc");
    k.init_with_constant(&q).expect("constant");
    let x = k.x();
    let mut nlp = KomoNlp::new(&mut k);
    let mut phi = Vec::new();
    let mut jac = SparseJacobian::default();
    nlp.evaluate(&x, &mut phi, &mut jac).expect("evaluates");
    let worst = phi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(worst < 1e-9, "max |φ| = {worst}");
}
