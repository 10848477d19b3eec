//! Building frames from a `.g` graph (RAI's `Configuration::readFromGraph`).
//!
//! Every top-level node whose value is a sub-graph becomes a frame, in node order; its
//! first parent names the parent frame (looked up among this file's frames first, then
//! among frames already in the configuration). Attributes are then interpreted frame by
//! frame: pose (`X`, then `Q`, then `pose`), `pre`/`origin` (which insert a
//! `<name>_origin` frame, appended after all frames of the file), the joint, the shape and
//! the inertia. Mimic references and the optional top-level `q` are resolved last.

use crate::config::{Config, FrameId};
use crate::joint::{Joint, JointType};
use crate::shape::{Inertia, Shape, ShapeKind};
use crate::transform::{parse_transform, pose_from_numbers, Pose};
use crate::urdf;
use crate::{KinError, Result};
use nalgebra::Vector3;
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
    let mut nodes: Vec<&Node> = Vec::new();
    let mut top_q: Option<(&Node, Vec<f64>)> = None;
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
    // 1. Create the frames in node order.
    let mut local: HashMap<String, usize> = HashMap::new();
    let mut ids = Vec::with_capacity(nodes.len());
    for node in &nodes {
        let name = format!("{prefix}{}", node.key);
        let id = config.push_frame_raw(&name, None);
        local.entry(node.key.clone()).or_insert(id.0);
        ids.push(id);
    }
    // 2. Parents (forward references allowed).
    for (node, &id) in nodes.iter().zip(&ids) {
        match node.parents.as_slice() {
            [] => {}
            [p] => {
                // Among this file's frames, then among the frames already there (the
                // name map does not know the new frames yet).
                let parent = local.get(p.as_str()).copied().or_else(|| {
                    let earlier = |name: &str| config.find(name).map(|f| f.0).filter(|&f| f < first_new);
                    earlier(p).or_else(|| earlier(&format!("{prefix}{p}")))
                });
                match parent {
                    Some(pid) if pid == id.0 => {
                        return Err(attr_err(
                            node,
                            &config.frames[id.0].name,
                            format!("the parents form a cycle (each frame → its parent): {p} → {p}"),
                        ))
                    }
                    Some(pid) => config.frames[id.0].parent = Some(FrameId(pid)),
                    None => config.warnings.push(format!(
                        "{}: parent '{p}' of frame '{}' is unknown; the frame becomes a root",
                        node.location, config.frames[id.0].name
                    )),
                }
            }
            _ => {
                return Err(attr_err(
                    node,
                    &node.key,
                    "a frame has at most one parent (the tuple-joint convention is deprecated)",
                ));
            }
        }
    }
    check_parent_cycles(config, &nodes, &ids)?;
    config.structure_changed();
    // 3. Attributes, frame by frame. Frames inserted for `pre`/`origin` mark the layout
    // stale instead of rebuilding it each time (once per frame was quadratic in a chain);
    // it is rebuilt when a world pose is needed and at the end.
    let mut mimics: Vec<(usize, String, &Node)> = Vec::new();
    let mut posts: Vec<(usize, Pose, &Node)> = Vec::new();
    let mut state = LoadState {
        first_new,
        ..LoadState::default()
    };
    for (node, &id) in nodes.iter().zip(&ids) {
        let Value::Graph(attrs) = &node.value else {
            continue;
        };
        interpret_frame(
            config,
            id.0,
            attrs,
            node,
            prefix,
            &mut mimics,
            &mut posts,
            &mut state,
        )?;
    }
    if state.layout_stale {
        config.structure_changed();
    }
    // 4. Mimics.
    for (i, target, node) in mimics {
        let name = config.frames[i].name.clone();
        let src = local
            .get(target.as_str())
            .copied()
            .or_else(|| config.find(&format!("{prefix}{target}")).map(|f| f.0))
            .or_else(|| config.find(&target).map(|f| f.0))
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
        if let Some(j) = &mut config.frames[i].joint {
            j.mimic = Some(FrameId(src));
        }
    }
    config.structure_changed();
    for i in first_new..config.frame_count() {
        if config.frames[i].joint.as_ref().is_some_and(|j| j.mimic.is_some()) {
            config.update_joint_rel(i);
        }
    }
    for (child, pose, node) in posts {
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

/// Interprets the attributes of one frame (`addFrame(name, parent, args)` uses this too).
#[allow(clippy::too_many_arguments, reason = "the loader's state, passed down")]
pub(crate) fn interpret_frame<'a>(
    config: &mut Config,
    i: usize,
    attrs: &Graph,
    node: &'a Node,
    prefix: &str,
    mimics: &mut Vec<(usize, String, &'a Node)>,
    posts: &mut Vec<(usize, Pose, &'a Node)>,
    state: &mut LoadState,
) -> Result<()> {
    let name = config.frames[i].name.clone();
    let err = |m: String| attr_err(node, &name, m);
    let mut kept = attrs.clone();
    kept.warnings.clear();
    // Pose: X, then Q, then pose (each later one wins).
    if let Some(v) = attrs.get("X") {
        let x = pose_value(v, node, &name, "X")?;
        let parent_world = match config.frames[i].parent {
            Some(p) => Some(state.world_of(config, p.0)?),
            None => None,
        };
        config.set_world_given_parent(FrameId(i), x, parent_world)?;
    }
    if let Some(v) = attrs.get("Q") {
        let q = pose_value(v, node, &name, "Q")?;
        config.state.rel[i] = q;
    }
    if let Some(v) = attrs.get("pose") {
        let p = pose_value(v, node, &name, "pose")?;
        if config.frames[i].parent.is_some() {
            config.state.rel[i] = p;
        } else {
            config.set_world_given_parent(FrameId(i), p, None)?;
        }
    }
    // Joint.
    let joint_kind = match attrs.get("joint") {
        None => None,
        Some(Value::String(s)) => Some(JointType::from_name(s).ok_or_else(|| {
            err(format!(
                "unknown joint type '{s}'; possible: hingeX hingeY hingeZ transX transY transZ hinge circleZ transXY trans3 transXYPhi transYPhi universal rigid quatBall phiTransXY XBall free tau none, or a generic code '_xyz...'"
            ))
        })?),
        Some(other) => return Err(err(format!("attribute 'joint': expected a joint type name, found {}", kind_name(other)))),
    };
    let pre = match attrs.get("pre").or_else(|| attrs.get("A")) {
        Some(v) => Some(pose_value(v, node, &name, "pre")?),
        None => None,
    };
    let origin = match attrs.get("origin") {
        Some(v) => Some(pose_value(v, node, &name, "origin")?),
        None => None,
    };
    let has_joint = joint_kind.as_ref().is_some_and(|k| *k != JointType::None);
    let insert = match (pre, origin) {
        (Some(p), _) if has_joint && !is_identity(&p) => Some(p),
        (_, Some(o)) if !is_identity(&o) => Some(o),
        _ => None,
    };
    if let Some(t) = insert {
        let parent = config.frames[i].parent;
        let o = config.push_frame_raw(&format!("{name}_origin"), parent);
        config.state.rel[o.0] = match parent {
            Some(_) => t,
            None => t,
        };
        config.frames[i].parent = Some(o);
        state.layout_stale = true;
        state.settle(config, o.0);
    }
    if let Some(kind) = joint_kind.clone().filter(|k| *k != JointType::None) {
        if config.frames[i].parent.is_none() {
            return Err(err("a joint needs a parent frame".into()));
        }
        let mut j = Joint::new(kind);
        if let Some(v) = attrs.get("joint_scale") {
            j.scale = match v {
                Value::Number(x) => *x,
                _ => return Err(err("attribute 'joint_scale' must be a number".into())),
            };
        }
        if let Some(v) = attrs.get("axis") {
            let a = numbers(v)
                .filter(|a| a.len() == 3)
                .ok_or_else(|| err("attribute 'axis' must be 3 numbers".into()))?;
            let a = Vector3::new(a[0], a[1], a[2]);
            let n = a.norm();
            if !(n > 0.0 && n.is_finite()) {
                return Err(err("attribute 'axis' must be a non-zero vector".into()));
            }
            j.axis = a / n;
        }
        if let Some(v) = attrs.get("limits") {
            let l = numbers(v).ok_or_else(|| err("attribute 'limits' must be numbers".into()))?;
            let d = j.dim();
            if l.len() < 2 * d && d > 0 {
                return Err(err(format!(
                    "attribute 'limits' needs [lo_1..lo_{d}, hi_1..hi_{d}] = {} numbers, given {}",
                    2 * d,
                    l.len()
                )));
            }
            if let Some(k) = (0..d).find(|&k| l[k] > l[d + k]) {
                return Err(err(format!(
                    "limits of coordinate {k}: lower {} > upper {}",
                    l[k],
                    l[d + k]
                )));
            }
            j.limits = l;
        }
        if let Some(v) = attrs.get("ctrl_H") {
            j.ctrl_h = numbers(v)
                .and_then(|n| n.first().copied())
                .ok_or_else(|| err("attribute 'ctrl_H' must be a number".into()))?;
        }
        if let Some(v) = attrs.get("joint_active") {
            j.active = !matches!(v, Value::Bool(false));
        }
        if let Some(v) = attrs.get("mimic") {
            match v {
                Value::String(s) => mimics.push((i, s.strip_prefix(prefix).unwrap_or(s).to_string(), node)),
                Value::Bool(true) => {}
                other => {
                    return Err(err(format!(
                        "attribute 'mimic': expected a joint name, found {}",
                        kind_name(other)
                    )))
                }
            }
        }
        let d = j.dim();
        // Coordinates: `q` wins; otherwise derived from the relative pose given.
        let q = match attrs.get("q") {
            Some(v) => {
                let q = numbers(v).ok_or_else(|| err("attribute 'q' must be numbers".into()))?;
                match q.len() {
                    1 => vec![q[0]; d],
                    n if n == d => q,
                    n => {
                        return Err(err(format!(
                            "given q (in config file) does not match dim: expected {d}, given {n}"
                        )))
                    }
                }
            }
            None if attrs.get("Q").is_some() || attrs.get("X").is_some() || attrs.get("pose").is_some() => {
                j.coordinates_from_pose(&config.state.rel[i], &j.q0)
            }
            None => j.q0.clone(),
        };
        // Quaternion coordinates are kept as written (RAI normalizes them): the transform
        // normalizes anyway, and keeping them lets write() → addFile() restore q exactly.
        j.q0.clone_from(&q);
        let keep_rel = attrs.get("q").is_none() && ["Q", "X", "pose"].iter().any(|k| attrs.get(k).is_some());
        config.state.q[i] = q;
        j.check().map_err(&err)?;
        config.frames[i].joint = Some(j);
        if !keep_rel {
            config.update_joint_rel(i);
        }
    } else if joint_kind == Some(JointType::None) {
        config.frames[i].joint = None;
    }
    if let Some(v) = attrs.get("post").or_else(|| attrs.get("B")) {
        let t = pose_value(v, node, &name, "post")?;
        let children: Vec<usize> = (0..config.frame_count())
            .filter(|&c| config.frames[c].parent == Some(FrameId(i)))
            .collect();
        match children.as_slice() {
            [c] => posts.push((*c, t, node)),
            _ => {
                return Err(err(
                    "a post transform requires the frame to have exactly one child".into(),
                ))
            }
        }
    }
    // Shape.
    let shape_attr = attrs.get("shape").or_else(|| attrs.get("type"));
    let mesh_attr = attrs.get("mesh");
    if shape_attr.is_some() || mesh_attr.is_some() || attrs.get("core").is_some() {
        let kind = match shape_attr {
            Some(Value::String(s)) => ShapeKind::from_name(s).ok_or_else(|| {
                err(format!(
                    "unknown shape type '{s}'; possible: {}",
                    ShapeKind::ALL
                        .iter()
                        .map(|t| t.name())
                        .collect::<Vec<_>>()
                        .join(" ")
                ))
            })?,
            Some(other) => {
                return Err(err(format!(
                    "attribute 'shape': expected a shape type name, found {}",
                    kind_name(other)
                )))
            }
            None => ShapeKind::Mesh,
        };
        let size = match attrs.get("size") {
            Some(v) => numbers(v).ok_or_else(|| err("attribute 'size' must be numbers".into()))?,
            None => Vec::new(),
        };
        ry_geo::check_size(kind, &size).map_err(|m| err(m.to_string()))?;
        let mut shape = Shape::new(kind, size);
        if let Some(v) = attrs.get("color") {
            let c = numbers(v)
                .filter(|c| (1..=4).contains(&c.len()))
                .ok_or_else(|| err("attribute 'color' must be 1 to 4 numbers".into()))?;
            shape.color = Some(c);
        }
        if let Some(v) = attrs.get("contact") {
            shape.contact = match v {
                Value::Number(x) if x.fract() == 0.0 && x.abs() < 1e6 => *x as i32,
                Value::Bool(b) => i32::from(*b),
                _ => return Err(err("attribute 'contact' must be an integer".into())),
            };
        }
        if let Some(v) = attrs.get("core") {
            let c = numbers(v)
                .filter(|c| !c.is_empty() && c.len() % 3 == 0)
                .ok_or_else(|| err("attribute 'core' must be 3·k numbers".into()))?;
            shape.core = Some(c.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect());
        }
        if let Some(v) = mesh_attr {
            let Value::File(tok) = v else {
                return Err(err(format!(
                    "attribute 'mesh': expected a file token <path>, found {}",
                    kind_name(v)
                )));
            };
            let scale = match attrs.get("meshscale") {
                None => [1.0; 3],
                Some(v) => match numbers(v).as_deref() {
                    Some([s]) => [*s; 3],
                    Some([a, b, c]) => [*a, *b, *c],
                    _ => return Err(err("attribute 'meshscale' must be 1 or 3 numbers".into())),
                },
            };
            let mesh = crate::mesh::load_mesh(&tok.resolved, scale)
                .map_err(|e| err(format!("mesh {}: {e}", tok.written)))?;
            shape.mesh = Some(mesh);
            shape.mesh_file = Some((tok.resolved.clone(), scale));
        }
        config.frames[i].shape = Some(shape);
    }
    // Inertia.
    if let Some(v) = attrs.get("mass") {
        let m = numbers(v)
            .and_then(|n| n.first().copied())
            .ok_or_else(|| err("attribute 'mass' must be a number".into()))?;
        let mut inertia = Inertia::default_for(m, config.frames[i].shape.as_ref());
        if let Some(v) = attrs.get("inertia") {
            let t = numbers(v).ok_or_else(|| err("attribute 'inertia' must be numbers".into()))?;
            inertia.tensor = match t.as_slice() {
                [a, b, c] => [[*a, 0., 0.], [0., *b, 0.], [0., 0., *c]],
                [xx, xy, xz, yy, yz, zz] => [[*xx, *xy, *xz], [*xy, *yy, *yz], [*xz, *yz, *zz]],
                [a, b, c, d, e, f, g, h, k] => [[*a, *b, *c], [*d, *e, *f], [*g, *h, *k]],
                _ => {
                    return Err(err(format!(
                        "attribute 'inertia' needs 3, 6 or 9 numbers, given {}",
                        t.len()
                    )))
                }
            };
        }
        if let Some(v) = attrs.get("com") {
            if let Some([x, y, z]) = numbers(v).as_deref() {
                inertia.com = [*x, *y, *z];
            }
        }
        config.frames[i].inertia = Some(inertia);
    }
    config.frames[i].attributes = kept;
    config.state_changed();
    state.settle(config, i);
    Ok(())
}

fn is_identity(p: &Pose) -> bool {
    p.translation.vector.norm() == 0.0 && (p.rotation.w.abs() - 1.0).abs() < 1e-15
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
        let mut mimics = Vec::new();
        let mut posts = Vec::new();
        let mut state = LoadState::default();
        interpret_frame(self, id.0, attrs, &node, "", &mut mimics, &mut posts, &mut state)?;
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
}
