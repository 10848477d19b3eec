//! Loads the Panda scene, sets a joint vector, and prints the gripper's pose and its
//! position Jacobian (forward kinematics and the exact derivative).
//!
//! `cargo run -p ry_kin --example fk_jacobian`

use ry_kin::{Config, KinError};
use std::path::Path;

fn main() -> Result<(), KinError> {
    let mut config = Config::new();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/scenarios/pandaSingle.g");
    config.add_file(&scene, "")?;
    println!(
        "{} frames, joint dimension {}",
        config.frame_count(),
        config.joint_dim()
    );

    let mut q = config.joint_state();
    q[1] += 0.3;
    config.set_joint_state(&q)?;

    let gripper = config.get("l_gripper")?;
    let world_from_gripper = config.world(gripper)?;
    let position = world_from_gripper.translation.vector;
    println!("l_gripper position {:?}", position.as_slice());
    println!(
        "l_gripper rotation {:?}",
        world_from_gripper.rotation.coords.as_slice()
    );

    // d position / d q, 3 x n.
    let jacobian = config.jacobian_pos(gripper, &position);
    println!("position Jacobian (3 x {}):{jacobian:.4}", jacobian.ncols());
    Ok(())
}
