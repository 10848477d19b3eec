//! Inverse kinematics as a one-slice KOMO problem on the Panda scene: the gripper to a
//! target position, close to the home posture, within the joint limits, without
//! collisions; then the solved joint vector and the remaining error.
//!
//! `cargo run -p ry_komo --example komo_ik`

use ry_kin::features::{FeatureSymbol as FS, Scale};
use ry_kin::Config;
use ry_komo::{Komo, KomoNlp};
use ry_optim::{Method, ObjectiveType as OT, Solver, SolverOptions};
use std::error::Error;
use std::path::Path;

fn main() -> Result<(), Box<dyn Error>> {
    let mut config = Config::new();
    config.add_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/scenarios/pandaSingle.g"),
        "",
    )?;
    let home = config.joint_state();

    // KOMO(C, phases = 1, slicesPerPhase = 1, kOrder = 0, enableCollisions = true).
    let mut komo = Komo::new(&config, 1.0, 1, 0, true, 1.0)?;
    komo.add_control_objective(&[], 0, 1e-1, home, 0, 0)?;
    komo.add_objective(
        &[],
        FS::AccumulatedCollisions,
        &[],
        OT::Eq,
        Scale::None,
        vec![],
        None,
    )?;
    komo.add_objective(&[], FS::JointLimits, &[], OT::Ineq, Scale::None, vec![], None)?;
    let target = vec![0.3, 0.2, 1.1];
    komo.add_objective(
        &[],
        FS::Position,
        &["l_gripper".into()],
        OT::Eq,
        Scale::Scalar(1e1),
        target,
        None,
    )?;

    let mut options = SolverOptions::with_method(Method::Sqp);
    options.verbose = 0;
    let mut solver = Solver::new(options);
    let ret = {
        let mut nlp = KomoNlp::new(&mut komo);
        solver.solve(&mut nlp, None)?
    };
    komo.set_x(&ret.x)?;
    println!("q = {:?}", ret.x);
    println!(
        "eq {:.1e}, ineq {:.1e}, {} evaluations, feasible {}",
        ret.eq, ret.ineq, ret.evals, ret.feasible
    );
    Ok(())
}
