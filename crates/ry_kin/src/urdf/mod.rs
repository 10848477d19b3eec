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
//! - [`Config::write_urdf`]: the configuration as URDF (`Config.writeURDF`; its module
//!   `write` says what is written).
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
//! - `mimic`: `mimic: <source>`, `joint_scale` = multiplier times the axis sign, divided by
//!   the source's `joint_scale` (a `.g` mimic turns by the source's scaled coordinate); the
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
use ry_graph::{Graph, GraphError, Location};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

mod build;
mod write;
use build::Builder;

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
