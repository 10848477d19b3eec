//! URDF export (`Config.writeURDF`): the configuration's links as URDF links and its
//! joints as URDF joints, so that the URDF import gives the same link poses.
//!
//! - A *link* is a root frame or a frame with a joint; its rigid sub-frames (the frames
//!   below it without a joint) are folded into it: their shapes become `<visual>`s (and
//!   `<collision>`s when they collide) at their pose in the link, their masses one
//!   `<inertial>` (the compound inertia, about its centre of mass).
//! - The URDF joint into a link is named after the link frame (so the re-imported joint
//!   names are the same), and its link `<frame>_link` (a root's link keeps the frame's
//!   name); its origin is the pose of the frame's parent in the parent link, its axis the
//!   joint's (negated for `joint_scale: -1`). An inactive joint is `fixed` at its current
//!   coordinates. hingeX/Y/Z and hinge → `revolute` (`continuous` without limits),
//!   transX/Y/Z → `prismatic`, free → `floating`, quatBall → `spherical`, rigid → `fixed`;
//!   mimics → `<mimic>` with the product of the scales as multiplier.
//! - Roots not at the world origin, or several roots, hang from one added `world` link by
//!   fixed joints `world_<root>` at their world poses (URDF links have no pose of their own).
//! - Geometry: box (ssBox without its rounding), sphere, cylinder (ssCylinder likewise),
//!   capsule, and meshes read from files (by absolute path, with `scale`); other shapes
//!   (markers, cameras, meshes given as arrays, ...) have no URDF form and are left out.
//! - Joint coordinates are not part of URDF: a re-imported robot starts at q = 0.

use crate::config::{Config, FrameId};
use crate::joint::JointType;
use crate::shape::{Inertia, ShapeKind};
use crate::transform::Pose;
use crate::{KinError, Result};
use std::fmt::Write as _;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn origin(p: &Pose) -> String {
    let t = p.translation.vector;
    let (r, pi, y) = p.rotation.euler_angles();
    format!(
        "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        t.x, t.y, t.z, r, pi, y
    )
}

/// The URDF link of link frame `l`: a root keeps its name, a joint frame's link is
/// `<name>_link` (the joint has the frame's name).
fn link_name(c: &Config, l: usize) -> String {
    let f = &c.frames[l];
    if f.parent.is_none() {
        esc(&f.name)
    } else {
        format!("{}_link", esc(&f.name))
    }
}

fn is_identity(p: &Pose) -> bool {
    p.translation.vector.norm() < 1e-12 && p.rotation.angle() < 1e-12
}

impl Config {
    /// The configuration as URDF text (see the module doc of `urdf::write`).
    ///
    /// # Errors
    /// [`KinError::Unsupported`] for a joint type URDF cannot express (transXY, universal,
    /// ...) or a joint scale other than ±1 on a joint that is not a mimic.
    pub fn write_urdf(&mut self, robot_name: &str) -> Result<String> {
        self.ensure_kinematics();
        let links = self.links();
        let is_link: Vec<bool> = {
            let mut v = vec![false; self.frames.len()];
            for l in &links {
                v[l.0] = true;
            }
            v
        };
        let roots: Vec<FrameId> = links
            .iter()
            .copied()
            .filter(|l| self.frames[l.0].parent.is_none())
            .collect();
        let world_link = roots.len() > 1 || roots.iter().any(|r| !is_identity(&self.state.world[r.0]));
        let mut out = String::new();
        let _ = writeln!(
            out,
            "<?xml version=\"1.0\"?>\n<robot name=\"{}\">",
            esc(robot_name)
        );
        if world_link {
            out.push_str("  <link name=\"world\"/>\n");
        }
        for &l in &links {
            self.write_urdf_link(&mut out, l);
        }
        for &l in &links {
            let f = &self.frames[l.0];
            let name = esc(&f.name);
            let Some(parent) = f.parent else {
                if world_link {
                    let _ = writeln!(
                        out,
                        "  <joint name=\"world_{name}\" type=\"fixed\">\n    <parent link=\"world\"/>\n    <child link=\"{name}\"/>\n    {}\n  </joint>",
                        origin(&self.state.world[l.0])
                    );
                }
                continue;
            };
            // up from the parent to its link, composing the poses passed
            let mut p = parent.0;
            let mut at = Pose::identity();
            while !is_link[p] {
                at = self.state.rel[p] * at;
                match self.frames[p].parent {
                    Some(q) => p = q.0,
                    None => break,
                }
            }
            let joint = f.joint.as_ref().filter(|j| j.active);
            // a mimic of an inactive joint does not move either
            let source_inactive = |j: &crate::Joint| {
                j.mimic
                    .and_then(|m| self.frames.get(m.0))
                    .and_then(|m| m.joint.as_ref())
                    .is_some_and(|m| !m.active)
            };
            let joint = joint.filter(|j| !source_inactive(j));
            if f.joint
                .as_ref()
                .is_some_and(|j| !j.active || source_inactive(j) || j.kind == JointType::Rigid)
            {
                // fixed where it is: a rigid joint's pose, an inactive joint's coordinates
                at *= self.state.rel[l.0];
            }
            let kind = joint.map_or(JointType::None, |j| j.kind.clone());
            let scale = joint.map_or(1.0, |j| j.scale);
            let mimic = joint.and_then(|j| j.mimic);
            let unsupported =
                |why: String| KinError::Unsupported(format!("writeURDF: frame '{}': {why}", f.name));
            let (urdf_type, axis) = match kind {
                JointType::None | JointType::Rigid => ("fixed", None),
                JointType::HingeX => ("revolute", Some([1.0, 0.0, 0.0])),
                JointType::HingeY => ("revolute", Some([0.0, 1.0, 0.0])),
                JointType::HingeZ => ("revolute", Some([0.0, 0.0, 1.0])),
                JointType::Hinge => ("revolute", joint.map(|j| [j.axis.x, j.axis.y, j.axis.z])),
                JointType::TransX => ("prismatic", Some([1.0, 0.0, 0.0])),
                JointType::TransY => ("prismatic", Some([0.0, 1.0, 0.0])),
                JointType::TransZ => ("prismatic", Some([0.0, 0.0, 1.0])),
                JointType::Free => ("floating", None),
                JointType::QuatBall => ("spherical", None),
                other => {
                    return Err(unsupported(format!(
                        "joint type {} has no URDF form",
                        other.name()
                    )))
                }
            };
            let (axis_sign, multiplier) = match mimic {
                None if axis.is_some() && (scale.abs() - 1.0).abs() > 1e-12 => {
                    return Err(unsupported(format!(
                        "joint_scale {scale} has no URDF form (only ±1)"
                    )));
                }
                None => (scale.signum(), None),
                Some(src) => {
                    let s = self.frames[src.0].joint.as_ref().map_or(1.0, |j| j.scale);
                    (1.0, Some((src, s * scale)))
                }
            };
            let limits = joint.and_then(|j| j.limit(0));
            let urdf_type = if urdf_type == "revolute" && limits.is_none() {
                "continuous"
            } else {
                urdf_type
            };
            let _ = writeln!(out, "  <joint name=\"{name}\" type=\"{urdf_type}\">");
            let parent_link = link_name(self, p);
            let child_link = link_name(self, l.0);
            let _ = writeln!(
                out,
                "    <parent link=\"{parent_link}\"/>\n    <child link=\"{child_link}\"/>"
            );
            let _ = writeln!(out, "    {}", origin(&at));
            if let Some(a) = axis {
                let _ = writeln!(
                    out,
                    "    <axis xyz=\"{} {} {}\"/>",
                    axis_sign * a[0],
                    axis_sign * a[1],
                    axis_sign * a[2]
                );
            }
            if let (Some((lo, hi)), "revolute" | "prismatic") = (limits, urdf_type) {
                // a negative scale is a negated axis: the coordinate (and its limits) stay
                let _ = writeln!(
                    out,
                    "    <limit lower=\"{lo}\" upper=\"{hi}\" effort=\"0\" velocity=\"0\"/>"
                );
            }
            if let Some((src, m)) = multiplier {
                let _ = writeln!(
                    out,
                    "    <mimic joint=\"{}\" multiplier=\"{m}\"/>",
                    esc(&self.frames[src.0].name)
                );
            }
            out.push_str("  </joint>\n");
        }
        out.push_str("</robot>\n");
        Ok(out)
    }

    fn write_urdf_link(&self, out: &mut String, l: FrameId) {
        let _ = writeln!(out, "  <link name=\"{}\">", link_name(self, l.0));
        let own = self.state.world[l.0];
        let mut members = vec![l];
        members.extend(self.rigid_sub_frames(l));
        let mut mass: Option<Inertia> = None;
        for &m in &members {
            let f = &self.frames[m.0];
            let rel = own.inv_mul(&self.state.world[m.0]);
            if let Some(i) = &f.inertia {
                let base = mass.take().unwrap_or(Inertia {
                    mass: 0.0,
                    com: [0.0; 3],
                    tensor: [[0.0; 3]; 3],
                });
                mass = Some(crate::config::add_inertia(&base, i, &rel));
            }
            let Some(s) = &f.shape else { continue };
            let at = |k: usize| s.size.get(k).copied().unwrap_or(0.0);
            let geometry = match s.kind {
                ShapeKind::Box | ShapeKind::SsBox if s.size.len() >= 3 => {
                    format!("<box size=\"{} {} {}\"/>", at(0), at(1), at(2))
                }
                ShapeKind::Sphere if !s.size.is_empty() => format!("<sphere radius=\"{}\"/>", at(0)),
                ShapeKind::Cylinder if s.size.len() >= 2 => {
                    format!("<cylinder length=\"{}\" radius=\"{}\"/>", at(0), at(1))
                }
                ShapeKind::SsCylinder if s.size.len() >= 2 => {
                    format!("<cylinder length=\"{}\" radius=\"{}\"/>", at(0), at(1))
                }
                ShapeKind::Capsule if s.size.len() >= 2 => {
                    format!("<capsule length=\"{}\" radius=\"{}\"/>", at(0), at(1))
                }
                ShapeKind::Mesh => match &s.mesh_file {
                    Some((path, scale)) => {
                        let path = std::path::absolute(path).unwrap_or_else(|_| path.clone());
                        format!(
                            "<mesh filename=\"{}\" scale=\"{} {} {}\"/>",
                            esc(&path.display().to_string()),
                            scale[0],
                            scale[1],
                            scale[2]
                        )
                    }
                    None => continue,
                },
                _ => continue,
            };
            let [r, g, b, a] = s.rgba();
            let _ = writeln!(
                out,
                "    <visual>\n      {}\n      <geometry>{geometry}</geometry>\n      <material name=\"\"><color rgba=\"{r} {g} {b} {a}\"/></material>\n    </visual>",
                origin(&rel)
            );
            if s.contact != 0 {
                let _ = writeln!(
                    out,
                    "    <collision>\n      {}\n      <geometry>{geometry}</geometry>\n    </collision>",
                    origin(&rel)
                );
            }
        }
        if let Some(m) = mass.filter(|m| m.mass > 0.0) {
            let t = m.tensor;
            let _ = writeln!(
                out,
                "    <inertial>\n      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>\n      <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>",
                m.com[0], m.com[1], m.com[2], m.mass, t[0][0], t[0][1], t[0][2], t[1][1], t[1][2], t[2][2]
            );
        }
        out.push_str("  </link>\n");
    }
}
