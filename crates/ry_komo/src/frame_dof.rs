//! Frames added to every slice of a KOMO problem, with a joint of their own (RAI's
//! `addFrameDof`), the sub-problem of one phase (`getSubProblem`), and a slice's frame at
//! a phase time (`getFrame`).
//!
//! A frame dof is a new frame below `parent` (or a root) in every slice, prefix included.
//! With an origin pose it first gets a fixed `<name>_origin` frame at that pose (relative
//! to the parent in the initial state) and hangs below it with its joint at zero, so the
//! joint's axes are those of the origin; a frame without joint (`JT.none`, `rigid`) sits
//! at the origin pose directly. The configuration as given (`original`) gets the same
//! frames without the joint, so names resolve to the same indices everywhere and the
//! path's columns (the original joints) do not change.
//!
//! The joint's coordinates are decision variables like a switch joint's (see `switch`):
//! *stable* — one set for the whole path, owned by slice 0 (RAI's mimicking of the first
//! slice; a prefix slice when k > 0, then they sit before block 0 of the decision
//! vector) — or one set per optimized slice (*non-stable*; the prefix copies keep their
//! initial coordinates). Limits follow RAI's `setAutoLimits`: `free` ±0.9·(size of the
//! parent's shape) in translation and ±1.1 on the quaternion, `transXY(Phi)` half the
//! parent box's extent (and ±2π), hinges ±2π; other types have none.
//!
//! A non-stable frame dof is marked in the configuration as given by the attribute
//! `komo_dof: per_slice` on its frame: sub-problems keep exactly those joints active
//! besides the original ones.
//!
//! Frames must be added before any `stableOn`-type switch: those append `_origin` frames
//! to some slices only, after which frame indices would differ between slices.

use crate::komo::{Komo, SwitchJoint};
use crate::KomoError;
use ry_kin::{Config, FrameId, Joint, JointType, Pose, Shape, ShapeKind};

type Result<T> = std::result::Result<T, KomoError>;

/// The attribute that marks a non-stable frame dof in the configuration as given.
const PER_SLICE_KEY: &str = "komo_dof";

/// RAI's `RAI_2PI` as it is defined there (6.283195…, 1e-5 above 2π): hinge and yaw limits.
const RAI_2PI: f64 = 6.283_195_307_179_587;

/// The shape a joint's limits are sized by: the parent's, else the grandparent's (an
/// `_origin` frame has none).
fn sizing_shape(c: &Config, parent: Option<FrameId>) -> Option<&Shape> {
    let p = c.frames().get(parent?.0)?;
    p.shape.as_ref().or_else(|| {
        let gp = p.parent?;
        c.frames().get(gp.0)?.shape.as_ref()
    })
}

/// RAI's `setAutoLimits` for a new frame dof below `parent`.
fn auto_limits(c: &Config, parent: Option<FrameId>, kind: &JointType) -> Vec<f64> {
    let shape = sizing_shape(c, parent).filter(|s| s.kind != ShapeKind::Marker);
    match kind {
        JointType::Free => {
            let size = shape.map_or(0.0, |s| {
                let at = |i: usize| s.size.get(i).copied().unwrap_or(0.0);
                match s.kind {
                    ShapeKind::Sphere => 2.0 * s.size.last().copied().unwrap_or(0.0),
                    ShapeKind::Cylinder | ShapeKind::SsCylinder => at(0) + 2.0 * at(1),
                    _ => s.size.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
                }
            });
            if size > 1e-4 {
                let t = 0.9 * size;
                vec![-t, -t, -t, -1.1, -1.1, -1.1, -1.1, t, t, t, 1.1, 1.1, 1.1, 1.1]
            } else {
                Vec::new()
            }
        }
        JointType::QuatBall => vec![-1.1, -1.1, -1.1, -1.1, 1.1, 1.1, 1.1, 1.1],
        JointType::CircleZ => vec![-1.1, -1.1, 1.1, 1.1],
        JointType::TransXY | JointType::TransXYPhi => match shape {
            Some(s) if s.size.len() >= 2 => {
                let (x, y) = (0.5 * s.size[0], 0.5 * s.size[1]);
                if *kind == JointType::TransXY {
                    vec![-x, -y, x, y]
                } else {
                    vec![-x, -y, -RAI_2PI, x, y, RAI_2PI]
                }
            }
            _ => Vec::new(),
        },
        JointType::Hinge | JointType::HingeX | JointType::HingeY | JointType::HingeZ => {
            vec![-RAI_2PI, RAI_2PI]
        }
        _ => Vec::new(),
    }
}

/// Adds `name` to one configuration, below `<name>_origin` when it has both an origin
/// pose and a joint (`jointed`); the joint itself is set only when given.
fn add_frames(
    c: &mut Config,
    name: &str,
    parent: Option<FrameId>,
    origin_rel: Option<Pose>,
    jointed: bool,
    joint: Option<&Joint>,
) -> Result<FrameId> {
    // A root's pose is its world pose; RAI gives roots the origin as world pose too.
    let place = |c: &mut Config, f: FrameId, rel: Pose| -> Result<()> {
        if parent.is_some() {
            c.set_rel(f, rel)?;
        } else {
            c.set_world(f, rel)?;
        }
        Ok(())
    };
    let f = match origin_rel {
        Some(rel) if jointed => {
            let o = c.add_frame(&format!("{name}_origin"), parent)?;
            place(c, o, rel)?;
            c.add_frame(name, Some(o))?
        }
        Some(rel) => {
            let f = c.add_frame(name, parent)?;
            place(c, f, rel)?;
            f
        }
        None => c.add_frame(name, parent)?,
    };
    c.frame_mut(f)?.shape = Some(Shape::new(ShapeKind::Marker, vec![0.05]));
    if let Some(j) = joint {
        c.set_joint(f, Some(j.clone()), false)?;
    }
    c.ensure_kinematics();
    Ok(f)
}

impl Komo {
    /// RAI's `addFrameDof(name, parent, jointType, stable, ...)`: a frame in every slice
    /// below `parent` (`None`: a root) with a joint of `kind` (`None`: no joint), its
    /// coordinates one set for the whole path (`stable`) or one per slice; `origin` is a
    /// world pose the frame starts at (its relative pose is taken in the initial state).
    /// Returns the new frame's index (the same in every slice). See the module doc.
    ///
    /// # Errors
    /// An existing name, an unknown parent, or a call after a switch that added frames to
    /// some slices only.
    pub fn add_frame_dof(
        &mut self,
        name: &str,
        parent: Option<&str>,
        kind: Option<JointType>,
        stable: bool,
        origin: Option<Pose>,
    ) -> Result<FrameId> {
        if self.original.find(name).is_some() {
            return Err(KomoError::Invalid(format!(
                "addFrameDof: a frame '{name}' exists already"
            )));
        }
        let count = self.original.frame_count();
        if let Some(s) = self.slices.iter().position(|c| c.frame_count() != count) {
            return Err(KomoError::Invalid(format!(
                "addFrameDof('{name}'): slice {} has frames that a mode switch added (stableOn and kin); add frame dofs before such switches",
                s as i64 - self.k_order as i64
            )));
        }
        let parent_id = match parent.filter(|p| !p.is_empty()) {
            Some(p) => Some(self.original.get(p)?),
            None => None,
        };
        let kind = kind.filter(|k| !matches!(k, JointType::None));
        let origin_rel = match origin {
            None => None,
            Some(world) => {
                let base = match (parent_id, self.slices.first_mut()) {
                    (Some(p), Some(c)) => c.world(p)?,
                    _ => Pose::identity(),
                };
                Some(base.inv_mul(&world))
            }
        };
        let joint = match &kind {
            Some(k) if k.dim() > 0 || *k == JointType::Rigid => {
                let mut j = Joint::new(k.clone());
                // The limits are sized on the configuration, where the origin frame exists.
                j.limits = auto_limits(&self.original, parent_id, k);
                Some(j)
            }
            _ => None,
        };
        let jointed = joint.as_ref().is_some_and(|j| j.dim() > 0);
        // The configuration as given only names the frames: its joint vector is unchanged.
        let id = add_frames(&mut self.original, name, parent_id, origin_rel, jointed, None)?;
        if jointed && !stable {
            self.original
                .frame_mut(id)?
                .attributes
                .set(PER_SLICE_KEY, ry_graph::Value::String("per_slice".into()));
        }
        let dim = joint.as_ref().map_or(0, Joint::dim);
        for s in 0..self.slices.len() {
            let f = add_frames(
                &mut self.slices[s],
                name,
                parent_id,
                origin_rel,
                jointed,
                joint.as_ref(),
            )?;
            if f != id {
                return Err(KomoError::Invalid(format!(
                    "addFrameDof('{name}'): frame indices of the slices and the configuration disagree"
                )));
            }
            if dim > 0 {
                let owner = if stable { 0 } else { s };
                self.switch_joints[s].push(SwitchJoint { frame: f.0, owner });
            }
        }
        self.structure_changed();
        Ok(id)
    }

    /// RAI's `getSubProblem(phase)` (one slice per phase): the configuration of the
    /// slice before `phase` (the initial one for phase 0) with the joints that move
    /// between two waypoints active — the original joints and the non-stable frame dofs
    /// (phase 0: the original joints only) — and those joints' coordinates in that slice
    /// (q0) and in slice `phase` (q1).
    ///
    /// # Errors
    /// More than one slice per phase, or a phase beyond the path.
    pub fn sub_problem(&mut self, phase: usize) -> Result<(Config, Vec<f64>, Vec<f64>)> {
        if self.slices_per_phase() != 1 {
            return Err(KomoError::Invalid(format!(
                "getSubProblem needs one slice per phase (a waypoint problem), this one has {}",
                self.slices_per_phase()
            )));
        }
        if phase >= self.t() {
            return Err(KomoError::Invalid(format!(
                "getSubProblem({phase}): the problem has phases 0 … {}",
                self.t().saturating_sub(1)
            )));
        }
        let before = phase as i64 - 1;
        if before + (self.k_order as i64) < 0 {
            return Err(KomoError::Invalid(format!(
                "getSubProblem({phase}) needs the slice before the phase; with kOrder 0 only phases ≥ 1 have one"
            )));
        }
        let mut c = self.slice(before)?.clone();
        let originals = &self.original.layout().active;
        let keep: Vec<String> = c
            .layout()
            .active
            .iter()
            .filter(|&&i| originals.contains(&i) || (phase > 0 && self.per_slice_dof(i)))
            .map(|&i| c.frames()[i].name.clone())
            .collect();
        c.select_joints(&keep, false)?;
        c.ensure_kinematics();
        let q0 = c.joint_state();
        let next = self.slice(phase as i64)?;
        let mut q1 = Vec::with_capacity(q0.len());
        for &i in &c.layout().active {
            q1.extend(next.frame_joint_state(FrameId(i)));
        }
        Ok((c, q0, q1))
    }

    /// Whether frame `f` carries a non-stable frame dof (its own coordinates in every
    /// slice), by the mark `add_frame_dof` leaves on the configuration as given.
    fn per_slice_dof(&self, f: usize) -> bool {
        self.original
            .frames()
            .get(f)
            .is_some_and(|fr| fr.attributes.get(PER_SLICE_KEY).is_some())
    }

    /// The slice index (into all k + T slices) that RAI's `getFrame(name, phaseTime)`
    /// reads: step(phaseTime) + k.
    ///
    /// # Errors
    /// A time whose step lies before the first slice.
    pub fn slice_at_time(&self, time: f64) -> Result<i64> {
        let t = self.step_of(time).min(self.t() as i64 - 1);
        if t + (self.k_order as i64) < 0 {
            return Err(KomoError::Invalid(format!(
                "getFrame at phase time {time}: step {t} is before the first slice (kOrder {})",
                self.k_order
            )));
        }
        Ok(t)
    }
}
