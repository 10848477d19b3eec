//! Building frames from a `.g` graph (RAI's `Configuration::readFromGraph`).
//!
//! Every top-level node whose value is a sub-graph becomes a frame, in node order; its
//! first parent names the parent frame (looked up among this file's frames first, then
//! among frames already in the configuration). Attributes are then interpreted frame by
//! frame: pose (`X`, then `Q`, then `pose`), `pre`/`origin` (which insert a
//! `<name>_origin` frame, appended after all frames of the file), the joint, the shape and
//! the inertia (`frame`: one frame's attributes). Mimic references and the optional
//! top-level `q` are resolved last.

mod frame;

use crate::config::{Config, FrameId};
use crate::transform::{parse_transform, pose_from_numbers, Pose};
use crate::urdf;
use crate::{KinError, Result};
use frame::{interpret_frame, Deferred};
use ry_graph::{Graph, Node, Value};
use std::collections::HashMap;
use std::path::Path;

/// Keys whose meaning the loader interprets (all others are kept verbatim only).
pub const INTERPRETED_KEYS: &[&str] = &[
    "X",
    "Q",
    "pose",
    "pre",
    "A",
    "origin",
    "post",
    "B",
    "joint",
    "q",
    "limits",
    "joint_scale",
    "axis",
    "mimic",
    "joint_active",
    "ctrl_H",
    "sampleSdv",
    "shape",
    "type",
    "size",
    "mesh",
    "meshscale",
    "color",
    "contact",
    "core",
    "mass",
    "inertia",
    "com",
];

fn attr_err(node: &Node, frame: &str, message: impl Into<String>) -> KinError {
    KinError::Attribute {
        location: format!("{}: ", node.location),
        frame: frame.to_string(),
        message: message.into(),
    }
}

fn numbers(v: &Value) -> Option<Vec<f64>> {
    match v {
        Value::Number(x) => Some(vec![*x]),
        Value::Numbers(xs) => Some(xs.clone()),
        _ => None,
    }
}

fn pose_value(v: &Value, node: &Node, frame: &str, key: &str) -> Result<Pose> {
    match v {
        Value::String(s) => {
            parse_transform(s).map_err(|e| attr_err(node, frame, format!("attribute '{key}': {e}")))
        }
        Value::Numbers(xs) => pose_from_numbers(xs).ok_or_else(|| {
            attr_err(
                node,
                frame,
                format!(
                    "attribute '{key}': a pose needs 3, 4 or 7 numbers, given {}",
                    xs.len()
                ),
            )
        }),
        other => Err(attr_err(
            node,
            frame,
            format!(
                "attribute '{key}': expected a transformation string or 3/4/7 numbers, found {}",
                kind_name(other)
            ),
        )),
    }
}

fn kind_name(v: &Value) -> &'static str {
    match v {
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::File(_) => "a file token",
        Value::Numbers(_) => "a numeric array",
        Value::Strings(_) => "a string array",
        Value::Arrays(_) => "a nested array",
        Value::Refs(_) => "a reference list",
        Value::Graph(_) => "a sub-graph",
    }
}

/// Loads the frames of a graph into the configuration; returns the first new frame.
///
/// `prefix` is prepended to every frame name and to `mimic` references (RAI's
/// `addFile(file, namePrefix)`).
///
/// # Errors
/// The first attribute that cannot be interpreted, with the node's location.
pub fn add_graph(config: &mut Config, graph: &Graph, prefix: &str) -> Result<Option<FrameId>> {
    config.warnings.extend(graph.warnings.iter().cloned());
    let first_new = config.frame_count();
    let TopLevel {
        frames: nodes,
        q: top_q,
    } = top_level_nodes(graph)?;
    // 1. The frames, in node order; 2. their parents (forward references allowed).
    let mut local: HashMap<String, usize> = HashMap::new();
    let mut ids = Vec::with_capacity(nodes.len());
    for node in &nodes {
        let id = config.push_frame_raw(&format!("{prefix}{}", node.key), None);
        local.entry(node.key.clone()).or_insert(id.0);
        ids.push(id);
    }
    for (node, &id) in nodes.iter().zip(&ids) {
        link_parent(config, node, id, &local, first_new, prefix)?;
    }
    check_parent_cycles(config, &nodes, &ids)?;
    config.structure_changed();
    // 3. Attributes, frame by frame. Frames inserted for `pre`/`origin` mark the layout
    // stale instead of rebuilding it each time (once per frame was quadratic in a chain);
    // it is rebuilt when a world pose is needed and at the end.
    let mut deferred = Deferred::default();
    let mut state = LoadState {
        first_new,
        ..LoadState::default()
    };
    for (node, &id) in nodes.iter().zip(&ids) {
        if let Value::Graph(attrs) = &node.value {
            interpret_frame(config, id.0, attrs, node, prefix, &mut deferred, &mut state)?;
        }
    }
    if state.layout_stale {
        config.structure_changed();
    }
    // 4. Mimics, post transforms, the top-level q.
    for (i, target, node) in &deferred.mimics {
        resolve_mimic(config, *i, target, node, &local, prefix)?;
    }
    config.structure_changed();
    for i in first_new..config.frame_count() {
        if config.frames[i].joint.as_ref().is_some_and(|j| j.mimic.is_some()) {
            config.update_joint_rel(i);
        }
    }
    for (child, pose, node) in deferred.posts {
        let name = config.frames[child].name.clone();
        config
            .set_rel(FrameId(child), pose)
            .map_err(|e| attr_err(node, &name, e.to_string()))?;
    }
    if let Some((node, q)) = top_q {
        config
            .set_joint_state(&q)
            .map_err(|e| attr_err(node, "", format!("top-level q: {e}")))?;
    }
    Ok((first_new < config.frame_count()).then_some(FrameId(first_new)))
}

/// The top level of a `.g` graph: frame nodes, and the joint state `q: [...]` if given.
struct TopLevel<'g> {
    frames: Vec<&'g Node>,
    q: Option<(&'g Node, Vec<f64>)>,
}

/// The frame nodes of a graph, and its top-level `q: [...]` if it has one; anything else
/// at the top level is an error.
fn top_level_nodes(graph: &Graph) -> Result<TopLevel<'_>> {
    let mut nodes = Vec::new();
    let mut top_q = None;
    for node in &graph.nodes {
        match &node.value {
            Value::Graph(_) => nodes.push(node),
            v if node.key == "q" => {
                let q = numbers(v).ok_or_else(|| attr_err(node, "", "top-level 'q' must be numbers"))?;
                top_q = Some((node, q));
            }
            other => {
                return Err(attr_err(
                    node,
                    &node.key,
                    format!(
                        "a top-level node must be a frame '{{...}}' (or 'q: [joint angles]'), found {}",
                        kind_name(other)
                    ),
                ));
            }
        }
    }
    Ok(TopLevel {
        frames: nodes,
        q: top_q,
    })
}

/// Sets the parent of the new frame `id` from its node: among this file's frames
/// (`local`), then among the frames that were there before (with or without the prefix).
/// An unknown parent is a warning and leaves the frame a root.
fn link_parent(
    config: &mut Config,
    node: &Node,
    id: FrameId,
    local: &HashMap<String, usize>,
    first_new: usize,
    prefix: &str,
) -> Result<()> {
    let p = match node.parents.as_slice() {
        [] => return Ok(()),
        [p] => p,
        _ => {
            return Err(attr_err(
                node,
                &node.key,
                "a frame has at most one parent (the tuple-joint convention is deprecated)",
            ));
        }
    };
    // The name map does not know the new frames yet.
    let parent = local.get(p.as_str()).copied().or_else(|| {
        let earlier = |name: &str| config.find(name).map(|f| f.0).filter(|&f| f < first_new);
        earlier(p).or_else(|| earlier(&format!("{prefix}{p}")))
    });
    match parent {
        Some(pid) if pid == id.0 => Err(attr_err(
            node,
            &config.frames[id.0].name,
            format!("the parents form a cycle (each frame → its parent): {p} → {p}"),
        )),
        Some(pid) => {
            config.frames_mut()[id.0].parent = Some(FrameId(pid));
            Ok(())
        }
        None => {
            let warning = format!(
                "{}: parent '{p}' of frame '{}' is unknown; the frame becomes a root",
                node.location, config.frames[id.0].name
            );
            config.warnings.push(warning);
            Ok(())
        }
    }
}

/// Points the joint of frame `i` at the joint it mimics, which must be of the same type:
/// looked up among this file's frames, then by name with and without the prefix.
fn resolve_mimic(
    config: &mut Config,
    i: usize,
    target: &str,
    node: &Node,
    local: &HashMap<String, usize>,
    prefix: &str,
) -> Result<()> {
    let name = config.frames[i].name.clone();
    let src = local
        .get(target)
        .copied()
        .or_else(|| config.find(&format!("{prefix}{target}")).map(|f| f.0))
        .or_else(|| config.find(target).map(|f| f.0))
        .ok_or_else(|| attr_err(node, &name, format!("mimic: no joint named '{target}'")))?;
    let src_kind = config.frames[src].joint.as_ref().map(|j| j.kind.clone());
    let own_kind = config.frames[i].joint.as_ref().map(|j| j.kind.clone());
    if src_kind.is_none() || src_kind != own_kind {
        return Err(attr_err(
            node,
            &name,
            format!("can't mimic joints of different type ('{target}')"),
        ));
    }
    if let Some(j) = &mut config.frames_mut()[i].joint {
        j.mimic = Some(FrameId(src));
    }
    Ok(())
}

/// Parents that form a cycle (`a (b)`, `b (a)`) are an error naming the cycle: such frames
/// have no root, and taking them as roots silently moved them.
fn check_parent_cycles(config: &Config, nodes: &[&Node], ids: &[FrameId]) -> Result<()> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        OnPath,
        Done,
    }
    let first = ids.first().map_or(0, |f| f.0);
    let mut mark = vec![Mark::New; ids.len()];
    let local = |f: usize| f.checked_sub(first).filter(|&k| k < ids.len());
    for start in 0..ids.len() {
        let mut path = Vec::new();
        let mut cur = Some(start);
        while let Some(k) = cur {
            match mark[k] {
                Mark::Done => break,
                Mark::OnPath => {
                    let from = path.iter().position(|&p| p == k).unwrap_or(0);
                    let mut names: Vec<&str> = path[from..]
                        .iter()
                        .map(|&p: &usize| config.frames[first + p].name.as_str())
                        .collect();
                    names.push(config.frames[first + k].name.as_str());
                    let node = nodes.get(k).copied().unwrap_or(nodes[start]);
                    return Err(attr_err(
                        node,
                        &config.frames[first + k].name,
                        format!(
                            "the parents form a cycle (each frame → its parent): {}",
                            names.join(" → ")
                        ),
                    ));
                }
                Mark::New => {
                    mark[k] = Mark::OnPath;
                    path.push(k);
                    cur = config.frames[first + k].parent.and_then(|p| local(p.0));
                }
            }
        }
        for k in path {
            mark[k] = Mark::Done;
        }
    }
    Ok(())
}

/// What the loader keeps between frames so that loading stays linear in the file size.
#[derive(Debug, Default)]
pub(crate) struct LoadState {
    /// Frames were inserted for `pre`/`origin` without rebuilding the layout (rebuilding
    /// once per frame was quadratic in a chain); it is rebuilt before a world pose is
    /// computed from it, and at the end.
    layout_stale: bool,
    /// World poses of frames whose relative pose and ancestors are final for this load
    /// (interpreted frames below interpreted frames, and frames that were there before),
    /// so that an `X:` pose needs its parent's pose without a forward kinematics of the
    /// whole chain (quadratic in a chain of `X:` frames).
    settled: HashMap<usize, Pose>,
    /// Frames below this index were there before the load: settled once computed.
    first_new: usize,
}

impl LoadState {
    /// The world pose of frame `p`: settled, else computed (and the layout made current).
    fn world_of(&mut self, config: &mut Config, p: usize) -> Result<Pose> {
        if let Some(w) = self.settled.get(&p) {
            return Ok(*w);
        }
        if std::mem::take(&mut self.layout_stale) {
            config.structure_changed();
        }
        let w = config.world(FrameId(p))?;
        if p < self.first_new {
            self.settled.insert(p, w);
        }
        Ok(w)
    }

    /// Records frame `i` as settled when its parent is (it has just been interpreted).
    fn settle(&mut self, config: &Config, i: usize) {
        let rel = config.state.rel[i];
        let world = match config.frames[i].parent {
            None => Some(rel),
            Some(p) => self.settled.get(&p.0).map(|w| w * rel),
        };
        if let Some(w) = world {
            self.settled.insert(i, w);
        }
    }
}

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
    pub(crate) fn add_graph_atomic(
        &mut self,
        graph: &ry_graph::Graph,
        prefix: &str,
    ) -> Result<Option<FrameId>> {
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
        // What a frame keeps must survive write() and addFile() unchanged (no NaN, no
        // text the file format cannot quote).
        for n in &attrs.nodes {
            let invalid = |message: String| KinError::InvalidArgument {
                frame: self.frames[id.0].name.clone(),
                message: format!("attribute '{}': {message}", n.key),
            };
            ry_graph::check_name(&n.key).map_err(invalid)?;
            ry_graph::check_value(&n.value).map_err(invalid)?;
        }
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
        let mut deferred = Deferred::default();
        let mut state = LoadState::default();
        interpret_frame(self, id.0, attrs, &node, "", &mut deferred, &mut state)?;
        self.frames_mut()[id.0].attributes = merged;
        for (i, target, _) in deferred.mimics {
            let src = self.get(&target)?;
            if let Some(j) = &mut self.frames_mut()[i].joint {
                j.mimic = Some(src);
            }
        }
        self.structure_changed();
        Ok(())
    }
}
