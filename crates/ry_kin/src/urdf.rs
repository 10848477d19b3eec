//! URDF import: a robot description as frames of a configuration.
//!
//! The URDF (parsed by `urdf-rs`) is translated into the `.g` graph that the loader reads,
//! so a URDF and the `.g` text written from it ([`urdf_to_g`]) give the same frames.
//!
//! - [`UrdfOptions`]: where `package://` meshes are searched, which geometry to import,
//!   the contact flag of collision shapes.
//! - [`read_urdf_file`], [`read_urdf_str`]: URDF → [`ry_graph::Graph`].
//! - [`urdf_to_g`]: URDF → `.g` text (the `ry-urdf2g` console script).
//! - [`Config::add_urdf_file`]: loads a URDF; [`Config::add_file`] calls it for `.urdf`.
//! - [`resolve_uri`]: a mesh `filename` (`package://`, `file://`, relative, absolute) → a path.
//!
//! # Frames
//! Names are the URDF's. Frames come in depth-first order from each root link, children
//! in document order, so the joint vector is the URDF's chain order.
//! - link `L`: frame `L` with the link's inertia (`mass`, `com`, `inertia` rotated into the
//!   link frame); root links are root frames.
//! - movable joint `J` (parent `P`, child `C`): `J_origin (P)` at the joint origin, `J
//!   (J_origin)` carrying the joint, and `C (J)`. `revolute` → `hingeX/Y/Z` for an axis
//!   ±x/±y/±z (a negative axis is `joint_scale: -1`), else `hinge` with `axis`;
//!   `continuous` likewise without limits; `prismatic` → `transX/Y/Z`, `planar` →
//!   `transXYPhi` (plane normal as z), `floating` → `free`, `spherical` → `quatBall`. A
//!   prismatic or planar axis that is not principal, and a mimic joint whose axis differs
//!   from its source's, turn `J_origin` so that the joint's own axis is the URDF axis;
//!   `C` then gets the inverse turn, so link frames are exact.
//! - `fixed` joint `J`: frame `J (P)` at the origin, no joint (its child moves with `P`).
//! - `mimic`: `mimic: <source>`, `joint_scale` = multiplier (times the axis sign); the
//!   offset is folded into `J_origin` (exact, since a joint transform composes along its axis).
//! - limits: `revolute`/`prismatic` with finite `lower <= upper` give `limits: [lower, upper]`.
//! - geometry: each `<visual>` k of `L` is a frame `L_vis<k> (L)`, each `<collision>` k a
//!   frame `L_coll<k> (L)`, at the element's origin: `box` → box, `cylinder` → cylinder
//!   `[length, radius]`, `sphere` → sphere, `capsule` → capsule `[length, radius]`, `mesh` →
//!   mesh with `meshscale`. Visuals take their material color (inline or the robot-level
//!   material of that name) and `contact: 0`; collisions get
//!   [`UrdfOptions::collision_contact`] and RAI's translucent collision color `[1 1 1 .1]`.
//!
//! # Errors
//! XML errors are [`ry_graph::GraphError::Syntax`] with the file; content errors (unknown
//! links, cycles, unresolvable meshes) name the file, the line and the element.

use crate::config::{Config, FrameId};
use crate::{KinError, Result};
use nalgebra::{Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use ry_graph::{FileToken, Graph, GraphError, Location, Node, Value};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// RAI's color of collision shapes in its robot models: white, nearly transparent.
const COLLISION_COLOR: [f64; 4] = [1.0, 1.0, 1.0, 0.1];
/// An axis counts as principal when it is this close (in unit-vector components).
const AXIS_TOL: f64 = 1e-12;

/// How a URDF is imported.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfOptions {
    /// Directories searched for `package://<pkg>/<path>`: `<dir>/<pkg>/<path>`, and
    /// `<dir>/<path>` when the directory itself is named `<pkg>`. Searched first.
    pub package_path: Vec<PathBuf>,
    /// Also search `ROS_PACKAGE_PATH` (as `package_path`) and `AMENT_PREFIX_PATH`
    /// (`<prefix>/share/<pkg>/<path>`). The URDF's own ancestor directories are always
    /// searched last.
    pub use_environment: bool,
    /// Import `<visual>` geometry.
    pub visuals: bool,
    /// Import `<collision>` geometry.
    pub collisions: bool,
    /// The `contact` flag of collision shapes (−1: not against the parent link's shapes,
    /// which touch them at the joint).
    pub collision_contact: i32,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        Self {
            package_path: Vec::new(),
            use_environment: true,
            visuals: true,
            collisions: true,
            collision_contact: -1,
        }
    }
}

/// Whether a path names a URDF file (extension `.urdf`, any case).
#[must_use]
pub fn is_urdf_path(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
}

impl Config {
    /// Loads a URDF file: links, joints and their geometry become frames (see the module
    /// doc); `prefix` is prepended to every name. Returns the first new frame. On error
    /// the configuration is unchanged.
    ///
    /// # Errors
    /// The file cannot be read or parsed, an element is inconsistent, or a mesh cannot be
    /// found or read; the message names the file, line and element.
    pub fn add_urdf_file(
        &mut self,
        path: &Path,
        prefix: &str,
        options: &UrdfOptions,
    ) -> Result<Option<FrameId>> {
        let graph = read_urdf_file(path, options)?;
        self.add_graph_atomic(&graph, prefix)
    }
}

/// Reads a URDF file into the `.g` graph of its frames.
///
/// # Errors
/// As [`Config::add_urdf_file`], except mesh files, which are only located here.
pub fn read_urdf_file(path: &Path, options: &UrdfOptions) -> Result<Graph> {
    if path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"))
    {
        return Err(syntax(
            path,
            0,
            "xacro files must be expanded to URDF first (xacro robot.urdf.xacro > robot.urdf)",
        ));
    }
    let text = ry_graph::read_scene_text(path).map_err(|source| {
        KinError::Graph(GraphError::Io {
            path: path.to_path_buf(),
            included_from: None,
            source,
        })
    })?;
    read_urdf_str(&text, Some(path), options)
}

/// Reads URDF text; `file` (if any) names it in errors and is where relative mesh paths
/// start (else the current directory).
///
/// # Errors
/// As [`read_urdf_file`].
pub fn read_urdf_str(text: &str, file: Option<&Path>, options: &UrdfOptions) -> Result<Graph> {
    let label = file.map_or_else(|| PathBuf::from("<string>"), Path::to_path_buf);
    let robot =
        urdf_rs::read_from_string(text).map_err(|e| syntax(&label, 0, &format!("not a valid URDF: {e}")))?;
    // Absolute, so that mesh paths stay valid in `.g` text written elsewhere.
    let base_dir = file
        .and_then(Path::parent)
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let base_dir = std::path::absolute(&base_dir).unwrap_or(base_dir);
    let graph = Builder {
        robot: &robot,
        file: &label,
        base_dir: &base_dir,
        options,
        lines: LineIndex::new(text),
        graph: Graph::default(),
    }
    .build()?;
    // The URDF parser reads `nan` and `inf` as numbers; a frame must not carry them (its
    // poses and inertias would be NaN, and its `.g` text would not read back).
    for node in &graph.nodes {
        if let Err(why) = ry_graph::check_value(&node.value) {
            let line = node.location.line as usize;
            return Err(syntax(&label, line, &format!("frame '{}': {why}", node.key)));
        }
    }
    Ok(graph)
}

/// The `.g` text of a URDF file (what the console script `ry-urdf2g` writes). Mesh paths
/// are written resolved, as absolute paths when the URDF path is absolute.
///
/// # Errors
/// As [`read_urdf_file`].
pub fn urdf_to_g(path: &Path, options: &UrdfOptions) -> Result<String> {
    let graph = read_urdf_file(path, options)?;
    let name = path.display();
    Ok(format!(
        "# converted from {name} by robotic-rs (ry-urdf2g)\n{}",
        ry_graph::write_graph(&graph)
    ))
}

fn syntax(file: &Path, line: usize, message: &str) -> KinError {
    KinError::Graph(GraphError::Syntax {
        location: Location {
            file: Some(file.to_path_buf()),
            line: u32::try_from(line).unwrap_or(u32::MAX),
            column: 1,
        },
        message: message.to_string(),
    })
}

/// Resolves a URDF mesh `filename` to a path (the file need not exist unless it is
/// searched for: `package://` returns the first existing candidate).
///
/// # Errors
/// A `package://` path found nowhere (the message lists the places tried), or a URL
/// scheme other than `package://` and `file://`.
pub fn resolve_uri(
    uri: &str,
    base_dir: &Path,
    options: &UrdfOptions,
) -> std::result::Result<PathBuf, String> {
    if let Some(rest) = uri.strip_prefix("package://") {
        let (package, sub) = rest.split_once('/').unwrap_or((rest, ""));
        let mut dirs: Vec<PathBuf> = options.package_path.clone();
        let mut prefixes: Vec<PathBuf> = Vec::new();
        if options.use_environment {
            if let Some(p) = std::env::var_os("ROS_PACKAGE_PATH") {
                dirs.extend(std::env::split_paths(&p));
            }
            if let Some(p) = std::env::var_os("AMENT_PREFIX_PATH") {
                prefixes.extend(std::env::split_paths(&p));
            }
        }
        let in_dir = |d: &Path| {
            let mut c = vec![d.join(package).join(sub)];
            if d.file_name().is_some_and(|n| n == package) {
                c.push(d.join(sub));
            }
            c
        };
        let absolute_base = std::path::absolute(base_dir).unwrap_or_else(|_| base_dir.to_path_buf());
        let candidates = dirs
            .iter()
            .flat_map(|d| in_dir(d))
            .chain(prefixes.iter().map(|p| p.join("share").join(package).join(sub)))
            .chain(absolute_base.ancestors().flat_map(in_dir));
        let mut tried = Vec::new();
        for c in candidates {
            if c.is_file() {
                return Ok(c);
            }
            tried.push(c);
        }
        let shown: Vec<String> = tried.iter().take(6).map(|p| p.display().to_string()).collect();
        let more = tried.len().saturating_sub(shown.len());
        return Err(format!(
            "package '{package}' not found for '{uri}' (give its parent directory in the package path or ROS_PACKAGE_PATH); tried {}{}",
            shown.join(", "),
            if more > 0 { format!(" and {more} more") } else { String::new() }
        ));
    }
    if let Some(path) = uri.strip_prefix("file://") {
        return Ok(base_dir.join(path));
    }
    if let Some((scheme, _)) = uri.split_once("://") {
        return Err(format!(
            "'{uri}': URL scheme '{scheme}://' is not supported (only package:// and file://)"
        ));
    }
    Ok(base_dir.join(uri))
}

/// Byte offsets of the `<link>`/`<joint>` start tags by name, and of their `<visual>` and
/// `<collision>` children, for error lines (urdf-rs keeps no positions).
#[derive(Debug)]
struct LineIndex {
    line_starts: Vec<usize>,
    elements: HashMap<(String, String), usize>,
    parts: HashMap<(String, String, usize), usize>,
}

impl LineIndex {
    fn new(text: &str) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        let mut elements = HashMap::new();
        let mut parts = HashMap::new();
        let mut current_link: Option<String> = None;
        let mut counts: HashMap<&'static str, usize> = HashMap::new();
        let mut pos = 0;
        while let Some(k) = text.get(pos..).and_then(|r| r.find('<')) {
            let at = pos + k;
            let rest = text.get(at..).unwrap_or_default();
            if rest.starts_with("<!--") {
                pos = rest.find("-->").map_or(text.len(), |e| at + e + 3);
                continue;
            }
            let end = rest.find('>').map_or(text.len(), |e| at + e + 1);
            let tag = text.get(at..end).unwrap_or_default();
            let name_of = || attribute(tag, "name");
            if tag.starts_with("</link") {
                current_link = None;
            } else if let Some(kind) = ["link", "joint"].into_iter().find(|k| tag_is(tag, k)) {
                if let Some(n) = name_of() {
                    elements.entry((kind.to_string(), n.clone())).or_insert(at);
                    if kind == "link" && !tag.ends_with("/>") {
                        current_link = Some(n);
                        counts.clear();
                    }
                }
            } else if let Some(part) = ["visual", "collision"].into_iter().find(|k| tag_is(tag, k)) {
                if let Some(link) = &current_link {
                    let c = counts.entry(part).or_insert(0);
                    parts.insert((link.clone(), part.to_string(), *c), at);
                    *c += 1;
                }
            }
            pos = end;
        }
        Self {
            line_starts,
            elements,
            parts,
        }
    }

    fn line_of(&self, offset: usize) -> usize {
        self.line_starts.partition_point(|&s| s <= offset)
    }

    fn element(&self, kind: &str, name: &str) -> usize {
        self.elements
            .get(&(kind.to_string(), name.to_string()))
            .map_or(0, |&o| self.line_of(o))
    }

    fn part(&self, link: &str, part: &str, k: usize) -> usize {
        self.parts
            .get(&(link.to_string(), part.to_string(), k))
            .map_or_else(|| self.element("link", link), |&o| self.line_of(o))
    }
}

fn tag_is(tag: &str, name: &str) -> bool {
    tag.strip_prefix('<')
        .and_then(|r| r.strip_prefix(name))
        .is_some_and(|r| r.starts_with(|c: char| c.is_whitespace() || c == '>' || c == '/'))
}

fn attribute(tag: &str, key: &str) -> Option<String> {
    for quote in ['"', '\''] {
        let pattern = format!("{key}={quote}");
        let mut from = 0;
        while let Some(k) = tag.get(from..).and_then(|r| r.find(&pattern)) {
            let at = from + k;
            let preceded_by_space = tag
                .get(..at)
                .and_then(|s| s.chars().last())
                .is_some_and(char::is_whitespace);
            let start = at + pattern.len();
            if preceded_by_space {
                let value = tag.get(start..)?;
                return value.find(quote).and_then(|e| value.get(..e)).map(str::to_string);
            }
            from = start;
        }
    }
    None
}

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

struct Builder<'a> {
    robot: &'a urdf_rs::Robot,
    file: &'a Path,
    base_dir: &'a Path,
    options: &'a UrdfOptions,
    lines: LineIndex,
    graph: Graph,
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

    fn build(mut self) -> Result<Graph> {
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
            if own.kind == source.kind {
                continue;
            }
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
            scale *= m.multiplier.unwrap_or(1.0);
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
