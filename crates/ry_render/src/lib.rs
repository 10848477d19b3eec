//! `ry_render`: a CPU renderer of robotic-rs configurations, and the tessellation of
//! RAI's shapes that the web viewer shares with it.
//!
//! Example (`cargo run -p ry_render --example render`):
//!
//! ```no_run
#![doc = include_str!("../examples/render.rs")]
//! ```
//!
//! Map of the crate:
//! - [`Camera`] (`camera`): pinhole cameras with RAI's conventions (looks along +z of its
//!   frame, rows along +y, `focalLength` relative to the image height, `zRange`), read
//!   from a camera frame's attributes or RAI's default viewer camera.
//! - [`Renderer`], [`RenderOptions`], [`Transparent`] (`renderer`), [`Images`] (`raster`): RGB, depth and
//!   segmentation images of a [`ry_kin::Config`]; the renderer keeps tessellated shapes
//!   between calls. [`Renderer::prepare`] → [`PreparedRender`] splits a render into the
//!   part that reads the configuration and the rasterization, which needs it no more.
//! - [`tessellate`] (module): [`TriMesh`]es of shapes and marker axes; [`geometry_key`]
//!   tells when a shape's mesh must be rebuilt.
//! - [`segmentation_color`], [`SEG_BACKGROUND`]: the segmentation palette.
//! - [`world_mesh`], [`write_world_ply`] (`export`): the scene as one mesh (`writeMesh`).
//! - [`RenderError`]: the crate's error type.
//!
//! No graphics library: triangles are rasterized with a depth buffer in `f32`, in bands
//! of rows spread over threads (`std::thread::scope`). What is drawn follows
//! `robotic`'s `CameraView`: opaque shapes, no markers, a 10 × 10 m floor at z = 0
//! seen from above, a white background.

#![warn(missing_docs)]

pub mod camera;
mod error;
mod export;
mod raster;
mod renderer;
pub mod tessellate;

pub use camera::Camera;
pub use error::{RenderError, Result};
pub use export::{world_mesh, write_world_ply};
pub use raster::{segmentation_color, Images, SEG_BACKGROUND};
pub use renderer::{geometry_key, PreparedRender, RenderOptions, Renderer, Transparent};
pub use tessellate::TriMesh;
