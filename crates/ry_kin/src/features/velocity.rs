//! The velocity family ([`VelocityFeature`]): `angularVel` and `linangVel`, features of
//! order 1 on two consecutive configurations.

use super::common::{jac_p, jac_quat, jac_w, names, quat_of};
use super::Feature;
use crate::config::{Config, FrameId};
use crate::{KinError, Result};
use nalgebra::{DMatrix, Quaternion};

/// `angularVel` (order 1) and `linangVel`: velocities across two configurations.
#[derive(Debug, Clone)]
pub struct VelocityFeature {
    pub(super) linear_too: bool,
    pub(super) frames: Vec<FrameId>,
}

impl Feature for VelocityFeature {
    fn name(&self, c: &Config) -> String {
        format!(
            "F_{}[{}]",
            if self.linear_too {
                "LinAngVel"
            } else {
                "AngularVel"
            },
            names(c, &self.frames)
        )
    }
    fn dim(&self, _c: &Config) -> usize {
        if self.linear_too {
            6
        } else {
            3
        }
    }
    fn eval(&self, _c: &Config, _y: &mut [f64], _j: &mut DMatrix<f64>) -> Result<()> {
        Err(KinError::Unsupported(format!(
            "{} is a velocity: it needs order 1 in KOMO (it has no value on one configuration)",
            if self.linear_too {
                "linangVel"
            } else {
                "angularVel"
            }
        )))
    }
    fn min_order(&self) -> usize {
        1
    }
    fn eval_tuple(
        &self,
        cs: &[&Config],
        tau: f64,
        y: &mut [f64],
        js: &mut [DMatrix<f64>],
    ) -> Option<Result<()>> {
        let (Some(prev), Some(cur)) = (cs.len().checked_sub(2).and_then(|i| cs.get(i)), cs.last()) else {
            return Some(Err(KinError::Unsupported(
                "a velocity needs two configurations".into(),
            )));
        };
        let a = self.frames[0];
        let q0 = quat_of(prev, a);
        let mut q1 = quat_of(cur, a);
        let mut flip = 1.0;
        if q0.coords.dot(&q1.coords) < 0.0 {
            q1 = -q1;
            flip = -1.0;
        }
        // w = 2·vec((q1 − q0) ⊗ conj(q0)) / τ
        let w = (q1 - q0) * q0.conjugate() * (2.0 / tau);
        let off = if self.linear_too { 3 } else { 0 };
        y[off] = w.i;
        y[off + 1] = w.j;
        y[off + 2] = w.k;
        let nb = js.len();
        // d/dq1: 2/τ·vec(dq1 ⊗ conj(q0)); d/dq0: 2/τ·vec(−dq0 ⊗ conj(q0) + (q1 − q0) ⊗ conj(dq0)).
        let jq1 = jac_quat(&jac_w(cur, a), &quat_of(cur, a)) * flip;
        let jq0 = jac_quat(&jac_w(prev, a), &q0);
        if let Some(j1) = js.get_mut(nb - 1) {
            for i in 0..jq1.ncols().min(j1.ncols()) {
                let d = Quaternion::new(jq1[(0, i)], jq1[(1, i)], jq1[(2, i)], jq1[(3, i)])
                    * q0.conjugate()
                    * (2.0 / tau);
                j1[(off, i)] += d.i;
                j1[(off + 1, i)] += d.j;
                j1[(off + 2, i)] += d.k;
            }
        }
        if nb >= 2 {
            if let Some(j0) = js.get_mut(nb - 2) {
                for i in 0..jq0.ncols().min(j0.ncols()) {
                    let dq0 = Quaternion::new(jq0[(0, i)], jq0[(1, i)], jq0[(2, i)], jq0[(3, i)]);
                    let d = (-dq0 * q0.conjugate() + (q1 - q0) * dq0.conjugate()) * (2.0 / tau);
                    j0[(off, i)] += d.i;
                    j0[(off + 1, i)] += d.j;
                    j0[(off + 2, i)] += d.k;
                }
            }
        }
        if self.linear_too {
            let p1 = cur.world_cached(a).translation.vector;
            let p0 = prev.world_cached(a).translation.vector;
            let v = (p1 - p0) / tau;
            y[..3].copy_from_slice(v.as_slice());
            if let Some(j1) = js.get_mut(nb - 1) {
                let jp = jac_p(cur, a, &p1) / tau;
                let cols = jp.ncols().min(j1.ncols());
                let mut blk = j1.view_mut((0, 0), (3, cols));
                blk += jp.view((0, 0), (3, cols));
            }
            if nb >= 2 {
                if let Some(j0) = js.get_mut(nb - 2) {
                    let jp = jac_p(prev, a, &p0) / tau;
                    let cols = jp.ncols().min(j0.ncols());
                    let mut blk = j0.view_mut((0, 0), (3, cols));
                    blk -= jp.view((0, 0), (3, cols));
                }
            }
        }
        Some(Ok(()))
    }
    fn frames(&self) -> &[FrameId] {
        &self.frames
    }
}
