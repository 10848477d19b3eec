//! The decision vector: bounds, reading and writing the path, initializations, and
//! following moved root objects.

use super::{Komo, Result};
use crate::KomoError;
use ry_kin::{Config, FrameId};

impl Komo {
    /// Box bounds of the decision vector (joint limits per slice; lo > hi: none).
    #[must_use]
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let (lo, hi) = self.original.joint_limits();
        let nx = self.x_dim();
        let mut l = Vec::with_capacity(nx);
        let mut h = Vec::with_capacity(nx);
        let push_own = |l: &mut Vec<f64>, h: &mut Vec<f64>, a: usize, b: usize| {
            for &(f, owner, _, d) in self.dofs.own_between(a, b) {
                let j = self
                    .slices
                    .get(owner)
                    .and_then(|c| c.frames().get(f))
                    .and_then(|fr| fr.joint.as_ref());
                for i in 0..d {
                    let (a, b) = j.and_then(|j| j.limit(i)).unwrap_or((0.0, -1.0));
                    l.push(a);
                    h.push(b);
                }
            }
        };
        push_own(&mut l, &mut h, 0, self.dofs.offsets[0]);
        for t in 0..self.steps {
            l.extend_from_slice(&lo);
            h.extend_from_slice(&hi);
            push_own(
                &mut l,
                &mut h,
                self.dofs.offsets[t] + self.n,
                self.dofs.offsets[t + 1],
            );
        }
        (l, h)
    }

    /// The coordinates of the original joints in slice index s (of all k + T).
    pub(crate) fn original_q(&self, s: usize) -> Vec<f64> {
        let c = &self.slices[s];
        let mut q = Vec::with_capacity(self.n);
        for &i in &self.original.layout().active {
            q.extend(c.frame_joint_state(FrameId(i)));
        }
        q
    }

    /// Sets the original joints of slice index s; switch joints keep their coordinates.
    fn set_original_q(&mut self, s: usize, q: &[f64]) -> Result<()> {
        if self.switch_joints[s].is_empty() {
            return Ok(self.slices[s].set_joint_state(q)?);
        }
        let ids: Vec<FrameId> = self
            .original
            .layout()
            .active
            .iter()
            .map(|&i| FrameId(i))
            .collect();
        ry_kin::check_vector("joint state", q, self.n)?;
        Ok(self.slices[s].set_joint_state_of(q, &ids)?)
    }

    /// The decision vector of the current path.
    #[must_use]
    pub fn x(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.x_dim()];
        // Latest slice first, so that a mode's first slice (the owner) writes last.
        for s in (0..self.slices.len()).rev() {
            let map = &self.dofs.cols[s];
            if map.iter().all(Option::is_none) {
                continue;
            }
            let q = self.slices[s].joint_state();
            for (g, v) in map.iter().zip(&q) {
                if let Some(g) = g {
                    x[*g] = *v;
                }
            }
        }
        x
    }

    /// Sets the path from a decision vector.
    ///
    /// # Errors
    /// Wrong length or non-finite values.
    pub fn set_x(&mut self, x: &[f64]) -> Result<()> {
        if x.len() != self.x_dim() {
            return Err(KomoError::Shape {
                what: "decision vector".into(),
                expected: format!("{} = T·n + switch dofs", self.x_dim()),
                given: x.len().to_string(),
            });
        }
        for s in 0..self.slices.len() {
            let map = &self.dofs.cols[s];
            if map.iter().all(Option::is_none) {
                continue;
            }
            let mut q = self.slices[s].joint_state();
            for (g, v) in map.iter().zip(q.iter_mut()) {
                if let Some(g) = g {
                    *v = x[*g];
                }
            }
            self.slices[s].set_joint_state(&q)?;
        }
        Ok(())
    }

    /// The path as T rows of n (the joints of the configuration as given).
    #[must_use]
    pub fn path(&self) -> Vec<Vec<f64>> {
        (0..self.steps)
            .map(|t| self.original_q(self.k_order + t))
            .collect()
    }

    /// The decision variables of each optimized slice: its n original joints, then the
    /// coordinates of the switch joints whose mode starts there (RAI's `getPath_qAll`;
    /// switch joints owned by the prefix are in none of the rows).
    #[must_use]
    pub fn path_all(&self) -> Vec<Vec<f64>> {
        let x = self.x();
        (0..self.steps)
            .map(|t| x[self.dofs.offsets[t]..self.dofs.offsets[t + 1]].to_vec())
            .collect()
    }

    /// Every slice set to q.
    ///
    /// # Errors
    /// q of the wrong length.
    pub fn init_with_constant(&mut self, q: &[f64]) -> Result<()> {
        for t in 0..self.steps {
            self.set_original_q(self.k_order + t, q)?;
        }
        Ok(())
    }

    /// The slices set from a T × n path.
    ///
    /// # Errors
    /// Wrong shape.
    pub fn init_with_path(&mut self, path: &[Vec<f64>]) -> Result<()> {
        if path.len() != self.steps {
            return Err(KomoError::Shape {
                what: "initWithPath".into(),
                expected: format!("{} rows", self.steps),
                given: path.len().to_string(),
            });
        }
        for (t, q) in path.iter().enumerate() {
            self.set_original_q(self.k_order + t, q)?;
        }
        Ok(())
    }

    /// Waypoint i sits at phase time (i + 1)/waypoint_slices_per_phase; the slices up to it
    /// hold it (or interpolate linearly from the previous waypoint, the first from the
    /// initial state); slices after the last waypoint keep it.
    ///
    /// # Errors
    /// Waypoints of the wrong length.
    pub fn init_with_waypoints(
        &mut self,
        waypoints: &[Vec<f64>],
        waypoint_slices_per_phase: usize,
        interpolate: bool,
    ) -> Result<()> {
        let wsp = waypoint_slices_per_phase.max(1) as f64;
        let mut prev_q = self.original_q(self.k_order.saturating_sub(1).min(self.slices.len() - 1));
        let mut prev_step: i64 = -1;
        for (i, w) in waypoints.iter().enumerate() {
            let step = self.step_of((i + 1) as f64 / wsp).min(self.steps as i64 - 1);
            if step <= prev_step {
                continue;
            }
            for s in (prev_step + 1)..=step {
                let q: Vec<f64> = if interpolate {
                    let a = (s - prev_step) as f64 / (step - prev_step) as f64;
                    prev_q.iter().zip(w).map(|(p, q)| p + a * (q - p)).collect()
                } else {
                    w.clone()
                };
                self.set_original_q(self.k_order + s as usize, &q)?;
            }
            prev_q.clone_from(w);
            prev_step = step;
        }
        if let Some(last) = waypoints.last() {
            for s in (prev_step + 1).max(0)..self.steps as i64 {
                self.set_original_q(self.k_order + s as usize, last)?;
            }
        }
        Ok(())
    }

    /// Copies the poses of C's frames that hang rigidly (no joint on the way) below a root
    /// into every slice, prefix included: a moved target or obstacle enters the problem.
    /// In slices where a mode switch has re-parented such a frame under a joint (an
    /// object in a gripper) the slice keeps its own pose.
    ///
    /// # Errors
    /// A configuration whose frames do not match the problem's.
    pub fn update_root_objects(&mut self, c: &mut Config) -> Result<()> {
        if c.frame_count() != self.original.frame_count() {
            return Err(KomoError::Invalid(format!(
                "updateRootObjects: the configuration has {} frames, the KOMO problem {}",
                c.frame_count(),
                self.original.frame_count()
            )));
        }
        c.ensure_kinematics();
        let rigid_below_root = |frames: &[ry_kin::Frame], i: usize| -> bool {
            let mut cur = Some(i);
            while let Some(f) = cur {
                let Some(fr) = frames.get(f) else { return false };
                if fr.joint.as_ref().is_some_and(|j| j.dim() > 0) {
                    return false;
                }
                cur = fr.parent.map(|p| p.0);
            }
            true
        };
        let movers: Vec<usize> = (0..c.frame_count())
            .filter(|&i| rigid_below_root(c.frames(), i))
            .collect();
        for s in &mut self.slices {
            let here: Vec<usize> = movers
                .iter()
                .copied()
                .filter(|&i| rigid_below_root(s.frames(), i))
                .collect();
            for i in here {
                s.set_world(FrameId(i), c.world_cached(FrameId(i)))?;
            }
        }
        Ok(())
    }
}
