//! Shared scene builders and problem set-ups of the criterion benchmarks (`benches/`).
//!
//! Map:
//! - [`models_dir`], [`panda`], [`panda_single`]: the shipped models.
//! - [`Rng`]: a seeded SplitMix64 source, so every bench input is fixed.
//! - [`random_panda_qs`], [`panda_targets`]: random arm states within the Panda limits and
//!   reachable gripper targets (the same rule as `bench_python.py`).
//! - [`with_free_objects`]: pandaSingle plus many small free-floating collision objects.
//! - [`hinge_chain`], [`chain_targets`]: an n-hinge chain as in `bench_python.py`.
//! - [`tutorial_ik`], [`komo_path`], [`solve`]: the seed tutorial's IK and the KOMO path
//!   problems, built with the same calls the Python layer makes.
//! - [`table_features`]: the order-0 features of the seed tutorial's feature table.

#![warn(missing_docs)]

use ry_kin::features::make_feature;
use ry_kin::{Config, Feature, FeatureSymbol, Pose, Scale};
use ry_komo::{Komo, KomoNlp};
use ry_optim::{Method, ObjectiveType, Solver, SolverOptions, SolverReturn};
use ry_rand::SplitMix64;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Failures while setting up a benchmark.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// Loading or querying a configuration.
    #[error(transparent)]
    Kin(#[from] ry_kin::KinError),
    /// Building a KOMO problem.
    #[error(transparent)]
    Komo(#[from] ry_komo::KomoError),
    /// The solver.
    #[error(transparent)]
    Optim(#[from] ry_optim::OptimError),
    /// A frame the scene should have.
    #[error("frame '{0}' not found")]
    Missing(String),
}

/// Result of the set-up helpers.
pub type Result<T> = std::result::Result<T, BenchError>;

/// The `models/` directory of the repository.
#[must_use]
pub fn models_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("models")
}

/// `models/scenarios/pandaSingle.g` (path).
#[must_use]
pub fn panda_single_path() -> PathBuf {
    models_dir().join("scenarios").join("pandaSingle.g")
}

/// `models/panda/panda.g` (path).
#[must_use]
pub fn panda_path() -> PathBuf {
    models_dir().join("panda").join("panda.g")
}

/// A configuration loaded from `models/scenarios/pandaSingle.g`.
///
/// # Errors
/// The file cannot be loaded.
pub fn panda_single() -> Result<Config> {
    let mut c = Config::new();
    c.add_file(&panda_single_path(), "")?;
    Ok(c)
}

/// A configuration loaded from `models/panda/panda.g`.
///
/// # Errors
/// The file cannot be loaded.
pub fn panda() -> Result<Config> {
    let mut c = Config::new();
    c.add_file(&panda_path(), "")?;
    Ok(c)
}

/// A seeded generator: the workspace's SplitMix64, with the draws the benches need.
#[derive(Debug, Clone)]
pub struct Rng(SplitMix64);

impl Rng {
    /// A generator with a fixed seed.
    #[must_use]
    pub fn new(seed: u64) -> Rng {
        Rng(SplitMix64::new(seed ^ 0x5DEE_CE66_D1CE_4E5B))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }

    /// A uniformly distributed unit quaternion `[w, x, y, z]` (Shoemake's method).
    pub fn quaternion(&mut self) -> [f64; 4] {
        let (u1, u2, u3) = (
            self.uniform(0.0, 1.0),
            self.uniform(0.0, 1.0),
            self.uniform(0.0, 1.0),
        );
        let tau = std::f64::consts::TAU;
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        [
            b * (tau * u3).cos(),
            a * (tau * u2).sin(),
            a * (tau * u2).cos(),
            b * (tau * u3).sin(),
        ]
    }
}

/// Limits of the 7 Panda arm joints (as in `panda.g` and `bench_python.py`).
pub const PANDA_LIMITS: ([f64; 7], [f64; 7]) = (
    [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, 0.5, -2.8973],
    [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.0, 2.8973],
);

/// `count` random arm states within [`PANDA_LIMITS`].
#[must_use]
pub fn random_panda_qs(count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|_| {
            (0..7)
                .map(|k| rng.uniform(PANDA_LIMITS.0[k], PANDA_LIMITS.1[k]))
                .collect()
        })
        .collect()
}

/// Reachable targets: world positions of `gripper` at random arm states, kept when above
/// the table top (z > 0.75). The configuration is left at the state it had.
///
/// # Errors
/// A missing frame or a configuration without the 7 arm joints.
pub fn panda_targets(c: &mut Config, gripper: &str, count: usize, seed: u64) -> Result<Vec<[f64; 3]>> {
    let home = c.joint_state();
    let g = c
        .find(gripper)
        .ok_or_else(|| BenchError::Missing(gripper.into()))?;
    let mut rng = Rng::new(seed);
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let mut q = home.clone();
        for (k, v) in q.iter_mut().take(7).enumerate() {
            *v = rng.uniform(PANDA_LIMITS.0[k], PANDA_LIMITS.1[k]);
        }
        c.set_joint_state(&q)?;
        let p = c.world(g)?.translation.vector;
        if p.z > 0.75 {
            out.push([p.x, p.y, p.z]);
        }
    }
    c.set_joint_state(&home)?;
    Ok(out)
}

/// pandaSingle with `count` small free-floating objects (`joint: free`, `contact: 1`;
/// boxes, spheres and capsules in turn) at random poses in a box around the arm.
///
/// # Errors
/// The scene cannot be built.
pub fn with_free_objects(count: usize, seed: u64) -> Result<Config> {
    let mut c = panda_single()?;
    let mut rng = Rng::new(seed);
    let mut text = String::new();
    for i in 0..count {
        let p = [
            rng.uniform(-0.7, 0.7),
            rng.uniform(-0.8, 0.6),
            rng.uniform(0.68, 1.6),
        ];
        let q = rng.quaternion();
        let shape = match i % 3 {
            0 => format!(
                "shape: box, size: [{:.3} {:.3} {:.3}]",
                rng.uniform(0.02, 0.06),
                rng.uniform(0.02, 0.06),
                rng.uniform(0.02, 0.06)
            ),
            1 => format!("shape: sphere, size: [{:.3}]", rng.uniform(0.01, 0.03)),
            _ => format!(
                "shape: capsule, size: [{:.3} {:.3}]",
                rng.uniform(0.02, 0.06),
                rng.uniform(0.01, 0.02)
            ),
        };
        // Writing into a String cannot fail.
        let _ = writeln!(
            text,
            "obj{i} (world): {{ X: [{:.4} {:.4} {:.4} {:.6} {:.6} {:.6} {:.6}], joint: free, {shape}, contact: 1 }}",
            p[0], p[1], p[2], q[0], q[1], q[2], q[3]
        );
    }
    c.add_str(&text, None, "")?;
    c.ensure_kinematics();
    Ok(c)
}

/// A chain of `n` hinges (alternating hingeX / hingeY, limits ±2) with links of length
/// 1/n along z, an end-effector marker `ee` and a marker `target` on `base`.
///
/// # Errors
/// The scene cannot be built.
pub fn hinge_chain(n: usize) -> Result<Config> {
    let mut text = String::from("base: {}\n");
    let length = 1.0 / n as f64;
    let mut parent = String::from("base");
    for i in 0..n {
        let axis = if i % 2 == 0 { "hingeX" } else { "hingeY" };
        let _ = writeln!(text, "j{i} ({parent}): {{ joint: {axis}, limits: [-2 2] }}");
        let _ = writeln!(text, "l{i} (j{i}): {{ Q: \"t(0 0 {length})\" }}");
        parent = format!("l{i}");
    }
    let _ = writeln!(text, "ee ({parent}): {{ shape: marker, size: [.05] }}");
    text.push_str("target (base): { shape: marker, size: [.05] }\n");
    let mut c = Config::new();
    c.add_str(&text, None, "")?;
    Ok(c)
}

/// `count` reachable targets of the chain's `ee`: its positions at random states in
/// [-1, 1]ⁿ. The configuration is left at the state it had.
///
/// # Errors
/// The chain lacks `ee`.
pub fn chain_targets(c: &mut Config, count: usize, seed: u64) -> Result<Vec<[f64; 3]>> {
    let home = c.joint_state();
    let ee = c.find("ee").ok_or_else(|| BenchError::Missing("ee".into()))?;
    let mut rng = Rng::new(seed);
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        let q: Vec<f64> = (0..home.len()).map(|_| rng.uniform(-1.0, 1.0)).collect();
        c.set_joint_state(&q)?;
        let p = c.world(ee)?.translation.vector;
        out.push([p.x, p.y, p.z]);
    }
    c.set_joint_state(&home)?;
    Ok(out)
}

/// Moves frame `name` to a world position (orientation kept).
///
/// # Errors
/// A missing frame.
pub fn set_position(c: &mut Config, name: &str, p: [f64; 3]) -> Result<()> {
    let id = c.find(name).ok_or_else(|| BenchError::Missing(name.into()))?;
    let mut pose: Pose = c.world(id)?;
    pose.translation.vector = nalgebra::Vector3::new(p[0], p[1], p[2]);
    c.set_world(id, pose)?;
    Ok(())
}

/// The options `NLP_Solver` uses in the Python layer (SQP, silent).
#[must_use]
pub fn solver_options() -> SolverOptions {
    let mut o = SolverOptions::with_method(Method::Sqp);
    o.verbose = 0;
    o
}

/// Solves a KOMO problem as `NLP_Solver(komo.nlp()).solve()` does (start: the
/// initialization sample) and leaves the path at the solution.
///
/// # Errors
/// Evaluation or solver failures.
pub fn solve(komo: &mut Komo) -> Result<SolverReturn> {
    let mut nlp = KomoNlp::new(komo);
    let start = ry_optim::Nlp::initialization(&mut nlp);
    let ret = Solver::new(solver_options()).solve(&mut nlp, Some(&start))?;
    nlp.komo.set_x(&ret.x)?;
    Ok(ret)
}

/// The seed tutorial's `IK(C, target, qHome)`: `KOMO(C, 1, 1, 0, collisions)` with
/// accumulatedCollisions eq (if `collisions`), jointState sos [1e-1] to the current state
/// and to `q_home`, positionDiff(`gripper`, `target`) eq `[1e1]`; solved.
///
/// # Errors
/// Unknown frames, evaluation or solver failures.
pub fn tutorial_ik(
    c: &Config,
    gripper: &str,
    target: &str,
    q_home: &[f64],
    collisions: bool,
) -> Result<(Vec<f64>, SolverReturn)> {
    let q0 = c.joint_state();
    let mut komo = Komo::new(c, 1.0, 1, 0, collisions, 1.0)?;
    if collisions {
        komo.add_objective(
            &[],
            FeatureSymbol::AccumulatedCollisions,
            &[],
            ObjectiveType::Eq,
            Scale::None,
            Vec::new(),
            None,
        )?;
    }
    let js = FeatureSymbol::QItself;
    komo.add_objective(
        &[],
        js,
        &[],
        ObjectiveType::Sos,
        Scale::Vector(vec![1e-1]),
        q0,
        None,
    )?;
    komo.add_objective(
        &[],
        js,
        &[],
        ObjectiveType::Sos,
        Scale::Vector(vec![1e-1]),
        q_home.to_vec(),
        None,
    )?;
    let frames = [gripper.to_string(), target.to_string()];
    komo.add_objective(
        &[],
        FeatureSymbol::PositionDiff,
        &frames,
        ObjectiveType::Eq,
        Scale::Vector(vec![1e1]),
        Vec::new(),
        None,
    )?;
    let ret = solve(&mut komo)?;
    let q = komo.path().into_iter().next().unwrap_or_default();
    Ok((q, ret))
}

/// The KOMO path problem of `bench_python.py`: `KOMO(C, 1, slices, 2, true)`, control
/// costs of order 0 (scale 0.1) and 2 (scale 1), accumulatedCollisions eq, positionDiff
/// (`l_gripper`, `goal`) eq `[1e1]` at t = 1, zero joint velocity eq `[1e1]` at t = 1.
///
/// # Errors
/// The configuration lacks `l_gripper` or `goal`.
pub fn komo_path(c: &Config, slices: usize) -> Result<Komo> {
    let mut komo = Komo::new(c, 1.0, slices, 2, true, 1.0)?;
    komo.add_control_objective(&[], 0, 1e-1, Vec::new(), 0, 0)?;
    komo.add_control_objective(&[], 2, 1.0, Vec::new(), 0, 0)?;
    komo.add_objective(
        &[],
        FeatureSymbol::AccumulatedCollisions,
        &[],
        ObjectiveType::Eq,
        Scale::None,
        Vec::new(),
        None,
    )?;
    let frames = ["l_gripper".to_string(), "goal".to_string()];
    komo.add_objective(
        &[1.0],
        FeatureSymbol::PositionDiff,
        &frames,
        ObjectiveType::Eq,
        Scale::Vector(vec![1e1]),
        Vec::new(),
        None,
    )?;
    komo.add_objective(
        &[1.0],
        FeatureSymbol::QItself,
        &[],
        ObjectiveType::Eq,
        Scale::Vector(vec![1e1]),
        Vec::new(),
        Some(1),
    )?;
    Ok(komo)
}

/// The goal of the KOMO path benches (as in `bench_python.py`).
pub const KOMO_GOAL: [f64; 3] = [0.4, 0.0, 0.9];

/// pandaSingle with a marker `goal` at [`KOMO_GOAL`].
///
/// # Errors
/// The scene cannot be built.
pub fn panda_single_with_goal() -> Result<Config> {
    let mut c = panda_single()?;
    c.add_str("goal: { shape: marker, size: [.1] }", None, "")?;
    set_position(&mut c, "goal", KOMO_GOAL)?;
    Ok(c)
}

/// pandaSingle with a marker `target` on the table (the tutorial's IK scene).
///
/// # Errors
/// The scene cannot be built.
pub fn panda_single_with_target() -> Result<Config> {
    let mut c = panda_single()?;
    c.add_str(
        "target (table): { shape: marker, size: [.1], Q: \"t(0 .3 .3)\" }",
        None,
        "",
    )?;
    Ok(c)
}

/// The order-0 features of the seed tutorial's table (angularVel is order 1 and left
/// out; vectorY and the other scalar products are the table's "same as above" rows and
/// are represented by vectorX and scalarProductXX), on pandaSingle: A = `l_gripper`
/// (`l_palm` for the distance), B = `table`.
///
/// # Errors
/// Missing frames.
pub fn table_features(c: &Config) -> Result<Vec<(&'static str, Box<dyn Feature>)>> {
    use FeatureSymbol as F;
    let id = |n: &str| c.find(n).ok_or_else(|| BenchError::Missing(n.into()));
    let (a, b, palm) = (id("l_gripper")?, id("table")?, id("l_palm")?);
    let list: [(&'static str, F, Vec<ry_kin::FrameId>); 19] = [
        ("position", F::Position, vec![a]),
        ("positionDiff", F::PositionDiff, vec![a, b]),
        ("positionRel", F::PositionRel, vec![a, b]),
        ("quaternion", F::Quaternion, vec![a]),
        ("quaternionDiff", F::QuaternionDiff, vec![a, b]),
        ("quaternionRel", F::QuaternionRel, vec![a, b]),
        ("pose", F::Pose, vec![a]),
        ("poseDiff", F::PoseDiff, vec![a, b]),
        ("poseRel", F::PoseRel, vec![a, b]),
        ("vectorX", F::VectorX, vec![a]),
        ("vectorXDiff", F::VectorXDiff, vec![a, b]),
        ("vectorXRel", F::VectorXRel, vec![a, b]),
        ("scalarProductXX", F::ScalarProductXX, vec![a, b]),
        ("accumulatedCollisions", F::AccumulatedCollisions, vec![]),
        ("jointLimits", F::JointLimits, vec![]),
        ("negDistance", F::NegDistance, vec![palm, b]),
        ("qItself", F::QItself, vec![]),
        ("aboveBox", F::AboveBox, vec![a, b]),
        ("insideBox", F::InsideBox, vec![a, b]),
    ];
    let mut out = Vec::with_capacity(list.len());
    for (name, fs, frames) in list {
        out.push((name, make_feature(fs, frames)?));
    }
    Ok(out)
}
