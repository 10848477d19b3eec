//! The joint family: [`JointStateFeature`] (`qItself`, `jointState`),
//! [`JointLimitsFeature`] (`jointLimits`) and [`QuaternionNormsFeature`]
//! (`qQuaternionNorms`).

use super::Feature;
use crate::config::{Config, FrameId};
use crate::Result;
use nalgebra::DMatrix;

/// `qItself` / `jointState`: the coordinates of all (or the listed) joints.
#[derive(Debug, Clone)]
pub struct JointStateFeature {
    pub(super) frames: Vec<FrameId>,
}

impl JointStateFeature {
    /// (frame, first column or None for inactive joints, dim) of every selected joint.
    fn joints(&self, c: &Config) -> Vec<(usize, Option<usize>, usize)> {
        let list: Vec<usize> = if self.frames.is_empty() {
            c.layout().active_with_mimics.clone()
        } else {
            self.frames.iter().map(|f| f.0).collect()
        };
        list.into_iter()
            .filter_map(|i| {
                let d = c.frames().get(i)?.joint.as_ref()?.dim();
                Some((i, c.layout().q_index.get(i).copied().flatten(), d))
            })
            .collect()
    }
}

impl Feature for JointStateFeature {
    fn name(&self, c: &Config) -> String {
        format!("F_qItself[#{}]", self.dim(c))
    }
    fn dim(&self, c: &Config) -> usize {
        self.joints(c).iter().map(|(_, _, d)| d).sum()
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        let mut row = 0;
        for (i, col, d) in self.joints(c) {
            let q = c.frame_joint_state(FrameId(i));
            let scale =
                c.frames()[i]
                    .joint
                    .as_ref()
                    .map_or(1.0, |jt| if jt.mimic.is_some() { jt.scale } else { 1.0 });
            for k in 0..d {
                if let Some(v) = y.get_mut(row + k) {
                    *v = q.get(k).copied().unwrap_or(0.0) * scale;
                }
                if let Some(col) = col {
                    if row + k < j.nrows() && col + k < j.ncols() {
                        j[(row + k, col + k)] = scale;
                    }
                }
            }
            row += d;
        }
        Ok(())
    }
    fn frames(&self) -> &[FrameId] {
        &self.frames
    }
}

/// `jointLimits`: (lo − q, q − hi) per limited dof.
#[derive(Debug, Clone)]
pub struct JointLimitsFeature;

/// Per limited dof: (q column, limits, joint scale).
type LimitedDof = (usize, Option<(f64, f64)>, f64);

impl JointLimitsFeature {
    fn dofs(c: &Config) -> Vec<LimitedDof> {
        let mut out = Vec::new();
        for &i in &c.layout().active {
            let Some(jt) = &c.frames()[i].joint else { continue };
            if jt.limits.is_empty() {
                continue;
            }
            let col = c.layout().q_index[i].unwrap_or(0);
            let q = c.frame_joint_state(FrameId(i));
            for k in 0..jt.dim() {
                out.push((
                    col + k,
                    jt.limit(k).filter(|(l, h)| l <= h),
                    q.get(k).copied().unwrap_or(0.0),
                ));
            }
        }
        out
    }
}

impl Feature for JointLimitsFeature {
    fn name(&self, _c: &Config) -> String {
        "F_qLimits".into()
    }
    fn dim(&self, c: &Config) -> usize {
        2 * Self::dofs(c).len()
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        for (k, (col, lim, q)) in Self::dofs(c).into_iter().enumerate() {
            if let Some((lo, hi)) = lim {
                y[2 * k] = lo - q;
                y[2 * k + 1] = q - hi;
                if col < j.ncols() {
                    j[(2 * k, col)] = -1.0;
                    j[(2 * k + 1, col)] = 1.0;
                }
            }
        }
        Ok(())
    }
    fn frames(&self) -> &[FrameId] {
        &[]
    }
}

/// `qQuaternionNorms`: ‖q_rot‖² − 1 per active quaternion joint.
#[derive(Debug, Clone)]
pub struct QuaternionNormsFeature;

impl QuaternionNormsFeature {
    fn joints(c: &Config) -> Vec<(usize, usize)> {
        c.layout()
            .active
            .iter()
            .filter_map(|&i| {
                // RAI counts quatBall and free joints only (verified on 0.4.2).
                let kind = &c.frames()[i].joint.as_ref()?.kind;
                if !matches!(kind, crate::JointType::QuatBall | crate::JointType::Free) {
                    return None;
                }
                Some((i, kind.quaternion_offset()?))
            })
            .collect()
    }
}

impl Feature for QuaternionNormsFeature {
    fn name(&self, _c: &Config) -> String {
        "F_qQuaternionNorms".into()
    }
    fn dim(&self, c: &Config) -> usize {
        Self::joints(c).len()
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        for (r, (i, off)) in Self::joints(c).into_iter().enumerate() {
            let q = c.frame_joint_state(FrameId(i));
            let col = c.layout().q_index[i].unwrap_or(0) + off;
            let quat = q.get(off..off + 4).unwrap_or(&[1.0, 0.0, 0.0, 0.0]);
            y[r] = quat.iter().map(|v| v * v).sum::<f64>() - 1.0;
            for (k, v) in quat.iter().enumerate() {
                if col + k < j.ncols() {
                    j[(r, col + k)] = 2.0 * v;
                }
            }
        }
        Ok(())
    }
    fn frames(&self) -> &[FrameId] {
        &[]
    }
}
