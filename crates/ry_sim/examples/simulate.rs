//! Steps the kinematic simulation of the Panda scene under velocity control and prints
//! the joint vector as it moves.
//!
//! `cargo run -p ry_sim --example simulate`

use ry_kin::Config;
use ry_sim::{ControlMode, Simulation};
use std::error::Error;
use std::path::Path;

fn main() -> Result<(), Box<dyn Error>> {
    let mut config = Config::new();
    config.add_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/scenarios/pandaSingle.g"),
        "",
    )?;
    let mut sim = Simulation::new(&mut config)?;
    let n = config.joint_dim();
    // Joint 1 turns at 0.5 rad/s, the others stay.
    let mut velocity = vec![0.0; n];
    velocity[0] = 0.5;
    let tau = 0.01;
    for step in 0..=100 {
        sim.step(&mut config, &velocity, tau, ControlMode::Velocity)?;
        if step % 25 == 0 {
            let q = config.joint_state();
            println!("t = {:.2} s: q[0] = {:.4}", f64::from(step + 1) * tau, q[0]);
        }
    }
    Ok(())
}
