//! `ry_kin`: kinematic configurations of robotic-rs.
//!
//! Map of the crate:
//! - [`Config`], [`Frame`], [`FrameId`], [`State`], [`Layout`] (`config`): the frame arena,
//!   the joint-vector layout, forward kinematics, position/angular Jacobians.
//! - [`Joint`], [`JointType`] (`joint`): every RAI joint type with its transform, exact
//!   local derivatives and the inverse map from a pose to coordinates.
//! - [`Shape`], [`ShapeType`], [`Inertia`] (`shape`): shapes with RAI's size conventions.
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
pub mod features;
pub mod joint;
mod load;
pub mod mesh;
pub mod shape;
pub mod transform;
pub mod urdf;
mod write;

pub use collision::Proxy;
pub use config::{check_vector, Config, FastHasher, FastMap, Frame, FrameId, Layout, State};
pub use error::{KinError, Result};
pub use features::{Feature, FeatureSymbol, Scale};
pub use joint::{Joint, JointType};
pub use load::{add_graph, INTERPRETED_KEYS};
pub use shape::{Inertia, MeshData, Shape, ShapeType};
pub use transform::Pose;

use std::path::Path;

impl Config {
    /// Reads a `.g` file (or, by its extension, a `.urdf` file: see [`urdf`]) and appends
    /// its frames (RAI's `addFile`); returns the first new frame.
    ///
    /// # Errors
    /// The file cannot be read or parsed, or an attribute is invalid.
    pub fn add_file(&mut self, path: &Path, prefix: &str) -> Result<Option<FrameId>> {
        if urdf::is_urdf_path(path) {
            return self.add_urdf_file(path, prefix, &urdf::UrdfOptions::default());
        }
        let graph = ry_graph::read_file(path)?;
        self.add_graph_atomic(&graph, prefix)
    }

    /// Parses `.g` text and appends its frames.
    ///
    /// # Errors
    /// As [`Config::add_file`].
    pub fn add_str(&mut self, text: &str, file: Option<&Path>, prefix: &str) -> Result<Option<FrameId>> {
        let graph = ry_graph::read_str(text, file)?;
        self.add_graph_atomic(&graph, prefix)
    }

    /// Adds a graph; on error the configuration is left as it was before the call.
    fn add_graph_atomic(&mut self, graph: &ry_graph::Graph, prefix: &str) -> Result<Option<FrameId>> {
        let backup = self.clone();
        match add_graph(self, graph, prefix) {
            Ok(f) => Ok(f),
            Err(e) => {
                *self = backup;
                Err(e)
            }
        }
    }

    /// Interprets `.g` attribute text (`"shape: box, size: [.1 .2 .3]"`) on an existing
    /// frame, as `addFrame(name, parent, args)` does.
    ///
    /// # Errors
    /// Text that does not parse or attributes that are invalid.
    pub fn set_frame_attributes_text(&mut self, id: FrameId, text: &str) -> Result<()> {
        let attrs = ry_graph::parse_str(text, None)?;
        self.set_frame_attributes(id, &attrs)
    }

    /// Merges attributes into a frame and interprets them (shape, joint, pose, ...).
    ///
    /// # Errors
    /// Invalid attributes.
    pub fn set_frame_attributes(&mut self, id: FrameId, attrs: &ry_graph::Graph) -> Result<()> {
        self.frame(id)?;
        let mut merged = self.frames[id.0].attributes.clone();
        for n in &attrs.nodes {
            merged.set(&n.key, n.value.clone());
        }
        let node = ry_graph::Node {
            key: self.frames[id.0].name.clone(),
            tags: Vec::new(),
            parents: Vec::new(),
            value: ry_graph::Value::Graph(merged.clone()),
            location: ry_graph::Location::default(),
        };
        // Only the new keys are re-interpreted; the merged dict is what the frame keeps.
        let mut mimics = Vec::new();
        let mut posts = Vec::new();
        load::interpret_frame(self, id.0, attrs, &node, "", &mut mimics, &mut posts)?;
        self.frames[id.0].attributes = merged;
        for (i, target, _) in mimics {
            let src = self.get(&target)?;
            if let Some(j) = &mut self.frames[i].joint {
                j.mimic = Some(src);
            }
        }
        self.structure_changed();
        Ok(())
    }

    /// Marks world poses stale (after a direct state change).
    pub fn state_changed(&mut self) {
        self.state.invalidate();
    }
}
