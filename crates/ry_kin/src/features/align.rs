//! `alignXWithDiff`, `alignYWithDiff` (RAI's `F_AlignWithDiff`): a velocity-like feature
//! on two consecutive configurations that asks an axis of frame A (at the earlier one) to
//! point along the displacement of frame B between them — how a straight push keeps the
//! pushed object moving along the pusher's axis.
//!
//! With `v` the axis of A at t − 1 and `d = p_B(t) − p_B(t − 1)`, the value is
//! `d / (ε + |d|) − v` (ε = 1e-4, RAI's regularized normalization), 3 entries. Its
//! Jacobian is exact except where `|d|` is below 1e-3·(ε + |d|), where RAI's
//! stabilized form (the projection without the (ε + |d|)/|d| factor) is used.

use super::common::{cross_cols, jac_p, jac_w, names};
use super::Feature;
use crate::{Config, FrameId, KinError, Result};
use nalgebra::{DMatrix, Matrix3, Vector3};

const EPS: f64 = 1e-4;

/// `F_AlignWithDiff` with the axis `axis` (0: x, 1: y).
#[derive(Debug, Clone)]
pub(super) struct AlignWithDiff {
    pub(super) axis: usize,
    pub(super) frames: Vec<FrameId>,
}

impl Feature for AlignWithDiff {
    fn name(&self, c: &Config) -> String {
        format!("F_AlignWithDiff[{}]", names(c, &self.frames))
    }
    fn dim(&self, _c: &Config) -> usize {
        3
    }
    fn eval(&self, _c: &Config, _y: &mut [f64], _j: &mut DMatrix<f64>) -> Result<()> {
        Err(KinError::Unsupported(
            "alignWithDiff compares two time slices: it needs order 1 in KOMO".into(),
        ))
    }
    fn min_order(&self) -> usize {
        1
    }
    fn eval_tuple(
        &self,
        cs: &[&Config],
        _tau: f64,
        y: &mut [f64],
        js: &mut [DMatrix<f64>],
    ) -> Option<Result<()>> {
        let nb = js.len();
        let (Some(prev), Some(cur)) = (cs.len().checked_sub(2).and_then(|i| cs.get(i)), cs.last()) else {
            return Some(Err(KinError::Unsupported(
                "alignWithDiff needs two configurations".into(),
            )));
        };
        let (a, b) = (self.frames[0], self.frames[1]);
        let mut e = Vector3::zeros();
        e[self.axis] = 1.0;
        let v = prev.world_cached(a).rotation * e;
        let (pb0, pb1) = (
            prev.world_cached(b).translation.vector,
            cur.world_cached(b).translation.vector,
        );
        let d = pb1 - pb0;
        let l = d.norm();
        let u = d / (EPS + l);
        let out = u - v;
        y[..3].copy_from_slice(out.as_slice());
        // ∂u/∂d: (I − ((ε + l)/l)·u uᵀ)/(ε + l), or RAI's stabilized form for tiny d.
        let factor = if l > 1e-3 * (EPS + l) { (EPS + l) / l } else { 1.0 };
        let du: Matrix3<f64> = (Matrix3::identity() - factor * u * u.transpose()) / (EPS + l);
        let apply = |m: &Matrix3<f64>, j: &DMatrix<f64>| -> DMatrix<f64> {
            let mut r = DMatrix::zeros(3, j.ncols());
            for col in 0..j.ncols() {
                let x = m * Vector3::new(j[(0, col)], j[(1, col)], j[(2, col)]);
                r[(0, col)] = x.x;
                r[(1, col)] = x.y;
                r[(2, col)] = x.z;
            }
            r
        };
        if let Some(j1) = js.get_mut(nb - 1) {
            let jp = apply(&du, &jac_p(cur, b, &pb1));
            let cols = jp.ncols().min(j1.ncols());
            let mut blk = j1.view_mut((0, 0), (3, cols));
            blk += jp.view((0, 0), (3, cols));
        }
        if nb >= 2 {
            if let Some(j0) = js.get_mut(nb - 2) {
                // −∂u/∂d·J_B(t−1) − ∂v/∂q, where ∂v/∂q_i = J_ω[:, i] × v.
                let jp = apply(&du, &jac_p(prev, b, &pb0));
                let jv = cross_cols(&jac_w(prev, a), &v);
                let cols = jp.ncols().min(j0.ncols());
                let mut blk = j0.view_mut((0, 0), (3, cols));
                blk -= jp.view((0, 0), (3, cols));
                blk -= jv.view((0, 0), (3, cols));
            }
        }
        Some(Ok(()))
    }
    fn frames(&self) -> &[FrameId] {
        &self.frames
    }
}
