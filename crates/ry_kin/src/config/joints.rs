//! Joints and the joint vector q: setting joints, reading and writing q (all, or some
//! joints), joint names and limits, selecting the active joints.

use super::{Config, FrameId};
use crate::joint::{write_axis_rotation, Joint};
use crate::transform::{sin_cos, sin_cos_pair};
use crate::{check_vector, KinError, Result};

impl Config {
    /// Sets (or removes, with `None`) the joint of a frame. The coordinates start at the
    /// joint's `q0` unless `keep_pose` asks to derive them from the current relative pose.
    ///
    /// # Errors
    /// A joint on a root frame.
    pub fn set_joint(&mut self, id: FrameId, joint: Option<Joint>, keep_pose: bool) -> Result<()> {
        self.frame(id)?;
        if let Some(j) = &joint {
            if self.frames[id.0].parent.is_none() && j.dim() > 0 {
                return Err(KinError::Invalid {
                    frame: self.frames[id.0].name.clone(),
                    message: "a joint needs a parent frame".into(),
                });
            }
            if let Err(message) = j.check() {
                return Err(KinError::InvalidArgument {
                    frame: self.frames[id.0].name.clone(),
                    message,
                });
            }
        }
        let rel = self.state.rel[id.0];
        self.state.q[id.0] = match &joint {
            Some(j) if keep_pose => j.coordinates_from_pose(&rel, &j.q0),
            Some(j) => j.q0.clone(),
            None => Vec::new(),
        };
        self.frames_mut()[id.0].joint = joint;
        self.update_joint_rel(id.0);
        self.structure_changed();
        Ok(())
    }

    /// Recomputes the relative pose of a joint frame from its coordinates (mimics copy).
    pub(crate) fn update_joint_rel(&mut self, i: usize) {
        let Some(j) = &self.frames[i].joint else { return };
        if j.dim() == 0 {
            return;
        }
        if let Some(src) = j.mimic {
            if src.0 != i && src.0 < self.state.q.len() {
                let src_scale = self
                    .frames
                    .get(src.0)
                    .and_then(|f| f.joint.as_ref())
                    .map_or(1.0, |s| s.scale);
                let (qs, qi) = if src.0 < i {
                    let (a, b) = self.state.q.split_at_mut(i);
                    (&a[src.0], &mut b[0])
                } else {
                    let (a, b) = self.state.q.split_at_mut(src.0);
                    (&b[0], &mut a[i])
                };
                self.state.rel[i] = j.transform_scaled(qs, j.scale * src_scale);
                qi.clone_from(qs);
            }
        } else {
            self.state.rel[i] = j.transform(&self.state.q[i]);
        }
        self.state.invalidate();
    }

    /// After the relative pose of a frame was set directly: re-derive its joint
    /// coordinates (RAI keeps the pose as set until the next joint-state change).
    pub(crate) fn sync_joint_from_rel(&mut self, i: usize) {
        if let Some(j) = &self.frames[i].joint {
            if j.dim() > 0 && j.mimic.is_none() {
                self.state.q[i] = j.coordinates_from_pose(&self.state.rel[i], &self.state.q[i]);
            }
        }
    }

    fn update_mimics(&mut self) {
        for k in 0..self.layout.mimics.len() {
            let i = self.layout.mimics[k];
            self.update_joint_rel(i);
        }
    }

    /// The joint dimension n.
    #[must_use]
    pub fn joint_dim(&self) -> usize {
        self.layout.n
    }

    /// The joint vector q.
    #[must_use]
    pub fn joint_state(&self) -> Vec<f64> {
        let mut q = Vec::with_capacity(self.layout.n);
        for &i in &self.layout.active {
            q.extend_from_slice(&self.state.q[i]);
        }
        q
    }

    /// Sets the joint vector q.
    ///
    /// # Errors
    /// Wrong length, or a non-finite entry.
    pub fn set_joint_state(&mut self, q: &[f64]) -> Result<()> {
        check_vector("joint state", q, self.layout.n)?;
        let mut k = 0;
        // `active` holds no mimics, so each relative pose is the joint's own transform
        // (the general `update_joint_rel` also handles mimics; those follow below). Axis
        // hinges go through `sin_cos_pair` two at a time: their sin/cos dominate here.
        let mut pending: Option<(usize, usize, f64)> = None;
        for &i in &self.layout.active {
            let qi = &mut self.state.q[i];
            let d = qi.len();
            // 1-dof joints by plain assignment (copy_from_slice calls memcpy).
            match (qi.as_mut_slice(), q.get(k..k + d)) {
                ([x], Some([v])) => *x = *v,
                (qi, Some(src)) => qi.copy_from_slice(src),
                (_, None) => {}
            }
            k += d;
            let Some(j) = &self.frames[i].joint else { continue };
            match j.coordinate_hinge_axis() {
                Some(axis) => {
                    let half = 0.5 * self.state.q[i].first().copied().unwrap_or(0.0) * j.scale;
                    match pending.take() {
                        None => pending = Some((i, axis, half)),
                        Some((i0, axis0, half0)) => {
                            let [(s0, c0), (s1, c1)] = sin_cos_pair(half0, half);
                            write_axis_rotation(&mut self.state.rel[i0], axis0, s0, c0);
                            write_axis_rotation(&mut self.state.rel[i], axis, s1, c1);
                        }
                    }
                }
                None => self.state.rel[i] = j.transform(&self.state.q[i]),
            }
        }
        if let Some((i0, axis0, half0)) = pending {
            let (s0, c0) = sin_cos(half0);
            write_axis_rotation(&mut self.state.rel[i0], axis0, s0, c0);
        }
        // Only mimics of active joints can have changed.
        for k in 0..self.layout.mimics.len() {
            let i = self.layout.mimics[k];
            if self.layout.q_index.get(i).is_some_and(Option::is_some) {
                self.update_joint_rel(i);
            }
        }
        self.state.invalidate();
        Ok(())
    }

    /// Sets the coordinates of the listed joint frames (active or not), in list order.
    ///
    /// # Errors
    /// A listed frame without a joint, or a wrong total length.
    pub fn set_joint_state_of(&mut self, q: &[f64], joints: &[FrameId]) -> Result<()> {
        let mut total = 0;
        for &id in joints {
            let f = self.frame(id)?;
            match &f.joint {
                Some(j) if j.dim() > 0 => total += j.dim(),
                _ => {
                    return Err(KinError::Invalid {
                        frame: f.name.clone(),
                        message: "is not a joint".into(),
                    });
                }
            }
        }
        check_vector("joint state", q, total)?;
        let mut k = 0;
        for &id in joints {
            let i = match self.frames[id.0].joint.as_ref().and_then(|j| j.mimic) {
                Some(src) => src.0,
                None => id.0,
            };
            let d = self.state.q[i].len();
            self.state.q[i].copy_from_slice(&q[k..k + d]);
            k += d;
            self.update_joint_rel(i);
        }
        self.update_mimics();
        Ok(())
    }

    /// Joint names as RAI's `getJointNames`: active joints including mimics, multi-dof
    /// joints expanded to `name:0`, `name:1`, ...
    #[must_use]
    pub fn joint_names(&self) -> Vec<String> {
        let mut names = Vec::new();
        for &i in &self.layout.active_with_mimics {
            let f = &self.frames[i];
            let d = f.joint.as_ref().map_or(0, Joint::dim);
            if d == 1 {
                names.push(f.name.clone());
            } else {
                names.extend((0..d).map(|k| format!("{}:{k}", f.name)));
            }
        }
        names
    }

    /// Lower and upper limits of q (`lo = 0, hi = −1` where a joint has none).
    #[must_use]
    pub fn joint_limits(&self) -> (Vec<f64>, Vec<f64>) {
        let mut lo = Vec::with_capacity(self.layout.n);
        let mut hi = Vec::with_capacity(self.layout.n);
        for &i in &self.layout.active {
            if let Some(j) = &self.frames[i].joint {
                for k in 0..j.dim() {
                    let (l, h) = j.limit(k).unwrap_or((0.0, -1.0));
                    lo.push(l);
                    hi.push(h);
                }
            }
        }
        (lo, hi)
    }

    /// Sets the standard deviation of `setRandom`'s noise on this frame's joint.
    ///
    /// # Errors
    /// [`KinError::Invalid`] without a joint; [`KinError::InvalidArgument`] for a negative
    /// or non-finite value.
    pub fn set_joint_sample_sdv(&mut self, id: FrameId, sdv: f64) -> Result<()> {
        let f = self.frame(id)?;
        if f.joint.as_ref().is_none_or(|j| j.dim() == 0) {
            return Err(KinError::Invalid {
                frame: f.name.clone(),
                message: "setJointSampleStdDev needs a joint (with coordinates)".into(),
            });
        }
        if !(sdv.is_finite() && sdv >= 0.0) {
            return Err(KinError::InvalidArgument {
                frame: f.name.clone(),
                message: format!("the sample standard deviation must be finite and >= 0, given {sdv}"),
            });
        }
        if let Some(j) = self.frames_mut()[id.0].joint.as_mut() {
            j.sample_sdv = sdv;
        }
        Ok(())
    }

    /// The `setRandom` standard deviation of each entry of q.
    #[must_use]
    pub fn joint_sample_sdvs(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.layout.n);
        for &i in &self.layout.active {
            if let Some(j) = &self.frames[i].joint {
                out.extend(std::iter::repeat_n(j.sample_sdv, j.dim()));
            }
        }
        out
    }

    /// Redefines the active joints: exactly the listed ones, or with `not_those` all but
    /// the listed ones.
    ///
    /// # Errors
    /// A listed name that is not a frame.
    pub fn select_joints(&mut self, names: &[String], not_those: bool) -> Result<()> {
        let mut listed = vec![false; self.frames.len()];
        for n in names {
            listed[self.get(n)?.0] = true;
        }
        for (i, f) in self.frames_mut().iter_mut().enumerate() {
            if let Some(j) = &mut f.joint {
                j.active = listed[i] != not_those;
            }
        }
        self.structure_changed();
        Ok(())
    }
}
