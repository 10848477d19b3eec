//! Frame dofs (`addFrameDof`) and sub-problems (`getSubProblem`) on pandaSingle with a box
//! on the table: the decision-vector layout (one coordinate set for a stable dof, one per
//! slice otherwise), the frames in every slice, the pick-and-place waypoint problem of the
//! manipulation helper (a stable free frame below the gripper, the box snapped onto it),
//! its sparse Jacobian against finite differences, and what the sub-problems hand on.

#![allow(
    clippy::expect_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failed expect is a failed test"
)]

use ry_kin::features::{FeatureSymbol as FS, Scale};
use ry_kin::{Config, JointType, Pose};
use ry_komo::{Komo, KomoNlp, SwitchMode};
use ry_optim::{check_jacobian, ObjectiveType as OT, Solver, SolverOptions};

const SCENE: &str = "
box: { X: [-.25, .1, .68], shape: ssBox, size: [.06, .06, .06, .005], contact: 1 }
";

fn scene() -> Config {
    let mut c = Config::new();
    let path = ry_testutil::model("scenarios/pandaSingle.g");
    c.add_file(&path, "").expect("pandaSingle loads");
    c.add_str(SCENE, None, "").expect("box");
    c
}

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_string()).collect()
}

fn world(k: &Komo, t: i64, name: &str) -> Pose {
    let mut c = k.slice(t).expect("slice").clone();
    let f = c.get(name).expect("frame");
    c.world(f).expect("pose")
}

fn close(a: &Pose, b: &Pose, tol: f64) -> bool {
    (a.translation.vector - b.translation.vector).norm() <= tol && a.rotation.angle_to(&b.rotation) <= tol
}

/// The helper's pick-and-place waypoints: 2 phases of one slice, kOrder 1, a stable free
/// frame `obj_grasp` below the gripper at the box, the box snapped onto it at phase 1.
fn pick_and_place_waypoints() -> Komo {
    let mut c = scene();
    let b = c.get("box").expect("box");
    let box_pose = c.world(b).expect("pose");
    let mut k = Komo::new(&c, 2.0, 1, 1, true, 1.0).expect("komo");
    k.add_control_objective(&[], 0, 1e-2, vec![], 0, 0)
        .expect("homing");
    k.add_control_objective(&[], 1, 1e-1, vec![], 0, 0)
        .expect("velocity");
    k.add_frame_dof(
        "obj_grasp",
        Some("l_gripper"),
        Some(JointType::Free),
        true,
        Some(box_pose),
    )
    .expect("frame dof");
    k.add_rigid_switch(1.0, &names(&["obj_grasp", "box"]), true)
        .expect("snap");
    k
}

#[test]
fn a_stable_frame_dof_is_one_coordinate_set_for_the_whole_path() {
    let c = scene();
    let n = c.joint_dim();
    let frames = c.frame_count();
    let k = pick_and_place_waypoints();
    assert_eq!(k.n(), n, "the path's columns are the original joints");
    assert_eq!(k.x_dim(), 2 * n + 7);
    assert_eq!(k.path().len(), 2);
    // The frame and its origin are in the configuration and in every slice, same indices.
    assert_eq!(k.original().frame_count(), frames + 2);
    for t in -1..2 {
        let s = k.slice(t).expect("slice");
        assert_eq!(s.frame_count(), frames + 2);
        assert_eq!(s.get("obj_grasp").expect("frame").0, frames + 1);
    }
    // It starts at the box, in every slice.
    let box0 = {
        let mut c = scene();
        let b = c.get("box").expect("box");
        c.world(b).expect("pose")
    };
    for t in -1..2 {
        assert!(close(&world(&k, t, "obj_grasp"), &box0, 1e-12), "slice {t}");
    }
    // Bounds of the shared coordinates: the gripper frame has no shape, so none.
    let (lo, hi) = k.bounds();
    assert_eq!(lo.len(), k.x_dim());
    assert!(lo[..7].iter().zip(&hi[..7]).all(|(l, h)| l > h));
}

#[test]
fn moving_the_shared_coordinates_moves_the_frame_in_every_slice() {
    let mut k = pick_and_place_waypoints();
    let mut x = k.x();
    // The stable dof is owned by the prefix slice: its 7 coordinates come first.
    x[0] += 0.03;
    x[2] -= 0.02;
    k.set_x(&x).expect("x");
    let rel = |k: &Komo, t: i64| world(k, t, "l_gripper").inv_mul(&world(k, t, "obj_grasp"));
    let r0 = rel(&k, 0);
    assert!(close(&r0, &rel(&k, 1), 1e-12));
    assert!(close(&r0, &rel(&k, -1), 1e-12));
    // The box hangs on it from phase 1 (step 0) on.
    for t in 0..2 {
        assert!(close(&world(&k, t, "box"), &world(&k, t, "obj_grasp"), 1e-12));
    }
}

#[test]
fn non_stable_frame_dofs_have_coordinates_per_slice() {
    let mut c = scene();
    let b = c.get("box").expect("box");
    let box_pose = c.world(b).expect("pose");
    let n = c.joint_dim();
    let mut k = Komo::new(&c, 2.0, 1, 1, false, 1.0).expect("komo");
    k.add_frame_dof(
        "obj_trans",
        Some("table"),
        Some(JointType::TransXY),
        false,
        Some(box_pose),
    )
    .expect("frame dof");
    assert_eq!(k.x_dim(), 2 * (n + 2));
    // Limits: half the table's extent.
    let table = c.frames()[c.get("table").expect("table").0]
        .shape
        .clone()
        .expect("shape");
    let (lo, hi) = k.bounds();
    assert!((hi[n] - 0.5 * table.size[0]).abs() < 1e-12 && (lo[n + 1] + 0.5 * table.size[1]).abs() < 1e-12);
    k.add_rigid_switch(1.0, &names(&["obj_trans", "box"]), true)
        .expect("snap");
    let mut x = k.x();
    let (second, _) = k.slice_columns(1).expect("slice 1");
    x[second + n] += 0.1;
    k.set_x(&x).expect("x");
    let (p0, p1) = (world(&k, 0, "box"), world(&k, 1, "box"));
    assert!(
        (p1.translation.vector - p0.translation.vector - nalgebra::Vector3::new(0.1, 0.0, 0.0)).norm()
            < 1e-12
    );
}

#[test]
fn the_waypoint_jacobian_matches_finite_differences() {
    let mut k = pick_and_place_waypoints();
    k.add_objective(
        &[1.0],
        FS::PositionDiff,
        &names(&["l_gripper", "box"]),
        OT::Eq,
        Scale::Vector(vec![1e1]),
        vec![],
        None,
    )
    .expect("grasp");
    k.add_objective(
        &[2.0],
        FS::Position,
        &names(&["box"]),
        OT::Eq,
        Scale::Vector(vec![1e1]),
        vec![0.2, 0.3, 0.9],
        None,
    )
    .expect("place");
    k.add_objective(
        &[],
        FS::AccumulatedCollisions,
        &[],
        OT::Eq,
        Scale::Vector(vec![1.0]),
        vec![],
        None,
    )
    .expect("collisions");
    let x0 = k.x();
    for trial in 0..3 {
        let x: Vec<f64> = x0
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.05 * ((i + 7 * trial) as f64).sin())
            .collect();
        let mut nlp = KomoNlp::new(&mut k);
        let r = check_jacobian(&mut nlp, &x, 1e-5).expect("check");
        assert!(r.max_error <= 1e-5, "trial {trial}: {r:?}");
    }
}

#[test]
fn pick_and_place_waypoints_solve_and_carry_the_box() {
    let mut k = pick_and_place_waypoints();
    k.add_objective(
        &[1.0],
        FS::PositionDiff,
        &names(&["l_gripper", "box"]),
        OT::Eq,
        Scale::Vector(vec![1e1]),
        vec![],
        None,
    )
    .expect("grasp");
    let target = vec![0.2, 0.25, 0.68];
    k.add_objective(
        &[2.0],
        FS::Position,
        &names(&["box"]),
        OT::Eq,
        Scale::Vector(vec![1e1]),
        target.clone(),
        None,
    )
    .expect("place");
    let mut solver = Solver::new(SolverOptions::quiet());
    let ret = {
        let x0 = k.x();
        let mut nlp = KomoNlp::new(&mut k);
        solver.solve(&mut nlp, Some(&x0)).expect("solves")
    };
    assert!(ret.feasible, "{ret}");
    k.set_x(&ret.x).expect("x");
    let box0 = world(&k, -1, "box");
    let (g1, b1, b2) = (
        world(&k, 0, "l_gripper"),
        world(&k, 0, "box"),
        world(&k, 1, "box"),
    );
    // Grasped where it stood (no jump at the snap), placed at the target.
    assert!((g1.translation.vector - box0.translation.vector).norm() < 1e-3);
    assert!((b1.translation.vector - box0.translation.vector).norm() < 1e-3);
    assert!((b2.translation.vector - nalgebra::Vector3::from_column_slice(&target)).norm() < 1e-3);
    // One offset to the gripper in both slices.
    let rel = |t: i64| world(&k, t, "l_gripper").inv_mul(&world(&k, t, "box"));
    assert!(close(&rel(0), &rel(1), 1e-9));
}

#[test]
fn sub_problems_hand_on_the_waypoints() {
    let mut k = pick_and_place_waypoints();
    let mut x = k.x();
    let (c0, _) = k.slice_columns(0).expect("slice 0");
    let (c1, _) = k.slice_columns(1).expect("slice 1");
    let n = k.n();
    for i in 0..n {
        x[c0 + i] += 0.1;
        x[c1 + i] -= 0.1;
    }
    k.set_x(&x).expect("x");
    let path = k.path();
    let start = scene().joint_state();
    let (c, q0, q1) = k.sub_problem(0).expect("phase 0");
    assert_eq!(c.joint_dim(), n);
    assert_eq!(q0, start);
    assert_eq!(q1, path[0]);
    let (c, q0, q1) = k.sub_problem(1).expect("phase 1");
    // The stable dof is not a joint of the sub-problem; the box hangs on the gripper.
    assert_eq!(c.joint_dim(), n);
    assert_eq!((q0.clone(), q1.clone()), (path[0].clone(), path[1].clone()));
    let mut c = c;
    let (g, b) = (c.get("l_gripper").expect("g"), c.get("box").expect("b"));
    let rel = c.world(g).expect("g").inv_mul(&c.world(b).expect("b"));
    c.set_joint_state(&q1).expect("q1");
    let rel1 = c.world(g).expect("g").inv_mul(&c.world(b).expect("b"));
    assert!(
        close(&rel, &rel1, 1e-12),
        "the box moves with the gripper in the sub-problem"
    );
    assert!(k.sub_problem(2).is_err());
    let c = scene();
    let mut path_problem = Komo::new(&c, 1.0, 10, 2, false, 1.0).expect("komo");
    assert!(path_problem.sub_problem(0).is_err(), "needs one slice per phase");
}

#[test]
fn non_stable_dofs_are_joints_of_later_sub_problems() {
    let mut c = scene();
    let b = c.get("box").expect("box");
    let box_pose = c.world(b).expect("pose");
    let n = c.joint_dim();
    let mut k = Komo::new(&c, 2.0, 1, 1, false, 1.0).expect("komo");
    k.add_frame_dof(
        "obj_trans",
        Some("table"),
        Some(JointType::TransXY),
        false,
        Some(box_pose),
    )
    .expect("frame dof");
    k.add_rigid_switch(1.0, &names(&["obj_trans", "box"]), true)
        .expect("snap");
    let mut x = k.x();
    let (s1, _) = k.slice_columns(1).expect("slice 1");
    x[s1 + n + 1] += 0.05;
    k.set_x(&x).expect("x");
    let (c0, _, _) = k.sub_problem(0).expect("phase 0");
    assert_eq!(c0.joint_dim(), n);
    let (c1, q0, q1) = k.sub_problem(1).expect("phase 1");
    assert_eq!(c1.joint_dim(), n + 2);
    assert!((q1[n + 1] - q0[n + 1] - 0.05).abs() < 1e-12);
}

#[test]
fn bad_frame_dofs_are_errors() {
    let c = scene();
    let mut k = Komo::new(&c, 2.0, 1, 1, false, 1.0).expect("komo");
    assert!(
        k.add_frame_dof("box", Some("table"), None, true, None).is_err(),
        "existing name"
    );
    assert!(
        k.add_frame_dof("x", Some("nope"), None, true, None).is_err(),
        "unknown parent"
    );
    k.add_mode_switch(
        &[1.0, -1.0],
        SwitchMode::StableOn,
        &names(&["table", "box"]),
        true,
    )
    .expect("stableOn");
    let e = k
        .add_frame_dof("late", Some("table"), Some(JointType::HingeZ), true, None)
        .expect_err("after stableOn");
    assert!(e.to_string().contains("before"), "{e}");
    // A frame without joint at a world pose: a root marker where asked.
    let mut k = Komo::new(&c, 1.0, 1, 0, false, 1.0).expect("komo");
    let at = Pose::translation(0.1, 0.2, 0.3);
    k.add_frame_dof("helper", None, None, true, Some(at))
        .expect("helper");
    assert_eq!(k.x_dim(), c.joint_dim());
    assert!(close(&world(&k, 0, "helper"), &at, 1e-12));
}

/// The helper's straight push: a stable hingeZ frame on the box, the box on a moving
/// transXY frame from phase 1, and alignYWithDiff (order 1) asking the hinge frame's y
/// axis to point along the box's displacement over phase 2.
#[test]
fn straight_push_alignment_jacobian_matches_finite_differences() {
    let mut c = scene();
    let b = c.get("box").expect("box");
    let box_pose = c.world(b).expect("pose");
    let mut k = Komo::new(&c, 2.0, 1, 1, false, 1.0).expect("komo");
    k.add_frame_dof(
        "obj_trans",
        Some("table"),
        Some(JointType::TransXY),
        false,
        Some(box_pose),
    )
    .expect("trans");
    k.add_rigid_switch(1.0, &names(&["obj_trans", "box"]), true)
        .expect("snap");
    k.add_frame_dof("push_start", Some("box"), Some(JointType::HingeZ), true, None)
        .expect("hinge");
    k.add_objective(
        &[2.0],
        FS::AlignYWithDiff,
        &names(&["push_start", "box"]),
        OT::Eq,
        Scale::Vector(vec![1.0]),
        vec![],
        Some(1),
    )
    .expect("align");
    k.add_objective(
        &[1.0],
        FS::NegDistance,
        &names(&["l_gripper", "box"]),
        OT::Eq,
        Scale::Vector(vec![1e1]),
        vec![-0.025],
        None,
    )
    .expect("touch");
    let x0 = k.x();
    for trial in 0..3 {
        let x: Vec<f64> = x0
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.05 * ((i + 5 * trial) as f64).cos())
            .collect();
        let mut nlp = KomoNlp::new(&mut k);
        let r = check_jacobian(&mut nlp, &x, 1e-5).expect("check");
        assert!(r.max_error <= 1e-5, "trial {trial}: {r:?}");
    }
    assert!(
        k.feature_names()
            .iter()
            .any(|n| n.starts_with("F_AlignWithDiff/vel")),
        "{:?}",
        k.feature_names()
    );
}

/// A box that sits on the table as its child without a joint (what `C.attach(table,
/// box)` leaves): the snap must not let it jump, so the grasp happens where it stands.
#[test]
fn a_box_attached_to_the_table_is_grasped_where_it_stands() {
    let mut c = scene();
    let (b, t) = (c.get("box").expect("box"), c.get("table").expect("table"));
    c.set_parent(b, Some(t), true).expect("attach");
    let box0 = c.world(b).expect("pose");
    let mut k = Komo::new(&c, 2.0, 1, 1, true, 1.0).expect("komo");
    k.add_control_objective(&[], 0, 1e-2, vec![], 0, 0)
        .expect("homing");
    k.add_control_objective(&[], 1, 1e-1, vec![], 0, 0)
        .expect("velocity");
    k.add_frame_dof(
        "obj_grasp",
        Some("l_gripper"),
        Some(JointType::Free),
        true,
        Some(box0),
    )
    .expect("frame dof");
    k.add_rigid_switch(1.0, &names(&["obj_grasp", "box"]), true)
        .expect("snap");
    k.add_objective(
        &[1.0],
        FS::PositionDiff,
        &names(&["l_gripper", "box"]),
        OT::Eq,
        Scale::Vector(vec![1e1]),
        vec![],
        None,
    )
    .expect("grasp");
    k.add_objective(
        &[2.0],
        FS::Position,
        &names(&["box"]),
        OT::Eq,
        Scale::Vector(vec![1e1]),
        vec![0.1, 0.25, 0.68],
        None,
    )
    .expect("place");
    let mut solver = Solver::new(SolverOptions::quiet());
    let ret = {
        let x0 = k.x();
        let mut nlp = KomoNlp::new(&mut k);
        solver.solve(&mut nlp, Some(&x0)).expect("solves")
    };
    assert!(ret.feasible, "{ret}");
    k.set_x(&ret.x).expect("x");
    assert!((world(&k, 0, "box").translation.vector - box0.translation.vector).norm() < 1e-3);
    assert!((world(&k, 0, "l_gripper").translation.vector - box0.translation.vector).norm() < 1e-3);
}

/// Mode-switch joints are stable (one set per mode): a sub-problem never makes them joints,
/// also when the object changes mode in the next phase.
#[test]
fn mode_switch_joints_are_not_joints_of_sub_problems() {
    let c = scene();
    let n = c.joint_dim();
    let mut k = Komo::new(&c, 2.0, 1, 1, false, 1.0).expect("komo");
    k.add_mode_switch(
        &[1.0, 2.0],
        SwitchMode::Stable,
        &names(&["l_gripper", "box"]),
        true,
    )
    .expect("stable");
    k.add_mode_switch(
        &[2.0, -1.0],
        SwitchMode::StableOn,
        &names(&["table", "box"]),
        false,
    )
    .expect("stableOn");
    for phase in 0..2 {
        let (c, q0, q1) = k.sub_problem(phase).expect("sub-problem");
        assert_eq!((c.joint_dim(), q0.len(), q1.len()), (n, n, n), "phase {phase}");
    }
}
