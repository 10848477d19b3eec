//! Writing a configuration back to a `.g` graph (`Config.write()`, `asDict()`).
//!
//! Each frame becomes `name (parent): { ... }` with its current state: the relative pose
//! as `pose` (world pose for roots), the joint with its current `q`, the shape, inertia,
//! and every attribute the frame carried that the loader does not interpret, in robotic's
//! order and short forms (a 3-number pose without rotation, 4 without translation, `q` left out at zero, a mesh
//! file standing for its shape type, a diagonal inertia as 3 numbers). Reading the text
//! back gives the same frames, poses and joint vector (tested on every model).

use crate::config::Config;
use crate::load::INTERPRETED_KEYS;
use crate::transform::pose_to_7;
use crate::{Inertia, Joint, Pose, Shape};
use ry_graph::{FileToken, Graph, Location, Node, Value};

impl Config {
    /// The attributes of one frame as a graph, reflecting its current state: the pose
    /// (unless a joint sets it), the joint, the shape, the inertia, then the attributes the
    /// loader does not interpret.
    #[must_use]
    pub fn frame_graph(&self, i: usize) -> Graph {
        let mut g = Graph::default();
        let Some(f) = self.frames.get(i) else { return g };
        let has_joint = f.joint.as_ref().is_some_and(|j| j.dim() > 0);
        // A joint frame's pose is its joint transform; writing `q` is enough and exact (a
        // mimic's follows from its source's `q`).
        if !has_joint {
            push_pose(&mut g, &self.state.rel[i]);
        }
        if let Some(j) = &f.joint {
            self.push_joint(&mut g, i, j);
        }
        if let Some(s) = &f.shape {
            push_shape(&mut g, s);
        }
        if let Some(m) = &f.inertia {
            push_inertia(&mut g, m);
        }
        // robotic lists it with the attributes it does not interpret, after the inertia.
        if f.joint.as_ref().is_some_and(|j| !j.active) {
            g.push("joint_active", Value::Bool(false));
        }
        for n in &f.attributes.nodes {
            if !INTERPRETED_KEYS.contains(&n.key.as_str()) {
                g.nodes.push(n.clone());
            }
        }
        g
    }

    /// The joint of frame `i` (`joint`, its scale, axis, limits, `ctrl_H`, and its source
    /// if a mimic, else a nonzero `q`).
    fn push_joint(&self, g: &mut Graph, i: usize, j: &Joint) {
        g.push("joint", Value::String(j.kind.name()));
        if j.scale != 1.0 {
            g.push("joint_scale", Value::Number(j.scale));
        }
        if j.kind == crate::JointType::Hinge {
            g.push("axis", Value::Numbers(j.axis.as_slice().to_vec()));
        }
        if !j.limits.is_empty() {
            g.push("limits", Value::Numbers(j.limits.clone()));
        }
        if j.ctrl_h != 1.0 {
            g.push("ctrl_H", Value::Number(j.ctrl_h));
        }
        if j.sample_sdv != crate::joint::DEFAULT_SAMPLE_SDV {
            g.push("sampleSdv", Value::Number(j.sample_sdv));
        }
        match j.mimic {
            Some(src) => {
                if let Some(s) = self.frames.get(src.0) {
                    g.push("mimic", Value::String(s.name.clone()));
                }
            }
            // Zero is every such joint's default (robotic leaves it out too).
            None if j.dim() > 0 && self.state.q[i].iter().any(|v| *v != 0.0) => {
                g.push("q", Value::Numbers(self.state.q[i].clone()));
            }
            None => {}
        }
    }

    /// The whole configuration as a graph of frame nodes, in ID order.
    #[must_use]
    pub fn to_graph(&self) -> Graph {
        let mut g = Graph::default();
        for (i, f) in self.frames.iter().enumerate() {
            g.nodes.push(Node {
                key: f.name.clone(),
                tags: Vec::new(),
                parents: f
                    .parent
                    .and_then(|p| self.frames.get(p.0))
                    .map(|p| vec![p.name.clone()])
                    .unwrap_or_default(),
                value: Value::Graph(self.frame_graph(i)),
                location: Location::default(),
            });
        }
        g
    }

    /// `.g` text of the configuration (RAI's `write()`).
    #[must_use]
    pub fn write(&self) -> String {
        ry_graph::write_graph(&self.to_graph())
    }
}

/// A frame's relative pose as robotic writes it: the position alone without rotation, the
/// quaternion alone without translation, nothing for the identity.
fn push_pose(g: &mut Graph, rel: &Pose) {
    let p = pose_to_7(rel);
    // As robotic writes it: the position alone without rotation, the quaternion
    // alone without translation.
    let (no_translation, no_rotation) = (p[..3] == [0., 0., 0.], p[3..] == [1., 0., 0., 0.]);
    match (no_translation, no_rotation) {
        (true, true) => {}
        (false, true) => g.push("pose", Value::Numbers(p[..3].to_vec())),
        (true, false) => g.push("pose", Value::Numbers(p[3..].to_vec())),
        (false, false) => g.push("pose", Value::Numbers(p.to_vec())),
    }
}

/// A frame's shape in robotic's order (a mesh file stands for its shape type and precedes
/// the color).
fn push_shape(g: &mut Graph, s: &Shape) {
    // robotic's order: a mesh file stands for its shape type and precedes the color.
    let mesh_file = s.mesh_file.as_ref().filter(|_| s.kind == crate::ShapeKind::Mesh);
    if mesh_file.is_none() {
        g.push("shape", Value::String(s.kind.name().to_string()));
    }
    if !s.size.is_empty() {
        g.push("size", Value::Numbers(s.size.clone()));
    }
    if let Some((path, scale)) = &s.mesh_file {
        let written = path.to_string_lossy().into_owned();
        g.push(
            "mesh",
            Value::File(FileToken {
                written,
                resolved: path.clone(),
            }),
        );
        if *scale != [1.0; 3] {
            g.push("meshscale", Value::Numbers(scale.to_vec()));
        }
    }
    if let Some(c) = &s.color {
        g.push("color", Value::Numbers(c.clone()));
    }
    if s.contact != 0 {
        g.push("contact", Value::Number(f64::from(s.contact)));
    }
    if let Some(core) = &s.core {
        g.push("core", Value::Numbers(core.iter().flatten().copied().collect()));
    }
}

/// A frame's inertia: mass, tensor (3 numbers if diagonal, as robotic's, else the upper
/// triangle) and a nonzero centre of mass.
fn push_inertia(g: &mut Graph, m: &Inertia) {
    g.push("mass", Value::Number(m.mass));
    let t = m.tensor;
    // Diagonal tensors as their 3 diagonal numbers (robotic's), else the upper triangle.
    let inertia = if t[0][1] == 0.0 && t[0][2] == 0.0 && t[1][2] == 0.0 {
        vec![t[0][0], t[1][1], t[2][2]]
    } else {
        vec![t[0][0], t[0][1], t[0][2], t[1][1], t[1][2], t[2][2]]
    };
    g.push("inertia", Value::Numbers(inertia));
    if m.com != [0.0; 3] {
        g.push("com", Value::Numbers(m.com.to_vec()));
    }
}
