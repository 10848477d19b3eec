//! The collision features' Jacobians in penetration and near contact, for every pair of
//! collidable shape kinds, against the change of their values.
//!
//! Scene: frame A on a two-hinge arm followed by a free joint, frame B on a free joint, so
//! that q holds robot joints and the raw coordinates of two free poses. For each pair of
//! shape kinds and seeded random relative poses at a target signed distance (shallow and
//! deep penetration, and just separated), random unit directions u in q are taken and
//!
//! - (a) `J·u` is compared with the central difference `(y(q + hu) − y(q − hu)) / 2h` at
//!   h = 1e-6: whether J is the derivative;
//! - (b) the forward prediction `y(q) + hJu` is compared with `y(q + hu)` at
//!   h ∈ {1e-4, 1e-3, 1e-2}: how far the linearization describes the change along a step
//!   of realistic length (reported; bounded only loosely, since contact geometry changes
//!   along such steps).
//!
//! The features: accumulatedCollisions, negDistance (the pairCollision_negScalar used as an
//! inequality), and pairCollision vector, normal, p1 and p2.
//!
//! What holds (asserted; docs/behaviour.md §F2.3 gives the choice and its reason):
//! - the scalar features KOMO constrains (accumulatedCollisions, negDistance) have the
//!   derivative of their value as Jacobian, for every pair of kinds and every regime (to
//!   a few percent on the curved kinds, exactly on the others);
//! - the vector features (pairCollision vector, normal, p1, p2) do too wherever the
//!   witness points are unique and move smoothly: between polytopes (box, quad, ssBox,
//!   ssCvx, mesh), and for spheres and capsules. For the curved kinds with flat parts
//!   (cylinder, ssCylinder, ssBoxElip) the witness points jump between the rim, the cap
//!   and the side as the pose changes, so no derivative describes them; the table shows
//!   how far the Jacobian is from the change there (not asserted).
//!
//! `cargo test -p ry_kin --test penetration_jacobians -- --nocapture` prints the tables.

#![expect(
    clippy::unwrap_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failure is a test failure"
)]

use nalgebra::{DMatrix, DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use ry_kin::features::Scale;
use ry_kin::features::{eval, make_feature, Evaluation, Feature, FeatureSymbol};
use ry_kin::{Config, FrameId};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// A 64-bit LCG (Knuth's MMIX constants): deterministic, no dependency.
struct Lcg(u64);

impl Lcg {
    fn next_u64(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0
    }
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// A standard normal sample (Box–Muller).
    fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.unit().max(1e-300), self.unit());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
    fn unit_vector(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(self.normal(), self.normal(), self.normal());
            if let Some(v) = v.try_normalize(1e-6) {
                return v;
            }
        }
    }
    fn rotation(&mut self) -> UnitQuaternion<f64> {
        let q = nalgebra::Quaternion::new(self.normal(), self.normal(), self.normal(), self.normal());
        UnitQuaternion::from_quaternion(q)
    }
}

fn mesh_file(name: &str) -> String {
    ry_testutil::model("panda/meshes")
        .join(name)
        .display()
        .to_string()
}

/// Every collidable shape kind, at robot-part sizes (5–20 cm). ssCvx takes eight fixed
/// points as its core; mesh is the Panda's hand (1102 vertices, so the hull's support
/// queries climb the vertex graph).
fn kinds() -> Vec<(&'static str, String)> {
    vec![
        ("sphere", "shape: sphere, size: [.06]".into()),
        ("capsule", "shape: capsule, size: [.2 .04]".into()),
        ("cylinder", "shape: cylinder, size: [.15 .05]".into()),
        ("box", "shape: box, size: [.12 .08 .1]".into()),
        ("ssBox", "shape: ssBox, size: [.14 .1 .08 .02]".into()),
        ("ssCylinder", "shape: ssCylinder, size: [.16 .06 .015]".into()),
        (
            "ssBoxElip",
            "shape: ssBoxElip, size: [.12 .1 .08 .02 .03 .01 .01]".into(),
        ),
        ("quad", "shape: quad, size: [.15 .1]".into()),
        (
            "ssCvx",
            "shape: ssCvx, size: [.015], core: [.05 .02 .01, -.04 .03 -.02, .01 -.05 .03, -.02 -.03 -.04, \
             .03 .04 .04, -.05 -.01 .02, .02 .01 -.05, 0 .05 -.01]"
                .into(),
        ),
        ("mesh", format!("shape: mesh, mesh: <{}>", mesh_file("hand.ply"))),
    ]
}

/// A on an arm (hingeZ, hingeX) and a free joint; B on a free joint. The shapes sit at an
/// offset from their joint frames so that rotations have lever arms.
fn scene(shape_a: &str, shape_b: &str) -> Config {
    let text = format!(
        r#"
world: {{}}
j1 (world): {{ joint: hingeZ }}
o1 (j1): {{ Q: "t(.3 0 .1)" }}
j2 (o1): {{ joint: hingeX }}
o2 (j2): {{ Q: "t(0 .2 0) d(30 0 1 0)" }}
fa (o2): {{ joint: free }}
A (fa): {{ Q: "t(.02 -.01 .03) d(25 1 2 0)", {shape_a}, contact: 1 }}
fb (world): {{ joint: free }}
B (fb): {{ Q: "t(-.01 .03 .02) d(-40 0 1 1)", {shape_b}, contact: 1 }}
"#
    );
    let mut c = Config::new();
    c.add_str(&text, None, "")
        .unwrap_or_else(|e| panic!("{e}\n{text}"));
    c
}

fn id(c: &Config, name: &str) -> FrameId {
    c.get(name).unwrap()
}

/// Places the shape frame `shape` (child of the free joint frame `joint`) at `pose`.
fn place(c: &mut Config, joint: FrameId, shape: FrameId, pose: &Isometry3<f64>) {
    let rel = c.world(joint).unwrap().inv_mul(&c.world(shape).unwrap());
    c.set_world(joint, pose * rel.inverse()).unwrap();
}

fn distance(c: &mut Config) -> f64 {
    let (a, b) = (id(c, "A"), id(c, "B"));
    c.pair_distance(a, b).unwrap().distance
}

/// Where the pair's signed distance is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Regime {
    /// Penetration by 2 mm.
    Shallow,
    /// Penetration by half the depth reached with coincident shape origins.
    Deep,
    /// Separated by 1 mm.
    Near,
}

impl Regime {
    const ALL: [Regime; 3] = [Regime::Shallow, Regime::Deep, Regime::Near];
}

/// Sets a random state with A at the regime's signed distance from B (A's orientation and
/// the approach direction random); false when the regime cannot be reached.
fn random_pose(c: &mut Config, rng: &mut Lcg, regime: Regime) -> bool {
    let n = c.joint_dim();
    let mut q: Vec<f64> = (0..n).map(|_| rng.range(-1.0, 1.0)).collect();
    for j in ["fa", "fb"] {
        let k = c.layout().q_index[id(c, j).0].unwrap();
        let r = rng.rotation();
        q[k..k + 3].copy_from_slice(&[rng.range(-0.3, 0.3), rng.range(-0.3, 0.3), rng.range(0.0, 0.5)]);
        q[k + 3..k + 7].copy_from_slice(&[r.w, r.i, r.j, r.k]);
    }
    c.set_joint_state(&q).unwrap();
    let (fa, a, b) = (id(c, "fa"), id(c, "A"), id(c, "B"));
    let xb = c.world(b).unwrap();
    let rot = rng.rotation();
    let dir = rng.unit_vector();
    let at = |c: &mut Config, s: f64| {
        let pose = Isometry3::from_parts(Translation3::from(xb.translation.vector + dir * s), rot);
        place(c, fa, a, &pose);
        distance(c)
    };
    let d0 = at(c, 0.0);
    let target = match regime {
        Regime::Shallow => -2e-3,
        Regime::Deep => 0.5 * d0,
        Regime::Near => 1e-3,
    };
    if d0 >= target || d0 > -4e-3 {
        return false;
    }
    // d(0) < target < d(1 m): bisect (d is continuous in s).
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..45 {
        let mid = 0.5 * (lo + hi);
        if at(c, mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let d = at(c, 0.5 * (lo + hi));
    (d - target).abs() < 1e-8
}

/// Which features a measurement evaluates.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Family {
    /// accumulatedCollisions and negDistance: what KOMO constrains.
    Scalar,
    /// pairCollision vector, normal, p1, p2.
    Vector,
    All,
}

impl Family {
    fn holds(self, feature: &str) -> bool {
        let scalar = matches!(feature, "accumulatedCollisions" | "negDistance");
        match self {
            Family::Scalar => scalar,
            Family::Vector => !scalar,
            Family::All => true,
        }
    }
}

/// The features under test, by name.
fn features(c: &Config, which: Family) -> Vec<(&'static str, Box<dyn Feature>)> {
    use FeatureSymbol as F;
    let ab = vec![id(c, "A"), id(c, "B")];
    [
        ("accumulatedCollisions", F::AccumulatedCollisions, vec![]),
        ("negDistance", F::NegDistance, ab.clone()),
        ("pairCollision_vector", F::PairCollisionVector, ab.clone()),
        ("pairCollision_normal", F::PairCollisionNormal, ab.clone()),
        ("pairCollision_p1", F::PairCollisionP1, ab.clone()),
        ("pairCollision_p2", F::PairCollisionP2, ab),
    ]
    .into_iter()
    .filter(|(name, _, _)| which.holds(name))
    .map(|(name, sym, frames)| (name, make_feature(sym, frames).unwrap()))
    .collect()
}

fn ev(c: &mut Config, f: &dyn Feature) -> Evaluation {
    eval(c, f, &[], &Scale::None).unwrap_or_else(|e| panic!("{}: {e}", f.name(c)))
}

fn values(c: &mut Config, fs: &[(&str, Box<dyn Feature>)], q: &[f64]) -> Vec<DVector<f64>> {
    c.set_joint_state(q).unwrap();
    fs.iter()
        .map(|(_, f)| DVector::from_vec(ev(c, f.as_ref()).y))
        .collect()
}

const H_EXACT: f64 = 1e-6;
const STEPS: [f64; 3] = [1e-4, 1e-3, 1e-2];

/// Relative error of a predicted change against the observed one: `‖a − b‖` over the
/// larger of `‖a‖`, `‖b‖` and 5 % of `‖J‖` (so that a direction nearly orthogonal to J's
/// rows does not divide by round-off).
fn rel_err(pred: &DVector<f64>, seen: &DVector<f64>, j: &DMatrix<f64>) -> f64 {
    let scale = pred.norm().max(seen.norm()).max(0.05 * j.norm()).max(1e-12);
    (pred - seen).norm() / scale
}

/// Max relative errors per (pair, feature, regime): index 0 at h = 1e-6 (central), then
/// the forward prediction at each of `STEPS`.
type Table = BTreeMap<(String, &'static str, Regime), [f64; 4]>;

/// Samples `poses` random poses per regime and `dirs` directions per pose for the pair.
fn measure_pair(ka: usize, kb: usize, which: Family, poses: usize, dirs: usize, table: &mut Table) -> usize {
    let ks = kinds();
    let (na, sa) = &ks[ka];
    let (nb, sb) = &ks[kb];
    let pair = format!("{na}–{nb}");
    let mut c = scene(sa, sb);
    let fs = features(&c, which);
    let mut rng = Lcg(1_000 + 37 * ka as u64 + 1_009 * kb as u64);
    let mut samples = 0;
    for regime in Regime::ALL {
        let mut placed = 0;
        let mut attempts = 0;
        while placed < poses && attempts < 20 * poses {
            attempts += 1;
            if !random_pose(&mut c, &mut rng, regime) {
                continue;
            }
            placed += 1;
            let q0 = c.joint_state();
            let e0: Vec<Evaluation> = fs.iter().map(|(_, f)| ev(&mut c, f.as_ref())).collect();
            for _ in 0..dirs {
                let mut u = DVector::from_fn(q0.len(), |_, _| rng.normal());
                u /= u.norm();
                let at = |c: &mut Config, h: f64| {
                    let q: Vec<f64> = q0.iter().zip(u.iter()).map(|(x, d)| x + h * d).collect();
                    values(c, &fs, &q)
                };
                let (yp, ym) = (at(&mut c, H_EXACT), at(&mut c, -H_EXACT));
                let steps: Vec<Vec<DVector<f64>>> = STEPS.iter().map(|&h| at(&mut c, h)).collect();
                for (k, (name, _)) in fs.iter().enumerate() {
                    let j = &e0[k].j;
                    let y0 = DVector::from_vec(e0[k].y.clone());
                    let ju = j * &u;
                    let mut errs = [0.0; 4];
                    errs[0] = rel_err(&ju, &((&yp[k] - &ym[k]) / (2.0 * H_EXACT)), j);
                    for (s, &h) in STEPS.iter().enumerate() {
                        errs[s + 1] = rel_err(&(&ju * h), &(&steps[s][k] - &y0), &(j * h));
                    }
                    let entry = table.entry((pair.clone(), *name, regime)).or_insert([0.0; 4]);
                    for (e, x) in entry.iter_mut().zip(errs) {
                        *e = e.max(x);
                    }
                }
                samples += 1;
            }
            c.set_joint_state(&q0).unwrap();
        }
    }
    samples
}

fn print_table(table: &Table) -> String {
    let mut out = String::new();
    writeln!(
        out,
        "{:<22} {:<22} {:<8} {:>9} {:>9} {:>9} {:>9}",
        "pair", "feature", "regime", "1e-6", "1e-4", "1e-3", "1e-2"
    )
    .unwrap();
    for ((pair, f, r), e) in table {
        writeln!(
            out,
            "{pair:<22} {f:<22} {:<8} {:>9.1e} {:>9.1e} {:>9.1e} {:>9.1e}",
            format!("{r:?}"),
            e[0],
            e[1],
            e[2],
            e[3]
        )
        .unwrap();
    }
    out
}

/// Kinds whose witness points jump between flat and curved parts (see the module doc).
const CURVED_WITH_FLAT_PARTS: [&str; 3] = ["cylinder", "ssCylinder", "ssBoxElip"];

/// Tolerance of `J·u` against the central difference for the scalar features: the pair
/// queries converge to about 1e-9 m, and on curved kinds the support points of the
/// penetration depth move with the query's own convergence, which leaves ~1 % here.
const SCALAR_TOL: f64 = 3e-2;
/// Tolerance for the vector features where the witness points are unique.
const VECTOR_TOL: f64 = 1e-5;

fn curved(pair: &str) -> bool {
    CURVED_WITH_FLAT_PARTS
        .iter()
        .any(|k| pair.split('–').any(|p| p == *k))
}

/// Measures the pairs `select` picks and checks `J·u` against the central difference.
fn check(which: Family, select: impl Fn(&str, &str) -> bool, poses: usize, dirs: usize, tol: f64) {
    let ks = kinds();
    let mut table = Table::new();
    let mut total = 0;
    for ka in 0..ks.len() {
        for kb in ka..ks.len() {
            if select(ks[ka].0, ks[kb].0) {
                total += measure_pair(ka, kb, which, poses, dirs, &mut table);
            }
        }
    }
    println!("{}", print_table(&table));
    println!("{total} samples");
    assert!(total >= 40, "too few poses reached their regime: {total}");
    let failures: Vec<String> = table
        .iter()
        .filter(|(_, e)| e[0] > tol)
        .map(|((pair, feature, regime), e)| format!("{pair} {feature} {regime:?}: {:.1e} > {tol:.0e}", e[0]))
        .collect();
    assert!(
        failures.is_empty(),
        "J·u differs from the central difference:\n{}",
        failures.join("\n")
    );
}

#[test]
fn scalar_collision_features_on_every_pair_of_kinds() {
    check(Family::Scalar, |_, _| true, 2, 2, SCALAR_TOL);
}

#[test]
fn vector_collision_features_where_witness_points_are_unique() {
    check(
        Family::Vector,
        |a, b| !curved(&format!("{a}–{b}")),
        1,
        2,
        VECTOR_TOL,
    );
}

/// The whole table, the curved kinds' vector features included (not asserted):
/// `cargo test -p ry_kin --test penetration_jacobians -- --ignored --nocapture`.
#[test]
#[ignore = "a report: about 4 minutes in a debug build"]
fn table_of_every_feature_and_pair() {
    check(Family::All, |_, _| true, 3, 2, f64::INFINITY);
}
