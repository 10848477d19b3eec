//! The kinematic engine: what moves in a configuration besides the joints.
//!
//! - **Grippers** ([`Gripper`]): the finger joints follow the gripper widths. A closing
//!   gripper grasps an object once it has closed: the object is attached rigidly to the
//!   gripper's centre frame where it is. Without a named object, the object is the one
//!   whose shape is nearest to (or contains) the centre point, within
//!   [`GRASP_REACH`], among the objects (see free frames below) that fit between the
//!   fingers (smallest extent of the shape's bounding box ≤ the gripper's maximal width); if that
//!   shape is part of a larger object (a chain of frames below a root), the topmost frame
//!   of that chain is attached. Closing on an object stops at its smallest extent.
//! - **Release**: opening a gripper re-parents the held object to the world root keeping
//!   its pose. With [`Release::Drop`] the object then drops straight down until it rests
//!   on the first collision shape (`contact ≠ 0`) below it: conservative advancement
//!   along −z with the signed distances of `ry_geo` (each step lowers the object by its
//!   current distance to the supports, which can never make it penetrate). Only shapes
//!   whose bounding box lies below the object's and overlaps it in x and y count as
//!   supports; with none, the object stays where it is (no physics, no falling forever).
//!   The object keeps its orientation: it does not tip over.
//! - **Free frames**: the objects, fixed at construction: frames with a surface shape that
//!   no joint moves, that carry no joint and whose link carries none (so not the table a
//!   robot stands on, nor the collision shapes of its base); their poses are the
//!   non-joint part of a simulation state.
//! - **Moved objects**: every frame whose pose the engine changed (grasped, dropped,
//!   attached, set), so that [`KinematicEngine::sync_into`] can copy exactly the state that
//!   differs into another configuration (robot joints, fingers, moved objects, by name).
//!
//! Frames are remembered by uid, so deleting other frames of the configuration does not
//! confuse the engine.

use crate::error::{Result, SimError};
use crate::gripper::Gripper;
use nalgebra::Point3;
use ry_kin::transform::pose_to_7;
use ry_kin::{Config, FrameId, Pose, ShapeKind};
use std::collections::BTreeMap;

/// How far (m) the surface of an object may be from a gripper's centre point for a
/// closing gripper to grasp it.
pub const GRASP_REACH: f64 = 0.02;

/// Distances (m) at or below this count as contact when dropping an object.
const CONTACT_TOLERANCE: f64 = 1e-6;
/// A support's top may be this far (m) above an object's bottom (resting objects
/// penetrate slightly).
const SUPPORT_SLACK: f64 = 1e-3;
/// Conservative-advancement steps before an object is left where the last step put it.
const MAX_DROP_STEPS: usize = 100;

/// What happens to an object a gripper releases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Release {
    /// It stays where it is (robotic's kinematic `Simulation`, which has no gravity).
    InPlace,
    /// It drops straight down onto the shape below it (as objects fall in robotic's
    /// physics-simulated `BotOp`).
    Drop,
}

/// A frame remembered by index and uid: the index is tried first, the uid decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct FrameRef {
    uid: u64,
    id: FrameId,
}

impl FrameRef {
    pub(crate) fn new(config: &Config, id: FrameId) -> Result<FrameRef> {
        Ok(FrameRef {
            uid: config.frame(id)?.uid,
            id,
        })
    }

    pub(crate) fn uid(&self) -> u64 {
        self.uid
    }

    pub(crate) fn resolve(&self, config: &Config) -> Result<FrameId> {
        match config.frames().get(self.id.0) {
            Some(f) if f.uid == self.uid => Ok(self.id),
            _ => Ok(config.by_uid(self.uid)?),
        }
    }
}

fn is_surface(kind: ShapeKind) -> bool {
    !matches!(
        kind,
        ShapeKind::Marker | ShapeKind::Camera | ShapeKind::PointCloud
    )
}

fn has_dof(config: &Config, i: usize) -> bool {
    config.frames()[i].joint.as_ref().is_some_and(|j| j.dim() > 0)
}

/// Whether a joint (with degrees of freedom) moves frame `i`: on `i` or an ancestor.
fn moved_by_joint(config: &Config, mut i: usize) -> bool {
    for _ in 0..=config.frame_count() {
        if has_dof(config, i) {
            return true;
        }
        match config.frames()[i].parent {
            Some(p) => i = p.0,
            None => return false,
        }
    }
    false
}

/// For every frame: whether it or a descendant has a joint with degrees of freedom.
fn carries_joint(config: &Config) -> Vec<bool> {
    let n = config.frame_count();
    let mut carries = vec![false; n];
    for j in 0..n {
        if !has_dof(config, j) {
            continue;
        }
        let mut cur = Some(j);
        let mut guard = 0;
        while let Some(i) = cur {
            if carries[i] && i != j || guard > n {
                break;
            }
            carries[i] = true;
            cur = config.frames()[i].parent.map(|p| p.0);
            guard += 1;
        }
    }
    carries
}

/// Whether frame `i` is (part of) an object: it has a surface shape, no joint moves it,
/// it carries no joint, and the link it belongs to (the nearest frame above it, itself
/// included, that has a joint of any type, rigid included) carries none either: so a
/// collision shape of a robot's base link is not an object, a box on the table is.
fn is_object(config: &Config, i: usize, carries: &[bool]) -> bool {
    if !surface_shape(config, i) || carries.get(i).copied().unwrap_or(true) || moved_by_joint(config, i) {
        return false;
    }
    let mut cur = i;
    for _ in 0..=config.frame_count() {
        if config.frames()[cur].joint.is_some() {
            return !carries.get(cur).copied().unwrap_or(true);
        }
        match config.frames()[cur].parent {
            Some(p) => cur = p.0,
            None => return true,
        }
    }
    false
}

/// The frame and its descendants.
fn subtree(config: &Config, root: usize) -> Vec<usize> {
    let mut out = vec![root];
    let mut k = 0;
    while k < out.len() {
        if let Some(children) = config.layout().children.get(out[k]) {
            out.extend(children.iter().copied());
        }
        k += 1;
        if out.len() > config.frame_count() {
            break;
        }
    }
    out
}

fn surface_shape(config: &Config, i: usize) -> bool {
    config.frames()[i]
        .shape
        .as_ref()
        .is_some_and(|s| is_surface(s.kind))
}

/// World bounding box of frame `i`'s shape.
fn world_aabb(config: &mut Config, i: usize) -> Result<(Point3<f64>, Point3<f64>)> {
    let c = config.collider(FrameId(i))?;
    let pose = config.world(FrameId(i))?;
    let (lo, hi) = c.local_aabb();
    let mut wlo = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut whi = -wlo;
    for k in 0..8 {
        let corner = Point3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        );
        let w = pose * corner;
        wlo = wlo.inf(&w);
        whi = whi.sup(&w);
    }
    Ok((wlo, whi))
}

/// The smallest extent of a frame's shape (its local bounding box).
fn shape_extent(config: &mut Config, i: usize) -> Result<f64> {
    let (lo, hi) = config.collider(FrameId(i))?.local_aabb();
    Ok((hi - lo).min())
}

/// The kinematic engine's state besides the configuration (see the module doc).
#[derive(Debug, Clone)]
pub struct KinematicEngine {
    grippers: Vec<Gripper>,
    gripper_refs: Vec<(FrameRef, FrameRef)>,
    release: Release,
    free: Vec<FrameRef>,
    robot_joints: Vec<(FrameRef, String)>,
    /// Moved frames, by uid, with their name (for copying into other configurations).
    moved: BTreeMap<u64, (FrameRef, String)>,
}

impl KinematicEngine {
    /// The engine of a configuration: its Panda grippers with these frame-name prefixes
    /// (each found once), its free frames and its active joints (the robot).
    ///
    /// # Errors
    /// None in practice (frame lookups of frames just listed).
    pub fn new(config: &mut Config, gripper_prefixes: &[&str], release: Release) -> Result<KinematicEngine> {
        config.ensure_kinematics();
        let mut grippers: Vec<Gripper> = Vec::new();
        for prefix in gripper_prefixes {
            if let Some(g) = Gripper::find(config, prefix) {
                if grippers.iter().all(|h| h.center != g.center) {
                    grippers.push(g);
                }
            }
        }
        let gripper_refs = grippers
            .iter()
            .map(|g| Ok((FrameRef::new(config, g.finger)?, FrameRef::new(config, g.center)?)))
            .collect::<Result<Vec<_>>>()?;
        let carries = carries_joint(config);
        let mut free = Vec::new();
        for i in 0..config.frame_count() {
            if is_object(config, i, &carries) {
                free.push(FrameRef::new(config, FrameId(i))?);
            }
        }
        let robot_joints = config
            .layout()
            .active
            .clone()
            .into_iter()
            .map(|i| {
                Ok((
                    FrameRef::new(config, FrameId(i))?,
                    config.frames()[i].name.clone(),
                ))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(KinematicEngine {
            grippers,
            gripper_refs,
            release,
            free,
            robot_joints,
            moved: BTreeMap::new(),
        })
    }

    /// The grippers.
    #[must_use]
    pub fn grippers(&self) -> &[Gripper] {
        &self.grippers
    }

    /// The gripper of this centre-frame name (`l_gripper`).
    ///
    /// # Errors
    /// [`SimError::NoGripper`].
    pub fn gripper_index(&self, name: &str) -> Result<usize> {
        self.grippers
            .iter()
            .position(|g| g.name == name)
            .ok_or_else(|| SimError::NoGripper {
                name: name.to_string(),
                known: self
                    .grippers
                    .iter()
                    .map(|g| g.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    fn gripper(&self, gi: usize) -> Result<&Gripper> {
        self.grippers.get(gi).ok_or_else(|| SimError::NoGripper {
            name: gi.to_string(),
            known: self
                .grippers
                .iter()
                .map(|g| g.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
    }

    /// What happens on release.
    #[must_use]
    pub fn release_mode(&self) -> Release {
        self.release
    }

    /// Re-resolves the grippers' frames (after frames of the configuration were deleted).
    fn refresh(&mut self, config: &Config) -> Result<()> {
        for (g, (finger, center)) in self.grippers.iter_mut().zip(&self.gripper_refs) {
            g.finger = finger.resolve(config)?;
            g.center = center.resolve(config)?;
        }
        Ok(())
    }

    /// The free frames (see the module doc), in frame order.
    ///
    /// # Errors
    /// A free frame that was deleted from the configuration.
    pub fn free_frames(&self, config: &Config) -> Result<Vec<FrameId>> {
        self.free.iter().map(|f| f.resolve(config)).collect()
    }

    /// World poses of the free frames as `[x y z qw qx qy qz]` rows.
    ///
    /// # Errors
    /// As [`KinematicEngine::free_frames`].
    pub fn free_poses(&self, config: &mut Config) -> Result<Vec<[f64; 7]>> {
        let ids = self.free_frames(config)?;
        config.ensure_kinematics();
        Ok(ids.iter().map(|&i| pose_to_7(&config.world_cached(i))).collect())
    }

    /// Sets the world poses of the free frames (rows in [`KinematicEngine::free_frames`]
    /// order).
    ///
    /// # Errors
    /// A wrong number of poses, deleted frames.
    pub fn set_free_poses(&mut self, config: &mut Config, poses: &[Pose]) -> Result<()> {
        let ids = self.free_frames(config)?;
        if ids.len() != poses.len() {
            return Err(SimError::invalid(
                "setState",
                format!("{} free frame poses for {} free frames", poses.len(), ids.len()),
            ));
        }
        for (&id, pose) in ids.iter().zip(poses) {
            config.set_world(id, *pose)?;
            self.mark_moved(config, id)?;
        }
        Ok(())
    }

    /// Remembers that the engine (or a user call) changed this frame's pose.
    ///
    /// # Errors
    /// An unknown frame.
    pub fn mark_moved(&mut self, config: &Config, id: FrameId) -> Result<()> {
        let r = FrameRef::new(config, id)?;
        self.moved.insert(r.uid, (r, config.frame(id)?.name.clone()));
        Ok(())
    }

    /// The earliest pending grasp: when a closing gripper will attach its object.
    #[must_use]
    pub fn next_event_time(&self) -> Option<f64> {
        self.grippers
            .iter()
            .filter(|g| g.grasp.is_some())
            .map(Gripper::t_done)
            .min_by(f64::total_cmp)
    }

    /// Sets every finger joint to its gripper's width at `t` and attaches the objects of
    /// grippers that have closed by `t`.
    ///
    /// # Errors
    /// Frames that were deleted, a loop when attaching.
    pub fn update_grippers(&mut self, config: &mut Config, t: f64) -> Result<()> {
        self.refresh(config)?;
        for gi in 0..self.grippers.len() {
            self.update_gripper(config, gi, t)?;
        }
        Ok(())
    }

    fn update_gripper(&mut self, config: &mut Config, gi: usize, t: f64) -> Result<()> {
        let g = self.gripper(gi)?;
        g.apply(config, t)?;
        if let (Some(obj), true) = (g.grasp, g.is_done(t)) {
            let center = g.center;
            config.attach(center, obj)?;
            self.mark_moved(config, obj)?;
            let g = &mut self.grippers[gi];
            g.held = Some(obj);
            g.grasp = None;
        }
        Ok(())
    }

    /// Moves gripper `gi` to `width` at `speed` from time `t` (BotOp's `gripperMove`):
    /// no grasping; opening releases a held object.
    ///
    /// # Errors
    /// An unknown gripper, a speed that is not positive.
    pub fn gripper_move(
        &mut self,
        config: &mut Config,
        gi: usize,
        width: f64,
        speed: f64,
        t: f64,
    ) -> Result<()> {
        self.refresh(config)?;
        self.gripper(gi)?;
        let g = &mut self.grippers[gi];
        let from = g.width(t);
        g.command(width, speed, t)?;
        g.grasp = None;
        if g.held.is_some() && g.target() > from {
            self.release(config, gi)?;
        }
        self.update_gripper(config, gi, t)
    }

    /// Closes gripper `gi` from time `t` onto `object` (to its smallest extent, at least
    /// `width`), or to `width` when there is none; the object is grasped once closed.
    ///
    /// # Errors
    /// As [`KinematicEngine::gripper_move`].
    pub fn gripper_close(
        &mut self,
        config: &mut Config,
        gi: usize,
        object: Option<FrameId>,
        width: f64,
        speed: f64,
        t: f64,
    ) -> Result<()> {
        self.refresh(config)?;
        self.gripper(gi)?;
        let target = match object {
            Some(o) => width.max(self.object_width(config, o)?),
            None => width,
        };
        let g = &mut self.grippers[gi];
        g.command(target, speed, t)?;
        g.grasp = if g.held.is_none() { object } else { None };
        self.update_gripper(config, gi, t)
    }

    /// Simulation's `moveGripper`: closing (to a smaller width, holding nothing) grasps the
    /// object between the fingers; otherwise as [`KinematicEngine::gripper_move`].
    ///
    /// # Errors
    /// As [`KinematicEngine::gripper_move`].
    pub fn move_gripper(
        &mut self,
        config: &mut Config,
        gi: usize,
        width: f64,
        speed: f64,
        t: f64,
    ) -> Result<()> {
        self.refresh(config)?;
        let g = self.gripper(gi)?;
        if width < g.width(t) && g.held.is_none() {
            let obj = self.object_between(config, gi)?;
            return self.gripper_close(config, gi, obj, width, speed, t);
        }
        self.gripper_move(config, gi, width, speed, t)
    }

    /// The object between gripper `gi`'s fingers (see the module doc), if any.
    ///
    /// # Errors
    /// An unknown gripper.
    pub fn object_between(&mut self, config: &mut Config, gi: usize) -> Result<Option<FrameId>> {
        let (center, max_width) = {
            let g = self.gripper(gi)?;
            (g.center, g.max_width)
        };
        config.ensure_kinematics();
        let carries = carries_joint(config);
        let mut best: Option<(f64, usize)> = None;
        for i in 0..config.frame_count() {
            if !is_object(config, i, &carries) {
                continue;
            }
            if shape_extent(config, i).map_or(true, |w| w > max_width + 1e-9) {
                continue;
            }
            let Ok(q) = config.pair_distance(center, FrameId(i)) else {
                continue;
            };
            if q.distance < GRASP_REACH && best.is_none_or(|(d, _)| q.distance < d) {
                best = Some((q.distance, i));
            }
        }
        Ok(best.map(|(_, i)| FrameId(object_of(config, i, &carries))))
    }

    /// How wide a gripper closes on `obj`: its shape's smallest extent (for a frame
    /// without shape: the smallest over the shapes below it).
    fn object_width(&self, config: &mut Config, obj: FrameId) -> Result<f64> {
        config.frame(obj)?;
        if surface_shape(config, obj.0) {
            return shape_extent(config, obj.0);
        }
        let mut w = f64::INFINITY;
        for i in subtree(config, obj.0) {
            if surface_shape(config, i) {
                w = w.min(shape_extent(config, i)?);
            }
        }
        Ok(if w.is_finite() { w } else { 0.0 })
    }

    fn release(&mut self, config: &mut Config, gi: usize) -> Result<()> {
        let Some(obj) = self.grippers.get_mut(gi).and_then(|g| g.held.take()) else {
            return Ok(());
        };
        self.detach(config, obj)?;
        if self.release == Release::Drop {
            self.drop_to_rest(config, obj)?;
        }
        Ok(())
    }

    /// Attaches `obj` rigidly to `parent`, where it is.
    ///
    /// # Errors
    /// Unknown frames, a loop.
    pub fn attach(&mut self, config: &mut Config, parent: FrameId, obj: FrameId) -> Result<()> {
        config.attach(parent, obj)?;
        self.mark_moved(config, obj)
    }

    /// Re-parents `obj` to the world root (the first root frame), where it is; a gripper
    /// holding it lets go.
    ///
    /// # Errors
    /// An unknown frame.
    pub fn detach(&mut self, config: &mut Config, obj: FrameId) -> Result<()> {
        config.frame(obj)?;
        let root = config
            .frames()
            .iter()
            .position(|f| f.parent.is_none())
            .filter(|&r| r != obj.0)
            .map(FrameId);
        config.set_parent(obj, root, true)?;
        for g in &mut self.grippers {
            if g.held == Some(obj) {
                g.held = None;
            }
        }
        self.mark_moved(config, obj)
    }

    /// Lowers `obj` straight down until it rests on a collision shape below it (see the
    /// module doc); returns how far it dropped (0 without support).
    ///
    /// # Errors
    /// An unknown frame.
    pub fn drop_to_rest(&mut self, config: &mut Config, obj: FrameId) -> Result<f64> {
        config.frame(obj)?;
        config.ensure_kinematics();
        let parts: Vec<usize> = subtree(config, obj.0)
            .into_iter()
            .filter(|&i| surface_shape(config, i))
            .collect();
        if parts.is_empty() {
            return Ok(0.0);
        }
        let mut in_object = vec![false; config.frame_count()];
        for i in subtree(config, obj.0) {
            in_object[i] = true;
        }
        let mut part_geo = Vec::with_capacity(parts.len());
        let (mut lo, mut hi) = (
            Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
            Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for &i in &parts {
            let (a, b) = world_aabb(config, i)?;
            lo = lo.inf(&a);
            hi = hi.sup(&b);
            part_geo.push((config.collider(FrameId(i))?, config.world(FrameId(i))?));
        }
        let mut supports = Vec::new();
        for (j, &inside) in in_object.iter().enumerate() {
            let contact = config.frames()[j]
                .shape
                .as_ref()
                .is_some_and(|s| is_surface(s.kind) && s.contact != 0);
            if inside || !contact {
                continue;
            }
            let Ok((a, b)) = world_aabb(config, j) else {
                continue;
            };
            let below = b.z <= lo.z + SUPPORT_SLACK && a.x < hi.x && b.x > lo.x && a.y < hi.y && b.y > lo.y;
            if below {
                supports.push((config.collider(FrameId(j))?, config.world(FrameId(j))?));
            }
        }
        if supports.is_empty() {
            return Ok(0.0);
        }
        let mut h = 0.0;
        for _ in 0..MAX_DROP_STEPS {
            let mut d = f64::INFINITY;
            for (pc, pose) in &part_geo {
                let mut lowered = *pose;
                lowered.translation.vector.z -= h;
                for (sc, spose) in &supports {
                    d = d.min(ry_geo::pair_distance(pc, &lowered, sc, spose).distance);
                }
            }
            if !d.is_finite() || d <= CONTACT_TOLERANCE {
                break;
            }
            h += d;
        }
        if h > 0.0 {
            let mut pose = config.world(obj)?;
            pose.translation.vector.z -= h;
            config.set_world(obj, pose)?;
            self.mark_moved(config, obj)?;
        }
        Ok(h)
    }

    /// Copies the state the engine simulates from `src` into `dst`, by frame name: the
    /// robot's joints (the active joints of `src` at construction), the finger joints and
    /// the world poses of the moved objects. Frames `dst` lacks are skipped.
    ///
    /// # Errors
    /// Frames of `src` that were deleted.
    pub fn sync_into(&self, src: &mut Config, dst: &mut Config) -> Result<()> {
        let mut ids = Vec::new();
        let mut values = Vec::new();
        let fingers = self
            .grippers
            .iter()
            .map(|g| (g.finger, src.frames().get(g.finger.0).map(|f| f.name.clone())));
        let joints: Vec<(FrameId, Option<String>)> = self
            .robot_joints
            .iter()
            .map(|(r, name)| Ok((r.resolve(src)?, Some(name.clone()))))
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .chain(fingers)
            .collect();
        for (id, name) in joints {
            let Some(name) = name else { continue };
            let Some(target) = dst.find(&name) else { continue };
            let q = src.frame_joint_state(id);
            let dim = dst.frames()[target.0]
                .joint
                .as_ref()
                .map_or(0, ry_kin::Joint::dim);
            if dim == q.len() && dim > 0 && !ids.contains(&target) {
                ids.push(target);
                values.extend(q);
            }
        }
        if !ids.is_empty() {
            dst.set_joint_state_of(&values, &ids)?;
        }
        for (r, name) in self.moved.values() {
            let Ok(id) = r.resolve(src) else { continue };
            if let Some(target) = dst.find(name) {
                dst.set_world(target, src.world(id)?)?;
            }
        }
        Ok(())
    }
}

/// The object a shape frame belongs to: the topmost frame above it that is not a root,
/// carries no joint and is not moved by one.
fn object_of(config: &Config, shape_frame: usize, carries: &[bool]) -> usize {
    let mut cur = shape_frame;
    for _ in 0..config.frame_count() {
        let Some(p) = config.frames()[cur].parent.map(|p| p.0) else {
            break;
        };
        let p_is_root = config.frames()[p].parent.is_none();
        if p_is_root || carries.get(p).copied().unwrap_or(true) || has_dof(config, p) {
            break;
        }
        cur = p;
    }
    cur
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "
world: {}
table (world): { Q: \"t(0 0 .6)\", shape: ssBox, size: [2 2 .1 .01], contact: 1 }
base (table): { Q: \"t(0 0 .05)\" }
slider (base): { joint: transX, q: 0 }
hand (slider): { Q: \"t(0 0 .5)\" }
l_panda_finger_joint1 (hand): { joint: transY, limits: [0, .04], q: .04, joint_active: false }
l_gripper (hand): { shape: marker, size: [.02] }
box (world): { Q: \"t(0 0 1.15)\", shape: ssBox, size: [.04 .04 .04 .005] }
far (world): { Q: \"t(.5 .5 .67)\", shape: box, size: [.04 .04 .04], contact: 1 }
";

    fn scene() -> Config {
        let mut c = Config::new();
        c.add_str(SCENE, None, "").unwrap();
        c
    }

    #[test]
    fn free_frames_are_the_objects() {
        let mut c = scene();
        let e = KinematicEngine::new(&mut c, &["l_"], Release::Drop).unwrap();
        let names: Vec<_> = e
            .free_frames(&c)
            .unwrap()
            .iter()
            .map(|&i| c.frames()[i.0].name.clone())
            .collect();
        assert_eq!(names, ["box", "far"]);
        assert_eq!(e.grippers().len(), 1);
    }

    #[test]
    fn grasp_carries_and_release_drops_onto_the_table() {
        let mut c = scene();
        let mut e = KinematicEngine::new(&mut c, &["l_"], Release::Drop).unwrap();
        let gi = e.gripper_index("l_gripper").unwrap();
        let boxf = c.get("box").unwrap();
        assert_eq!(e.object_between(&mut c, gi).unwrap(), Some(boxf));
        e.move_gripper(&mut c, gi, 0.0, 0.2, 0.0).unwrap();
        assert!((e.next_event_time().unwrap() - 0.2).abs() < 1e-12);
        e.update_grippers(&mut c, 0.1).unwrap();
        assert!(e.grippers()[gi].held().is_none());
        e.update_grippers(&mut c, 0.2).unwrap();
        assert_eq!(e.grippers()[gi].held(), Some(boxf));
        assert!((e.grippers()[gi].width(1.0) - 0.04).abs() < 1e-12);
        c.set_joint_state(&[0.3]).unwrap();
        let p = c.world(boxf).unwrap().translation.vector;
        assert!((p.x - 0.3).abs() < 1e-12 && (p.z - 1.15).abs() < 1e-12);
        e.gripper_move(&mut c, gi, 0.08, 0.2, 1.0).unwrap();
        assert!(e.grippers()[gi].held().is_none());
        let p = c.world(boxf).unwrap().translation.vector;
        // the table top is at .65, the box is .04 high
        assert!((p.x - 0.3).abs() < 1e-12 && (p.z - 0.67).abs() < 1e-5, "{p:?}");
        assert_eq!(c.frames()[boxf.0].parent, c.find("world"));
        // the dropped box is copied into another configuration by name
        let mut other = scene();
        e.sync_into(&mut c, &mut other).unwrap();
        let q = other.world(other.get("box").unwrap()).unwrap().translation.vector;
        assert!((q - p).norm() < 1e-12);
        assert_eq!(other.joint_state(), vec![0.3]);
    }

    #[test]
    fn release_in_place_and_drop_without_support() {
        let mut c = scene();
        let mut e = KinematicEngine::new(&mut c, &["l_"], Release::InPlace).unwrap();
        let boxf = c.get("box").unwrap();
        e.gripper_close(&mut c, 0, Some(boxf), 0.0, 1.0, 0.0).unwrap();
        e.update_grippers(&mut c, 1.0).unwrap();
        e.gripper_move(&mut c, 0, 0.08, 1.0, 1.0).unwrap();
        assert!((c.world(boxf).unwrap().translation.vector.z - 1.15).abs() < 1e-12);
        // off the table: nothing below, it stays
        c.set_world(boxf, Pose::translation(5.0, 0.0, 1.0)).unwrap();
        assert_eq!(e.drop_to_rest(&mut c, boxf).unwrap(), 0.0);
        // above the other box: it lands on it
        c.set_world(boxf, Pose::translation(0.5, 0.5, 1.0)).unwrap();
        let h = e.drop_to_rest(&mut c, boxf).unwrap();
        assert!(
            (c.world(boxf).unwrap().translation.vector.z - 0.71).abs() < 1e-5,
            "{h}"
        );
    }
}
