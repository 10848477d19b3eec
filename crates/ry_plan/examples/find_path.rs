//! Finds a collision-free path for the ext_rrt tutorial's bar: a box on a planar joint that
//! must turn around a bar obstacle to get from one side to the other.
//!
//! `cargo run -p ry_plan --example find_path`

use ry_kin::Config;
use ry_plan::path::length;
use ry_plan::{solve, PathProblem, RrtOptions};
use std::error::Error;

fn main() -> Result<(), Box<dyn Error>> {
    let mut config = Config::new();
    config.add_str(
        "base: { X: [0, 0, .5] }
         ego(base): { joint: transXYPhi, limits: [-1, -1, -3, 1, 1, 3],
                      shape: ssBox, size: [.05, .3, .05, .01], contact: 1 }
         obstacle: { X: [0, 0, .5], shape: ssBox, size: [.05, .3, .05, .01], contact: 1 }",
        None,
        "",
    )?;
    let options = RrtOptions::default();
    let mut problem = PathProblem::new(&config, options.collision_tolerance)?;
    let (start, goal) = ([-0.2, 0.0, 0.0], [0.2, 0.0, 0.0]);
    let solution = solve(&mut problem, &start, &goal, &options, 0)?;
    println!(
        "{} rows, length {:.3}, {} iterations, {} configurations checked",
        solution.path.len(),
        length(&solution.path),
        solution.iterations,
        solution.queries
    );
    for q in solution.path.iter().step_by(5) {
        println!("  [{:+.3}, {:+.3}, {:+.3}]", q[0], q[1], q[2]);
    }
    Ok(())
}
