//! The φ layout of KOMO problems against behaviour.md §O and the numbers recorded from the real
//! `robotic` 0.4.2 (tests/reference/komo.json, copied here because ry_komo has no JSON
//! dev-dependency): the §O5 worked example, the §O1.1 time-indexing table, the §O1.3 control
//! objectives, bounds from joint limits, and the linear growth of φ with T.
//!
//! Tolerance: 1e-9 (tests/reference/README.md: NLP/KOMO evaluation is deterministic).

#![allow(
    clippy::expect_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failed expect is a failed test"
)]

use ry_kin::features::{FeatureSymbol as FS, Scale};
use ry_kin::Config;
use ry_komo::{Komo, KomoError, KomoNlp};
use ry_optim::{Nlp, ObjectiveType as OT, SparseJacobian};
use ry_testutil::model;

const TOL: f64 = 1e-9;
/// 2·√2 = 1/τ²·√τ with τ = 0.5 (order-2 control) and 1/τ·√τ·2 (order-1, scale 2).
const R8: f64 = 2.828_427_124_746_19;

/// komo.json `protocol.transX_scene`.
const TRANSX: &str = "base: {}\nslider (base): { joint: transX, limits: [-10, 10] }\ne (slider): { shape: sphere, size: [.05] }\n";
/// komo.json `protocol.transX_scene_q_in_file`.
const TRANSX_Q: &str = "base: {}\nslider (base): { joint: transX, limits: [-10, 10], q: .5 }\ne (slider): { shape: sphere, size: [.05] }\n";
/// komo.json `protocol.control` (ctrl_H variant).
const TRANSX_H3: &str = "base: {}\nslider (base): { joint: transX, limits: [-10, 10], q: .5, ctrl_H: 3 }\ne (slider): { shape: sphere, size: [.05] }\n";

fn config(text: &str) -> Config {
    let mut c = Config::new();
    c.add_str(text, None, "").expect("scene parses");
    c
}

/// The transX scene with q = 0.5 set by `setJointState` (default coordinate 0).
fn transx_set() -> Config {
    let mut c = config(TRANSX);
    c.set_joint_state(&[0.5]).expect("1 dof");
    c
}

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_string()).collect()
}

fn eval_dense(komo: &mut Komo, x: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>, SparseJacobian) {
    let mut nlp = KomoNlp::new(komo);
    let mut phi = Vec::new();
    let mut jac = SparseJacobian::default();
    nlp.evaluate(x, &mut phi, &mut jac).expect("evaluates");
    let m = phi.len();
    let n = x.len();
    assert_eq!((jac.rows, jac.cols), (m, n), "Jacobian shape");
    let flat = jac.to_dense().expect("triplets inside the matrix");
    let rows = (0..m).map(|i| flat[i * n..(i + 1) * n].to_vec()).collect();
    (phi, rows, jac)
}

fn assert_vec(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length {got:?} vs {want:?}");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= TOL,
            "{what}[{i}]: got {g}, expected {w}\n got {got:?}\nwant {want:?}"
        );
    }
}

/// behaviour.md §O5: KOMO(C, 2, 2, 2) with the five objectives of the worked example.
fn worked_example(c: &Config) -> Komo {
    let mut k = Komo::new(c, 2.0, 2, 2, false, 1.0).expect("komo");
    let e = names(&["e"]);
    k.add_control_objective(&[], 0, 1.0, vec![], 0, 0)
        .expect("control 0");
    k.add_control_objective(&[], 2, 1.0, vec![], 0, 0)
        .expect("control 2");
    k.add_objective(
        &[1.0],
        FS::Position,
        &e,
        OT::Eq,
        Scale::Vector(vec![1.0]),
        vec![1.0, 0.0, 0.0],
        None,
    )
    .expect("eq");
    k.add_objective(
        &[0.5, 1.5],
        FS::Position,
        &e,
        OT::Ineq,
        Scale::Vector(vec![1.0]),
        vec![3.0, 0.0, 0.0],
        None,
    )
    .expect("ineq");
    k.add_objective(
        &[2.0],
        FS::Position,
        &e,
        OT::Sos,
        Scale::Vector(vec![1.0]),
        vec![],
        Some(1),
    )
    .expect("vel");
    k
}

/// komo.json `phi_layout.*.J_dense` (identical in both variants).
fn worked_example_jacobian() -> Vec<Vec<f64>> {
    let z = [0.0; 4];
    let mut j = vec![
        vec![1.0, 0.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.0, 0.0],
        vec![0.0, 0.0, 1.0, 0.0],
        vec![0.0, 0.0, 0.0, 1.0],
        // Order-2 control: (x_t − 2x_{t−1} + x_{t−2})/τ²·√τ; the reference has −2·R8 in the
        // middle (the reference notes printed these rows wrongly).
        vec![R8, 0.0, 0.0, 0.0],
        vec![-2.0 * R8, R8, 0.0, 0.0],
        vec![R8, -2.0 * R8, R8, 0.0],
        vec![0.0, R8, -2.0 * R8, R8],
        // eq position at slice 1
        vec![0.0, 1.0, 0.0, 0.0],
        z.to_vec(),
        z.to_vec(),
    ];
    // ineq position at slices 0, 1, 2
    for t in 0..3 {
        let mut r = z.to_vec();
        r[t] = 1.0;
        j.push(r);
        j.push(z.to_vec());
        j.push(z.to_vec());
    }
    // sos velocity at slice 3: (x_3 − x_2)/τ
    j.push(vec![0.0, 0.0, -2.0, 2.0]);
    j.push(z.to_vec());
    j.push(z.to_vec());
    j
}

fn worked_example_types() -> Vec<OT> {
    let mut t = vec![OT::Sos; 8];
    t.extend([OT::Eq; 3]);
    t.extend([OT::Ineq; 9]);
    t.extend([OT::Sos; 3]);
    t
}

#[test]
fn worked_example_set_joint_state_matches_reference() {
    let c = transx_set();
    let mut k = worked_example(&c);
    assert_eq!(k.t(), 4);
    assert!((k.tau() - 0.5).abs() < TOL);
    assert_eq!(k.phi_dim(), 23);
    assert_eq!(k.feature_types(), worked_example_types());
    let (phi, jd, _) = eval_dense(&mut k, &[1.0, 2.0, 3.0, 4.0]);
    // komo.json phi_layout.setJointState.phi: order-0 control is q − q0 with q0 = 0 (the
    // default coordinate, not the state 0.5 set afterwards).
    let s2 = std::f64::consts::SQRT_2;
    let want = [
        1.0, 2.0, 3.0, 4.0, s2, s2, 0.0, 0.0, 1.0, 0.0, 0.0, -2.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        2.0, 0.0, 0.0,
    ];
    assert_vec(&phi, &want, "phi");
    for (i, (g, w)) in jd.iter().zip(worked_example_jacobian()).enumerate() {
        assert_vec(g, &w, &format!("J row {i}"));
    }
}

#[test]
fn worked_example_q_in_file_matches_reference() {
    let c = config(TRANSX_Q);
    let mut k = worked_example(&c);
    let (phi, jd, _) = eval_dense(&mut k, &[1.0, 2.0, 3.0, 4.0]);
    // komo.json phi_layout.q_in_file.phi: q0 = 0.5 from the file.
    let s2 = std::f64::consts::SQRT_2;
    let want = [
        0.5, 1.5, 2.5, 3.5, s2, s2, 0.0, 0.0, 1.0, 0.0, 0.0, -2.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        2.0, 0.0, 0.0,
    ];
    assert_vec(&phi, &want, "phi");
    for (i, (g, w)) in jd.iter().zip(worked_example_jacobian()).enumerate() {
        assert_vec(g, &w, &format!("J row {i}"));
    }
}

#[test]
fn worked_example_nlp_signature() {
    let c = transx_set();
    let mut k = worked_example(&c);
    let nlp = KomoNlp::new(&mut k);
    assert_eq!(nlp.dimension(), 4);
    assert_eq!(nlp.bounds(), (vec![-10.0; 4], vec![10.0; 4]));
    assert_eq!(nlp.feature_types(), worked_example_types());
}

#[test]
fn evaluation_leaves_prefix_untouched() {
    let c = transx_set();
    let mut k = worked_example(&c);
    let _ = eval_dense(&mut k, &[1.0, 2.0, 3.0, 4.0]);
    for t in [-2, -1] {
        assert_vec(
            &k.slice(t).expect("prefix slice").joint_state(),
            &[0.5],
            "prefix q",
        );
    }
    assert_eq!(k.path(), vec![vec![1.0], vec![2.0], vec![3.0], vec![4.0]]);
    assert_vec(&k.x(), &[1.0, 2.0, 3.0, 4.0], "x");
}

/// behaviour.md §O1.1, P = 2, S = 4 (T = 8): every row of the verified table.
#[test]
fn time_indexing_table() {
    let c = transx_set();
    let mut k = Komo::new(&c, 2.0, 4, 2, false, 1.0).expect("komo");
    assert_eq!(k.t(), 8);
    let cases: &[(&[f64], &[usize])] = &[
        (&[], &[0, 1, 2, 3, 4, 5, 6, 7]),
        (&[1.0], &[3]),
        (&[1.5], &[5]),
        (&[2.0], &[7]),
        (&[0.2], &[0]),
        (&[0.5, 1.5], &[1, 2, 3, 4, 5]),
        (&[0.5, -1.0], &[1, 2, 3, 4, 5, 6, 7]),
        (&[-1.0], &[7]),
        (&[0.0], &[]),
        (&[3.0], &[]),
    ];
    for (times, want) in cases {
        assert_eq!(k.steps_of(times), want.to_vec(), "times {times:?}");
    }
    // step(t) = floor(t·S + 0.500001) − 1
    for (t, s) in [
        (0.0, -1),
        (0.125, 0),
        (0.25, 0),
        (1.0, 3),
        (0.3749, 0),
        (0.375, 1),
        (2.0, 7),
    ] {
        assert_eq!(k.step_of(t), s, "step_of({t})");
    }
}

#[test]
fn time_indexing_through_objectives() {
    let c = transx_set();
    let mut k = Komo::new(&c, 2.0, 4, 2, false, 1.0).expect("komo");
    let e = names(&["e"]);
    let before = k.warnings.len();
    for (times, n) in [
        (vec![0.5, 1.5], 5),
        (vec![0.0], 0),
        (vec![3.0], 0),
        (vec![-1.0], 1),
        (vec![], 8),
    ] {
        let i = k
            .add_objective(&times, FS::Position, &e, OT::Sos, Scale::None, vec![], None)
            .expect("objective");
        assert_eq!(k.objectives()[i].steps.len(), n, "times {times:?}");
        assert_eq!(k.objectives()[i].dim, 3);
    }
    assert_eq!(k.phi_dim(), 3 * (5 + 1 + 8));
    // `[3]` is beyond the time (RAI warns); nothing else warns.
    assert_eq!(k.warnings.len(), before + 1, "warnings: {:?}", k.warnings);
    // P = S = 1 (IK): `[0]` gives nothing, `[1]` the one slice.
    let mut ik = Komo::new(&c, 1.0, 1, 0, false, 1.0).expect("komo");
    assert_eq!(ik.steps_of(&[0.0]), Vec::<usize>::new());
    assert_eq!(ik.steps_of(&[1.0]), vec![0]);
    assert_eq!(ik.steps_of(&[]), vec![0]);
}

#[test]
fn slice_count_and_tau() {
    let c = transx_set();
    // behaviour.md §O1: P = 2.5, S = 3 → T = ceil(7.5) = 8, τ = 1/3.
    let k = Komo::new(&c, 2.5, 3, 1, false, 1.0).expect("komo");
    assert_eq!(k.t(), 8);
    assert!((k.tau() - 1.0 / 3.0).abs() < TOL);
    // Deprecated setTiming(2, 3, durationPerPhase = 4, 2): τ = 4/3 (verified on robotic).
    let k = Komo::new(&c, 2.0, 3, 2, false, 4.0).expect("komo");
    assert_eq!(k.t(), 6);
    assert!((k.tau() - 4.0 / 3.0).abs() < TOL);
    assert!(k.slice(-2).is_ok() && k.slice(5).is_ok());
    assert!(k.slice(-3).is_err() && k.slice(6).is_err());
    assert!(Komo::new(&c, 1.0, 0, 1, false, 1.0).is_err(), "slicesPerPhase 0");
    assert!(Komo::new(&c, 0.0, 1, 1, false, 1.0).is_err(), "0 phases");
    assert!(Komo::new(&c, f64::NAN, 1, 1, false, 1.0).is_err(), "NaN phases");
}

/// behaviour.md §O1.3 and komo.json `control`: KOMO(C, 1, 2, 1), τ = 0.5, x = [1, 2].
#[test]
fn control_objectives_match_reference() {
    let s2 = std::f64::consts::SQRT_2;
    // (scene, set q by setJointState?, order, scale, phi, J)
    type Case = (&'static str, bool, usize, f64, [f64; 2], [[f64; 2]; 2]);
    let cases: Vec<Case> = vec![
        (TRANSX, true, 0, 1.0, [1.0, 2.0], [[1.0, 0.0], [0.0, 1.0]]),
        (TRANSX, true, 1, 2.0, [s2, 2.0 * s2], [[R8, 0.0], [-R8, R8]]),
        (TRANSX_Q, false, 0, 1.0, [0.5, 1.5], [[1.0, 0.0], [0.0, 1.0]]),
        (TRANSX_Q, false, 1, 2.0, [s2, 2.0 * s2], [[R8, 0.0], [-R8, R8]]),
        (TRANSX_H3, false, 0, 1.0, [1.5, 4.5], [[3.0, 0.0], [0.0, 3.0]]),
        (
            TRANSX_H3,
            false,
            1,
            1.0,
            [2.121_320_343_559_642_4, 4.242_640_687_119_285],
            [
                [4.242_640_687_119_285, 0.0],
                [-4.242_640_687_119_285, 4.242_640_687_119_285],
            ],
        ),
    ];
    for (scene, set, order, scale, phi_want, j_want) in cases {
        let mut c = config(scene);
        if set {
            c.set_joint_state(&[0.5]).expect("1 dof");
        }
        let mut k = Komo::new(&c, 1.0, 2, 1, false, 1.0).expect("komo");
        k.add_control_objective(&[], order, scale, vec![], 0, 0)
            .expect("control");
        assert_eq!(k.feature_types(), vec![OT::Sos; 2]);
        let (phi, jd, _) = eval_dense(&mut k, &[1.0, 2.0]);
        let what = format!("order {order} scale {scale} ctrl_H {}", scene.contains("ctrl_H"));
        assert_vec(&phi, &phi_want, &format!("{what}: phi"));
        for r in 0..2 {
            assert_vec(&jd[r], &j_want[r], &format!("{what}: J row {r}"));
        }
    }
}

#[test]
fn control_objective_target_and_delta_slices() {
    let c = config(TRANSX_Q);
    let mut k = Komo::new(&c, 1.0, 4, 1, false, 1.0).expect("komo");
    // order 0 with an explicit target replaces q0.
    k.add_control_objective(&[], 0, 2.0, vec![1.0], 0, 0)
        .expect("control");
    // deltaFromSlice = 1, deltaToSlice = −1 on all of [0, 3] → steps 1 … 2.
    let i = k
        .add_control_objective(&[], 1, 1.0, vec![], 1, -1)
        .expect("control");
    assert_eq!(k.objectives()[i].steps, vec![1, 2]);
    let (phi, _, _) = eval_dense(&mut k, &[1.0, 2.0, 4.0, 7.0]);
    let f = 0.25f64.sqrt() / 0.25; // 1/τ·√τ with τ = 0.25
    assert_vec(
        &phi,
        &[0.0, 2.0, 6.0, 12.0, (2.0 - 1.0) * f, (4.0 - 2.0) * f],
        "phi",
    );
}

#[test]
fn control_order_above_k_order_is_an_error() {
    let c = config(TRANSX_Q);
    let mut k = Komo::new(&c, 1.0, 2, 1, false, 1.0).expect("komo");
    let e = k
        .add_control_objective(&[], 2, 1.0, vec![], 0, 0)
        .expect_err("order 2 > k 1");
    assert!(
        matches!(
            e,
            KomoError::Order {
                order: 2,
                k_order: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = k
        .add_objective(
            &[],
            FS::Position,
            &names(&["e"]),
            OT::Sos,
            Scale::None,
            vec![],
            Some(2),
        )
        .expect_err("order 2 > k 1");
    match &e {
        KomoError::Order {
            name,
            order: 2,
            k_order: 1,
        } => assert!(name.contains("Position"), "{name}"),
        other => panic!("expected an order error, got {other}"),
    }
    assert!(e.to_string().contains("k-order"), "{e}");
    assert!(k.objectives().is_empty(), "a failed objective is not added");
}

#[test]
fn unknown_frame_is_an_error_naming_it() {
    let c = config(TRANSX_Q);
    let mut k = Komo::new(&c, 1.0, 2, 1, false, 1.0).expect("komo");
    let e = k
        .add_objective(
            &[],
            FS::Position,
            &names(&["nope"]),
            OT::Sos,
            Scale::None,
            vec![],
            None,
        )
        .expect_err("unknown frame");
    assert!(e.to_string().contains("nope"), "{e}");
    let e = k
        .add_objective(
            &[],
            FS::Position,
            &names(&["e"]),
            OT::Sos,
            Scale::None,
            vec![1.0, 2.0],
            None,
        )
        .expect_err("target of length 2");
    assert!(matches!(e, KomoError::Shape { .. } | KomoError::Kin(_)), "{e}");
}

/// Bounds are the joint limits of every optimized slice; unlimited joints give lo > hi.
#[test]
fn bounds_from_joint_limits() {
    let scene = "base: {}\na (base): { joint: hingeX, limits: [-1, 2] }\nb (a): { joint: transY }\nc (b): { joint: hingeZ, limits: [-.5, .25] }\n";
    let c = config(scene);
    let k = Komo::new(&c, 1.0, 3, 2, false, 1.0).expect("komo");
    let (lo, hi) = k.bounds();
    assert_eq!(lo.len(), 9);
    for t in 0..3 {
        assert_eq!((lo[3 * t], hi[3 * t]), (-1.0, 2.0));
        assert!(
            lo[3 * t + 1] > hi[3 * t + 1],
            "transY without limits is unbounded"
        );
        assert_eq!((lo[3 * t + 2], hi[3 * t + 2]), (-0.5, 0.25));
    }
}

#[test]
fn panda_bounds_are_reference_limits() {
    // fk_models.json `panda/panda.g` joint_limits (RAI's getJointLimits).
    let lo = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, 0.5, -2.8973];
    let hi = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.0, 2.8973];
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").expect("panda");
    let k = Komo::new(&c, 1.0, 2, 1, false, 1.0).expect("komo");
    let (l, h) = k.bounds();
    for t in 0..2 {
        assert_vec(&l[7 * t..7 * t + 7], &lo, "lower");
        assert_vec(&h[7 * t..7 * t + 7], &hi, "upper");
    }
}

/// The problem is banded: φ dimension and Jacobian non-zeros grow linearly with T.
#[test]
fn phi_dimension_and_nnz_grow_linearly_with_t() {
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").expect("panda");
    let mut dims = Vec::new();
    for s in [5, 10, 20] {
        let mut k = Komo::new(&c, 1.0, s, 2, false, 1.0).expect("komo");
        k.add_control_objective(&[], 2, 1.0, vec![], 0, 0).expect("acc");
        k.add_objective(
            &[],
            FS::Position,
            &names(&["gripper"]),
            OT::Sos,
            Scale::None,
            vec![],
            Some(1),
        )
        .expect("vel");
        k.add_objective(
            &[1.0],
            FS::Position,
            &names(&["gripper"]),
            OT::Eq,
            Scale::None,
            vec![0.3, 0.2, 0.6],
            None,
        )
        .expect("end");
        let x = k.x();
        let (phi, _, jac) = eval_dense(&mut k, &x);
        assert_eq!(phi.len(), 7 * s + 3 * s + 3, "φ dimension at T = {s}");
        dims.push((s as f64, jac.triplets.len() as f64));
    }
    // nnz(T) = a·T + b exactly: equal increments per added slice.
    let slope1 = (dims[1].1 - dims[0].1) / (dims[1].0 - dims[0].0);
    let slope2 = (dims[2].1 - dims[1].1) / (dims[2].0 - dims[1].0);
    assert!((slope1 - slope2).abs() < TOL, "nnz {dims:?}");
    // per slice at most: 7·3 (acc) + 3·7·2 (vel) entries
    assert!(slope1 <= 21.0 + 42.0, "nnz per slice {slope1}");
}

#[test]
fn feature_types_and_names_per_entry() {
    let c = transx_set();
    let k = worked_example(&c);
    let names = k.feature_names();
    assert_eq!(names.len(), 23);
    // komo.json phi_layout feature_names: the order suffix precedes the frame list.
    assert!(names[8].starts_with("F_Position"), "{}", names[8]);
    assert_eq!(names[20], "F_Position/vel[e]");
    assert_eq!(names[4], "F_qItself/acc[slider,base]");
    assert_eq!(names[0], "F_qItself[slider,base]");
}

/// `report` per objective, as RAI's `KOMO.report` (komo.json `waypoints.report`): control
/// costs name the joint frame and its parent (or `#N` beyond three frames) and report their
/// scale per dof, `ctrl_H` included; `err` sums φ² (sos), |φ| (eq), max(0, φ) (ineq).
#[test]
fn report_and_error_traces() {
    let c = transx_set();
    let mut k = worked_example(&c);
    k.set_x(&[1.0, 2.0, 3.0, 4.0]).expect("x");
    let rep = k.report().expect("report");
    assert_eq!(rep.len(), 5);
    assert_eq!(rep[0].frames, names(&["slider", "base"]));
    assert_eq!(rep[0].scale, vec![1.0]);
    assert_eq!((rep[0].ot, rep[0].order, rep[0].slices), (OT::Sos, 0, [0, 3]));
    assert_eq!(
        (rep[2].ot, rep[2].slices, rep[2].frames.clone()),
        (OT::Eq, [1, 1], names(&["e"]))
    );
    assert_eq!(
        (rep[3].ot, rep[3].slices, rep[3].target.clone()),
        (OT::Ineq, [0, 2], vec![3.0, 0.0, 0.0])
    );
    assert_eq!(
        (rep[4].order, rep[4].slices, rep[4].times.clone()),
        (1, [3, 3], vec![2.0])
    );
    // sos q²: 1 + 4 + 9 + 16; acc: 2·(√2)²; eq |2 − 1|; ineq: all ≤ 0; vel ((4 − 3)/0.5)².
    let errs: Vec<f64> = rep.iter().map(|r| r.err).collect();
    assert_vec(&errs, &[30.0, 4.0, 1.0, 0.0, 4.0], "err");
    // (T × O) per-step errors.
    let tr = k.error_traces().expect("traces");
    let want = [
        [1.0, 2.0, 0.0, 0.0, 0.0],
        [4.0, 2.0, 1.0, 0.0, 0.0],
        [9.0, 0.0, 0.0, 0.0, 0.0],
        [16.0, 0.0, 0.0, 0.0, 4.0],
    ];
    assert_eq!(tr.len(), 4);
    for (t, (g, w)) in tr.iter().zip(want).enumerate() {
        assert_vec(g, &w, &format!("error trace t={t}"));
    }
    // An objective with no active step reports slices [0, −1].
    k.add_objective(
        &[0.0],
        FS::Position,
        &names(&["e"]),
        OT::Eq,
        Scale::None,
        vec![],
        None,
    )
    .expect("empty");
    assert_eq!(k.report().expect("report")[5].slices, [0, -1]);
    // ctrl_H: 3 with scale 2 reports scale [6].
    let mut k = Komo::new(&config(TRANSX_H3), 1.0, 2, 1, false, 1.0).expect("komo");
    k.add_control_objective(&[], 0, 2.0, vec![], 0, 0)
        .expect("control");
    assert_eq!(k.report().expect("report")[0].scale, vec![6.0]);
    // Panda: 7 joints → 14 frames → `#14`; scale 0.1 per dof (komo.json waypoints report o0).
    let mut p = Config::new();
    p.add_file(&model("panda/panda.g"), "").expect("panda");
    let mut k = Komo::new(&p, 1.0, 2, 2, false, 1.0).expect("komo");
    k.add_control_objective(&[], 0, 0.1, vec![], 0, 0)
        .expect("control");
    k.add_control_objective(&[], 2, 1.0, vec![], 0, 0)
        .expect("control");
    let rep = k.report().expect("report");
    assert_eq!(rep[0].frames, names(&["#14"]));
    assert_eq!(rep[0].scale, vec![0.1; 7]);
    assert_eq!(k.objectives()[1].name, "F_qItself/acc[#14]");
}
