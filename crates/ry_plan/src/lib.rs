//! `ry_plan`: sample-based path finding for robotic-rs (RAI's `RRT_PathFinder`).
//!
//! Example (`cargo run -p ry_plan --example find_path`):
//!
//! ```no_run
#![doc = include_str!("../examples/find_path.rs")]
//! ```
//!
//! Map of the crate:
//! - [`CollisionChecker`] (`checker`): feasibility of joint vectors (summed penetration
//!   below a tolerance) and of straight edges between them, over the contact flags'
//!   pairs or an explicit pair list; built once per problem, early exit at the first
//!   contact that decides.
//! - [`PathProblem`], [`RrtOptions`], [`solve`], [`RrtSolution`] (`rrt`): the problem (a
//!   configuration copy, its limits, the checker) and bidirectional RRT-connect with
//!   shortcutting.
//! - `path`: lengths, RAI's index-linear resampling ([`path::resample_linear`]),
//!   densifying, shortcutting.
//! - [`Rng`] (`rng`): the seeded generator a solve draws from.
//! - [`PlanError`]: the crate's error type.
//!
//! Conventions: joint vectors are the active joints of the configuration in its order;
//! paths are lists of rows start → goal; distances in joint space are Euclidean.

#![warn(missing_docs)]

pub mod checker;
mod error;
pub mod path;
pub mod rng;
pub mod rrt;

pub use checker::CollisionChecker;
pub use error::{PlanError, Result};
pub use rng::Rng;
pub use rrt::{solve, PathProblem, RrtOptions, RrtSolution};
