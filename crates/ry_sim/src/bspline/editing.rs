//! Editing a running path: appending points after the end, overwriting the spline from a
//! cut time on (RAI's `append` and `overwriteSmooth`).

use super::{check_times, rows_of, BSpline};
use crate::error::{Result, SimError};

impl BSpline {
    /// Appends points at times relative to the current end (RAI's `append`). Without
    /// `inside` the current end point stays a point of the spline, passed with zero
    /// velocity (the spline before it is unchanged); with `inside` the end's duplicate knot
    /// and control points are removed, so the spline blends through the old end smoothly.
    ///
    /// # Errors
    /// A spline that is not set, a different dimension, times that decrease or are
    /// negative.
    pub fn append(&mut self, points: &[f64], dim: usize, times_rel: &[f64], inside: bool) -> Result<()> {
        self.ensure_set("BSpline.append")?;
        let k = rows_of("BSpline.append", points, dim)?;
        if dim != self.dim {
            return Err(SimError::invalid(
                "BSpline.append",
                format!("points of dimension {dim}, the spline has {}", self.dim),
            ));
        }
        if times_rel.len() != k {
            return Err(SimError::invalid(
                "BSpline.append",
                format!("{k} points but {} times", times_rel.len()),
            ));
        }
        check_times("BSpline.append", times_rel)?;
        if times_rel.first().is_some_and(|&t| t < 0.0) {
            return Err(SimError::invalid("BSpline.append", "relative times must be ≥ 0"));
        }
        let p = self.degree;
        let pad = self.pad();
        let t_last = self.end();
        let mult = self.knots.iter().rev().take_while(|&&x| x == t_last).count();
        let keep = match (p % 2 == 1, inside) {
            (true, false) => pad + 1,
            (true, true) => 1,
            (false, false) => pad,
            (false, true) => 0,
        };
        let mut knots = self.knots.clone();
        knots.truncate(knots.len() - mult.saturating_sub(keep));
        let abs: Vec<f64> = times_rel.iter().map(|t| t_last + t).collect();
        let t_end = abs.last().copied().unwrap_or(t_last);
        if p % 2 == 1 {
            knots.extend_from_slice(&abs);
            knots.extend(std::iter::repeat_n(t_end, p));
        } else {
            let start = if inside {
                knots.last().copied().unwrap_or(t_last)
            } else {
                t_last
            };
            let mut prev = start;
            for &t in &abs {
                knots.push(0.5 * (prev + t));
                prev = t;
            }
            knots.extend(std::iter::repeat_n(t_end, p + 1));
        }
        let mut ctrl = self.ctrl.clone();
        if inside {
            ctrl.truncate(ctrl.len().saturating_sub(pad * dim));
        }
        ctrl.extend_from_slice(points);
        let last = &points[points.len() - dim..];
        for _ in 0..pad {
            ctrl.extend_from_slice(last);
        }
        if knots.len() != ctrl.len() / dim + p + 1 {
            return Err(SimError::invalid(
                "BSpline.append",
                format!(
                    "the spline's end is not clamped ({} knots, {} control points)",
                    knots.len(),
                    ctrl.len() / dim
                ),
            ));
        }
        self.knots = knots;
        self.ctrl = ctrl;
        Ok(())
    }

    /// Replaces the spline from `t_cut` on: it starts with the position and velocity the
    /// current spline has at `t_cut` and passes the points at `t_cut + times_rel` (RAI's
    /// `overwriteSmooth`).
    ///
    /// # Errors
    /// A spline that is not set, a different dimension, decreasing times.
    pub fn overwrite_smooth(
        &mut self,
        points: &[f64],
        dim: usize,
        times_rel: &[f64],
        t_cut: f64,
    ) -> Result<()> {
        self.ensure_set("BSpline.overwriteSmooth")?;
        let k = rows_of("BSpline.overwriteSmooth", points, dim)?;
        if dim != self.dim {
            return Err(SimError::invalid(
                "BSpline.overwriteSmooth",
                format!("points of dimension {dim}, the spline has {}", self.dim),
            ));
        }
        if times_rel.len() != k {
            return Err(SimError::invalid(
                "BSpline.overwriteSmooth",
                format!("{k} points but {} times", times_rel.len()),
            ));
        }
        if !t_cut.is_finite() {
            return Err(SimError::invalid(
                "BSpline.overwriteSmooth",
                "time_cut must be finite",
            ));
        }
        let x = self.eval(t_cut, 0)?;
        let v = self.eval(t_cut, 1)?;
        let mut all = x;
        all.extend_from_slice(points);
        let mut times = Vec::with_capacity(k + 1);
        times.push(t_cut);
        times.extend(times_rel.iter().map(|t| t_cut + t));
        let degree = self.degree;
        self.set(degree, &all, dim, &times, Some(&v), None)?;
        Ok(())
    }
}
