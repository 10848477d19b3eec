//! Mode switches (`addModeSwitch`, `addRigidSwitch`) on pandaSingle with a box on the
//! table: the decision-vector layout and the objectives against the numbers the real
//! `robotic` 0.4.2 gives for the same calls (tests/reference/switches.json, recorded by
//! tests/reference/generate_switches.py), the per-slice kinematic trees, the sparse
//! Jacobian against finite differences, and a pick-and-place solved to feasibility.

#![allow(
    clippy::expect_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failed expect is a failed test"
)]

use ry_kin::features::{FeatureSymbol as FS, Scale};
use ry_kin::{Config, FrameId, Pose};
use ry_komo::{Komo, KomoNlp, SwitchMode};
use ry_optim::{check_jacobian, Nlp, ObjectiveType as OT, Solver, SolverOptions};
use ry_rand::SplitMix64;

/// Central differences with h = 1e-6 (see jacobian.rs): order-2 terms scale with 1/τ²
/// (τ = 1/4 here), still far below a wrong block.
const FD_TOL: f64 = 1e-5;

/// The box of the brief: an ssBox of 6 cm on the table top (table: z = 0.6, height 0.1),
/// a root frame as in the komo_1_intro tutorial; a marker where it should be placed.
const SCENE: &str = "
box: { X: [-.25, .1, .68], shape: ssBox, size: [.06, .06, .06, .005], contact: 1 }
target: { X: [.25, .2, .68], shape: marker, size: [.1] }
";

fn scene() -> Config {
    let mut c = Config::new();
    let path = ry_testutil::model("scenarios/pandaSingle.g");
    c.add_file(&path, "").expect("pandaSingle loads");
    c.add_str(SCENE, None, "").expect("box and target");
    c
}

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_string()).collect()
}

fn id(c: &Config, name: &str) -> FrameId {
    c.get(name).expect("frame")
}

fn world(k: &Komo, t: i64, f: FrameId) -> Pose {
    let mut c = k.slice(t).expect("slice").clone();
    c.world(f).expect("pose")
}

fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol,
            "{what}[{i}]: {x} vs {y} (tol {tol})\n{a:?}\n{b:?}"
        );
    }
}

/// The brief's pick and place: grasp at phase 1 (positionDiff eq), stable gripper → box
/// over [1, 2], the box at the target at phase 2, then resting on the table.
fn pick_and_place(slices: usize, place: SwitchMode) -> Komo {
    let c = scene();
    let mut k = Komo::new(&c, 2.0, slices, 2, false, 1.0).expect("komo");
    k.add_control_objective(&[], 0, 1e-1, vec![], 0, 0)
        .expect("control 0");
    k.add_control_objective(&[], 2, 1e0, vec![], 0, 0)
        .expect("control 2");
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
    k.add_mode_switch(
        &[1.0, 2.0],
        SwitchMode::Stable,
        &names(&["l_gripper", "box"]),
        true,
    )
    .expect("pick");
    k.add_objective(
        &[2.0],
        FS::PositionDiff,
        &names(&["box", "target"]),
        OT::Eq,
        Scale::Vector(vec![1e1]),
        vec![],
        None,
    )
    .expect("place");
    k.add_mode_switch(&[2.0, -1.0], place, &names(&["table", "box"]), false)
        .expect("place switch");
    k
}

/// robotic 0.4.2, KOMO(C, 2, 4, 2): the decision dimension grows from 56 to 63 (free
/// joint, 7) to 66 (transXYPhi, 3); `getPath_qAll` has 14 entries at the pick slice 3 and
/// 10 at the place slice 7; the objectives the switches add, in RAI's order.
#[test]
fn layout_and_objectives_match_robotic() {
    let c = scene();
    let mut k = Komo::new(&c, 2.0, 4, 2, false, 1.0).expect("komo");
    assert_eq!(k.x_dim(), 56);
    k.add_mode_switch(
        &[1.0, 2.0],
        SwitchMode::Stable,
        &names(&["l_gripper", "box"]),
        true,
    )
    .expect("pick");
    assert_eq!(k.x_dim(), 63);
    k.add_mode_switch(
        &[2.0, -1.0],
        SwitchMode::StableOn,
        &names(&["table", "box"]),
        false,
    )
    .expect("place");
    assert_eq!(k.x_dim(), 66);
    let rows: Vec<usize> = k.path_all().iter().map(Vec::len).collect();
    assert_eq!(rows, vec![7, 7, 7, 14, 7, 7, 7, 10]);
    assert_eq!(k.path().len(), 8);
    assert!(k.path().iter().all(|q| q.len() == 7));
    // switches.json layout.objectives: name, order, steps, entries.
    let got: Vec<(String, usize, Vec<usize>, usize)> = k
        .objectives()
        .iter()
        .map(|o| (o.name.clone(), o.order, o.steps.clone(), o.dims.iter().sum()))
        .collect();
    let want = vec![
        ("F_Pose/vel[box]".to_string(), 1, vec![3], 7),
        ("F_LinAngVel/acc[box]".to_string(), 2, vec![4], 6),
        ("F_PoseRel/vel[box,l_gripper]".to_string(), 1, vec![7], 7),
        // At time 2 shifted by +1: beyond T − 1, no entries (RAI: the same 6 + 0 entries).
        ("F_LinAngVel/acc[box]".to_string(), 2, vec![], 0),
    ];
    assert_eq!(got, want);
    let types: Vec<OT> = k.objectives().iter().map(|o| o.ot).collect();
    assert_eq!(types, vec![OT::Eq; 4]);
    let rep = k.report().expect("report");
    // RAI reports the slices of `times`, without the +1 shift.
    let slices: Vec<[i64; 2]> = rep.iter().map(|r| r.slices).collect();
    assert_eq!(slices, vec![[3, 3], [3, 3], [7, 7], [7, 7]]);
    assert_eq!(rep[2].frames, names(&["box", "l_gripper"]));
    // Bounds of the switch joints (switches.json layout.bounds): the free joint's
    // translation ±0.9·0.06 (the box; the gripper is a marker), quaternion ±1.1; on the
    // table ±1.25 (half its 2.5 m) and ±2π.
    let (lo, hi) = k.bounds();
    let t = 0.9 * 0.06;
    assert_close(
        &lo[28..35],
        &[-t, -t, -t, -1.1, -1.1, -1.1, -1.1],
        1e-12,
        "free lo",
    );
    assert_close(&hi[28..35], &[t, t, t, 1.1, 1.1, 1.1, 1.1], 1e-12, "free hi");
    // RAI's RAI_2PI is 6.283195307179587 (sic, 1e-5 above 2π).
    let yaw = 6.283_195_307_179_587;
    assert_close(&lo[63..66], &[-1.25, -1.25, -yaw], 1e-15, "stableOn lo");
    assert_close(&hi[63..66], &[1.25, 1.25, yaw], 1e-15, "stableOn hi");
    // The robot joints keep the Panda's limits in every block.
    assert_close(&lo[..7], &lo[35..42], 0.0, "robot bounds");
}

/// The switch re-parents the box in the slices of its mode; before, it is untouched.
/// `stable` keeps the box where it is; `stableOn` puts it on the table top at height
/// ½(0.1 + 0.06) above the table's center, keeping x, y and the yaw.
#[test]
fn slices_differ_in_their_trees() {
    let k = pick_and_place(4, SwitchMode::StableOn);
    let c = scene();
    let (bx, gr, table) = (id(&c, "box"), id(&c, "l_gripper"), id(&c, "table"));
    let box0 = c.clone().world(bx).expect("box");
    for t in -2..8 {
        let s = k.slice(t).expect("slice");
        let parent = s.frames()[bx.0].parent;
        match t {
            ..=2 => assert_eq!(parent, None, "slice {t}: the box is a root before the pick"),
            3..=6 => assert_eq!(parent, Some(gr), "slice {t}"),
            _ => {
                let p = parent.expect("parent");
                assert_eq!(s.frames()[p.0].name, "box_origin");
                assert_eq!(s.frames()[p.0].parent, Some(table));
                let rel = s.rel(p).expect("rel");
                assert_close(
                    rel.translation.vector.as_slice(),
                    &[0.0, 0.0, 0.08],
                    1e-12,
                    "stableOn offset",
                );
            }
        }
        let w = world(&k, t, bx);
        assert_close(
            w.translation.vector.as_slice(),
            box0.translation.vector.as_slice(),
            1e-12,
            &format!("box at slice {t}"),
        );
        assert!(w.rotation.angle_to(&box0.rotation) < 1e-12, "slice {t}");
    }
    assert_eq!(k.switch_frames(2), vec![]);
    assert_eq!(k.switch_frames(4), vec![(bx, 3)]);
    assert_eq!(k.switch_frames(7), vec![(bx, 7)]);
    // Frames added by a switch are appended; the configuration as given keeps its count.
    assert_eq!(k.slice(7).expect("7").frame_count(), c.frame_count() + 1);
    assert_eq!(k.frame_count(), c.frame_count());
}

/// A random path (robot joints inside their limits, switch coordinates inside theirs,
/// the free joint's quaternion at random unit and non-unit values) and the Jacobian of
/// every kind of objective across the switches, against central differences.
#[test]
fn jacobian_with_switches_matches_finite_differences() {
    let c = scene();
    let mut k = Komo::new(&c, 3.0, 3, 2, false, 1.0).expect("komo");
    let frames = |v: &[&str]| names(v);
    k.add_control_objective(&[], 2, 1.0, vec![], 0, 0)
        .expect("control");
    k.add_control_objective(&[], 0, 0.5, vec![], 0, 0)
        .expect("control 0");
    k.add_objective(
        &[],
        FS::QItself,
        &[],
        OT::Sos,
        Scale::Vector(vec![1.0]),
        vec![],
        Some(1),
    )
    .expect("qItself vel");
    k.add_objective(
        &[],
        FS::JointLimits,
        &[],
        OT::Ineq,
        Scale::Vector(vec![1.0]),
        vec![],
        Some(0),
    )
    .expect("limits");
    k.add_objective(
        &[],
        FS::QQuaternionNorms,
        &[],
        OT::Eq,
        Scale::Vector(vec![3.0]),
        vec![],
        Some(0),
    )
    .expect("norms");
    k.add_objective(
        &[],
        FS::Position,
        &frames(&["box"]),
        OT::Sos,
        Scale::Vector(vec![1.0]),
        vec![],
        Some(2),
    )
    .expect("box acc");
    k.add_objective(
        &[],
        FS::Quaternion,
        &frames(&["box"]),
        OT::Sos,
        Scale::Vector(vec![1.0]),
        vec![],
        Some(1),
    )
    .expect("box quat vel");
    k.add_objective(
        &[],
        FS::PoseDiff,
        &frames(&["box", "target"]),
        OT::Sos,
        Scale::Vector(vec![1.0]),
        vec![],
        Some(0),
    )
    .expect("pose diff");
    k.add_objective(
        &[],
        FS::AngularVel,
        &frames(&["box"]),
        OT::Sos,
        Scale::Vector(vec![1.0]),
        vec![],
        Some(2),
    )
    .expect("ang acc");
    k.add_mode_switch(
        &[1.0, 2.0],
        SwitchMode::Stable,
        &frames(&["l_gripper", "box"]),
        true,
    )
    .expect("pick");
    k.add_mode_switch(
        &[2.0, 2.67],
        SwitchMode::StableOn,
        &frames(&["table", "box"]),
        false,
    )
    .expect("place");
    k.add_rigid_switch(2.67, &frames(&["l_gripper", "box"]), true)
        .expect("rigid");
    assert_eq!(k.x_dim(), 9 * 7 + 7 + 3);
    let (lo, hi) = k.bounds();
    let mut rng = SplitMix64::new(0x5eed);
    let mut unit = move || rng.unit();
    for trial in 0..3 {
        let x: Vec<f64> = lo
            .iter()
            .zip(&hi)
            .map(|(&l, &h)| {
                if l < h {
                    l + 0.05 * (h - l) + 0.9 * (h - l) * unit()
                } else {
                    -1.0 + 2.0 * unit()
                }
            })
            .collect();
        let mut nlp = KomoNlp::new(&mut k);
        let r = check_jacobian(&mut nlp, &x, FD_TOL).expect("check");
        assert!(
            r.max_error <= FD_TOL,
            "trial {trial}: max error {} at {:?}",
            r.max_error,
            r
        );
    }
}

/// The brief's pick and place, solved with the default method (AugmentedLag, RAI's
/// options) from the initial path clipped to the bounds: feasible; the box stays where it
/// was until the pick, keeps one offset to the gripper during [1, 2), rests on the table
/// (z = 0.68) at the target after. robotic's solution of the same problem
/// (switches.json pick_and_place[0], from its noisy start) agrees loosely.
#[test]
fn pick_and_place_solves() {
    let mut k = pick_and_place(4, SwitchMode::StableOn);
    let mut solver = Solver::new(SolverOptions::quiet());
    let (lo, hi) = k.bounds();
    let x0: Vec<f64> = k
        .x()
        .iter()
        .zip(lo.iter().zip(&hi))
        .map(|(v, (l, h))| if l <= h { v.clamp(*l, *h) } else { *v })
        .collect();
    let ret = {
        let mut nlp = KomoNlp::new(&mut k);
        solver.solve(&mut nlp, Some(&x0)).expect("solves")
    };
    assert!(ret.feasible, "{ret}");
    assert!(ret.eq <= 1e-3 && ret.ineq <= 1e-3, "{ret}");
    // robotic: sos 12.666142410057015, eq 0.000845502787778696.
    assert!((ret.sos - 12.666_142_410_057_015).abs() < 1e-2, "{ret}");
    k.set_x(&ret.x).expect("x");
    let c = scene();
    let (bx, gr, target) = (id(&c, "box"), id(&c, "l_gripper"), id(&c, "target"));
    let box0 = c.clone().world(bx).expect("box");
    for t in 0..3 {
        let w = world(&k, t, bx);
        assert_close(
            w.translation.vector.as_slice(),
            box0.translation.vector.as_slice(),
            1e-12,
            &format!("box before the pick, slice {t}"),
        );
    }
    // The grasp: gripper at the box at slice 3 (positionDiff eq), and the box has not
    // jumped (pose velocity eq): still at its start.
    assert_close(
        world(&k, 3, gr).translation.vector.as_slice(),
        box0.translation.vector.as_slice(),
        2e-3,
        "gripper at the box",
    );
    assert_close(
        world(&k, 3, bx).translation.vector.as_slice(),
        box0.translation.vector.as_slice(),
        2e-3,
        "box at the pick",
    );
    // Inside the mode the offset to the gripper is one constant.
    let rel3 = world(&k, 3, gr).inv_mul(&world(&k, 3, bx));
    for t in 4..7 {
        let rel = world(&k, t, gr).inv_mul(&world(&k, t, bx));
        assert_close(
            rel.translation.vector.as_slice(),
            rel3.translation.vector.as_slice(),
            1e-12,
            &format!("offset at slice {t}"),
        );
        assert!(rel.rotation.angle_to(&rel3.rotation) < 1e-12);
    }
    // robotic's box on the way (slices 5, 6).
    let rai = [
        [
            -0.167_683_255_815_492_43,
            0.172_074_979_559_106_25,
            0.678_698_712_219_957_9,
        ],
        [
            0.011_424_036_415_601_531,
            0.236_602_503_170_096_5,
            0.677_334_427_664_959_2,
        ],
    ];
    for (t, want) in [(5, rai[0]), (6, rai[1])] {
        assert_close(
            world(&k, t, bx).translation.vector.as_slice(),
            &want,
            5e-3,
            &format!("box vs robotic at slice {t}"),
        );
    }
    // Placed: on the table top at the target.
    let w7 = world(&k, 7, bx);
    assert!((w7.translation.z - 0.68).abs() < 1e-12, "on the table: {w7}");
    assert_close(
        w7.translation.vector.as_slice(),
        world(&k, 7, target).translation.vector.as_slice(),
        2e-3,
        "at the target",
    );
    assert_eq!(k.path().len(), 8);
}

/// A rigid switch snaps the object onto the parent frame (RAI: zero relative pose) and
/// adds no variables; the no-jump objectives of a first switch come with it.
#[test]
fn rigid_switch_snaps_onto_the_parent() {
    let c = scene();
    let mut k = Komo::new(&c, 2.0, 4, 2, false, 1.0).expect("komo");
    k.add_rigid_switch(1.0, &names(&["l_gripper", "box"]), true)
        .expect("rigid");
    assert_eq!(k.x_dim(), 56);
    let got: Vec<(String, Vec<usize>)> = k
        .objectives()
        .iter()
        .map(|o| (o.name.clone(), o.steps.clone()))
        .collect();
    assert_eq!(
        got,
        vec![
            ("F_Pose/vel[box]".to_string(), vec![3]),
            ("F_LinAngVel/acc[box]".to_string(), vec![4])
        ]
    );
    let (bx, gr) = (id(&c, "box"), id(&c, "l_gripper"));
    for t in 3..8 {
        let (b, g) = (world(&k, t, bx), world(&k, t, gr));
        assert_close(
            b.translation.vector.as_slice(),
            g.translation.vector.as_slice(),
            1e-12,
            "snapped",
        );
        assert!(b.rotation.angle_to(&g.rotation) < 1e-12);
    }
}

/// Picking the box again from a stable mode on the table: the no-jump objective is then
/// the pose relative to the table (RAI: `F_PoseRel[box, table]`), and each mode has its
/// own 7 coordinates (robotic: qAll rows 7, 14, 7, 14, 7, 14).
#[test]
fn second_pick_is_relative_to_the_previous_parent() {
    let c = scene();
    let mut k = Komo::new(&c, 3.0, 2, 2, false, 1.0).expect("komo");
    k.add_mode_switch(
        &[1.0, 2.0],
        SwitchMode::Stable,
        &names(&["l_gripper", "box"]),
        true,
    )
    .expect("1");
    k.add_mode_switch(&[2.0, 3.0], SwitchMode::Stable, &names(&["table", "box"]), false)
        .expect("2");
    k.add_mode_switch(
        &[3.0, -1.0],
        SwitchMode::Stable,
        &names(&["l_gripper", "box"]),
        true,
    )
    .expect("3");
    let rows: Vec<usize> = k.path_all().iter().map(Vec::len).collect();
    assert_eq!(rows, vec![7, 14, 7, 14, 7, 14]);
    let got: Vec<&str> = k.objectives().iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        got,
        vec![
            "F_Pose/vel[box]",
            "F_LinAngVel/acc[box]",
            "F_PoseRel/vel[box,l_gripper]",
            "F_LinAngVel/acc[box]",
            "F_PoseRel/vel[box,table]",
            "F_LinAngVel/acc[box]",
            "F_PoseRel/vel[box,table]",
            "F_LinAngVel/acc[box]",
        ]
    );
}

/// A switch at phase time 0 starts in the prefix: robotic makes its coordinates 7
/// variables in front of slice 0 (dimension 35 for T = 4) that no qAll row shows.
#[test]
fn switch_at_time_zero_puts_its_coordinates_first() {
    let c = scene();
    let mut k = Komo::new(&c, 1.0, 4, 2, false, 1.0).expect("komo");
    k.add_mode_switch(
        &[0.0, -1.0],
        SwitchMode::Stable,
        &names(&["l_gripper", "box"]),
        true,
    )
    .expect("switch");
    assert_eq!(k.x_dim(), 35);
    assert_eq!(k.path_all().iter().map(Vec::len).collect::<Vec<_>>(), vec![7; 4]);
    assert_eq!(k.slice_columns(0), Some((7, 14)));
    // The no-jump objectives at time 0 have no entries (step −1), as in RAI.
    assert!(k
        .objectives()
        .iter()
        .all(|o| o.steps.is_empty() || o.name.starts_with("F_LinAngVel")));
    // Moving the 7 coordinates moves the box in the prefix slice −1 and in all slices.
    let mut x = k.x();
    x[0] += 0.01;
    k.set_x(&x).expect("x");
    let bx = id(&c, "box");
    let p = world(&k, -1, bx).translation.x;
    let q = world(&k, 3, bx).translation.x;
    assert!(p.is_finite() && q.is_finite());
    let mut k2 = Komo::new(&c, 1.0, 4, 2, false, 1.0).expect("komo");
    k2.add_mode_switch(
        &[0.0, -1.0],
        SwitchMode::Stable,
        &names(&["l_gripper", "box"]),
        true,
    )
    .expect("switch");
    let before = world(&k2, -1, bx);
    let after = world(&k, -1, bx);
    assert!(
        (before.translation.vector - after.translation.vector).norm() > 1e-3,
        "the prefix slice moved with x"
    );
    assert_eq!(
        k2.slice(-2).expect("s").frames()[bx.0].parent,
        None,
        "slice −2 is before the switch"
    );
}

#[test]
fn invalid_switches_are_errors() {
    let c = scene();
    let mut k = Komo::new(&c, 2.0, 2, 2, false, 1.0).expect("komo");
    let err = SwitchMode::try_from(11).expect_err("dynamic");
    assert!(err.to_string().contains("SY.dynamic"), "{err}");
    assert_eq!(SwitchMode::try_from(10).expect("stableOn"), SwitchMode::StableOn);
    assert!(
        k.add_mode_switch(&[1.0], SwitchMode::Stable, &names(&["l_gripper", "box"]), true)
            .is_err(),
        "one time"
    );
    assert!(
        k.add_mode_switch(&[1.0, 2.0], SwitchMode::Stable, &names(&["box"]), true)
            .is_err(),
        "one frame"
    );
    assert!(
        k.add_mode_switch(
            &[1.0, 2.0],
            SwitchMode::Stable,
            &names(&["l_gripper", "nobox"]),
            true
        )
        .is_err(),
        "unknown"
    );
    // An original joint frame is not re-parented.
    let e = k
        .add_mode_switch(
            &[1.0, 2.0],
            SwitchMode::Stable,
            &names(&["table", "l_panda_joint7"]),
            true,
        )
        .expect_err("joint");
    assert!(e.to_string().contains("active joint"), "{e}");
    // stableOn needs a box to stand on.
    assert!(
        k.add_mode_switch(
            &[1.0, 2.0],
            SwitchMode::StableOn,
            &names(&["target", "box"]),
            true
        )
        .is_err(),
        "marker support"
    );
    // A loop: box below target from phase 1, then target below box.
    k.add_mode_switch(&[1.0, -1.0], SwitchMode::Stable, &names(&["target", "box"]), true)
        .expect("box under target");
    let e = k
        .add_mode_switch(&[1.5, -1.0], SwitchMode::Stable, &names(&["box", "target"]), true)
        .expect_err("loop");
    assert!(e.to_string().contains("hangs below"), "{e}");
    // kOrder 0: the no-jump objectives are velocities (RAI: task requires larger k-order).
    let mut ik = Komo::new(&c, 2.0, 2, 0, false, 1.0).expect("komo");
    assert!(ik
        .add_mode_switch(
            &[1.0, 2.0],
            SwitchMode::Stable,
            &names(&["l_gripper", "box"]),
            true
        )
        .is_err());
    let n = KomoNlp::new(&mut k).dimension();
    assert_eq!(n, k.x_dim());
}
