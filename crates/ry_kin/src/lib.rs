//! `ry_kin`: kinematic configurations of robotic-rs.
//!
//! Example (`cargo run -p ry_kin --example fk_jacobian`):
//!
//! ```no_run
#![doc = include_str!("../examples/fk_jacobian.rs")]
//! ```
//!
//! Map of the crate:
//! - [`Config`], [`Frame`], [`FrameId`], [`State`], [`Layout`] (with [`FkStep`] and
//!   [`FrameLink`]) (`config`): the frame arena,
//!   the joint-vector layout, forward kinematics, position/angular Jacobians.
//! - [`Joint`], [`JointType`] (`joint`): every RAI joint type with its transform, exact
//!   local derivatives and the inverse map from a pose to coordinates.
//! - [`Shape`], [`ShapeKind`], [`Inertia`] (`shape`): shapes with RAI's size conventions.
//! - [`Quat`] (`quaternion`): RAI's quaternion value type behind `ry.Quaternion`.
//! - `transform`: poses, RAI's 7-vector layout and the transformation-string grammar.
//! - `load` / `write`: `.g` graphs to frames and back ([`Config::add_file`],
//!   [`Config::write`]).
//! - [`urdf`]: URDF robot descriptions to frames ([`Config::add_urdf_file`]; `add_file`
//!   picks it for `.urdf` files).
//! - [`KinError`]: the crate's error type.
//!
//! Conventions: poses are `world_from_frame` (`X`) or `parent_from_frame` (`Q`);
//! quaternions are `[w, x, y, z]`; angles are radians; q is the vector of active,
//! non-mimic joint coordinates in frame-ID order.

#![warn(missing_docs)]

pub mod collision;
mod config;
mod error;
mod fast_map;
pub mod features;
pub mod joint;
mod load;
pub mod mesh;
mod quaternion;
pub mod shape;
pub mod transform;
pub mod urdf;
mod write;

pub use collision::Proxy;
pub use config::{
    check_frame_name, check_vector, Config, FkStep, Frame, FrameId, FrameLink, Layout, State,
    StructureOptions, SURFACE_DENSITY,
};
pub use error::{KinError, Result};
pub use fast_map::{FastHasher, FastMap};
pub use features::{Feature, FeatureSymbol, Scale};
pub use joint::{Joint, JointType};
pub use load::{add_graph, INTERPRETED_KEYS};
pub use quaternion::Quat;
pub use shape::{shell_inertia, Inertia, MeshData, Shape, ShapeKind, Shell};
pub use transform::Pose;
