//! One frame's attributes: pose (`X`, then `Q`, then `pose`), the `pre`/`origin` frame
//! inserted above a joint, the joint, the `post` transform of its child, the shape and
//! the inertia ([`interpret_frame`], which `addFrame(name, parent, args)` uses too).

use super::{attr_err, kind_name, numbers, pose_value, LoadState};
use crate::config::{Config, FrameId};
use crate::joint::{Joint, JointType};
use crate::shape::{Inertia, Shape, ShapeKind};
use crate::transform::Pose;
use crate::{KinError, Result};
use nalgebra::Vector3;
use ry_graph::{Graph, Node, Value};

/// What is resolved after every frame of a file is read: mimic references (by name, the
/// prefix stripped) and `post` transforms (the child's relative pose).
#[derive(Debug, Default)]
pub(crate) struct Deferred<'a> {
    pub(crate) mimics: Vec<(usize, String, &'a Node)>,
    pub(crate) posts: Vec<(usize, Pose, &'a Node)>,
}

/// The frame being read and its node, for error messages.
struct Ctx<'a> {
    node: &'a Node,
    name: &'a str,
    attrs: &'a Graph,
}

impl Ctx<'_> {
    fn err(&self, message: impl Into<String>) -> KinError {
        attr_err(self.node, self.name, message)
    }

    fn pose(&self, key: &str, v: &Value) -> Result<Pose> {
        pose_value(v, self.node, self.name, key)
    }

    fn has(&self, key: &str) -> bool {
        self.attrs.get(key).is_some()
    }
}

/// Interprets the attributes of frame `i`, in RAI's order: pose, the inserted origin
/// frame, joint, post transform, shape, inertia. Mimics and posts are left in `deferred`.
pub(crate) fn interpret_frame<'a>(
    config: &mut Config,
    i: usize,
    attrs: &Graph,
    node: &'a Node,
    prefix: &str,
    deferred: &mut Deferred<'a>,
    state: &mut LoadState,
) -> Result<()> {
    let name = config.frames[i].name.clone();
    let cx = Ctx {
        node,
        name: &name,
        attrs,
    };
    let mut kept = attrs.clone();
    kept.warnings.clear();
    read_pose(config, i, &cx, state)?;
    let joint_kind = joint_kind(&cx)?;
    let has_joint = joint_kind.as_ref().is_some_and(|k| *k != JointType::None);
    insert_origin(config, i, &cx, has_joint, state)?;
    match joint_kind {
        Some(JointType::None) => config.frames_mut()[i].joint = None,
        Some(kind) => {
            if let Some(target) = read_joint(config, i, kind, &cx)? {
                let target = target.strip_prefix(prefix).unwrap_or(&target).to_string();
                deferred.mimics.push((i, target, node));
            }
        }
        None => {}
    }
    if let Some(v) = attrs.get("post").or_else(|| attrs.get("B")) {
        let t = cx.pose("post", v)?;
        let children: Vec<usize> = (0..config.frame_count())
            .filter(|&c| config.frames[c].parent == Some(FrameId(i)))
            .collect();
        match children.as_slice() {
            [c] => deferred.posts.push((*c, t, node)),
            _ => return Err(cx.err("a post transform requires the frame to have exactly one child")),
        }
    }
    if let Some(shape) = read_shape(&cx)? {
        config.frames_mut()[i].shape = Some(shape);
    }
    if let Some(inertia) = read_inertia(&cx, config.frames[i].shape.as_ref())? {
        config.frames_mut()[i].inertia = Some(inertia);
    }
    config.frames_mut()[i].attributes = kept;
    config.state_changed();
    state.settle(config, i);
    Ok(())
}

/// `X` (world pose), then `Q` (relative), then `pose` (relative, or world for a root):
/// each later one wins.
fn read_pose(config: &mut Config, i: usize, cx: &Ctx<'_>, state: &mut LoadState) -> Result<()> {
    if let Some(v) = cx.attrs.get("X") {
        let x = cx.pose("X", v)?;
        let parent_world = match config.frames[i].parent {
            Some(p) => Some(state.world_of(config, p.0)?),
            None => None,
        };
        config.set_world_given_parent(FrameId(i), x, parent_world)?;
    }
    if let Some(v) = cx.attrs.get("Q") {
        config.state.rel[i] = cx.pose("Q", v)?;
    }
    if let Some(v) = cx.attrs.get("pose") {
        let p = cx.pose("pose", v)?;
        if config.frames[i].parent.is_some() {
            config.state.rel[i] = p;
        } else {
            config.set_world_given_parent(FrameId(i), p, None)?;
        }
    }
    Ok(())
}

/// The `joint` attribute's type, if there is one.
fn joint_kind(cx: &Ctx<'_>) -> Result<Option<JointType>> {
    match cx.attrs.get("joint") {
        None => Ok(None),
        Some(Value::String(s)) => JointType::from_name(s).map(Some).ok_or_else(|| {
            cx.err(format!(
                "unknown joint type '{s}'; possible: hingeX hingeY hingeZ transX transY transZ hinge circleZ transXY trans3 transXYPhi transYPhi universal rigid quatBall phiTransXY XBall free tau none, or a generic code '_xyz...'"
            ))
        }),
        Some(other) => Err(cx.err(format!(
            "attribute 'joint': expected a joint type name, found {}",
            kind_name(other)
        ))),
    }
}

/// `pre` (above a joint) or `origin`: a `<name>_origin` frame between the frame and its
/// parent carries the transform, so that the frame's own relative pose is the joint's.
fn insert_origin(
    config: &mut Config,
    i: usize,
    cx: &Ctx<'_>,
    has_joint: bool,
    state: &mut LoadState,
) -> Result<()> {
    let pre = match cx.attrs.get("pre").or_else(|| cx.attrs.get("A")) {
        Some(v) => Some(cx.pose("pre", v)?),
        None => None,
    };
    let origin = match cx.attrs.get("origin") {
        Some(v) => Some(cx.pose("origin", v)?),
        None => None,
    };
    let insert = match (pre, origin) {
        (Some(p), _) if has_joint && !is_identity(&p) => Some(p),
        (_, Some(o)) if !is_identity(&o) => Some(o),
        _ => None,
    };
    if let Some(t) = insert {
        let parent = config.frames[i].parent;
        let o = config.push_frame_raw(&format!("{}_origin", cx.name), parent);
        config.state.rel[o.0] = t;
        config.frames_mut()[i].parent = Some(o);
        state.layout_stale = true;
        state.settle(config, o.0);
    }
    Ok(())
}

/// Makes frame `i` a joint of this kind with the joint attributes and its coordinates;
/// returns the name of the joint it mimics, if any.
fn read_joint(config: &mut Config, i: usize, kind: JointType, cx: &Ctx<'_>) -> Result<Option<String>> {
    if config.frames[i].parent.is_none() {
        return Err(cx.err("a joint needs a parent frame"));
    }
    let mut j = joint_from_attrs(kind, cx)?;
    let mimic = match cx.attrs.get("mimic") {
        Some(Value::String(s)) => Some(s.clone()),
        Some(Value::Bool(true)) | None => None,
        Some(other) => {
            return Err(cx.err(format!(
                "attribute 'mimic': expected a joint name, found {}",
                kind_name(other)
            )))
        }
    };
    let pose_given = ["Q", "X", "pose"].iter().any(|k| cx.has(k));
    let q = joint_coordinates(
        &j,
        cx,
        || j.coordinates_from_pose(&config.state.rel[i], &j.q0),
        pose_given,
    )?;
    // Quaternion coordinates are kept as written (RAI normalizes them): the transform
    // normalizes anyway, and keeping them lets write() → addFile() restore q exactly.
    j.q0.clone_from(&q);
    config.state.q[i] = q;
    j.check().map_err(|m| cx.err(m))?;
    config.frames_mut()[i].joint = Some(j);
    // A pose given without `q` stays as written (its coordinates were derived from it).
    if cx.has("q") || !pose_given {
        config.update_joint_rel(i);
    }
    Ok(mimic)
}

/// A joint of this kind with `joint_scale`, `axis`, `limits`, `ctrl_H`, `sampleSdv`,
/// `joint_active`.
fn joint_from_attrs(kind: JointType, cx: &Ctx<'_>) -> Result<Joint> {
    let mut j = Joint::new(kind);
    if let Some(v) = cx.attrs.get("joint_scale") {
        j.scale = match v {
            Value::Number(x) => *x,
            _ => return Err(cx.err("attribute 'joint_scale' must be a number")),
        };
    }
    if let Some(v) = cx.attrs.get("axis") {
        let a = numbers(v)
            .filter(|a| a.len() == 3)
            .ok_or_else(|| cx.err("attribute 'axis' must be 3 numbers"))?;
        let a = Vector3::new(a[0], a[1], a[2]);
        let n = a.norm();
        if !(n > 0.0 && n.is_finite()) {
            return Err(cx.err("attribute 'axis' must be a non-zero vector"));
        }
        j.axis = a / n;
    }
    if let Some(v) = cx.attrs.get("limits") {
        let l = numbers(v).ok_or_else(|| cx.err("attribute 'limits' must be numbers"))?;
        let d = j.dim();
        if l.len() < 2 * d && d > 0 {
            return Err(cx.err(format!(
                "attribute 'limits' needs [lo_1..lo_{d}, hi_1..hi_{d}] = {} numbers, given {}",
                2 * d,
                l.len()
            )));
        }
        if let Some(k) = (0..d).find(|&k| l[k] > l[d + k]) {
            return Err(cx.err(format!(
                "limits of coordinate {k}: lower {} > upper {}",
                l[k],
                l[d + k]
            )));
        }
        j.limits = l;
    }
    if let Some(v) = cx.attrs.get("ctrl_H") {
        j.ctrl_h = numbers(v)
            .and_then(|n| n.first().copied())
            .ok_or_else(|| cx.err("attribute 'ctrl_H' must be a number"))?;
    }
    if let Some(v) = cx.attrs.get("sampleSdv") {
        j.sample_sdv = numbers(v)
            .and_then(|n| n.first().copied())
            .ok_or_else(|| cx.err("attribute 'sampleSdv' must be a number"))?;
    }
    if let Some(v) = cx.attrs.get("joint_active") {
        j.active = !matches!(v, Value::Bool(false));
    }
    Ok(j)
}

/// The joint's coordinates: `q` wins (one number fills every coordinate); otherwise
/// derived from the relative pose given, else the joint's default.
fn joint_coordinates(
    j: &Joint,
    cx: &Ctx<'_>,
    from_pose: impl FnOnce() -> Vec<f64>,
    pose_given: bool,
) -> Result<Vec<f64>> {
    let d = j.dim();
    match cx.attrs.get("q") {
        Some(v) => {
            let q = numbers(v).ok_or_else(|| cx.err("attribute 'q' must be numbers"))?;
            match q.len() {
                1 => Ok(vec![q[0]; d]),
                n if n == d => Ok(q),
                n => Err(cx.err(format!(
                    "given q (in config file) does not match dim: expected {d}, given {n}"
                ))),
            }
        }
        None if pose_given => Ok(from_pose()),
        None => Ok(j.q0.clone()),
    }
}

/// The shape of `shape`/`type`, `size`, `color`, `contact`, `core` and `mesh`/`meshscale`,
/// if any of `shape`, `type`, `mesh` or `core` is given.
fn read_shape(cx: &Ctx<'_>) -> Result<Option<Shape>> {
    let shape_attr = cx.attrs.get("shape").or_else(|| cx.attrs.get("type"));
    if shape_attr.is_none() && !cx.has("mesh") && !cx.has("core") {
        return Ok(None);
    }
    let kind = match shape_attr {
        Some(Value::String(s)) => ShapeKind::from_name(s).ok_or_else(|| {
            cx.err(format!(
                "unknown shape type '{s}'; possible: {}",
                ShapeKind::ALL
                    .iter()
                    .map(|t| t.name())
                    .collect::<Vec<_>>()
                    .join(" ")
            ))
        })?,
        Some(other) => {
            return Err(cx.err(format!(
                "attribute 'shape': expected a shape type name, found {}",
                kind_name(other)
            )))
        }
        None => ShapeKind::Mesh,
    };
    let size = match cx.attrs.get("size") {
        Some(v) => numbers(v).ok_or_else(|| cx.err("attribute 'size' must be numbers"))?,
        None => Vec::new(),
    };
    ry_geo::check_size(kind, &size).map_err(|m| cx.err(m.to_string()))?;
    let mut shape = Shape::new(kind, size);
    if let Some(v) = cx.attrs.get("color") {
        let c = numbers(v)
            .filter(|c| (1..=4).contains(&c.len()))
            .ok_or_else(|| cx.err("attribute 'color' must be 1 to 4 numbers"))?;
        shape.color = Some(c);
    }
    if let Some(v) = cx.attrs.get("contact") {
        shape.contact = match v {
            Value::Number(x) if x.fract() == 0.0 && x.abs() < 1e6 => *x as i32,
            Value::Bool(b) => i32::from(*b),
            _ => return Err(cx.err("attribute 'contact' must be an integer")),
        };
    }
    if let Some(v) = cx.attrs.get("core") {
        let c = numbers(v)
            .filter(|c| !c.is_empty() && c.len() % 3 == 0)
            .ok_or_else(|| cx.err("attribute 'core' must be 3·k numbers"))?;
        shape.core = Some(c.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect());
    }
    if let Some(v) = cx.attrs.get("mesh") {
        read_mesh(&mut shape, v, cx)?;
    }
    Ok(Some(shape))
}

/// Loads the `mesh` file token, scaled by `meshscale` (1 or 3 numbers).
fn read_mesh(shape: &mut Shape, v: &Value, cx: &Ctx<'_>) -> Result<()> {
    let Value::File(tok) = v else {
        return Err(cx.err(format!(
            "attribute 'mesh': expected a file token <path>, found {}",
            kind_name(v)
        )));
    };
    let scale = match cx.attrs.get("meshscale") {
        None => [1.0; 3],
        Some(v) => match numbers(v).as_deref() {
            Some([s]) => [*s; 3],
            Some([a, b, c]) => [*a, *b, *c],
            _ => return Err(cx.err("attribute 'meshscale' must be 1 or 3 numbers")),
        },
    };
    let mesh = crate::mesh::load_mesh(&tok.resolved, scale)
        .map_err(|e| cx.err(format!("mesh {}: {e}", tok.written)))?;
    shape.mesh = Some(mesh);
    shape.mesh_file = Some((tok.resolved.clone(), scale));
    Ok(())
}

/// The inertia of `mass` (RAI's default for the shape), with `inertia` (3, 6 or 9
/// numbers: diagonal, upper triangle, full) and `com` if given.
fn read_inertia(cx: &Ctx<'_>, shape: Option<&Shape>) -> Result<Option<Inertia>> {
    let Some(v) = cx.attrs.get("mass") else {
        return Ok(None);
    };
    let m = numbers(v)
        .and_then(|n| n.first().copied())
        .ok_or_else(|| cx.err("attribute 'mass' must be a number"))?;
    let mut inertia = Inertia::default_for(m, shape);
    if let Some(v) = cx.attrs.get("inertia") {
        let t = numbers(v).ok_or_else(|| cx.err("attribute 'inertia' must be numbers"))?;
        inertia.tensor = match t.as_slice() {
            [a, b, c] => [[*a, 0., 0.], [0., *b, 0.], [0., 0., *c]],
            [xx, xy, xz, yy, yz, zz] => [[*xx, *xy, *xz], [*xy, *yy, *yz], [*xz, *yz, *zz]],
            [a, b, c, d, e, f, g, h, k] => [[*a, *b, *c], [*d, *e, *f], [*g, *h, *k]],
            _ => {
                return Err(cx.err(format!(
                    "attribute 'inertia' needs 3, 6 or 9 numbers, given {}",
                    t.len()
                )))
            }
        };
    }
    if let Some(v) = cx.attrs.get("com") {
        if let Some([x, y, z]) = numbers(v).as_deref() {
            inertia.com = [*x, *y, *z];
        }
    }
    Ok(Some(inertia))
}

fn is_identity(p: &Pose) -> bool {
    p.translation.vector.norm() == 0.0 && (p.rotation.w.abs() - 1.0).abs() < 1e-15
}
