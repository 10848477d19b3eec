//! `ry_sim`: robot operation in simulation for robotic-rs (RAI's `BotOp` with
//! `useRealRobot=False`, `Simulation` and `BSpline`).
//!
//! Example (`cargo run -p ry_sim --example simulate`):
//!
//! ```no_run
#![doc = include_str!("../examples/simulate.rs")]
//! ```
//!
//! Map of the crate:
//! - [`BSpline`] (`bspline`): B-splines of vectors with RAI's construction rule, its
//!   `append` and `overwriteSmooth`, evaluation and the B-matrix.
//! - [`Reference`] (`reference`): the cubic reference spline a robot tracks, in absolute
//!   time: appending (the old end passed at rest) and overwriting (position and velocity
//!   continuous), [`waypoint_times`] (robotic's spacing of a single total time),
//!   [`auto_timed_times`] (the timing of `moveAutoTimed`).
//! - [`Gripper`] (`gripper`): a parallel gripper whose width moves linearly.
//! - [`KinematicEngine`], [`Release`] (`engine`): what moves besides the joints: grasping
//!   attaches the object between the fingers to the gripper, releasing re-parents it to
//!   the world (and, for BotOp, drops it onto the shape below); free frames; copying the
//!   simulated state into another configuration.
//! - [`physics`]: rigid-body physics on rapier (robotic's physx engine): the scene's
//!   static, free and articulated bodies, joint drives, finger drives that grasp by
//!   friction.
//! - [`Simulation`], [`SimulationState`], [`ControlMode`], [`Engine`] (`simulation`):
//!   RAI's stepped simulation on physics or the kinematic engine, `getState`/`setState`.
//! - [`SimRobot`], [`Command`] (`robot`): BotOp's simulated robot on physics (default) or
//!   the kinematic engine, tracking the reference in steps of 1 ms; an [`Observer`] hook
//!   for displays.
//! - [`ControlLoop`], [`ClockMode`] (`control`): the robot in a thread that steps it at a
//!   fixed control period with a real-time (or scaled, or virtual) clock; deterministic in
//!   control time.
//! - [`SimError`]: the crate's error type.
//!
//! Conventions: times are seconds of control time; joint vectors are the active joints of
//! the configuration in its order; poses are `[x y z qw qx qy qz]` in the world frame;
//! point arrays are row-major `K × n` slices.

#![warn(missing_docs)]

pub mod bspline;
pub mod control;
pub mod engine;
mod error;
pub mod gripper;
pub mod physics;
pub mod reference;
pub mod robot;
pub mod simulation;

pub use bspline::{BSpline, MAX_SPLINE_DEGREE};
pub use control::{ClockMode, ControlLoop, CONTROL_STEP_SECS};
pub use engine::{KinematicEngine, Release};
pub use error::{Result, SimError};
pub use gripper::Gripper;
pub use reference::{auto_timed_times, waypoint_times, Reference, AUTO_TIMED_MIN_WAYPOINTS};
pub use robot::{Command, Observer, SimRobot, BOTOP_GRIPPER_PREFIXES, GRIP_FORCE};
pub use simulation::{ControlMode, Engine, Simulation, SimulationState};
