//! Whole-configuration clean-ups: `processInertias` (mass and inertia per link, optionally
//! re-estimated from the shapes) and `processStructure` (rigid joints dropped, frames
//! re-linked to their link, shapes moved onto empty parents, useless frames deleted).
//! Every world pose stays as it was.

use super::{Config, FrameId};
use crate::joint::JointType;
use crate::shape::{shell_inertia, Inertia, ShapeKind};
use crate::transform::Pose;
use crate::Result;

/// RAI's surface density for re-estimated masses: 5 kg per m² of shape surface.
pub const SURFACE_DENSITY: f64 = 5.0;

/// Options of [`Config::process_structure`] (the arguments of `Config.processStructure`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StructureOptions {
    /// Remove rigid joints (their frames become plain children).
    pub prune_rigid_joints: bool,
    /// Re-link frames to the frame of their link and move shapes onto shape-less parents.
    pub reconnect_to_links: bool,
    /// Delete leaf frames whose shape does not collide (markers excepted).
    pub prune_non_contact_shapes: bool,
    /// Delete leaf frames whose shape is transparent.
    pub prune_transparent: bool,
}

impl Default for StructureOptions {
    fn default() -> Self {
        StructureOptions {
            prune_rigid_joints: false,
            reconnect_to_links: true,
            prune_non_contact_shapes: false,
            prune_transparent: false,
        }
    }
}

fn has_joint(c: &Config, i: usize) -> bool {
    c.frames[i]
        .joint
        .as_ref()
        .is_some_and(|j| j.kind != JointType::None)
}

impl Config {
    /// The link frames: roots and frames with a joint, in ID order.
    #[must_use]
    pub fn links(&self) -> Vec<FrameId> {
        (0..self.frames.len())
            .filter(|&i| self.frames[i].parent.is_none() || has_joint(self, i))
            .map(FrameId)
            .collect()
    }

    /// Collects each link's mass onto the link frame (RAI's `processInertias`). With
    /// `recompute` every opaque (or `simulate`) shape on a link gets the thin-shell mass of
    /// its surface at [`SURFACE_DENSITY`] first, and other frames lose theirs; with
    /// `diagonalize` each link frame is then moved onto its centre of mass and principal
    /// axes ([`Config::transform_to_diag_inertia`]). Roots without any mass are skipped.
    ///
    /// # Errors
    /// From [`Config::transform_to_diag_inertia`]: a link that would have to move carries
    /// a shape or a joint that cannot move.
    pub fn process_inertias(&mut self, recompute: bool, diagonalize: bool) -> Result<()> {
        for link in self.links() {
            let mut sub = vec![link];
            sub.extend(self.rigid_sub_frames(link));
            let has_mass = sub.iter().any(|f| self.frames[f.0].inertia.is_some());
            if !has_mass && !has_joint(self, link.0) {
                continue;
            }
            if recompute {
                for &f in &sub {
                    let frame = &self.frames[f.0];
                    let simulate = matches!(
                        frame.attributes.get("simulate"),
                        Some(ry_graph::Value::Bool(true))
                    ) || matches!(frame.attributes.get("simulate"), Some(ry_graph::Value::Number(v)) if *v != 0.0);
                    let needs = frame.shape.as_ref().is_some_and(|s| {
                        !matches!(s.kind, ShapeKind::Marker | ShapeKind::Camera)
                            && (simulate || s.rgba()[3] == 1.0)
                    });
                    let estimate = needs
                        .then(|| frame.shape.as_ref().and_then(shell_inertia))
                        .flatten()
                        .map(|shell| {
                            let mass = SURFACE_DENSITY * shell.area;
                            Inertia {
                                mass,
                                com: shell.com,
                                tensor: shell.tensor.map(|row| row.map(|v| v * mass)),
                            }
                        });
                    self.frames_mut()[f.0].inertia = estimate;
                }
            }
            self.compute_compound_inertia(link)?;
            if diagonalize {
                let diagonal = self.frames[link.0].inertia.as_ref().is_some_and(|m| {
                    m.com == [0.0; 3] && (0..3).all(|r| (0..3).all(|c| r == c || m.tensor[r][c] == 0.0))
                });
                if !diagonal {
                    self.transform_to_diag_inertia(link, false)?;
                }
            }
        }
        Ok(())
    }

    /// Simplifies the tree (RAI's `processStructure`), keeping every world pose: rigid
    /// joints removed (optional); shapes that are meshes without vertices dropped; each
    /// frame re-linked to its link frame (a joint frame only when nothing lies between);
    /// a shape sitting at its parent's origin moved onto a shape-less parent; then leaf
    /// frames without shape, joint or mass deleted (and, optionally, non-colliding or
    /// transparent ones). Frame order is kept (RAI also sorts frames parents first; this
    /// configuration's frames always are).
    ///
    /// # Errors
    /// Only on an inconsistent tree (not expected).
    pub fn process_structure(&mut self, options: StructureOptions) -> Result<()> {
        let n = self.frames.len();
        if options.prune_rigid_joints {
            for i in 0..n {
                if self.frames[i]
                    .joint
                    .as_ref()
                    .is_some_and(|j| j.kind == JointType::Rigid)
                {
                    self.set_joint(FrameId(i), None, true)?;
                }
            }
        }
        for i in 0..n {
            let empty = self.frames[i].shape.as_ref().is_some_and(|s| {
                (s.kind == ShapeKind::Mesh && s.mesh.as_ref().is_none_or(|m| m.vertices.is_empty()))
                    || (s.kind == ShapeKind::SsCvx
                        && s.core.as_ref().is_none_or(Vec::is_empty)
                        && s.mesh.as_ref().is_none_or(|m| m.vertices.is_empty()))
            });
            if empty {
                self.frames_mut()[i].shape = None;
            }
        }
        if options.reconnect_to_links {
            self.reconnect_to_links()?;
            self.move_shapes_to_parents();
        }
        self.prune_useless_frames(options)?;
        self.structure_changed();
        Ok(())
    }

    fn reconnect_to_links(&mut self) -> Result<()> {
        for i in 0..self.frames.len() {
            let Some(parent) = self.frames[i].parent else {
                continue;
            };
            // up from the parent to its link, composing the poses passed
            let mut link = parent.0;
            let mut between = Pose::identity();
            while !has_joint(self, link) {
                let Some(p) = self.frames[link].parent else { break };
                between = self.state.rel[link] * between;
                link = p.0;
            }
            if link == parent.0 {
                continue;
            }
            if has_joint(self, i) && !is_identity(&between) {
                continue;
            }
            self.set_parent(FrameId(i), Some(FrameId(link)), true)?;
        }
        Ok(())
    }

    fn move_shapes_to_parents(&mut self) {
        for i in 0..self.frames.len() {
            let f = &self.frames[i];
            let Some(p) = f.parent else { continue };
            if has_joint(self, i) || f.shape.is_none() || self.frames[p.0].shape.is_some() {
                continue;
            }
            if !is_identity(&self.state.rel[i]) {
                continue;
            }
            let frames = self.frames_mut();
            let shape = frames[i].shape.take();
            if let Some(mesh) = frames[i].attributes.get("mesh").cloned() {
                frames[p.0].attributes.set("mesh", mesh);
            }
            frames[p.0].shape = shape;
        }
    }

    fn prune_useless_frames(&mut self, options: StructureOptions) -> Result<()> {
        for i in (0..self.frames.len()).rev() {
            let f = &self.frames[i];
            let has_children = self.frames.iter().any(|g| g.parent == Some(FrameId(i)));
            if has_children || has_joint(self, i) || f.inertia.is_some() {
                continue;
            }
            let prune = match &f.shape {
                None => true,
                Some(s) => {
                    (options.prune_non_contact_shapes && s.contact == 0 && s.kind != ShapeKind::Marker)
                        || (options.prune_transparent && s.rgba()[3] < 1.0)
                }
            };
            if prune {
                self.delete_frame(FrameId(i))?;
            }
        }
        Ok(())
    }
}

fn is_identity(p: &Pose) -> bool {
    p.translation.vector.norm() < 1e-12 && p.rotation.angle() < 1e-12
}
