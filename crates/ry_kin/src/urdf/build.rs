//! The URDF → `.g` translation proper: the link tree, one frame per link, joint and
//! geometry element as the module doc of [`super`] lists them, and the joint types and
//! axis alignments they map to.

use super::{resolve_uri, syntax, LineIndex, UrdfOptions, AXIS_TOL, COLLISION_COLOR};
use crate::KinError;
use crate::Result;
use nalgebra::{Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use ry_graph::{FileToken, Graph, Location, Node, Value};
use std::collections::HashMap;
use std::path::Path;
/// A joint's representation in `.g` terms.
#[derive(Debug, Clone)]
struct JointSpec {
    kind: &'static str,
    /// `hinge` axis.
    axis: Option<Vector3<f64>>,
    /// Turns the joint frame so that the `.g` type's axis is the URDF axis.
    align: UnitQuaternion<f64>,
    scale: f64,
    /// The URDF axis, unit.
    unit_axis: Vector3<f64>,
    revolute_like: bool,
    /// For a mimic joint: its source's `joint_scale`. The `.g` kinematics turn a mimic by
    /// the source's scaled coordinate (`q · scale_source · scale_mimic`), so the mimic's
    /// scale divides it out to give URDF's `multiplier · q_source` about the mimic's axis.
    mimic_source_scale: f64,
}

/// The robot's links and joints indexed by name, with the tree they form.
#[derive(Default)]
struct Tree<'r> {
    link_index: HashMap<&'r str, usize>,
    joint_names: HashMap<&'r str, usize>,
    /// The joint each child link hangs from.
    parent_joint: HashMap<&'r str, usize>,
    /// The joints below each parent link, in document order.
    children: HashMap<&'r str, Vec<usize>>,
}

/// The translation of one URDF: what it reads and the graph it writes.
pub(super) struct Builder<'a> {
    pub(super) robot: &'a urdf_rs::Robot,
    pub(super) file: &'a Path,
    pub(super) base_dir: &'a Path,
    pub(super) options: &'a UrdfOptions,
    pub(super) lines: LineIndex,
    pub(super) graph: Graph,
}

impl<'a> Builder<'a> {
    fn err(&self, line: usize, element: &str, message: impl std::fmt::Display) -> KinError {
        syntax(self.file, line, &format!("{element}: {message}"))
    }

    fn location(&self, line: usize) -> Location {
        Location {
            file: Some(self.file.to_path_buf()),
            line: u32::try_from(line).unwrap_or(u32::MAX),
            column: 1,
        }
    }

    fn push_frame(&mut self, name: &str, parent: Option<&str>, attrs: Graph, line: usize) {
        let location = self.location(line);
        self.graph.nodes.push(Node {
            key: name.to_string(),
            tags: Vec::new(),
            parents: parent.map(|p| vec![p.to_string()]).unwrap_or_default(),
            value: Value::Graph(attrs),
            location,
        });
    }

    pub(super) fn build(mut self) -> Result<Graph> {
        let tree = self.tree()?;
        let mut specs: Vec<JointSpec> = self.robot.joints.iter().map(joint_spec).collect();
        self.align_mimics(&tree, &mut specs)?;
        self.emit_depth_first(&tree, &specs)?;
        Ok(self.graph)
    }

    /// Indexes links and joints by name and checks the tree: unique names, joints between
    /// links of the robot, at most one parent joint per link.
    fn tree(&self) -> Result<Tree<'a>> {
        let robot = self.robot;
        let mut tree = Tree::default();
        for (i, l) in robot.links.iter().enumerate() {
            if tree.link_index.insert(l.name.as_str(), i).is_some() {
                let line = self.lines.element("link", &l.name);
                return Err(self.err(
                    line,
                    &format!("<link name=\"{}\">", l.name),
                    "a second link of this name",
                ));
            }
            // Link names become frame names, which write() must be able to write back.
            if let Err(why) = ry_graph::check_frame_name(&l.name) {
                let line = self.lines.element("link", &l.name);
                return Err(self.err(line, &format!("<link name=\"{}\">", l.name), why));
            }
        }
        for (j, joint) in robot.joints.iter().enumerate() {
            let line = self.lines.element("joint", &joint.name);
            let element = format!("<joint name=\"{}\">", joint.name);
            if tree.joint_names.insert(joint.name.as_str(), j).is_some() {
                return Err(self.err(line, &element, "a second joint of this name"));
            }
            if let Err(why) = ry_graph::check_frame_name(&joint.name) {
                return Err(self.err(line, &element, why));
            }
            for (role, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
                if !tree.link_index.contains_key(link.as_str()) {
                    return Err(self.err(
                        line,
                        &element,
                        format!("{role} link '{link}' is not a link of the robot"),
                    ));
                }
            }
            if let Some(&other) = tree.parent_joint.get(joint.child.link.as_str()) {
                let other = robot.joints.get(other).map_or("", |o| o.name.as_str());
                return Err(self.err(
                    line,
                    &element,
                    format!(
                        "link '{}' is already the child of joint '{other}'",
                        joint.child.link
                    ),
                ));
            }
            tree.parent_joint.insert(joint.child.link.as_str(), j);
            tree.children
                .entry(joint.parent.link.as_str())
                .or_default()
                .push(j);
        }
        Ok(tree)
    }

    /// A mimic joint must have its source's `.g` type: re-expresses it with an alignment
    /// turn (or as a `hinge` with its own axis).
    fn align_mimics(&self, tree: &Tree<'_>, specs: &mut [JointSpec]) -> Result<()> {
        let robot = self.robot;
        for (j, joint) in robot.joints.iter().enumerate() {
            let Some(src) = joint.mimic.as_ref().map(|m| m.joint.as_str()) else {
                continue;
            };
            let line = self.lines.element("joint", &joint.name);
            let element = format!("<joint name=\"{}\">", joint.name);
            let &s = tree
                .joint_names
                .get(src)
                .ok_or_else(|| self.err(line, &element, format!("mimic: no joint named '{src}'")))?;
            let (own, source) = (specs[j].clone(), specs[s].clone());
            let one_dof = |k: &str| {
                matches!(
                    k,
                    "hingeX" | "hingeY" | "hingeZ" | "hinge" | "transX" | "transY" | "transZ"
                )
            };
            if own.revolute_like != source.revolute_like || !one_dof(own.kind) || !one_dof(source.kind) {
                return Err(self.err(
                    line,
                    &element,
                    format!("mimic: cannot mimic '{src}', a joint of another kind"),
                ));
            }
            if own.kind != source.kind {
                specs[j] = if source.kind == "hinge" {
                    JointSpec {
                        kind: "hinge",
                        axis: Some(own.unit_axis),
                        align: UnitQuaternion::identity(),
                        scale: 1.0,
                        ..own
                    }
                } else {
                    JointSpec {
                        kind: source.kind,
                        axis: None,
                        align: rotation_between(&principal(source.kind), &own.unit_axis),
                        scale: 1.0,
                        ..own
                    }
                };
            }
            specs[j].mimic_source_scale = source.scale;
        }
        Ok(())
    }

    /// Emits the frames depth-first from every root link, children in document order;
    /// a joint's frames come right before its child link, so frames (and the joint
    /// vector) are in depth-first order. Links no root reaches are a cycle.
    fn emit_depth_first(&mut self, tree: &Tree<'_>, specs: &[JointSpec]) -> Result<()> {
        let robot = self.robot;
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&i| {
                robot
                    .links
                    .get(i)
                    .is_some_and(|l| !tree.parent_joint.contains_key(l.name.as_str()))
            })
            .collect();
        if roots.is_empty() && !robot.links.is_empty() {
            return Err(self.err(
                1,
                "<robot>",
                "every link is the child of a joint (the joints form a cycle)",
            ));
        }
        let mut visited = vec![false; robot.links.len()];
        for root in roots {
            // (link, the joint it hangs from)
            let mut stack: Vec<(usize, Option<usize>)> = vec![(root, None)];
            while let Some((link, via)) = stack.pop() {
                if std::mem::replace(&mut visited[link], true) {
                    continue;
                }
                let l = &robot.links[link];
                let (parent_name, child_turn) = match via {
                    None => (None, UnitQuaternion::identity()),
                    Some(j) => (
                        Some(robot.joints[j].name.as_str()),
                        self.joint(&robot.joints[j], &specs[j])?,
                    ),
                };
                self.link(l, parent_name, &child_turn)?;
                let kids = tree
                    .children
                    .get(l.name.as_str())
                    .map(Vec::as_slice)
                    .unwrap_or_default();
                for &j in kids.iter().rev() {
                    if let Some(&c) = tree.link_index.get(robot.joints[j].child.link.as_str()) {
                        stack.push((c, Some(j)));
                    }
                }
            }
        }
        if let Some(i) = visited.iter().position(|v| !v) {
            let name = &robot.links[i].name;
            let line = self.lines.element("link", name);
            return Err(self.err(
                line,
                &format!("<link name=\"{name}\">"),
                "unreachable from any root link (the joints form a cycle)",
            ));
        }
        Ok(())
    }

    /// Emits the joint's frames; returns the turn its child link frame needs.
    fn joint(&mut self, joint: &urdf_rs::Joint, spec: &JointSpec) -> Result<UnitQuaternion<f64>> {
        let line = self.lines.element("joint", &joint.name);
        let origin = pose_of(&joint.origin);
        let parent = joint.parent.link.as_str();
        if spec.kind == "none" {
            let mut attrs = Graph::default();
            push_pose(&mut attrs, "Q", &origin);
            self.push_frame(&joint.name, Some(parent), attrs, line);
            return Ok(UnitQuaternion::identity());
        }
        let mut origin_to_joint =
            origin * nalgebra::Isometry3::from_parts(Translation3::identity(), spec.align);
        let mut attrs = Graph::default();
        attrs.push("joint", Value::String(spec.kind.to_string()));
        if let Some(a) = spec.axis {
            attrs.push("axis", Value::Numbers(a.as_slice().to_vec()));
        }
        let mut scale = spec.scale;
        if let Some(m) = &joint.mimic {
            scale *= m.multiplier.unwrap_or(1.0) / spec.mimic_source_scale;
            let offset = m.offset.unwrap_or(0.0);
            if offset != 0.0 {
                // The offset along the joint's own axis (in the turned frame): x/y/z or `axis`.
                let own_axis = spec.axis.unwrap_or_else(|| principal(spec.kind)) * spec.scale.signum();
                let shift = if spec.revolute_like {
                    nalgebra::Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&Unit::new_normalize(own_axis), offset),
                    )
                } else {
                    nalgebra::Isometry3::from_parts(
                        Translation3::from(own_axis * offset),
                        UnitQuaternion::identity(),
                    )
                };
                origin_to_joint *= shift;
            }
            attrs.push("mimic", Value::String(m.joint.clone()));
        }
        if scale != 1.0 {
            attrs.push("joint_scale", Value::Number(scale));
        }
        let limited = matches!(
            joint.joint_type,
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic
        );
        let l = &joint.limit;
        let given = !(l.lower == 0.0 && l.upper == 0.0 && l.velocity == 0.0 && l.effort == 0.0);
        if limited && given && l.lower.is_finite() && l.upper.is_finite() {
            if l.lower > l.upper {
                return Err(self.err(
                    line,
                    &format!("<joint name=\"{}\"> <limit>", joint.name),
                    format!("lower {} > upper {}", l.lower, l.upper),
                ));
            }
            attrs.push("limits", Value::Numbers(vec![l.lower, l.upper]));
        }
        let mut origin_attrs = Graph::default();
        push_pose(&mut origin_attrs, "Q", &origin_to_joint);
        let origin_name = format!("{}_origin", joint.name);
        self.push_frame(&origin_name, Some(parent), origin_attrs, line);
        self.push_frame(&joint.name, Some(&origin_name), attrs, line);
        Ok(spec.align.inverse())
    }

    fn link(&mut self, link: &urdf_rs::Link, parent: Option<&str>, turn: &UnitQuaternion<f64>) -> Result<()> {
        let line = self.lines.element("link", &link.name);
        let mut attrs = Graph::default();
        if turn.angle() != 0.0 {
            push_pose(
                &mut attrs,
                "Q",
                &nalgebra::Isometry3::from_parts(Translation3::identity(), *turn),
            );
        }
        let inertial = &link.inertial;
        if inertial.mass.value != 0.0 {
            let m = inertial.mass.value;
            if !(m.is_finite() && m > 0.0) {
                return Err(self.err(
                    line,
                    &format!("<link name=\"{}\"> <inertial>", link.name),
                    format!("mass {m} is not positive"),
                ));
            }
            let frame = pose_of(&inertial.origin);
            let i = &inertial.inertia;
            let tensor = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
            let r = frame.rotation.to_rotation_matrix();
            let t = r.matrix() * tensor * r.matrix().transpose();
            attrs.push("mass", Value::Number(m));
            let com = frame.translation.vector;
            if com != Vector3::zeros() {
                attrs.push("com", Value::Numbers(com.as_slice().to_vec()));
            }
            attrs.push(
                "inertia",
                Value::Numbers(vec![
                    t[(0, 0)],
                    t[(0, 1)],
                    t[(0, 2)],
                    t[(1, 1)],
                    t[(1, 2)],
                    t[(2, 2)],
                ]),
            );
        }
        self.push_frame(&link.name, parent, attrs, line);
        if self.options.visuals {
            for (k, v) in link.visual.iter().enumerate() {
                let line = self.lines.part(&link.name, "visual", k);
                let element = format!("<link name=\"{}\"> <visual> {k}", link.name);
                let mut attrs = Graph::default();
                push_pose(&mut attrs, "Q", &pose_of(&v.origin));
                self.geometry(&mut attrs, &v.geometry, line, &element)?;
                if let Some(c) = self.material_color(v.material.as_ref()) {
                    attrs.push("color", Value::Numbers(c.to_vec()));
                }
                self.push_frame(&format!("{}_vis{k}", link.name), Some(&link.name), attrs, line);
            }
        }
        if self.options.collisions {
            for (k, c) in link.collision.iter().enumerate() {
                let line = self.lines.part(&link.name, "collision", k);
                let element = format!("<link name=\"{}\"> <collision> {k}", link.name);
                let mut attrs = Graph::default();
                push_pose(&mut attrs, "Q", &pose_of(&c.origin));
                self.geometry(&mut attrs, &c.geometry, line, &element)?;
                attrs.push("color", Value::Numbers(COLLISION_COLOR.to_vec()));
                attrs.push(
                    "contact",
                    Value::Number(f64::from(self.options.collision_contact)),
                );
                self.push_frame(&format!("{}_coll{k}", link.name), Some(&link.name), attrs, line);
            }
        }
        Ok(())
    }

    fn geometry(&self, attrs: &mut Graph, g: &urdf_rs::Geometry, line: usize, element: &str) -> Result<()> {
        let (shape, size) = match g {
            urdf_rs::Geometry::Box { size } => ("box", size.to_vec()),
            urdf_rs::Geometry::Cylinder { radius, length } => ("cylinder", vec![*length, *radius]),
            urdf_rs::Geometry::Capsule { radius, length } => ("capsule", vec![*length, *radius]),
            urdf_rs::Geometry::Sphere { radius } => ("sphere", vec![*radius]),
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let path = resolve_uri(filename, self.base_dir, self.options)
                    .map_err(|m| self.err(line, element, m))?;
                attrs.push("shape", Value::String("mesh".into()));
                attrs.push(
                    "mesh",
                    Value::File(FileToken {
                        written: path.display().to_string(),
                        resolved: path,
                    }),
                );
                if let Some(s) = scale {
                    if s.0 != [1.0; 3] {
                        attrs.push("meshscale", Value::Numbers(s.to_vec()));
                    }
                }
                return Ok(());
            }
        };
        if let Some(bad) = size.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
            return Err(self.err(line, element, format!("{shape} dimension {bad} is not positive")));
        }
        attrs.push("shape", Value::String(shape.into()));
        attrs.push("size", Value::Numbers(size));
        Ok(())
    }

    fn material_color(&self, material: Option<&urdf_rs::Material>) -> Option<[f64; 4]> {
        let m = material?;
        let color = m.color.as_ref().or_else(|| {
            self.robot
                .materials
                .iter()
                .find(|r| r.name == m.name)
                .and_then(|r| r.color.as_ref())
        })?;
        Some(color.rgba.0)
    }
}

fn pose_of(p: &urdf_rs::Pose) -> nalgebra::Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [roll, pitch, yaw] = p.rpy.0;
    nalgebra::Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

fn push_pose(attrs: &mut Graph, key: &str, pose: &nalgebra::Isometry3<f64>) {
    let t = pose.translation.vector;
    let q = pose.rotation.quaternion();
    if t == Vector3::zeros() && pose.rotation.angle() == 0.0 {
        return;
    }
    attrs.push(key, Value::Numbers(vec![t.x, t.y, t.z, q.w, q.i, q.j, q.k]));
}

fn principal(kind: &str) -> Vector3<f64> {
    match kind {
        "hingeY" | "transY" => Vector3::y(),
        "hingeZ" | "transZ" | "transXYPhi" => Vector3::z(),
        _ => Vector3::x(),
    }
}

/// The shortest rotation taking unit `from` to unit `to` (half a turn about a
/// perpendicular axis when they are opposite).
fn rotation_between(from: &Vector3<f64>, to: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(from, to).unwrap_or_else(|| {
        let perpendicular = if from.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let axis = Unit::new_normalize(from.cross(&perpendicular));
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_axis_angle(&axis, std::f64::consts::PI))
    })
}

fn joint_spec(joint: &urdf_rs::Joint) -> JointSpec {
    let raw = Vector3::from(joint.axis.xyz.0);
    let unit_axis = raw.try_normalize(0.0).unwrap_or_else(Vector3::x);
    let base = JointSpec {
        kind: "none",
        axis: None,
        align: UnitQuaternion::identity(),
        scale: 1.0,
        unit_axis,
        revolute_like: false,
        mimic_source_scale: 1.0,
    };
    // ±x, ±y, ±z within AXIS_TOL, as (index, sign).
    let principal_axis = (0..3).find_map(|k| {
        let others_zero = (0..3).filter(|&m| m != k).all(|m| unit_axis[m].abs() <= AXIS_TOL);
        (others_zero && (unit_axis[k].abs() - 1.0).abs() <= AXIS_TOL).then(|| (k, unit_axis[k].signum()))
    });
    match joint.joint_type {
        urdf_rs::JointType::Fixed => base,
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => match principal_axis {
            Some((k, sign)) => JointSpec {
                kind: ["hingeX", "hingeY", "hingeZ"][k],
                scale: sign,
                revolute_like: true,
                ..base
            },
            None => JointSpec {
                kind: "hinge",
                axis: Some(unit_axis),
                revolute_like: true,
                ..base
            },
        },
        urdf_rs::JointType::Prismatic => match principal_axis {
            Some((k, sign)) => JointSpec {
                kind: ["transX", "transY", "transZ"][k],
                scale: sign,
                ..base
            },
            None => JointSpec {
                kind: "transX",
                align: rotation_between(&Vector3::x(), &unit_axis),
                ..base
            },
        },
        urdf_rs::JointType::Planar => JointSpec {
            kind: "transXYPhi",
            align: rotation_between(&Vector3::z(), &unit_axis),
            ..base
        },
        urdf_rs::JointType::Floating => JointSpec { kind: "free", ..base },
        urdf_rs::JointType::Spherical => JointSpec {
            kind: "quatBall",
            ..base
        },
    }
}
