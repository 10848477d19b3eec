//! Path initializations (`initWithConstant`, `initWithPath`, `initWithWaypoints` piecewise
//! constant and interpolated), `updateRootObjects`, and small solves whose optimum is known
//! in closed form (behaviour.md §O4: the transX IK, x = 1; RAI's recorded x = 0.999167).
//!
//! RAI 0.4.2's `initWithWaypoints` crashes the process (segmentation fault, also on
//! pandaSingle with 7-dim waypoints), so its expected slices here follow behaviour.md §O1.4 and
//! the rule documented on `Komo::init_with_waypoints`: waypoint i sits at phase time
//! (i + 1)/waypointSlicesPerPhase; piecewise constant fills the slices since the previous
//! waypoint with it, interpolation goes linearly from the previous waypoint (the first from
//! the initial state); later slices keep the last waypoint.

#![allow(
    clippy::expect_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failed expect is a failed test"
)]

use ry_kin::features::{FeatureSymbol as FS, Scale};
use ry_kin::transform::pose_from_7;
use ry_kin::Config;
use ry_komo::{Komo, KomoNlp};
use ry_optim::{Method, Nlp, ObjectiveType as OT, Solver, SolverOptions, SparseJacobian};
use ry_testutil::model;

const TOL: f64 = 1e-12;
const TRANSX: &str = "base: {}\nslider (base): { joint: transX, limits: [-10, 10] }\ne (slider): { shape: sphere, size: [.05] }\n";

fn transx() -> Config {
    let mut c = Config::new();
    c.add_str(TRANSX, None, "").expect("scene");
    c.set_joint_state(&[0.5]).expect("q");
    c
}

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_string()).collect()
}

fn flat(path: &[Vec<f64>]) -> Vec<f64> {
    path.iter().flatten().copied().collect()
}

fn assert_vec(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: {got:?} vs {want:?}");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= TOL,
            "{what}[{i}]: got {g}, expected {w}\n got {got:?}\nwant {want:?}"
        );
    }
}

#[test]
fn init_with_constant_and_path() {
    let c = transx();
    let mut k = Komo::new(&c, 1.0, 3, 2, false, 1.0).expect("komo");
    assert_vec(&k.x(), &[0.5; 3], "a new path is the initial state");
    k.init_with_constant(&[1.5]).expect("constant");
    assert_vec(&k.x(), &[1.5; 3], "constant");
    k.init_with_path(&[vec![1.0], vec![2.0], vec![3.0]])
        .expect("path");
    assert_vec(&k.x(), &[1.0, 2.0, 3.0], "path");
    assert!(
        k.init_with_path(&[vec![1.0], vec![2.0]]).is_err(),
        "2 rows for T = 3"
    );
    assert!(k.init_with_constant(&[1.0, 2.0]).is_err(), "2 values for n = 1");
    // the prefix is never touched
    assert_vec(&k.slice(-1).expect("prefix").joint_state(), &[0.5], "prefix");
    assert_vec(&k.slice(-2).expect("prefix").joint_state(), &[0.5], "prefix");
}

#[test]
fn init_with_waypoints_piecewise_constant() {
    let c = transx();
    // P = 2, S = 4: waypoints at phase times 1, 2 → steps 3, 7.
    let mut k = Komo::new(&c, 2.0, 4, 1, false, 1.0).expect("komo");
    k.init_with_waypoints(&[vec![1.0], vec![2.0]], 1, false)
        .expect("waypoints");
    assert_vec(
        &flat(&k.path()),
        &[1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 2.0],
        "piecewise constant",
    );
    // Two waypoints per phase: phase times 0.5, 1, 1.5, 2 → steps 1, 3, 5, 7.
    let mut k = Komo::new(&c, 2.0, 4, 1, false, 1.0).expect("komo");
    k.init_with_waypoints(&[vec![1.0], vec![2.0], vec![3.0], vec![4.0]], 2, false)
        .expect("waypoints");
    assert_vec(
        &flat(&k.path()),
        &[1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 4.0, 4.0],
        "2 per phase",
    );
    // Fewer waypoints than phases: the rest keeps the last one.
    let mut k = Komo::new(&c, 3.0, 2, 1, false, 1.0).expect("komo");
    k.init_with_waypoints(&[vec![1.0]], 1, false).expect("waypoints");
    assert_vec(&flat(&k.path()), &[1.0; 6], "one waypoint");
}

#[test]
fn init_with_waypoints_interpolated() {
    let c = transx();
    let mut k = Komo::new(&c, 2.0, 4, 1, false, 1.0).expect("komo");
    k.init_with_waypoints(&[vec![1.0], vec![2.0]], 1, true)
        .expect("waypoints");
    // From the initial 0.5 to 1 over steps 0…3, then 1 → 2 over steps 4…7.
    assert_vec(
        &flat(&k.path()),
        &[0.625, 0.75, 0.875, 1.0, 1.25, 1.5, 1.75, 2.0],
        "interpolated",
    );
    // On the Panda, entry by entry.
    let mut p = Config::new();
    p.add_file(&model("panda/panda.g"), "").expect("panda");
    let q0 = p.joint_state();
    let w1: Vec<f64> = q0.iter().map(|v| v + 0.2).collect();
    let w2: Vec<f64> = q0.iter().map(|v| v - 0.1).collect();
    let mut k = Komo::new(&p, 2.0, 2, 2, false, 1.0).expect("komo");
    k.init_with_waypoints(&[w1.clone(), w2.clone()], 1, true)
        .expect("waypoints");
    let path = k.path();
    for i in 0..7 {
        let want = [q0[i] + 0.1, w1[i], 0.5 * (w1[i] + w2[i]), w2[i]];
        let got: Vec<f64> = path.iter().map(|q| q[i]).collect();
        assert_vec(&got, &want, &format!("joint {i}"));
    }
}

#[test]
fn init_with_waypoints_rejects_wrong_length() {
    let c = transx();
    let mut k = Komo::new(&c, 2.0, 4, 1, false, 1.0).expect("komo");
    assert!(k.init_with_waypoints(&[vec![1.0, 2.0]], 1, false).is_err());
}

/// A root target moved in the original configuration enters every slice, prefix included,
/// together with what hangs rigidly on it; jointed frames keep the path's coordinates.
#[test]
fn update_root_objects_moves_a_root_target_in_every_slice() {
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").expect("panda");
    c.add_str(
        "target: { X: [.3, .2, .5] }\ntargetTip (target): { Q: [0, 0, .1] }\n",
        None,
        "",
    )
    .expect("target");
    let target = c.get("target").expect("target");
    let tip = c.get("targetTip").expect("tip");
    let mut k = Komo::new(&c, 1.0, 3, 2, false, 1.0).expect("komo");
    k.add_objective(
        &[],
        FS::PositionDiff,
        &names(&["gripper", "target"]),
        OT::Eq,
        Scale::None,
        vec![],
        None,
    )
    .expect("objective");
    let q = c.joint_state();
    let path_before = k.path();
    let eval = |k: &mut Komo| {
        let x = k.x();
        let mut nlp = KomoNlp::new(k);
        let mut phi = Vec::new();
        let mut jac = SparseJacobian::default();
        nlp.evaluate(&x, &mut phi, &mut jac).expect("evaluates");
        phi
    };
    let phi_before = eval(&mut k);
    // Move the target by d.
    let d = [0.1, -0.3, 0.2];
    c.set_world(target, pose_from_7(&[0.4, -0.1, 0.7, 1.0, 0.0, 0.0, 0.0]))
        .expect("move");
    c.ensure_kinematics();
    k.update_root_objects(&mut c).expect("update");
    for t in -2..3 {
        let s = k.slice_mut(t).expect("slice");
        s.ensure_kinematics();
        let p = s.world_cached(target).translation.vector;
        assert_vec(p.as_slice(), &[0.4, -0.1, 0.7], &format!("target in slice {t}"));
        let pt = s.world_cached(tip).translation.vector;
        assert_vec(
            pt.as_slice(),
            &[0.4, -0.1, 0.8],
            &format!("target child in slice {t}"),
        );
        assert_vec(&s.joint_state(), &q, &format!("joints of slice {t}"));
    }
    assert_eq!(k.path(), path_before);
    // positionDiff(gripper, target) shifts by −d in every slice.
    let phi_after = eval(&mut k);
    for t in 0..3 {
        for i in 0..3 {
            let shift = phi_after[3 * t + i] - phi_before[3 * t + i];
            assert!(
                (shift + d[i]).abs() < 1e-12,
                "slice {t} entry {i}: shift {shift}, expected {}",
                -d[i]
            );
        }
    }
    // A configuration with other frames is rejected.
    let mut other = Config::new();
    other.add_str("a: {}\n", None, "").expect("a");
    assert!(k.update_root_objects(&mut other).is_err());
}

/// behaviour.md §O4: sos (x − 2)² + x² on the transX joint → x = 1 (RAI: 0.999167, 6 evals).
#[test]
fn transx_ik_reaches_the_closed_form_optimum() {
    for method in [Method::AugmentedLag, Method::Sqp] {
        let c = transx();
        let mut k = Komo::new(&c, 1.0, 1, 0, false, 1.0).expect("komo");
        k.add_objective(
            &[],
            FS::Position,
            &names(&["e"]),
            OT::Sos,
            Scale::Vector(vec![1.0]),
            vec![2.0, 0.0, 0.0],
            None,
        )
        .expect("position");
        k.add_objective(
            &[],
            FS::QItself,
            &[],
            OT::Sos,
            Scale::Vector(vec![1.0]),
            vec![],
            None,
        )
        .expect("jointState");
        let mut nlp = KomoNlp::new(&mut k);
        let mut solver = Solver::new(SolverOptions {
            verbose: 0,
            ..SolverOptions::with_method(method)
        });
        let ret = solver.solve(&mut nlp, Some(&[0.5])).expect("solves");
        // README tolerance for solver results: 2e-3.
        assert!((ret.x[0] - 1.0).abs() < 2e-3, "{method:?}: x = {}", ret.x[0]);
        assert!(ret.feasible && ret.eq == 0.0 && ret.ineq == 0.0);
        // sos at the optimum: (1 − 2)² + 1² = 2
        assert!((ret.sos - 2.0).abs() < 1e-4, "{method:?}: sos {}", ret.sos);
        assert!(ret.evals >= 2);
    }
}

/// An equality-constrained path: reach x = 3 at the end (eq), minimal acceleration.
/// Without other costs the optimum is exact: eq ≤ 1e-3 and the end slice at the target.
#[test]
fn constrained_path_reaches_its_end_target() {
    let c = transx();
    let mut k = Komo::new(&c, 1.0, 5, 2, false, 1.0).expect("komo");
    k.add_control_objective(&[], 2, 1.0, vec![], 0, 0).expect("acc");
    k.add_objective(
        &[1.0],
        FS::Position,
        &names(&["e"]),
        OT::Eq,
        Scale::Vector(vec![10.0]),
        vec![3.0, 0.0, 0.0],
        None,
    )
    .expect("end");
    k.add_objective(
        &[1.0],
        FS::QItself,
        &[],
        OT::Eq,
        Scale::Vector(vec![1.0]),
        vec![],
        Some(1),
    )
    .expect("rest");
    let x0 = k.x();
    let mut nlp = KomoNlp::new(&mut k);
    let mut solver = Solver::new(SolverOptions::quiet());
    solver.options_mut().method = Method::Sqp;
    let ret = solver.solve(&mut nlp, Some(&x0)).expect("solves");
    assert!(ret.feasible && ret.eq <= 1e-3, "{ret}");
    let last = *ret.x.last().expect("T = 5");
    assert!((last - 3.0).abs() < 1e-3, "end at {last}");
    // Monotone motion from 0.5 to 3 (a minimum-acceleration path does not overshoot here).
    let mut prev = 0.5;
    for v in &ret.x {
        assert!(*v >= prev - 1e-6, "path {:?}", ret.x);
        prev = *v;
    }
    // After a solve, the binding leaves the path at ret.x; here we set it ourselves.
    k.set_x(&ret.x).expect("set");
    assert_vec(&k.x(), &ret.x, "path");
    let nlp = KomoNlp::new(&mut k);
    assert_eq!(nlp.dimension(), 5);
}
