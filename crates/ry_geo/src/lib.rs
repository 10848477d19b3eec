//! `ry_geo`: collision geometry of RAI shapes: meshes, convex cores, signed distances and a
//! broadphase. It knows nothing of frames; poses are `nalgebra::Isometry3<f64>`. It is the
//! only crate of the workspace that uses parry (`parry3d-f64` 0.25), and no parry type
//! appears in its API.
//!
//! Example (`cargo run -p ry_geo --example pair_distance`):
//!
//! ```no_run
#![doc = include_str!("../examples/pair_distance.rs")]
//! ```
//!
//! Map of the crate:
//! - [`ShapeKind`], [`check_size`]: RAI's shape types (`ry.ST`) and their `size` rules.
//! - [`Mesh`], [`load_mesh`], [`parse_mesh`], [`MeshFormat`], [`MAX_MESH_FILE_BYTES`]:
//!   triangle meshes and the STL (binary, ASCII), OBJ (+ `.mtl`), PLY (ASCII, binary
//!   LE/BE) and COLLADA (`.dae`) readers: STL through `mesh-loader`, OBJ through `tobj`,
//!   COLLADA's XML through `roxmltree`, PLY our own; the module `io` says why each. All
//!   pure Rust, so the Python wheel needs no system library. [`ply_bytes`] writes PLY.
//! - [`Grid`]: values on a lattice over a box; its zero level set as a mesh (marching
//!   tetrahedra), box smoothing and resampling (implicit-surface and tensor shapes).
//! - [`Collider`]: a shape's convex core ⊕ radius, built once per shape.
//! - [`pair_distance`] → [`PairDistance`]: signed distance, witness points and normal of
//!   two colliders at given poses (RAI's `pairCollision` semantics).
//! - [`penetration_depth`]: the overlap depth only as far as a feasibility test against a
//!   cap needs it (planners' hot loop: early-exit GJK, EPA only for shallow overlaps).
//! - [`Broadphase`]: candidate pairs from bounding boxes, refitted as poses change.
//! - [`GeoError`], [`MeshLocation`]: every failure.
//!
//! Conventions: every shape is a convex core ⊕ a ball of radius r ("swept sphere"); the
//! distance of two shapes is the distance of their cores minus both radii, negative when
//! they penetrate; the normal points from B towards A.

#![warn(missing_docs)]

mod broadphase;
mod collider;
mod distance;
mod error;
mod io;
mod isosurface;
mod mesh;
mod penetration;
mod shape;

pub use broadphase::Broadphase;
pub use collider::Collider;
pub use distance::{pair_distance, PairDistance};
pub use error::{GeoError, MeshLocation};
pub use io::{load_mesh, parse_mesh, ply_bytes, MeshFormat, MAX_MESH_FILE_BYTES};
pub use isosurface::Grid;
pub use mesh::Mesh;
pub use penetration::penetration_depth;
pub use shape::{check_size, ShapeKind};
