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
//!   `DeleteBranch` at read time, `Edit` (both spellings) after the file is read; its
//!   budgets [`MAX_INCLUDE_DEPTH`], [`MAX_FILE_READS`], [`MAX_TOTAL_BYTES`].
//! - [`read_scene_text`], [`MAX_SCENE_FILE_BYTES`]: a scene file's text (regular files of
//!   bounded size only; also used for URDF).
//! - [`write_graph`]: a graph back to `.g` text that re-parses to an equal graph;
//!   [`check_name`], [`check_frame_name`], [`check_value`]: whether a name or value is
//!   within what round-trips (callers that accept names and values check with these).
//! - [`set_rai_path`], [`expand_rai_path`]: the directory `$RAI_PATH` names in file tokens.
//! - [`GraphError`]: every failure, with file, line and column where it has one.
//! - `yaml` (private): the flow-style YAML subset of RAI's `*_conv.yml` files, read by `Include`.
//!
//! The format is RAI's; `tests/fixtures/valid/format_by_example.g` shows every construct, and the
//! fixtures beside it with their snapshots pin down the behaviour.

#![warn(missing_docs)]

mod error;
mod file;
mod model;
mod parse;
mod rai_path;
mod read;
mod write;
mod yaml;

pub use error::GraphError;
pub use file::{read_scene_text, MAX_SCENE_FILE_BYTES};
pub use model::{FileToken, Graph, Location, Node, Value};
pub use parse::parse_str;
pub use rai_path::{expand_rai_path, rai_path, set_rai_path, RAI_PATH_VARIABLE};
pub use read::{read_file, read_str, MAX_FILE_READS, MAX_INCLUDE_DEPTH, MAX_TOTAL_BYTES};
pub use write::{check_frame_name, check_name, check_value, write_graph};
