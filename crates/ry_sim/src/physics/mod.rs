//! Rigid-body physics on rapier (`rapier3d-f64`): what robotic's physx engine does behind
//! `Simulation(C, ry.SimulationEngine.physx)` and the simulated `BotOp`.
//!
//! Map of the module:
//! - [`Scene`], [`Link`], [`LinkKind`] (`scene`): which frames become static bodies, free
//!   bodies or articulated robot links, with which shapes and masses.
//! - `shapes`: RAI shapes as rapier colliders, materials from `friction`/`restitution`.
//! - [`PhysicsParams`] (`params`): gravity, default materials, drive gains (robotic's
//!   `physx/*` parameters and defaults).
//! - [`PhysicsWorld`] (`world`): the rapier world of a configuration: drive targets from the
//!   configuration's joint coordinates, stepping, and writing the simulated state back;
//!   `assembly` builds it (bodies, colliders, articulation joints and their drives).
//! - [`PhysicsBackend`] (`backend`): the world plus the grippers' finger drives, one
//!   step of both, copying the simulated state into another configuration.
//! - `describe`: [`Scene::describe`], the scene as text (what `verbose` prints).
//! - [`FingerDrive`] (`finger`): a gripper's finger joint driven to a width and squeezing
//!   what it closes on (robotic's position reference with a capped step).
//!
//! Why rapier 0.31: it is the last release built on `parry3d-f64` 0.25 and `nalgebra`
//! 0.34, the versions `ry_geo` uses, so the workspace has one geometry stack; rapier
//! 0.32 and later moved to parry 0.26 and glam types (see `docs/physics.md`).

mod assembly;
mod backend;
mod describe;
mod finger;
mod params;
mod scene;
mod shapes;
mod world;

pub use backend::PhysicsBackend;
pub use describe::PREFIX as DESCRIBE_PREFIX;
pub use finger::FingerDrive;
pub use params::PhysicsParams;
pub use scene::{
    simulated_shape, JointDofs, Link, LinkKind, LinkMass, LinkShape, Scene, MIN_MASS, SURFACE_DENSITY,
};
pub use world::PhysicsWorld;
