//! `ry_graph`: the `.g` scene-file format of RAI as a generic, ordered graph.
//!
//! Example (`cargo run -p ry_graph --example read_scene`):
//!
//! ```no_run
#![doc = include_str!("../examples/read_scene.rs")]
//! ```
//!
//! A `.g` file is an ordered list of [`Node`]s. Each node has a key, an optional list of
//! parent names and a [`Value`]; a value may itself be a nested [`Graph`]. This crate knows
//! nothing about frames or kinematics: `ry_kin` turns the top-level sub-graph nodes into
//! frames.
//!
//! Map of the crate:
//! - [`Graph`], [`Node`], [`Value`], [`FileToken`], [`Location`]: the data model.
//! - [`parse_str`]: text to a raw graph (no directive processing).
//! - [`read_file`] / [`read_str`]: the full reader: `Include`, `Prefix`, `Delete`,
//!   `DeleteBranch` at read time, `Edit` (both spellings) after the file is read.
//! - [`write_graph`]: a graph back to `.g` text that re-parses to an equal graph.
//! - [`GraphError`]: every failure, with file, line and column where it has one.
//! - `yaml` (private): the flow-style YAML subset of RAI's `*_conv.yml` files, read by `Include`.
//!
//! The format is RAI's; `resources/valid/format_by_example.g` shows every construct, and the
//! fixtures beside it with their snapshots pin down the behaviour.

#![warn(missing_docs)]

mod error;
mod model;
mod parse;
mod read;
mod write;
mod yaml;

pub use error::GraphError;
pub use model::{FileToken, Graph, Location, Node, Value};
pub use parse::parse_str;
pub use read::{read_file, read_str};
pub use write::write_graph;
