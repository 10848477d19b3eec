//! Mode switches (RAI's `addModeSwitch`, `addRigidSwitch`): from the switch step to the
//! end of the path, an object frame hangs below a new parent through a joint, so the
//! kinematic tree differs per slice.
//!
//! A switch at phase time t0 re-parents the object in every slice from step(t0) on (a
//! later switch of the same object overrides it from its own step on, which is how a
//! mode ends). The joint's coordinates are decision variables of the mode's first slice
//! only; the later slices of the mode copy them (RAI's `mimicStable`): they enter the
//! decision vector once per mode, after the original joints of that slice, and stay
//! constant over the mode by construction. A switch at t0 = 0 starts in the prefix, where
//! nothing is optimized: the relative pose is then the initial one, fixed.
//!
//! | mode (`SY`) | joint | initial coordinates | limits |
//! |---|---|---|---|
//! | `stable` | `free` (7) | the current relative pose | ±0.9·s translation, ±1.1 quaternion, s = size of both shapes |
//! | `stableOn` | `transXYPhi` (3) below a frame `<object>_origin` at height ½(h_support + h_object) | the projection of the current pose | ±½ support size, ±2π |
//! | `stableZero`, `addRigidSwitch` | `rigid` (0) | the identity: the object snaps onto the parent | – |
//! | `stableYPhi` | `transY` (1) | the current pose | – |
//! | `stableOnX` / `stableOnY` | `transXYPhi` / `_xzb` below a turned `<object>_origin` | zero | ½ box sizes, ±2π |
//!
//! Quaternion coordinates of a `free` switch joint are not constrained to unit norm: the
//! joint's rotation is that of the normalized quaternion, whose Jacobian has no radial
//! component, and the bounds ±1.1 keep the coordinates away from zero. (RAI adds no norm
//! objective either; `addQuaternionNorms` covers switch joints like any other.)
//!
//! Besides the switch, RAI's consistency objectives are added (all `eq`):
//! * first switch (`firstSwitch` / `noJumpStart`): at t0 the object's world pose has no
//!   velocity (`pose` order 1, scale 10; relative to its previous parent, `poseRel`, if it
//!   was already in a stable mode), and with kOrder ≥ 2 no acceleration one step later
//!   (`linAngVel` order 2, scale 1);
//! * a mode end t1 ≥ 0: at t1 the object's pose relative to the parent of this mode has no
//!   velocity (`poseRel` order 1, scale 10) — this is what carries the object's pose into
//!   the next mode, whose switch is added with `firstSwitch = false` — plus, with kOrder ≥
//!   2, no acceleration one step later.
//!
//! Differences from RAI: an object that is not a root is detached from its parent (RAI
//! re-roots the tree at the object and fails when that closes a loop); an object with an
//! active joint of its own in the configuration is refused; `jointLimits` sees a switch
//! joint in every slice of its mode (RAI only in the first), which repeats identical rows.

use crate::komo::{Komo, SwitchJoint};
use crate::KomoError;
use ry_kin::features::{FeatureSymbol as FS, Scale};
use ry_kin::{Config, FrameId, Joint, JointType, Pose, ShapeKind};
use ry_optim::ObjectiveType;
use std::f64::consts::FRAC_PI_2;

/// RAI's `RAI_2PI` as it is defined there (6.283195…, 1e-5 above 2π): the yaw bound of
/// the `stableOn` joints.
const RAI_2PI: f64 = 6.283_195_307_179_587;

type Result<T> = std::result::Result<T, KomoError>;

/// RAI's skeleton symbols `ry.SY` by value (17 and 45 are unused).
pub const SY_NAMES: [(i32, &str); 45] = [
    (0, "touch"),
    (1, "above"),
    (2, "inside"),
    (3, "oppose"),
    (4, "restingOn"),
    (5, "poseEq"),
    (6, "positionEq"),
    (7, "stableRelPose"),
    (8, "stablePose"),
    (9, "stable"),
    (10, "stableOn"),
    (11, "dynamic"),
    (12, "dynamicOn"),
    (13, "dynamicTrans"),
    (14, "quasiStatic"),
    (15, "quasiStaticOn"),
    (16, "downUp"),
    (18, "stableZero"),
    (19, "contact"),
    (20, "contactStick"),
    (21, "contactComplementary"),
    (22, "bounce"),
    (23, "push"),
    (24, "magic"),
    (25, "magicTrans"),
    (26, "pushAndPlace"),
    (27, "topBoxGrasp"),
    (28, "topBoxPlace"),
    (29, "dampMotion"),
    (30, "identical"),
    (31, "alignByInt"),
    (32, "makeFree"),
    (33, "forceBalance"),
    (34, "relPosY"),
    (35, "touchBoxNormalX"),
    (36, "touchBoxNormalY"),
    (37, "touchBoxNormalZ"),
    (38, "boxGraspX"),
    (39, "boxGraspY"),
    (40, "boxGraspZ"),
    (41, "lift"),
    (42, "stableYPhi"),
    (43, "stableOnX"),
    (44, "stableOnY"),
    (46, "end"),
];

/// The `ry.SY` modes that [`Komo::add_mode_switch`] implements.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SwitchMode {
    /// `SY.stable` (9): a `free` joint, the object keeps its relative pose.
    Stable,
    /// `SY.stableOn` (10): a `transXYPhi` joint on the support's top surface.
    StableOn,
    /// `SY.stableZero` (18): a rigid link with zero relative pose.
    StableZero,
    /// `SY.stableYPhi` (42): a `transY` joint.
    StableYPhi,
    /// `SY.stableOnX` (43): a `transXYPhi` joint on the support's x face.
    StableOnX,
    /// `SY.stableOnY` (44): a `_xzb` joint below the support, turned about x.
    StableOnY,
}

/// The mode of an `ry.SY` value.
///
/// # Errors
/// A symbol that is not one of the stable modes (dynamic, contact, ... are not
/// implemented), named in the message.
impl TryFrom<i32> for SwitchMode {
    type Error = KomoError;

    fn try_from(value: i32) -> Result<SwitchMode> {
        Ok(match value {
            9 => SwitchMode::Stable,
            10 => SwitchMode::StableOn,
            18 => SwitchMode::StableZero,
            42 => SwitchMode::StableYPhi,
            43 => SwitchMode::StableOnX,
            44 => SwitchMode::StableOnY,
            other => {
                let name = SY_NAMES.iter().find(|(v, _)| *v == other).map_or("?", |(_, n)| n);
                return Err(KomoError::Invalid(format!(
                    "addModeSwitch: SY.{name} ({other}) is not implemented; the modes are stable, stableOn, stableZero, stableYPhi, stableOnX, stableOnY"
                )));
            }
        })
    }
}

impl SwitchMode {
    /// The `ry.SY` value.
    #[must_use]
    pub fn sy_value(self) -> i32 {
        match self {
            SwitchMode::Stable => 9,
            SwitchMode::StableOn => 10,
            SwitchMode::StableZero => 18,
            SwitchMode::StableYPhi => 42,
            SwitchMode::StableOnX => 43,
            SwitchMode::StableOnY => 44,
        }
    }
}

/// How a switch links the object.
#[derive(Debug, Clone)]
struct SwitchSpec {
    kind: JointType,
    /// Initial coordinates from the current relative pose (else zero: the object snaps).
    copy_pose: bool,
    /// A fixed frame between parent and object (RAI's pre-link `<object>_origin`).
    pre: Option<Pose>,
    limits: Vec<f64>,
}

/// RAI's `shapeSize`: the extent along axis i of a frame's shape (or of a child of the
/// same name that has one): twice the radius of spheres and capsules, the height of
/// cylinders, 0 for markers and frames without shape.
fn shape_size(c: &Config, f: FrameId, i: usize) -> f64 {
    let frames = c.frames();
    let own = frames.get(f.0).and_then(|fr| fr.shape.as_ref());
    let shape = own.or_else(|| {
        let name = &frames.get(f.0)?.name;
        c.layout()
            .children
            .get(f.0)?
            .iter()
            .filter_map(|&ch| frames.get(ch))
            .find(|ch| &ch.name == name && ch.shape.is_some())?
            .shape
            .as_ref()
    });
    let Some(s) = shape else { return 0.0 };
    let at = |k: usize| s.size.get(k).copied().unwrap_or(0.0);
    match s.kind {
        ShapeKind::Marker => 0.0,
        ShapeKind::Sphere | ShapeKind::Capsule => 2.0 * s.size.last().copied().unwrap_or(0.0),
        ShapeKind::Cylinder | ShapeKind::SsCylinder => at(0),
        _ => at(i),
    }
}

/// The ssBox sizes of a frame, for the modes that place an object on a box face.
fn box_size(c: &Config, f: FrameId, mode: &str) -> Result<[f64; 3]> {
    match c.frames().get(f.0).and_then(|fr| fr.shape.as_ref()) {
        Some(s) if s.kind == ShapeKind::SsBox && s.size.len() >= 3 => Ok([s.size[0], s.size[1], s.size[2]]),
        _ => Err(KomoError::Invalid(format!(
            "addModeSwitch {mode}: frame '{}' needs an ssBox shape",
            c.frames().get(f.0).map_or("?", |fr| fr.name.as_str())
        ))),
    }
}

/// The object-size term of the `stable` joint's translation limits (RAI: twice the first
/// size of round shapes, the largest size of others, nothing for markers).
fn stable_extent(c: &Config, f: FrameId) -> f64 {
    match c.frames().get(f.0).and_then(|fr| fr.shape.as_ref()) {
        None => 0.0,
        Some(s) => match s.kind {
            ShapeKind::Marker => 0.0,
            ShapeKind::Sphere | ShapeKind::Cylinder | ShapeKind::SsCylinder => {
                2.0 * s.size.first().copied().unwrap_or(0.0)
            }
            _ => s.size.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
        },
    }
}

fn spec_of(c: &Config, mode: SwitchMode, from: FrameId, to: FrameId) -> Result<SwitchSpec> {
    Ok(match mode {
        SwitchMode::Stable => {
            let m = stable_extent(c, from) + stable_extent(c, to);
            let limits = if m > 1e-4 {
                let t = 0.9 * m;
                vec![-t, -t, -t, -1.1, -1.1, -1.1, -1.1, t, t, t, 1.1, 1.1, 1.1, 1.1]
            } else {
                Vec::new()
            };
            SwitchSpec {
                kind: JointType::Free,
                copy_pose: true,
                pre: None,
                limits,
            }
        }
        SwitchMode::StableZero => SwitchSpec {
            kind: JointType::Rigid,
            copy_pose: false,
            pre: None,
            limits: Vec::new(),
        },
        SwitchMode::StableOn => {
            let height = 0.5 * (shape_size(c, from, 2) + shape_size(c, to, 2));
            let on = box_size(c, from, "stableOn")?;
            let limits = vec![
                -0.5 * on[0],
                -0.5 * on[1],
                -RAI_2PI,
                0.5 * on[0],
                0.5 * on[1],
                RAI_2PI,
            ];
            SwitchSpec {
                kind: JointType::TransXYPhi,
                copy_pose: true,
                pre: Some(Pose::translation(0.0, 0.0, height)),
                limits,
            }
        }
        SwitchMode::StableOnX => {
            let x = 0.5 * (shape_size(c, from, 0) + shape_size(c, to, 2));
            let on = box_size(c, from, "stableOnX")?;
            let mut pre = Pose::translation(x, 0.0, 0.0);
            pre.rotation = ry_kin::transform::axis_angle(nalgebra::Vector3::y(), FRAC_PI_2);
            let limits = vec![
                -0.5 * on[2],
                -0.5 * on[1],
                -RAI_2PI,
                0.5 * on[2],
                0.5 * on[1],
                RAI_2PI,
            ];
            SwitchSpec {
                kind: JointType::TransXYPhi,
                copy_pose: false,
                pre: Some(pre),
                limits,
            }
        }
        SwitchMode::StableOnY => {
            let z = -0.5 * (shape_size(c, from, 2) + shape_size(c, to, 1));
            let obj = box_size(c, to, "stableOnY")?;
            let mut pre = Pose::translation(0.0, 0.0, z);
            pre.rotation = ry_kin::transform::axis_angle(nalgebra::Vector3::x(), FRAC_PI_2);
            let limits = vec![
                -0.5 * obj[0],
                -0.5 * obj[2],
                -RAI_2PI,
                0.5 * obj[0],
                0.5 * obj[2],
                RAI_2PI,
            ];
            SwitchSpec {
                kind: JointType::Generic("xzb".into()),
                copy_pose: false,
                pre: Some(pre),
                limits,
            }
        }
        SwitchMode::StableYPhi => SwitchSpec {
            kind: JointType::TransY,
            copy_pose: true,
            pre: None,
            limits: Vec::new(),
        },
    })
}

impl Komo {
    /// RAI's `addModeSwitch(times, newMode, frames, firstSwitch)`: from phase time
    /// `times[0]` on, `frames[1]` (the object) hangs below `frames[0]` through the mode's
    /// joint; `times[1]` (≥ 0) is where the mode ends (the next switch of the object
    /// starts there), −1 for the end of the path. See the module doc for the objectives
    /// this adds.
    ///
    /// # Errors
    /// Fewer than two times or frames, unknown frames, a mode RAI needs a box for on
    /// other shapes, an object with an active joint of its own, a parent below the
    /// object, or kOrder 0 (the no-jump objectives are velocities).
    pub fn add_mode_switch(
        &mut self,
        times: &[f64],
        mode: SwitchMode,
        frames: &[String],
        first_switch: bool,
    ) -> Result<()> {
        crate::komo::check_times(times, "addModeSwitch")?;
        let (&[t0, t1, ..], [from, to, ..]) = (times, frames) else {
            return Err(KomoError::Invalid(format!("addModeSwitch needs times [start, end] and frames [parent, object], given {times:?} and {frames:?}")));
        };
        let from = self.original.get(from)?;
        let to = self.original.get(to)?;
        let spec = spec_of(&self.original, mode, from, to)?;
        self.check_switch(from, to, self.step_of(t0))?;
        if first_switch {
            self.add_no_jump_start(t0, to)?;
        }
        if t1 >= 0.0 {
            self.add_objective_ids(
                &[t1],
                FS::PoseRel,
                vec![to, from],
                ObjectiveType::Eq,
                Scale::Vector(vec![1e1]),
                Vec::new(),
                Some(1),
                (0, 0),
            )?;
            if self.k_order > 1 {
                self.add_objective_ids(
                    &[t1],
                    FS::LinAngVel,
                    vec![to],
                    ObjectiveType::Eq,
                    Scale::Vector(vec![1e0]),
                    Vec::new(),
                    Some(2),
                    (1, 1),
                )?;
            }
        }
        self.apply_switch(self.step_of(t0), from, to, &spec)
    }

    /// RAI's `addRigidSwitch(time, frames, noJumpStart)`: from phase time `time` on,
    /// `frames[1]` is rigidly attached to `frames[0]` with zero relative pose (it snaps
    /// onto the parent frame); `no_jump_start` adds the no-jump objectives of a first
    /// switch.
    ///
    /// # Errors
    /// As [`Komo::add_mode_switch`].
    pub fn add_rigid_switch(&mut self, time: f64, frames: &[String], no_jump_start: bool) -> Result<()> {
        crate::komo::check_times(&[time], "addRigidSwitch")?;
        let [from, to, ..] = frames else {
            return Err(KomoError::Invalid(format!(
                "addRigidSwitch needs frames [parent, object], given {frames:?}"
            )));
        };
        let from = self.original.get(from)?;
        let to = self.original.get(to)?;
        let spec = spec_of(&self.original, SwitchMode::StableZero, from, to)?;
        self.check_switch(from, to, self.step_of(time))?;
        if no_jump_start {
            self.add_no_jump_start(time, to)?;
        }
        self.apply_switch(self.step_of(time), from, to, &spec)
    }

    /// The frames that carry a switch joint in optimized slice t, with the step whose
    /// coordinates they hold (negative: a prefix slice, not optimized).
    #[must_use]
    pub fn switch_frames(&self, t: usize) -> Vec<(FrameId, i64)> {
        self.switch_joints
            .get(self.k_order + t)
            .map_or_else(Vec::new, |v| {
                v.iter()
                    .map(|sj| (FrameId(sj.frame), sj.owner as i64 - self.k_order as i64))
                    .collect()
            })
    }

    /// Refuses a switch before anything is added: the object itself as parent, an object
    /// with an original joint, a parent that hangs below the object in a slice of the mode.
    fn check_switch(&self, from: FrameId, to: FrameId, start: i64) -> Result<()> {
        let name = |f: FrameId| {
            self.original
                .frames()
                .get(f.0)
                .map_or("?", |fr| fr.name.as_str())
                .to_string()
        };
        if from == to {
            return Err(KomoError::Invalid(format!(
                "a switch cannot link '{}' to itself",
                name(to)
            )));
        }
        if self
            .original
            .layout()
            .q_index
            .get(to.0)
            .copied()
            .flatten()
            .is_some()
        {
            return Err(KomoError::Invalid(format!(
                "a switch cannot re-parent '{}': it has an active joint of its own in the configuration (its coordinates are columns of the path)",
                name(to)
            )));
        }
        let s0 = usize::try_from(start + self.k_order as i64).unwrap_or(0);
        for (s, c) in self.slices.iter().enumerate().skip(s0) {
            let mut a = Some(from);
            while let Some(x) = a {
                if x == to {
                    return Err(KomoError::Invalid(format!(
                        "a switch cannot put '{}' below '{}': that frame hangs below '{}' in slice {}",
                        name(to),
                        name(from),
                        name(to),
                        s as i64 - self.k_order as i64
                    )));
                }
                a = c.frames().get(x.0).and_then(|f| f.parent);
            }
        }
        Ok(())
    }

    /// The no-jump objectives of a first switch at phase time `time` for object `to`.
    fn add_no_jump_start(&mut self, time: f64, to: FrameId) -> Result<()> {
        let last = self.slices.len() - 1;
        let s = usize::try_from(self.step_of(time) + self.k_order as i64)
            .unwrap_or(0)
            .min(last);
        // The link that moves with the object: up from it to the first frame with a joint.
        // A parent that nothing moves (a table the object was attached to) stays behind
        // when the switch detaches the object, so the walk ends below it.
        let c = &self.slices[s];
        let moves = |f: FrameId| c.layout().joint_above.get(f.0).is_some_and(|j| j.get().is_some());
        let mut root = to;
        while let Some(fr) = c.frames().get(root.0) {
            match fr.parent {
                Some(p) if fr.joint.is_none() && moves(p) => root = p,
                _ => break,
            }
        }
        if root.0 >= self.original.frame_count() {
            root = to;
        }
        // Already in a stable mode one slice earlier: no jump relative to that parent.
        let previous_parent = s.checked_sub(1).and_then(|p| {
            if !self.switch_joints[p].iter().any(|sj| sj.frame == root.0) {
                return None;
            }
            let pc = &self.slices[p];
            let mut parent = pc.frames().get(root.0)?.parent?;
            // Skip the `<object>_origin` frame of a `stableOn` mode: it is fixed on the support.
            while parent.0 >= self.original.frame_count() {
                parent = pc.frames().get(parent.0)?.parent?;
            }
            Some(parent)
        });
        match previous_parent {
            Some(p) => self.add_objective_ids(
                &[time],
                FS::PoseRel,
                vec![root, p],
                ObjectiveType::Eq,
                Scale::Vector(vec![1e1]),
                Vec::new(),
                Some(1),
                (0, 0),
            )?,
            None => self.add_objective_ids(
                &[time],
                FS::Pose,
                vec![root],
                ObjectiveType::Eq,
                Scale::Vector(vec![1e1]),
                Vec::new(),
                Some(1),
                (0, 0),
            )?,
        };
        if self.k_order > 1 {
            self.add_objective_ids(
                &[time],
                FS::LinAngVel,
                vec![to],
                ObjectiveType::Eq,
                Scale::Vector(vec![1e0]),
                Vec::new(),
                Some(2),
                (1, 1),
            )?;
        }
        Ok(())
    }

    /// Re-parents `to` below `from` (through the spec's joint) in every slice from step
    /// `start` on.
    fn apply_switch(&mut self, start: i64, from: FrameId, to: FrameId, spec: &SwitchSpec) -> Result<()> {
        let s0 = usize::try_from(start + self.k_order as i64).unwrap_or(0);
        let end = self.slices.len();
        let name = self.original.frames()[to.0].name.clone();
        if s0 >= end {
            self.warnings.push(format!(
                "a switch of '{name}' at step {start} is beyond the time horizon: not applied"
            ));
            return Ok(());
        }
        let mut owner_q = Vec::new();
        let mut owner_rel = Pose::identity();
        let mut joint = Joint::new(spec.kind.clone());
        joint.limits.clone_from(&spec.limits);
        for s in s0..end {
            let c = &mut self.slices[s];
            c.ensure_kinematics();
            let parent = match spec.pre {
                Some(pre) => {
                    let id = c.add_frame(&format!("{name}_origin"), Some(from))?;
                    c.set_rel(id, pre)?;
                    id
                }
                None => from,
            };
            c.set_parent(to, Some(parent), true)?;
            if s == s0 {
                c.set_joint(to, Some(joint.clone()), spec.copy_pose)?;
                if joint.dim() == 0 {
                    c.set_rel(to, Pose::identity())?;
                }
                owner_q = c.frame_joint_state(to);
                owner_rel = c.rel(to)?;
                if spec.copy_pose && spec.kind == JointType::Free {
                    // RAI's q0 of a stable joint: its initial coordinates.
                    joint.q0.clone_from(&owner_q);
                    if let Some(j) = c.frame_mut(to)?.joint.as_mut() {
                        j.q0.clone_from(&owner_q);
                    }
                }
            } else {
                c.set_joint(to, Some(joint.clone()), false)?;
                if joint.dim() > 0 {
                    c.set_joint_state_of(&owner_q, &[to])?;
                } else {
                    c.set_rel(to, owner_rel)?;
                }
            }
            c.ensure_kinematics();
            let list = &mut self.switch_joints[s];
            list.retain(|sj| sj.frame != to.0);
            list.push(SwitchJoint {
                frame: to.0,
                owner: s0,
            });
        }
        self.structure_changed();
        Ok(())
    }
}
