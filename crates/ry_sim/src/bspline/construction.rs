//! Setting a spline by RAI's rule: the knots from the times, the control points with the
//! end points repeated, and the velocities at the ends.

use super::{check_degree, check_times, check_vel, rows_of, BSpline};
use crate::error::{Result, SimError};

/// RAI's knot vector for points at `times` (see the module doc).
fn knots_from_times(degree: usize, times: &[f64]) -> Vec<f64> {
    let (Some(&first), Some(&last)) = (times.first(), times.last()) else {
        return Vec::new();
    };
    let mut knots = Vec::with_capacity(times.len() + 2 * degree + 2);
    if degree % 2 == 1 {
        knots.extend(std::iter::repeat_n(first, degree));
        knots.extend_from_slice(times);
        knots.extend(std::iter::repeat_n(last, degree));
    } else {
        knots.extend(std::iter::repeat_n(first, degree + 1));
        knots.extend(times.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        knots.extend(std::iter::repeat_n(last, degree + 1));
    }
    knots
}

impl BSpline {
    /// Sets the spline from K points (row-major `K × dim`) at K non-decreasing times, by
    /// RAI's rule; `start_vel`/`end_vel` (degree ≥ 2, K ≥ 2) move the second and the
    /// second-to-last control point so that the spline starts/ends with that velocity.
    ///
    /// # Errors
    /// Shapes that do not fit, non-finite values, decreasing times.
    pub fn set(
        &mut self,
        degree: usize,
        points: &[f64],
        dim: usize,
        times: &[f64],
        start_vel: Option<&[f64]>,
        end_vel: Option<&[f64]>,
    ) -> Result<&mut Self> {
        let k = rows_of("BSpline.set", points, dim)?;
        if times.len() != k {
            return Err(SimError::invalid(
                "BSpline.set",
                format!("{k} points but {} times", times.len()),
            ));
        }
        check_times("BSpline.set", times)?;
        check_degree("BSpline.set", degree)?;
        let mut next = BSpline {
            degree,
            knots: knots_from_times(degree, times),
            ctrl: Vec::new(),
            dim: 0,
        };
        next.fill_ctrl(points, dim, true, true)?;
        next.set_boundary_velocities(start_vel, end_vel, k)?;
        *self = next;
        Ok(self)
    }

    /// Sets degree and knots from times (RAI's `setKnots`); control points must be set
    /// after, with [`BSpline::set_ctrl_points`].
    ///
    /// # Errors
    /// An empty, non-finite or decreasing time vector.
    pub fn set_knots(&mut self, degree: usize, times: &[f64]) -> Result<()> {
        if times.is_empty() {
            return Err(SimError::invalid("BSpline.setKnots", "times must not be empty"));
        }
        check_times("BSpline.setKnots", times)?;
        check_degree("BSpline.setKnots", degree)?;
        self.degree = degree;
        self.knots = knots_from_times(degree, times);
        self.ctrl.clear();
        self.dim = 0;
        Ok(())
    }

    /// Sets the control points, adding the boundary duplicates of RAI's rule when asked;
    /// their number must fit the knots.
    ///
    /// # Errors
    /// No knots yet, or a number of points that does not fit them.
    pub fn set_ctrl_points(
        &mut self,
        points: &[f64],
        dim: usize,
        add_start_duplicates: bool,
        add_end_duplicates: bool,
        start_vel: Option<&[f64]>,
        end_vel: Option<&[f64]>,
    ) -> Result<()> {
        if self.knots.is_empty() {
            return Err(SimError::invalid(
                "BSpline.setCtrlPoints",
                "set the knots first (setKnots)",
            ));
        }
        let k = rows_of("BSpline.setCtrlPoints", points, dim)?;
        let mut next = self.clone();
        next.fill_ctrl(points, dim, add_start_duplicates, add_end_duplicates)?;
        next.set_boundary_velocities(start_vel, end_vel, k)?;
        *self = next;
        Ok(())
    }

    fn fill_ctrl(&mut self, points: &[f64], dim: usize, add_start: bool, add_end: bool) -> Result<()> {
        let pad = self.pad();
        let first = points.get(..dim).unwrap_or_default();
        let last = points.get(points.len().saturating_sub(dim)..).unwrap_or_default();
        let mut ctrl = Vec::with_capacity(points.len() + 2 * pad * dim);
        if add_start {
            for _ in 0..pad {
                ctrl.extend_from_slice(first);
            }
        }
        ctrl.extend_from_slice(points);
        if add_end {
            for _ in 0..pad {
                ctrl.extend_from_slice(last);
            }
        }
        let count = ctrl.len() / dim;
        let expected = self.knots.len().saturating_sub(self.degree + 1);
        if count != expected {
            return Err(SimError::invalid(
                "BSpline.setCtrlPoints",
                format!(
                    "{count} control points do not fit {} knots of degree {} (expected {expected})",
                    self.knots.len(),
                    self.degree
                ),
            ));
        }
        self.ctrl = ctrl;
        self.dim = dim;
        Ok(())
    }

    /// The derivative of a clamped spline at its start is `degree·(c1 − c0)/(k[degree+1] − k[1])`
    /// (and symmetrically at its end): solving for c1 (c_{n−2}) sets the velocity.
    fn set_boundary_velocities(
        &mut self,
        start_vel: Option<&[f64]>,
        end_vel: Option<&[f64]>,
        k: usize,
    ) -> Result<()> {
        let (p, dim) = (self.degree, self.dim);
        let start_vel = start_vel.filter(|v| !v.is_empty());
        let end_vel = end_vel.filter(|v| !v.is_empty());
        if p < 2 || k < 2 || (start_vel.is_none() && end_vel.is_none()) {
            return Ok(());
        }
        let m = self.knots.len();
        let n = self.ctrl_count();
        if let Some(v) = start_vel {
            check_vel("startVel", v, dim)?;
            let span = self.knots[p + 1] - self.knots[1];
            let (first, rest) = self.ctrl.split_at_mut(dim);
            for ((c1, c0), vc) in rest.iter_mut().zip(first.iter()).zip(v) {
                *c1 = c0 + vc * span / p as f64;
            }
        }
        if let Some(v) = end_vel {
            check_vel("endVel", v, dim)?;
            let span = self.knots[m - 2] - self.knots[m - p - 2];
            let (head, last) = self.ctrl.split_at_mut((n - 1) * dim);
            for ((c1, c0), vc) in head[(n - 2) * dim..].iter_mut().zip(last.iter()).zip(v) {
                *c1 = c0 - vc * span / p as f64;
            }
        }
        Ok(())
    }
}
