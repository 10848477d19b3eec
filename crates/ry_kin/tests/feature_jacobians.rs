//! Every feature of the catalog: analytic Jacobians against central finite differences,
//! on the Panda and on random trees holding every joint type of behaviour.md §K3, plus the
//! value identities and the target/scale examples of behaviour.md §F1–§F2.1.
//!
//! The finite-difference check perturbs the raw joint vector with `set_joint_state` (for
//! quaternion joints all four coordinates independently: the Jacobian is taken w.r.t. the
//! unnormalized coordinates) and re-evaluates through `ry_kin::features::eval`, which also
//! recomputes collision proxies, so `accumulatedCollisions` is differentiated as a user sees it.
//!
//! Where a feature is not smooth or its Jacobian is documented as approximate, the check is
//! skipped or loosened, each with its reason next to it (see `Check`).

#![expect(
    clippy::unwrap_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failure is a test failure"
)]

use nalgebra::{DMatrix, Quaternion, UnitQuaternion, Vector3};
use ry_kin::features::{eval, make_feature, Evaluation, Feature, FeatureSymbol, Scale};
use ry_kin::{Config, FrameId, JointType, KinError, Pose};
use ry_rand::SplitMix64;
use ry_testutil::central_difference_jacobian;
use ry_testutil::model;
use std::collections::BTreeSet;

/// Finite-difference step. Central differences: truncation O(h²) ≈ 1e-12, round-off
/// ≈ ε·|y|/h ≈ 1e-10, so 1e-6 relative leaves ample margin.
const H: f64 = 1e-6;
/// Relative Jacobian error accepted where the feature is smooth. This holds for the pairs
/// whose distance comes from GJK (box cores against segments or boxes) too.
const TOL: f64 = 1e-6;

fn ev(c: &mut Config, f: &dyn Feature) -> Evaluation {
    eval(c, f, &[], &Scale::None).unwrap_or_else(|e| panic!("{}: {e}", f.name(c)))
}

/// Analytic evaluations and central-difference Jacobians of several features at the
/// current joint state (the state is restored).
fn jacobians(c: &mut Config, fs: &[&dyn Feature]) -> (Vec<Evaluation>, Vec<DMatrix<f64>>) {
    let q0 = c.joint_state();
    let analytic: Vec<Evaluation> = fs.iter().map(|f| ev(c, *f)).collect();
    let dims: Vec<usize> = analytic.iter().map(|e| e.y.len()).collect();
    let stacked = central_difference_jacobian(&q0, H, |q| {
        c.set_joint_state(q).unwrap();
        let ys: Vec<Vec<f64>> = fs.iter().map(|f| ev(c, *f).y).collect();
        for (k, y) in ys.iter().enumerate() {
            assert_eq!(
                y.len(),
                dims[k],
                "{}: dimension changed under perturbation",
                fs[k].name(c)
            );
        }
        ys.concat()
    });
    c.set_joint_state(&q0).unwrap();
    let mut row = 0;
    let fd = dims
        .iter()
        .map(|&d| {
            let j = stacked.rows(row, d).into_owned();
            row += d;
            j
        })
        .collect();
    (analytic, fd)
}

/// `max |J − J_fd| ≤ tol · max(1, max |J|)`; returns the relative error.
fn compare(c: &Config, f: &dyn Feature, e: &Evaluation, jfd: &DMatrix<f64>, tol: f64) -> f64 {
    let n = c.joint_dim();
    assert_eq!(
        (e.j.nrows(), e.j.ncols()),
        (e.y.len(), n),
        "{}: J shape",
        f.name(c)
    );
    let scale = e.j.amax().max(1.0);
    let mut worst = (0.0, 0, 0);
    for r in 0..e.j.nrows() {
        for k in 0..n {
            let err = (e.j[(r, k)] - jfd[(r, k)]).abs() / scale;
            if err > worst.0 {
                worst = (err, r, k);
            }
        }
    }
    let (err, r, k) = worst;
    assert!(
        err <= tol,
        "{} at q = {:?}: J[{r},{k}] = {} but finite differences give {} (relative error {err:.2e} > {tol:.0e})\nJ = {:.6}\nJ_fd = {:.6}",
        f.name(c),
        c.joint_state(),
        e.j[(r, k)],
        jfd[(r, k)],
        e.j,
        jfd
    );
    err
}

/// The generic check: the analytic J of `eval` against central differences of `eval`,
/// perturbing each joint coordinate with `set_joint_state`.
fn check_feature(c: &mut Config, f: &dyn Feature, tol: f64) -> f64 {
    let (e, fd) = jacobians(c, &[f]);
    compare(c, f, &e[0], &fd[0], tol)
}

fn ids(c: &Config, names: &[&str]) -> Vec<FrameId> {
    names
        .iter()
        .map(|n| c.get(n).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

/// How a case is checked.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Check {
    /// Full Jacobian check with this tolerance.
    Full(f64),
    /// A pair feature: full check while the pair is separated (tolerance given); skipped
    /// in penetration, where the signed distance of the cores is not differentiable in
    /// general (behaviour.md §F2.3: RAI's and ours are approximations there).
    Separated(f64),
    /// `pairCollision_vector`: its J treats the witness points as fixed on their frames, which
    /// is only the normal component of the true derivative (behaviour.md §F2.3: test values,
    /// not Jacobians). Checked: nᵀJ equals nᵀJ_fd (since n·∂n = 0, that is ∂d/∂q).
    NormalComponent,
    /// normal / p1 / p2: the value is smooth but the J is approximate by design
    /// (behaviour.md §F2.3); only evaluated.
    ValueOnly,
}

/// Frames of one scene, chosen so that every feature is meaningful.
struct Scene {
    one: Vec<&'static str>,
    two: Vec<[&'static str; 2]>,
    /// Pairs for the collision family: closed-form geometries and GJK ones (box cores).
    pairs: Vec<[&'static str; 2]>,
    /// (A, B) with B an ssBox.
    boxes: Vec<[&'static str; 2]>,
    /// (F1, F2, O) whose cores are points (spheres, markers): there the witness points are
    /// the frame origins and `oppose`'s J is exact. With box or segment cores it is not (see
    /// the Python tests, which compare with RAI's J where ours is wrong).
    oppose: Vec<[&'static str; 3]>,
    /// Joint frames for `qItself` with an explicit list.
    joints: Vec<&'static str>,
}

/// The symbols `make_feature` refuses (not provided, as documented in behaviour.md §F2.4);
/// 32 has no symbol.
fn refused() -> BTreeSet<i32> {
    use FeatureSymbol as F;
    let mut s: BTreeSet<i32> = [
        F::StandingAbove,
        F::TotalForce,
        F::Physics,
        F::ContactConstraints,
        F::Energy,
        F::EqCenterOfMass,
        F::TransAccelerations,
        F::TransVelocities,
        F::OpposeCentral,
    ]
    .into_iter()
    .map(|f| f as i32)
    .collect();
    s.insert(32);
    s
}

/// Frame lists (and how to check them) for the feature with value `v` at the `k`-th state.
/// Each state takes one entry of each list of the scene in turn, so that a run of states
/// covers them all at a fraction of the cost.
fn cases(v: i32, sc: &Scene, k: usize) -> Vec<(Vec<&'static str>, Check)> {
    use FeatureSymbol as F;
    let Ok(sym) = FeatureSymbol::try_from(v) else {
        return vec![(vec![], Check::Full(TOL))];
    };
    let full = Check::Full(TOL);
    let one = || vec![(vec![sc.one[k % sc.one.len()]], full)];
    let two = || vec![(sc.two[k % sc.two.len()].to_vec(), full)];
    // Two pairs per state: the pair list is the longest.
    let pairs = [
        sc.pairs[(2 * k) % sc.pairs.len()],
        sc.pairs[(2 * k + 1) % sc.pairs.len()],
    ];
    let pair_cases =
        |check: &dyn Fn(f64) -> Check| pairs.iter().map(|p| (p.to_vec(), check(TOL))).collect::<Vec<_>>();
    match sym {
        F::Position | F::Quaternion | F::Pose | F::VectorX | F::VectorY | F::VectorZ => one(),
        // Order-1 features: constructed with one frame, evaluated only in KOMO.
        F::AngularVel | F::LinAngVel => one(),
        F::PositionDiff
        | F::PositionRel
        | F::QuaternionDiff
        | F::QuaternionRel
        | F::PoseDiff
        | F::PoseRel
        | F::VectorXDiff
        | F::VectorXRel
        | F::VectorYDiff
        | F::VectorYRel
        | F::VectorZDiff
        | F::VectorZRel
        | F::ScalarProductXX
        | F::ScalarProductXY
        | F::ScalarProductXZ
        | F::ScalarProductYX
        | F::ScalarProductYY
        | F::ScalarProductYZ
        | F::ScalarProductZZ
        | F::GazeAt
        | F::AlignXWithDiff
        | F::AlignYWithDiff => two(),
        F::NegDistance | F::PairCollisionNegScalar => pair_cases(&Check::Separated),
        F::PairCollisionVector => pair_cases(&|_| Check::NormalComponent),
        F::PairCollisionNormal | F::PairCollisionP1 | F::PairCollisionP2 => pair_cases(&|_| Check::ValueOnly),
        F::InsideBox | F::AboveBox => vec![(sc.boxes[k % sc.boxes.len()].to_vec(), full)],
        F::Oppose | F::OpposeCentral => vec![(sc.oppose[k % sc.oppose.len()].to_vec(), full)],
        F::QItself => vec![(vec![], full), (sc.joints.clone(), full)],
        F::AccumulatedCollisions => vec![(vec![], full)],
        F::JointLimits | F::QQuaternionNorms => vec![(vec![], full)],
        _ => vec![(sc.one.iter().take(1).copied().collect(), full)],
    }
}

/// Counts of what was checked, to make sure no feature silently drops out.
#[derive(Default)]
struct Tally {
    checked: BTreeSet<i32>,
    full_checks: usize,
    skipped_penetrating: usize,
}

/// One feature to differentiate at the current state.
struct Job {
    f: Box<dyn Feature>,
    tol: f64,
    /// Only the normal component of J is exact (`pairCollision_vector`).
    normal_only: bool,
}

/// Runs every symbol 0..=52 at the current state of `c`.
///
/// All features of the state are differentiated together: each perturbation of q costs one
/// forward kinematics for all of them (the debug build is slow enough for that to matter).
fn check_all_features(c: &mut Config, sc: &Scene, k: usize, tally: &mut Tally) {
    let mut jobs = Vec::new();
    for v in 0..=52 {
        for (names, check) in cases(v, sc, k) {
            let frames = ids(c, &names);
            let made = FeatureSymbol::try_from(v)
                .map_err(|v| format!("no symbol has the value {v}"))
                .and_then(|sym| make_feature(sym, frames).map_err(|e| e.to_string()));
            let f = match made {
                Ok(f) => f,
                Err(e) => {
                    assert!(
                        refused().contains(&v),
                        "FS {v} refused with frames {names:?}: {e}"
                    );
                    continue;
                }
            };
            assert!(
                !refused().contains(&v),
                "FS {v} is listed as refused but constructs"
            );
            tally.checked.insert(v);
            if f.min_order() > 0 {
                // A velocity: no value on a single configuration (KOMO evaluates it).
                assert!(
                    eval(c, f.as_ref(), &[], &Scale::None).is_err(),
                    "{} evaluated at order 0",
                    f.name(c)
                );
                continue;
            }
            match check {
                Check::Full(tol) => {
                    if !quaternion_diff_near_switch(c, v, &names) {
                        jobs.push(Job {
                            f,
                            tol,
                            normal_only: false,
                        });
                    }
                }
                Check::Separated(tol) => {
                    if ev(c, f.as_ref()).y[0] >= 0.0 {
                        tally.skipped_penetrating += 1;
                    } else {
                        jobs.push(Job {
                            f,
                            tol,
                            normal_only: false,
                        });
                    }
                }
                Check::NormalComponent => {
                    let dist = make_feature(FeatureSymbol::NegDistance, ids(c, &names)).unwrap();
                    if ev(c, dist.as_ref()).y[0] < 0.0 {
                        jobs.push(Job {
                            f,
                            tol: TOL,
                            normal_only: true,
                        });
                    }
                }
                Check::ValueOnly => {
                    let e = ev(c, f.as_ref());
                    assert!(e.y.iter().all(|x| x.is_finite()), "{}: {:?}", f.name(c), e.y);
                }
            }
        }
    }
    let feats: Vec<&dyn Feature> = jobs.iter().map(|j| j.f.as_ref()).collect();
    let (analytic, fd) = jacobians(c, &feats);
    for ((job, e), jfd) in jobs.iter().zip(&analytic).zip(&fd) {
        if job.normal_only {
            compare_normal_component(c, job.f.as_ref(), e, jfd, job.tol);
        } else {
            compare(c, job.f.as_ref(), e, jfd, job.tol);
        }
        tally.full_checks += 1;
    }
}

/// `pairCollision_vector`: y = d·n and n·∂n = 0, so nᵀ∂y/∂q = ∂d/∂q must hold for its J.
fn compare_normal_component(c: &Config, f: &dyn Feature, e: &Evaluation, jfd: &DMatrix<f64>, tol: f64) {
    let d = e.y.iter().map(|x| x * x).sum::<f64>().sqrt();
    let n = Vector3::new(e.y[0], e.y[1], e.y[2]) / d;
    let a = n.transpose() * &e.j;
    let b = n.transpose() * jfd;
    let err = (a - &b).amax() / b.amax().max(1.0);
    assert!(err < tol, "{}: nᵀJ differs from nᵀJ_fd by {err:.2e}", f.name(c));
}

/// quaternionDiff (and poseDiff) switch σ where q_A·q_B changes sign: not differentiable there.
fn quaternion_diff_near_switch(c: &mut Config, v: i32, names: &[&str]) -> bool {
    if v != FeatureSymbol::QuaternionDiff as i32 && v != FeatureSymbol::PoseDiff as i32 {
        return false;
    }
    let f = ids(c, names);
    let qa = c.world(f[0]).unwrap().rotation.into_inner();
    let qb = c.world(f[1]).unwrap().rotation.into_inner();
    qa.coords.dot(&qb.coords).abs() < 1e-3
}

// ------------------------------------------------------------------------------ Panda

/// The Panda plus a rotated root ssBox `B`, far obstacles (always separated from the arm)
/// and a sphere `fing` on link 5, so that point-core `oppose` triples exist.
fn panda_scene() -> (Config, Scene) {
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").unwrap();
    c.add_str(
        r#"
B: { X: "t(.4 .1 .5) d(40 1 2 3)", shape: ssBox, size: [.2 .3 .1 .02] }
obst: { X: "t(2 .2 .6)", shape: sphere, size: [.1] }
obst_cap: { X: "t(-1.8 .3 1) d(50 1 0 1)", shape: capsule, size: [.4 .05] }
obst_box: { X: "t(.3 -2 .4) d(30 0 0 1)", shape: ssBox, size: [.3 .2 .2 .03] }
fing (panda_joint5): { Q: "t(0 .1 0)", shape: sphere, size: [.03] }
"#,
        None,
        "",
    )
    .unwrap();
    let sc = Scene {
        one: vec!["gripper", "panda_coll7", "finger1", "panda_joint3"],
        two: vec![
            ["gripper", "B"],
            ["panda_coll3", "gripper"],
            ["finger1", "palm"],
            ["B", "panda_coll5"],
        ],
        pairs: vec![
            ["panda_coll7", "obst"],     // segment – point
            ["panda_coll7", "obst_cap"], // segment – segment
            ["gripper", "obst_cap"],     // point – segment
            ["palm", "obst"],            // segment – point
            ["finger1", "obst"],         // box – point
            ["obst", "fing"],            // point – point
            ["gripper", "B"],            // point – box (may be inside: then skipped)
            ["finger1", "obst_cap"],     // box – segment: GJK
            ["panda_coll6", "obst_box"],
        ],
        boxes: vec![["gripper", "B"], ["fing", "B"], ["panda_coll7", "obst_box"]],
        oppose: vec![["gripper", "fing", "obst"], ["fing", "gripper", "obst"]],
        joints: vec![
            "panda_joint2",
            "panda_joint5",
            "panda_finger_joint1",
            "panda_finger_joint2",
            "panda_joint1",
        ],
    };
    (c, sc)
}

fn random_q_in_limits(c: &Config, rng: &mut SplitMix64) -> Vec<f64> {
    let (lo, hi) = c.joint_limits();
    lo.iter()
        .zip(&hi)
        .map(|(l, h)| {
            if h > l {
                rng.uniform(*l, *h)
            } else {
                rng.uniform(-3.0, 3.0)
            }
        })
        .collect()
}

#[test]
fn panda_jacobians_match_finite_differences() {
    let (mut c, sc) = panda_scene();
    let mut rng = SplitMix64::new(20_240_601);
    let mut tally = Tally::default();
    for k in 0..=20 {
        if k > 0 {
            let q = random_q_in_limits(&c, &mut rng);
            c.set_joint_state(&q).unwrap();
        }
        check_all_features(&mut c, &sc, k, &mut tally);
    }
    let all: BTreeSet<i32> = (0..=52).collect();
    let expected: BTreeSet<i32> = all.difference(&refused()).copied().collect();
    assert_eq!(
        tally.checked, expected,
        "every constructible feature was evaluated"
    );
    // 21 states × ≈ 37 smooth symbols: a silent skip would show here.
    assert!(
        tally.full_checks > 21 * 35,
        "only {} full checks",
        tally.full_checks
    );
    assert!(
        tally.skipped_penetrating <= 8,
        "{} pair checks skipped as penetrating",
        tally.skipped_penetrating
    );
}

// ------------------------------------------------------------------------------ random trees

/// One joint of a random tree: its `.g` attributes (without the random pose) and a sampler of
/// its coordinates.
#[derive(Clone, Copy)]
struct JointSpec {
    kind: &'static str,
    extra: &'static str,
}

/// Every joint type of behaviour.md §K3, generic codes, joint_scale ≠ 1 and limits.
const JOINTS: &[JointSpec] = &[
    JointSpec {
        kind: "hingeX",
        extra: "limits: [-2, 2]",
    },
    JointSpec {
        kind: "hingeY",
        extra: "joint_scale: .7",
    },
    JointSpec {
        kind: "hingeZ",
        extra: "",
    },
    JointSpec {
        kind: "hinge",
        extra: "axis: [.3 -.5 .8]",
    },
    JointSpec {
        kind: "hinge",
        extra: "axis: [1 1 0], joint_scale: -1.3",
    },
    JointSpec {
        kind: "transX",
        extra: "limits: [-.3, .3]",
    },
    JointSpec {
        kind: "transY",
        extra: "joint_scale: 2",
    },
    JointSpec {
        kind: "transZ",
        extra: "",
    },
    JointSpec {
        kind: "transXY",
        extra: "",
    },
    JointSpec {
        kind: "trans3",
        extra: "limits: [-.5 -.5 -.5 .5 .5 .5]",
    },
    JointSpec {
        kind: "transXYPhi",
        extra: "",
    },
    JointSpec {
        kind: "transYPhi",
        extra: "joint_scale: -.8",
    },
    JointSpec {
        kind: "phiTransXY",
        extra: "",
    },
    JointSpec {
        kind: "universal",
        extra: "limits: [-1 -1 1 1]",
    },
    JointSpec {
        kind: "quatBall",
        extra: "",
    },
    JointSpec {
        kind: "XBall",
        extra: "",
    },
    JointSpec {
        kind: "free",
        extra: "",
    },
    JointSpec {
        kind: "circleZ",
        extra: "",
    },
    JointSpec {
        kind: "_xcYa",
        extra: "",
    },
    JointSpec {
        kind: "_bzwwww",
        extra: "",
    },
];

/// Three chains 10 m apart (so that pairs across chains never touch), each a sequence of
/// `o_k` (random offset) – `j_k` (joint) segments with shapes at the tips, and a mimic joint
/// copying the plain hingeZ with joint_scale −1.
fn random_tree(rng: &mut SplitMix64) -> String {
    let mut order: Vec<usize> = (0..JOINTS.len()).collect();
    for i in (1..order.len()).rev() {
        order.swap(i, rng.below(i + 1));
    }
    let mut text = String::from("world: {}\n");
    let per_chain = order.len().div_ceil(3);
    let mut hinge_z = String::new();
    let mut tips = Vec::new();
    let mut mid0 = String::new();
    for (chain, chunk) in order.chunks(per_chain).enumerate() {
        let mut parent = format!("base{chain}");
        text += &format!("{parent} (world): {{ Q: \"t({} 0 0)\" }}\n", 10.0 * chain as f64);
        for (k, &ji) in chunk.iter().enumerate() {
            let spec = JOINTS[ji];
            let (o, j) = (format!("o{chain}_{k}"), format!("j{chain}_{k}"));
            text += &format!(
                "{o} ({parent}): {{ Q: \"t({:.3} {:.3} {:.3}) d({:.1} {:.2} {:.2} {:.2})\" }}\n",
                rng.uniform(-0.1, 0.1),
                rng.uniform(-0.1, 0.1),
                rng.uniform(0.05, 0.15),
                rng.uniform(-90.0, 90.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(0.1, 1.0),
            );
            let sep = if spec.extra.is_empty() { "" } else { ", " };
            text += &format!("{j} ({o}): {{ joint: {}{sep}{} }}\n", spec.kind, spec.extra);
            if spec.kind == "hingeZ" {
                hinge_z = j.clone();
            }
            if chain == 0 && k == chunk.len() / 2 {
                mid0 = j.clone();
            }
            parent = j;
        }
        tips.push(parent);
    }
    let (t0, t1, t2) = (&tips[0], &tips[1], &tips[2]);
    text += &format!(
        r#"
m_origin ({t2}): {{ Q: "t(.05 .02 .1) d(20 1 0 0)" }}
m (m_origin): {{ joint: hingeZ, mimic: {hinge_z}, joint_scale: -1 }}
A ({t0}): {{ Q: "t(.05 0 .02) d(20 1 1 0)", shape: sphere, size: [.05], contact: 1 }}
A_cap (A): {{ Q: "t(0 .1 0) d(40 1 0 0)", shape: capsule, size: [.2 .04], contact: 1 }}
A_mark (A): {{ Q: "t(.1 0 0) d(-60 0 1 0)", shape: marker, size: [.1] }}
A_mid ({mid0}): {{ Q: "t(.02 .03 .04)", shape: sphere, size: [.03], contact: 1 }}
B ({t1}): {{ Q: "t(0 0 .1) d(30 0 1 1)", shape: ssBox, size: [.2 .3 .1 .02], contact: 1 }}
B_sph (B): {{ Q: "t(0 0 .3)", shape: sphere, size: [.06], contact: 1 }}
C ({t2}): {{ Q: "t(0 .05 0)", shape: sphere, size: [.04], contact: 1 }}
C_cap (C): {{ Q: "t(.1 0 0) d(70 0 1 0)", shape: capsule, size: [.3 .05], contact: 1 }}
M (m): {{ Q: "t(.1 .1 0)", shape: sphere, size: [.02], contact: 1 }}
"#
    );
    text
}

/// Random coordinates per joint type; quaternions deliberately unnormalized (norm 0.7–1.3).
fn random_tree_q(c: &Config, rng: &mut SplitMix64) -> Vec<f64> {
    let mut q = Vec::new();
    for &i in &c.layout().active {
        let j = c.frames()[i].joint.as_ref().unwrap();
        let quat = j.kind.quaternion_offset();
        let mut v: Vec<f64> = (0..j.dim()).map(|_| rng.uniform(-0.4, 0.4)).collect();
        if matches!(j.kind, JointType::CircleZ) {
            let (a, r) = (rng.uniform(-3.0, 3.0), rng.uniform(0.7, 1.3));
            v = vec![r * a.cos(), r * a.sin()];
        }
        if let Some(o) = quat {
            let raw = Quaternion::new(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            );
            let u = raw.normalize() * rng.uniform(0.7, 1.3);
            v[o..o + 4].copy_from_slice(&[u.w, u.i, u.j, u.k]);
        }
        q.extend(v);
    }
    q
}

fn tree_scene() -> Scene {
    Scene {
        one: vec!["A", "A_mark", "B", "M", "A_mid"],
        two: vec![
            ["A", "B"],
            ["A_cap", "C_cap"],
            ["A_mid", "A"],
            ["B", "A_mark"],
            ["M", "C"],
        ],
        pairs: vec![
            ["A", "B"],          // point – box
            ["A_cap", "C_cap"],  // segment – segment
            ["A", "C"],          // point – point
            ["A_mark", "C_cap"], // point – segment
            ["B_sph", "M"],
            ["A_mid", "A_cap"], // same chain: may penetrate (then skipped)
            ["A_cap", "B"],     // segment – box: GJK
        ],
        boxes: vec![["A", "B"], ["C", "B"], ["A_mark", "B"], ["B_sph", "B"]],
        oppose: vec![["A", "A_mid", "C"], ["A_mark", "C", "B_sph"], ["M", "A", "A_mid"]],
        joints: vec!["j0_0", "m", "j2_1", "j1_0"],
    }
}

/// Random trees of the given seeds, `states` random joint vectors each; `k0` offsets the
/// rotation through the scene's frame lists.
fn check_random_trees(seeds: std::ops::Range<u64>, states: usize, k0: usize) {
    let sc = tree_scene();
    let mut tally = Tally::default();
    let mut k = k0;
    for seed in seeds {
        let mut rng = SplitMix64::new(seed * 7919 + 17);
        let text = random_tree(&mut rng);
        let mut c = Config::new();
        c.add_str(&text, None, "")
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        // Every joint type is present and the mimic adds no dof.
        let kinds: BTreeSet<String> = c
            .frames()
            .iter()
            .filter_map(|f| f.joint.as_ref())
            .map(|j| j.kind.name())
            .collect();
        for spec in JOINTS {
            assert!(kinds.contains(spec.kind), "{} missing", spec.kind);
        }
        let dofs: usize = JOINTS
            .iter()
            .map(|s| JointType::from_name(s.kind).unwrap().dim())
            .sum();
        assert_eq!(c.joint_dim(), dofs);
        for _ in 0..states {
            let q = random_tree_q(&c, &mut rng);
            c.set_joint_state(&q).unwrap();
            check_all_features(&mut c, &sc, k, &mut tally);
            k += 1;
        }
    }
    let all: BTreeSet<i32> = (0..=52).collect();
    let expected: BTreeSet<i32> = all.difference(&refused()).copied().collect();
    assert_eq!(tally.checked, expected);
    assert!(tally.full_checks > 30 * states);
}

#[test]
fn random_trees_every_joint_type_a() {
    check_random_trees(0..1, 2, 0);
}

#[test]
fn random_trees_every_joint_type_b() {
    check_random_trees(1..2, 2, 2);
}

/// qQuaternionNorms is ‖q_rot‖² − 1 of the raw coordinates (J = 2 q_rotᵀ), and the joint
/// Jacobians are w.r.t. those raw coordinates: scaling a quaternion joint's 4 coordinates does
/// not move anything.
#[test]
fn quaternion_joints_use_raw_coordinates() {
    let mut c = Config::new();
    c.add_str(
        "w: {}\na (w): { joint: quatBall }\nb (a): { Q: \"t(.3 .1 0)\", shape: sphere, size: [.1] }\n",
        None,
        "",
    )
    .unwrap();
    let qn = make_feature(FeatureSymbol::QQuaternionNorms, vec![]).unwrap();
    let pos = make_feature(FeatureSymbol::Position, ids(&c, &["b"])).unwrap();
    c.set_joint_state(&[0.5, 0.5, -0.5, 1.0]).unwrap();
    let e = ev(&mut c, qn.as_ref());
    assert!((e.y[0] - (0.25 + 0.25 + 0.25 + 1.0 - 1.0)).abs() < 1e-15);
    assert_eq!(e.j.as_slice(), &[1.0, 1.0, -1.0, 2.0]);
    let p1 = ev(&mut c, pos.as_ref()).y;
    c.set_joint_state(&[1.0, 1.0, -1.0, 2.0]).unwrap();
    let p2 = ev(&mut c, pos.as_ref());
    assert_vec(
        &p2.y,
        &p1,
        1e-15,
        "position after scaling the quaternion coordinates",
    );
    // Along the radial direction q the position is constant: J q = 0.
    let q = nalgebra::DVector::from_vec(vec![1.0, 1.0, -1.0, 2.0]);
    assert!((&p2.j * q).amax() < 1e-12);
    check_feature(&mut c, pos.as_ref(), TOL);
}

// ------------------------------------------------------------------------------ values

fn panda_with_b() -> Config {
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").unwrap();
    c.add_str("B: { shape: ssBox, size: [.2 .3 .1 .02] }", None, "")
        .unwrap();
    let b = c.get("B").unwrap();
    let rot = UnitQuaternion::from_quaternion(Quaternion::new(1.0, 0.2, 0.3, 0.1));
    c.set_world(
        b,
        Pose::from_parts(nalgebra::Translation3::new(0.4, 0.1, 0.5), rot),
    )
    .unwrap();
    c
}

fn eval_sym(
    c: &mut Config,
    sym: FeatureSymbol,
    frames: &[&str],
    target: &[f64],
    scale: &Scale,
) -> Result<Evaluation, KinError> {
    let f = make_feature(sym, ids(c, frames))?;
    eval(c, f.as_ref(), target, scale)
}

fn assert_vec(actual: &[f64], expected: &[f64], tol: f64, what: &str) {
    assert_eq!(actual.len(), expected.len(), "{what}: {actual:?} vs {expected:?}");
    for (a, e) in actual.iter().zip(expected) {
        assert!((a - e).abs() <= tol, "{what}: {actual:?} vs {expected:?}");
    }
}

/// behaviour.md §F2.1 worked values (recorded from RAI, 5 digits).
#[test]
fn worked_values_of_pose_features() {
    use FeatureSymbol as F;
    let mut c = panda_with_b();
    let none = Scale::None;
    let mut v = |s: F, fr: &[&str], t: &[f64]| eval_sym(&mut c, s, fr, t, &none).unwrap().y;
    let ab = ["gripper", "B"];
    assert_vec(
        &v(F::Quaternion, &["B"], &[]),
        &[0.93659, 0.18732, 0.28098, 0.09366],
        1e-5,
        "q_B",
    );
    assert_vec(
        &v(F::Quaternion, &["gripper"], &[]),
        &[-0.95906, -0.03518, 0.24489, 0.13779],
        1e-5,
        "q_A",
    );
    assert_vec(
        &v(F::PositionDiff, &ab, &[]),
        &[0.07625, -0.1, 0.11678],
        1e-5,
        "positionDiff",
    );
    assert_vec(
        &v(F::PositionRel, &ab, &[]),
        &[-0.02256, -0.04946, 0.16278],
        1e-5,
        "positionRel",
    );
    assert_vec(
        &v(F::QuaternionDiff, &ab, &[]),
        &[-0.02248, 0.15213, 0.52587, 0.23145],
        1e-5,
        "quaternionDiff",
    );
    assert_vec(
        &v(F::QuaternionRel, &ab, &[]),
        &[0.82312, -0.13091, -0.52794, -0.16312],
        1e-5,
        "quaternionRel",
    );
    assert_vec(
        &v(F::VectorX, &["gripper"], &[]),
        &[0.84208, -0.28154, 0.46003],
        1e-5,
        "vectorX",
    );
    assert_vec(
        &v(F::VectorZRel, &ab, &[]),
        &[-0.82641, 0.38776, 0.40828],
        1e-5,
        "vectorZRel",
    );
    assert_vec(
        &v(F::ScalarProductXY, &ab, &[]),
        &[-0.13031],
        1e-5,
        "scalarProductXY",
    );
    assert_vec(
        &v(F::ScalarProductZZ, &ab, &[]),
        &[0.40828],
        1e-5,
        "scalarProductZZ",
    );
    assert_vec(&v(F::GazeAt, &ab, &[]), &[-0.02256, -0.04946], 1e-5, "gazeAt");
    // Quaternion targets: quaternion flips to the target's hemisphere, pose does not.
    assert_vec(
        &v(F::Quaternion, &["gripper"], &[1., 0., 0., 0.]),
        &[-0.04094, 0.03518, -0.24489, -0.13779],
        1e-5,
        "flip",
    );
    let pose = v(F::Pose, &["gripper"], &[0., 0., 0., 1., 0., 0., 0.]);
    assert!((pose[3] + 1.95906).abs() < 1e-5, "{pose:?}");
    // jointLimits at home: (lo − q, q − hi) per joint (behaviour.md §F2.2).
    let lim = v(F::JointLimits, &[], &[]);
    assert_vec(
        &lim[..4],
        &[-2.8973, -2.8973, -1.2628, -2.2628],
        1e-12,
        "jointLimits",
    );
    assert_eq!(lim.len(), 14);
}

/// positionRel = R_Bᵀ(p_A − p_B), vector*Rel = R_Bᵀ R_A e, quaternionDiff = q_A − σ q_B with
/// σ the sign of q_A·q_B, quaternionRel = −conj(q_B) ⊗ q_A: on random Panda states, computed
/// here from the world poses.
#[test]
fn value_identities_on_random_states() {
    use FeatureSymbol as F;
    let mut c = panda_with_b();
    let mut rng = SplitMix64::new(99);
    let pairs = [
        ["gripper", "B"],
        ["panda_coll3", "gripper"],
        ["finger1", "panda_joint6"],
    ];
    let none = Scale::None;
    let mut flips = 0;
    for _ in 0..20 {
        let q = random_q_in_limits(&c, &mut rng);
        c.set_joint_state(&q).unwrap();
        for p in &pairs {
            let f = ids(&c, p);
            let (xa, xb) = (c.world(f[0]).unwrap(), c.world(f[1]).unwrap());
            let rbt = xb.rotation.inverse();
            let rel = rbt * (xa.translation.vector - xb.translation.vector);
            assert_vec(
                &eval_sym(&mut c, F::PositionRel, p, &[], &none).unwrap().y,
                rel.as_slice(),
                1e-12,
                "positionRel",
            );
            let zrel = rbt * (xa.rotation * Vector3::z());
            assert_vec(
                &eval_sym(&mut c, F::VectorZRel, p, &[], &none).unwrap().y,
                zrel.as_slice(),
                1e-12,
                "vectorZRel",
            );
            let (qa, qb) = (xa.rotation.into_inner(), xb.rotation.into_inner());
            let sigma = if qa.coords.dot(&qb.coords) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            flips += usize::from(sigma < 0.0);
            let d = qa - qb * sigma;
            let y = eval_sym(&mut c, F::QuaternionDiff, p, &[], &none).unwrap().y;
            assert_vec(&y, &[d.w, d.i, d.j, d.k], 1e-12, "quaternionDiff");
            // σ picks the nearer of ±q_B: ‖y‖ ≤ √2.
            assert!(y.iter().map(|x| x * x).sum::<f64>() <= 2.0 + 1e-12);
            let r = -(qb.conjugate() * qa);
            let y = eval_sym(&mut c, F::QuaternionRel, p, &[], &none).unwrap().y;
            assert_vec(&y, &[r.w, r.i, r.j, r.k], 1e-12, "quaternionRel");
            let sp = (xa.rotation * Vector3::y()).dot(&(xb.rotation * Vector3::z()));
            assert_vec(
                &eval_sym(&mut c, F::ScalarProductYZ, p, &[], &none).unwrap().y,
                &[sp],
                1e-12,
                "scalarProductYZ",
            );
        }
    }
    assert!(flips > 0, "no state exercised σ = −1");
}

/// quaternionRel's documented exception: q_B.w exactly 1 (B unrotated) gives +q_A.
#[test]
fn quaternion_rel_with_unrotated_b() {
    let mut c = panda_with_b();
    c.add_str("U: { X: \"t(1 0 0)\" }", None, "").unwrap();
    let qa = c.world(c.get("gripper").unwrap()).unwrap().rotation.into_inner();
    let y = eval_sym(
        &mut c,
        FeatureSymbol::QuaternionRel,
        &["gripper", "U"],
        &[],
        &Scale::None,
    )
    .unwrap()
    .y;
    assert_vec(
        &y,
        &[qa.w, qa.i, qa.j, qa.k],
        1e-15,
        "quaternionRel(A, unrotated)",
    );
}

/// behaviour.md §F1: target first, then scale (number / vector / matrix); wrong shapes fail.
#[test]
fn scale_and_target_examples() {
    use FeatureSymbol as F;
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").unwrap();
    let g = ["gripper"];
    let base = eval_sym(&mut c, F::Position, &g, &[], &Scale::None).unwrap();
    assert_vec(&base.y, &[0.47625, 0.0, 0.61678], 1e-5, "gripper");

    let e = eval_sym(&mut c, F::Position, &g, &[1., 1., 1.], &Scale::Vector(vec![2.])).unwrap();
    assert_vec(&e.y, &[-1.0475, -2.0, -0.7664], 1e-4, "scale [2], target [1,1,1]");
    assert!((&e.j - &base.j * 2.0).amax() < 1e-15);
    let s = eval_sym(&mut c, F::Position, &g, &[1., 1., 1.], &Scale::Scalar(2.)).unwrap();
    assert_eq!(s, e, "Scale::Scalar(2) = Scale::Vector([2])");

    let e = eval_sym(&mut c, F::Position, &g, &[], &Scale::Vector(vec![1., 2., 3.])).unwrap();
    assert_vec(&e.y, &[0.4763, 0.0, 1.8504], 1e-4, "scale [1,2,3]");
    for k in 0..7 {
        assert!((e.j[(2, k)] - 3.0 * base.j[(2, k)]).abs() < 1e-15);
    }

    let m = Scale::Matrix {
        rows: 2,
        data: vec![1., 0., 0., 0., 0., 1.],
    };
    let e = eval_sym(&mut c, F::Position, &g, &[], &m).unwrap();
    assert_vec(&e.y, &[0.4763, 0.6168], 1e-4, "matrix scale");
    assert_eq!((e.j.nrows(), e.j.ncols()), (2, 7));
    assert_eq!(e.j.row(1), base.j.row(2));

    let e = eval_sym(&mut c, F::Position, &g, &[1.], &Scale::None).unwrap();
    assert_vec(&e.y, &[-0.5237, -1.0, -0.3832], 1e-4, "target [1]");
    assert_eq!(e.j, base.j);

    // Target before scale: S(y − t), not S y − t.
    let m = Scale::Matrix {
        rows: 1,
        data: vec![1., 1., 1.],
    };
    let e = eval_sym(&mut c, F::Position, &g, &[0.1, 0.2, 0.3], &m).unwrap();
    assert!((e.y[0] - (base.y.iter().sum::<f64>() - 0.6)).abs() < 1e-14);

    // A quaternion target on the other hemisphere flips y and J (quaternion, not pose).
    let q = eval_sym(&mut c, F::Quaternion, &g, &[], &Scale::None).unwrap();
    let e = eval_sym(&mut c, F::Quaternion, &g, &[1., 0., 0., 0.], &Scale::None).unwrap();
    assert_eq!(e.j, -&q.j);
    let e = eval_sym(&mut c, F::Pose, &g, &[0., 0., 0., 1., 0., 0., 0.], &Scale::None).unwrap();
    assert_eq!(e.j.rows(3, 4), q.j.rows(0, 4));

    for (t, s) in [
        (vec![], Scale::Vector(vec![1., 2.])),
        (
            vec![],
            Scale::Matrix {
                rows: 2,
                data: vec![1., 0., 0., 1.],
            },
        ),
        (vec![1., 2.], Scale::None),
    ] {
        match eval_sym(&mut c, F::Position, &g, &t, &s) {
            Err(KinError::Shape { .. }) => {}
            other => panic!("target {t:?}, scale {s:?}: expected a shape error, got {other:?}"),
        }
    }
}

/// Wrong frame counts are refused when the feature is made, naming expected vs given.
#[test]
fn wrong_frame_counts() {
    let c = panda_with_b();
    for (sym, n) in [
        (FeatureSymbol::Position, 2),
        (FeatureSymbol::PositionDiff, 1),
        (FeatureSymbol::Oppose, 2),
        (FeatureSymbol::NegDistance, 3),
    ] {
        let frames = ids(&c, &["gripper", "B", "panda_coll7"])[..n].to_vec();
        match make_feature(sym, frames) {
            Err(KinError::Shape { given, .. }) => assert_eq!(given, n),
            other => panic!("{sym:?} with {n} frames: {other:?}"),
        }
    }
    let err = make_feature(FeatureSymbol::StandingAbove, vec![]).err().unwrap();
    assert!(err.to_string().contains("standingAbove"), "{err}");
}

/// The harness itself: a Jacobian off by 0.1 % in one entry is caught.
#[derive(Debug)]
struct OffByAlittle(Box<dyn Feature>);

impl Feature for OffByAlittle {
    fn name(&self, c: &Config) -> String {
        format!("OffByAlittle({})", self.0.name(c))
    }
    fn dim(&self, c: &Config) -> usize {
        self.0.dim(c)
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> ry_kin::Result<()> {
        self.0.eval(c, y, j)?;
        j[(0, 1)] *= 1.001;
        Ok(())
    }
    fn frames(&self) -> &[FrameId] {
        self.0.frames()
    }
}

#[test]
#[should_panic(expected = "finite differences give")]
fn harness_detects_a_wrong_jacobian() {
    let (mut c, _) = panda_scene();
    let f = OffByAlittle(make_feature(FeatureSymbol::Position, ids(&c, &["gripper"])).unwrap());
    check_feature(&mut c, &f, TOL);
}
