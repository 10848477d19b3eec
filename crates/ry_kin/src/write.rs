//! Writing a configuration back to a `.g` graph (`Config.write()`, `asDict()`).
//!
//! Each frame becomes `name (parent): { ... }` with its current state: the relative pose
//! as `pose` (world pose for roots), the joint with its current `q`, the shape, inertia,
//! and every attribute the frame carried that the loader does not interpret. Reading the
//! text back gives the same frames, poses and joint vector (tested on every model).

use crate::config::Config;
use crate::load::INTERPRETED_KEYS;
use crate::transform::pose_to_7;
use ry_graph::{FileToken, Graph, Location, Node, Value};

impl Config {
    /// The attributes of one frame as a graph, reflecting its current state.
    #[must_use]
    pub fn frame_graph(&self, i: usize) -> Graph {
        let mut g = Graph::default();
        let Some(f) = self.frames.get(i) else { return g };
        let rel = self.state.rel[i];
        let has_joint = f.joint.as_ref().is_some_and(|j| j.dim() > 0);
        // A joint frame's pose is its joint transform; writing `q` is enough and exact.
        if !has_joint || f.joint.as_ref().is_some_and(|j| j.mimic.is_some()) {
            let p = pose_to_7(&rel);
            if p != [0., 0., 0., 1., 0., 0., 0.] {
                g.push("pose", Value::Numbers(p.to_vec()));
            }
        }
        if let Some(j) = &f.joint {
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
            if !j.active {
                g.push("joint_active", Value::Bool(false));
            }
            match j.mimic {
                Some(src) => {
                    if let Some(s) = self.frames.get(src.0) {
                        g.push("mimic", Value::String(s.name.clone()));
                    }
                }
                None if j.dim() > 0 => {
                    g.push("q", Value::Numbers(self.state.q[i].clone()));
                }
                None => {}
            }
        }
        if let Some(s) = &f.shape {
            g.push("shape", Value::String(s.kind.name().to_string()));
            if !s.size.is_empty() {
                g.push("size", Value::Numbers(s.size.clone()));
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
        }
        if let Some(m) = &f.inertia {
            g.push("mass", Value::Number(m.mass));
            let t = m.tensor;
            g.push(
                "inertia",
                Value::Numbers(vec![t[0][0], t[0][1], t[0][2], t[1][1], t[1][2], t[2][2]]),
            );
            if m.com != [0.0; 3] {
                g.push("com", Value::Numbers(m.com.to_vec()));
            }
        }
        for n in &f.attributes.nodes {
            if !INTERPRETED_KEYS.contains(&n.key.as_str()) {
                g.nodes.push(n.clone());
            }
        }
        g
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
