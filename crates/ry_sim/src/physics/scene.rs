//! What a configuration means to the physics engine: its links, which of their shapes
//! are simulated, which links are static, dynamic or part of an articulated robot, and
//! their mass properties. Pure analysis of a [`Config`]; nothing here touches rapier.
//!
//! Rules (those of robotic's physx engine, see `docs/physics.md`):
//! - A **link** is a root frame or a frame with a joint (rigid and free joints included);
//!   it owns itself and the frames below it down to the next joint ("rigid subframes").
//! - A shape is **simulated** if its frame says `simulate: true`, or, without that
//!   attribute, if it is opaque (alpha 1) — transparent shapes are helpers. Markers,
//!   cameras, quads and point clouds never are.
//! - Links whose joint has degrees of freedom (hinges, prismatic joints, `transXY`,
//!   `trans3`, `transXYPhi`) form **articulations**: each tree of such links hangs from a
//!   **base**, the first link above them without such a joint (a robot's rigidly mounted
//!   base, or a root). The base is fixed in the world; the articulation has no gravity
//!   and no self-collisions, and each joint is driven by a PD motor.
//! - Any other link is **dynamic** if it or one of its rigid subframes has a mass and it
//!   has a simulated shape, else **static** (a mass without a simulated shape, e.g. a
//!   transparent one, stays where it is, as in robotic).
//! - Masses: frames' inertias combined per link (about the link's centre of mass); an
//!   articulation link without any mass gets the thin-shell mass of its simulated shapes
//!   at [`SURFACE_DENSITY`] (RAI's `defaultMassDensity`), and at least [`MIN_MASS`].

use crate::error::{Result, SimError};
use nalgebra::{Matrix3, Point3, Vector3};
use ry_kin::{Config, FrameId, JointType, Pose, ShapeKind};

/// Surface density (kg/m²) that gives articulation links without a mass theirs.
pub const SURFACE_DENSITY: f64 = 5.0;
/// The least mass (kg) of an articulation link, and the inertia (kg·m²) per axis it
/// then gets.
pub const MIN_MASS: f64 = 1e-3;
const MIN_INERTIA: f64 = 1e-6;

/// How a link moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkKind {
    /// Never moves (collides with what moves).
    Static,
    /// A free rigid body under gravity.
    Dynamic,
    /// The fixed base of an articulation.
    Base,
    /// A link of an articulation, moved by its joint.
    Articulated,
}

/// The degrees of freedom of an articulation joint, in its parent frame: translations
/// first (axes 0–2), then at most one rotation (axes 3–5), as rapier's multibody joints
/// compose them (translate, then rotate).
#[derive(Debug, Clone, PartialEq)]
pub struct JointDofs {
    /// The unlocked axes, in joint-coordinate order (0–2 linear x y z, 3–5 angular).
    pub axes: Vec<usize>,
    /// The joint's coordinate scale (`joint_scale`; −1 mirrors a finger).
    pub scale: f64,
    /// Lower and upper limits per dof (scaled into the physics coordinate), if any.
    pub limits: Vec<Option<(f64, f64)>>,
}

/// Mass properties of a link in its frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkMass {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (link frame).
    pub com: Point3<f64>,
    /// Inertia tensor about the centre of mass (link frame).
    pub tensor: Matrix3<f64>,
}

/// One simulated shape of a link.
#[derive(Debug, Clone)]
pub struct LinkShape {
    /// The frame carrying the shape.
    pub frame: FrameId,
    /// Its pose in the link frame.
    pub rel: Pose,
}

/// One link (see the module doc).
#[derive(Debug, Clone)]
pub struct Link {
    /// The link frame.
    pub frame: FrameId,
    /// Its name.
    pub name: String,
    /// How it moves.
    pub kind: LinkKind,
    /// Its simulated shapes.
    pub shapes: Vec<LinkShape>,
    /// Mass properties (dynamic and articulated links).
    pub mass: Option<LinkMass>,
    /// For articulated links: the parent link (index into [`Scene::links`]) and the pose of
    /// the joint's parent frame in the parent link's frame.
    pub parent: Option<(usize, Pose)>,
    /// For articulated links: the joint.
    pub dofs: Option<JointDofs>,
}

/// The physics view of a configuration.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The links in frame order (parents before children).
    pub links: Vec<Link>,
}

/// A frame's attribute as a number (a number, a one-element array, or a bool).
pub(crate) fn attr_f64(config: &Config, frame: FrameId, key: &str) -> Option<f64> {
    use ry_graph::Value;
    match config.frames().get(frame.0)?.attributes.get(key)? {
        Value::Number(v) => Some(*v),
        Value::Numbers(v) if v.len() == 1 => Some(v[0]),
        Value::Bool(b) => Some(if *b { 1.0 } else { 0.0 }),
        _ => None,
    }
}

/// A frame's attribute as a bool (`key`, `key!`, `key: true`, a number ≠ 0).
pub(crate) fn attr_bool(config: &Config, frame: FrameId, key: &str) -> Option<bool> {
    attr_f64(config, frame, key).map(|v| v != 0.0)
}

fn is_link(config: &Config, i: usize) -> bool {
    let f = &config.frames()[i];
    f.parent.is_none() || f.joint.as_ref().is_some_and(|j| j.kind != JointType::None)
}

/// Whether frame `i`'s shape takes part in the simulation.
pub fn simulated_shape(config: &Config, i: usize) -> bool {
    let Some(shape) = config.frames()[i].shape.as_ref() else {
        return false;
    };
    if matches!(
        shape.kind,
        ShapeKind::Marker
            | ShapeKind::Camera
            | ShapeKind::Quad
            | ShapeKind::PointCloud
            | ShapeKind::Sdf
            | ShapeKind::Tensor
            | ShapeKind::Lines
    ) {
        return false;
    }
    match attr_bool(config, FrameId(i), "simulate") {
        Some(s) => s,
        None => shape.rgba()[3] >= 1.0,
    }
}

/// The dofs of a joint that an articulation can carry, or `None` for joints without
/// dofs (and for `free`, which makes a link a free body).
fn joint_dofs(joint: &ry_kin::Joint, name: &str) -> Result<Option<JointDofs>> {
    let axes: Vec<usize> = match joint.kind {
        JointType::None | JointType::Rigid | JointType::Free => return Ok(None),
        JointType::HingeX => vec![3],
        JointType::HingeY => vec![4],
        JointType::HingeZ => vec![5],
        JointType::TransX => vec![0],
        JointType::TransY => vec![1],
        JointType::TransZ => vec![2],
        JointType::TransXY => vec![0, 1],
        JointType::Trans3 => vec![0, 1, 2],
        JointType::TransXYPhi => vec![0, 1, 5],
        ref other => {
            return Err(SimError::invalid(
                "physics",
                format!(
                    "joint '{name}' of type {} cannot be simulated (supported: hingeX/Y/Z, transX/Y/Z, transXY, trans3, transXYPhi, rigid, free)",
                    other.name()
                ),
            ))
        }
    };
    if joint.dim() != axes.len() {
        return Ok(None);
    }
    let scale = joint.scale;
    let limits = (0..axes.len())
        .map(|k| {
            joint.limit(k).filter(|(lo, hi)| hi > lo).map(|(lo, hi)| {
                let (a, b) = (scale * lo, scale * hi);
                (a.min(b), a.max(b))
            })
        })
        .collect();
    Ok(Some(JointDofs { axes, scale, limits }))
}

impl Scene {
    /// Analyses a configuration (see the module doc).
    ///
    /// # Errors
    /// A joint type articulations cannot carry.
    pub fn new(config: &mut Config) -> Result<Scene> {
        config.ensure_kinematics();
        let topology = Topology::new(config)?;
        let n = config.frame_count();
        let order: Vec<usize> = {
            let mut o: Vec<usize> = (0..n).filter(|&i| topology.link_of[i] == i).collect();
            // frame order is not always parent-first: sort by depth-first FK order
            let rank: Vec<usize> = {
                let mut r = vec![0; n];
                for (k, &i) in config.layout().fk_order.iter().enumerate() {
                    r[i] = k;
                }
                r
            };
            o.sort_by_key(|&i| rank[i]);
            o
        };
        let mut index_of = vec![usize::MAX; n];
        let mut links = Vec::with_capacity(order.len());
        for &l in &order {
            let link = topology.link(config, l, &index_of)?;
            index_of[l] = links.len();
            links.push(link);
        }
        Ok(Scene { links })
    }
}

/// Which link each frame belongs to, the articulation joints and their bases.
struct Topology {
    /// `link_of[i]`: the link frame `i` belongs to.
    link_of: Vec<usize>,
    /// The articulation dofs of each frame's joint, if it has any.
    dofs: Vec<Option<JointDofs>>,
    /// The base of every articulated link.
    base_of: Vec<Option<usize>>,
    /// Whether a link is the base of an articulation.
    is_base: Vec<bool>,
}

impl Topology {
    fn new(config: &Config) -> Result<Topology> {
        let n = config.frame_count();
        let mut link_of = vec![0usize; n];
        for &i in &config.layout().fk_order.clone() {
            link_of[i] = if is_link(config, i) {
                i
            } else {
                config.frames()[i].parent.map_or(i, |p| link_of[p.0])
            };
        }
        let dofs = articulation_dofs(config)?;
        // the base of every articulated link: up through articulated links
        let parent_link = |i: usize| config.frames()[i].parent.map(|p| link_of[p.0]);
        let mut base_of: Vec<Option<usize>> = vec![None; n];
        for &i in &config.layout().fk_order.clone() {
            if dofs[i].is_some() {
                base_of[i] = match parent_link(i) {
                    Some(p) if dofs[p].is_some() => base_of[p],
                    Some(p) => Some(p),
                    None => None,
                };
            }
        }
        let is_base: Vec<bool> = (0..n).map(|i| base_of.contains(&Some(i))).collect();
        Ok(Topology {
            link_of,
            dofs,
            base_of,
            is_base,
        })
    }

    /// The link of link frame `l`: its simulated shapes, kind, mass and (articulated)
    /// joint; `index_of` maps the link frames before it to their indices in the scene.
    fn link(&self, config: &mut Config, l: usize, index_of: &[usize]) -> Result<Link> {
        let n = config.frame_count();
        let link_pose = config.world(FrameId(l))?;
        let members: Vec<usize> = (0..n).filter(|&i| self.link_of[i] == l).collect();
        let mut shapes = Vec::new();
        for &i in &members {
            if simulated_shape(config, i) {
                let rel = link_pose.inverse() * config.world(FrameId(i))?;
                shapes.push(LinkShape {
                    frame: FrameId(i),
                    rel,
                });
            }
        }
        let given = compound_mass(config, &members, &link_pose)?;
        let kind = if self.dofs[l].is_some() && self.base_of[l].is_some() {
            LinkKind::Articulated
        } else if self.is_base[l] {
            LinkKind::Base
        } else if given.is_some() && !shapes.is_empty() {
            LinkKind::Dynamic
        } else {
            LinkKind::Static
        };
        let mass = match kind {
            LinkKind::Dynamic => given,
            LinkKind::Articulated => Some(match given {
                Some(m) => m,
                None => shell_mass(config, &shapes)?,
            }),
            _ => None,
        };
        let parent = match kind {
            LinkKind::Articulated => {
                let jp = config.frames()[l].parent.map_or(l, |p| p.0);
                let pl = self.link_of[jp];
                let rel = config.world(FrameId(pl))?.inverse() * config.world(FrameId(jp))?;
                Some((index_of[pl], rel))
            }
            _ => None,
        };
        Ok(Link {
            frame: FrameId(l),
            name: config.frames()[l].name.clone(),
            kind,
            shapes,
            mass,
            parent,
            dofs: if kind == LinkKind::Articulated {
                self.dofs[l].clone()
            } else {
                None
            },
        })
    }
}

/// The articulation dofs of every frame's joint (a mimic's scaled by its source's).
fn articulation_dofs(config: &Config) -> Result<Vec<Option<JointDofs>>> {
    let n = config.frame_count();
    let mut dofs: Vec<Option<JointDofs>> = vec![None; n];
    for (i, slot) in dofs.iter_mut().enumerate() {
        if let Some(j) = &config.frames()[i].joint {
            *slot = joint_dofs(j, &config.frames()[i].name)?;
            // a mimic moves by its own scale times its source's
            let src_scale = j
                .mimic
                .and_then(|m| config.frames().get(m.0))
                .and_then(|f| f.joint.as_ref())
                .map_or(1.0, |sj| sj.scale);
            if let Some(d) = slot.as_mut() {
                d.scale *= src_scale;
                for l in d.limits.iter_mut().flatten() {
                    let (a, b) = (l.0 * src_scale, l.1 * src_scale);
                    *l = (a.min(b), a.max(b));
                }
            }
        }
    }
    Ok(dofs)
}

/// The combined inertia of the frames that carry one, in the link frame; `None` without
/// any mass.
fn compound_mass(config: &mut Config, members: &[usize], link_pose: &Pose) -> Result<Option<LinkMass>> {
    let mut parts = Vec::new();
    for &i in members {
        let Some(inertia) = config.frames()[i].inertia.clone() else {
            continue;
        };
        if inertia.mass.is_nan() || inertia.mass <= 0.0 {
            continue;
        }
        let rel = link_pose.inverse() * config.world(FrameId(i))?;
        let r = rel.rotation.to_rotation_matrix().into_inner();
        let com = rel * Point3::from(Vector3::from(inertia.com));
        let t = Matrix3::from_fn(|a, b| inertia.tensor[a][b]);
        parts.push((inertia.mass, com, r * t * r.transpose()));
    }
    Ok(combine(&parts))
}

/// Masses at centres with tensors about them → one mass about the common centre.
fn combine(parts: &[(f64, Point3<f64>, Matrix3<f64>)]) -> Option<LinkMass> {
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    if mass.is_nan() || mass <= 0.0 {
        return None;
    }
    let com = Point3::from(parts.iter().map(|(m, c, _)| c.coords * *m).sum::<Vector3<f64>>() / mass);
    let mut tensor = Matrix3::zeros();
    for (m, c, t) in parts {
        let d = c - com;
        tensor += t + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * *m;
    }
    Some(LinkMass { mass, com, tensor })
}

/// The thin-shell mass of a link's simulated shapes at [`SURFACE_DENSITY`], at least
/// [`MIN_MASS`].
fn shell_mass(config: &Config, shapes: &[LinkShape]) -> Result<LinkMass> {
    let mut parts = Vec::new();
    for s in shapes {
        let Some(shape) = config.frames()[s.frame.0].shape.as_ref() else {
            continue;
        };
        let Some(shell) = ry_kin::shell_inertia(shape) else {
            continue;
        };
        let m = SURFACE_DENSITY * shell.area;
        let r = s.rel.rotation.to_rotation_matrix().into_inner();
        let com = s.rel * Point3::from(Vector3::from(shell.com));
        let t = Matrix3::from_fn(|a, b| shell.tensor[a][b] * m);
        parts.push((m, com, r * t * r.transpose()));
    }
    let mut m = combine(&parts).unwrap_or(LinkMass {
        mass: 0.0,
        com: Point3::origin(),
        tensor: Matrix3::zeros(),
    });
    if m.mass < MIN_MASS {
        m = LinkMass {
            mass: MIN_MASS,
            com: m.com,
            tensor: Matrix3::identity() * MIN_INERTIA,
        };
    }
    for k in 0..3 {
        m.tensor[(k, k)] = m.tensor[(k, k)].max(MIN_INERTIA);
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "
world: {}
table (world): { Q: \"t(0 0 .6)\", shape: ssBox, size: [2 2 .1 .01], contact: 1 }
helper (table): { shape: box, size: [.1 .1 .1], color: [1 0 0 .5] }
base (table): { Q: \"t(0 0 .05)\", joint: rigid, shape: box, size: [.1 .1 .1] }
j1 (base): { joint: hingeZ, limits: [-1 1], shape: capsule, size: [.2 .05] }
arm (j1): { Q: \"t(.3 0 .5)\", shape: sphere, size: [.05] }
finger (arm): { joint: transY, joint_scale: -1, limits: [0 .04], shape: box, size: [.02 .02 .02] }
box: { Q: \"t(.3 0 1.15)\", shape: ssBox, size: [.04 .04 .04 .005], mass: .1 }
lid (box): { Q: \"t(0 0 .03)\", shape: box, size: [.04 .04 .01], mass: .1 }
ghost: { shape: box, size: [.1 .1 .1], simulate: false, mass: 1 }
";

    #[test]
    fn links_kinds_shapes_and_masses() {
        let mut c = Config::new();
        c.add_str(SCENE, None, "").unwrap();
        let s = Scene::new(&mut c).unwrap();
        let by = |n: &str| s.links.iter().find(|l| l.name == n).unwrap();
        assert_eq!(s.links.len(), 6);
        let world = by("world");
        assert_eq!(world.kind, LinkKind::Static);
        // the transparent helper is not simulated
        assert_eq!(world.shapes.len(), 1);
        assert_eq!(by("base").kind, LinkKind::Base);
        let j1 = by("j1");
        assert_eq!(j1.kind, LinkKind::Articulated);
        assert_eq!(j1.dofs.as_ref().unwrap().axes, vec![5]);
        // j1 owns its capsule and arm's sphere; its shell mass is 5 kg/m² of both
        assert_eq!(j1.shapes.len(), 2);
        let area = 2.0 * std::f64::consts::PI * 0.05 * 0.2 + 2.0 * 4.0 * std::f64::consts::PI * 0.05 * 0.05;
        assert!((j1.mass.as_ref().unwrap().mass - SURFACE_DENSITY * area).abs() < 1e-12);
        let finger = by("finger");
        let d = finger.dofs.as_ref().unwrap();
        assert_eq!(
            (d.axes.clone(), d.scale, d.limits[0]),
            (vec![1], -1.0, Some((-0.04, 0.0)))
        );
        assert_eq!(finger.parent.as_ref().unwrap().0, 2);
        // box and lid: one body of 0.2 kg with its centre between them
        let b = by("box");
        assert_eq!(b.kind, LinkKind::Dynamic);
        let m = b.mass.as_ref().unwrap();
        assert!((m.mass - 0.2).abs() < 1e-12 && (m.com.z - 0.015).abs() < 1e-12);
        // parallel axes: each part 0.1 kg at 1.5 cm from the centre
        let lid = Inertia::default_for(0.1, c.frames()[c.get("lid").unwrap().0].shape.as_ref());
        let bx = Inertia::default_for(0.1, c.frames()[c.get("box").unwrap().0].shape.as_ref());
        let expected = lid.tensor[0][0] + bx.tensor[0][0] + 2.0 * 0.1 * 0.015 * 0.015;
        assert!((m.tensor[(0, 0)] - expected).abs() < 1e-12);
        // a mass without a simulated shape does not move (robotic: not even created)
        let g = by("ghost");
        assert_eq!((g.kind, g.shapes.len()), (LinkKind::Static, 0));
    }

    use ry_kin::Inertia;

    #[test]
    fn unsupported_joints_are_named() {
        let mut c = Config::new();
        c.add_str("a: {}\nb (a): { joint: quatBall }", None, "").unwrap();
        let e = Scene::new(&mut c).unwrap_err().to_string();
        assert!(e.contains("'b'") && e.contains("quatBall"), "{e}");
    }
}
