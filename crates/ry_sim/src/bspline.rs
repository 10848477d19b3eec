//! B-splines of vectors over time with RAI's construction rule (`ry.BSpline`).
//!
//! `set(degree, points, times)` makes the given points the control points, the first and
//! last repeated `degree / 2` times, and the knots the times clamped at both ends (odd
//! degree: `degree` extra copies of the first and last time) or, for even degree, the
//! midpoints between consecutive times (with `degree + 1` copies of the ends). The spline
//! starts at the first point and ends at the last one with zero velocity; it does not pass
//! through the inner points. Evaluation is Cox–de Boor on the span of `t`.
//!
//! Outside `[begin, end]` a spline stays at its end points; derivatives are 0 for
//! `t < begin` and for `t ≥ end` (as robotic 0.4.2 reports them, which makes a reference
//! that has ended be at rest).

use crate::error::{Result, SimError};

/// A B-spline of `dim`-vectors (RAI's `BSpline`).
#[derive(Debug, Clone, PartialEq)]
pub struct BSpline {
    degree: usize,
    knots: Vec<f64>,
    /// Control points, row-major: `ctrl_count × dim`.
    ctrl: Vec<f64>,
    dim: usize,
}

impl Default for BSpline {
    fn default() -> Self {
        BSpline::new()
    }
}

fn check_finite(what: &str, v: &[f64]) -> Result<()> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(SimError::invalid(
            what,
            format!("value {i} is {} (finite numbers required)", v[i]),
        )),
        None => Ok(()),
    }
}

/// The number of rows of a row-major `K × dim` array, checked.
fn rows_of(what: &str, points: &[f64], dim: usize) -> Result<usize> {
    if dim == 0 || points.is_empty() || !points.len().is_multiple_of(dim) {
        return Err(SimError::invalid(
            what,
            format!(
                "points must be a non-empty K × n array, given {} values for n = {dim}",
                points.len()
            ),
        ));
    }
    check_finite(what, points)?;
    Ok(points.len() / dim)
}

fn check_times(what: &str, times: &[f64]) -> Result<()> {
    check_finite(what, times)?;
    if times.windows(2).any(|w| w[1] < w[0]) {
        return Err(SimError::invalid(what, "times must be non-decreasing"));
    }
    Ok(())
}

/// RAI's knot vector for points at `times` (see the module doc).
/// The highest spline degree accepted. Paths use degrees 1 to 5; the knot vector and
/// every evaluation grow with the degree, so a degree of 10^9 from a caller would take
/// gigabytes and minutes.
pub const MAX_SPLINE_DEGREE: usize = 64;

fn check_degree(what: &str, degree: usize) -> Result<()> {
    if degree > MAX_SPLINE_DEGREE {
        return Err(SimError::invalid(
            what,
            format!("degree {degree} is above the highest supported degree {MAX_SPLINE_DEGREE}"),
        ));
    }
    Ok(())
}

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
    /// An empty spline of degree 3 (RAI: "non-initialized").
    #[must_use]
    pub fn new() -> BSpline {
        BSpline {
            degree: 3,
            knots: Vec::new(),
            ctrl: Vec::new(),
            dim: 0,
        }
    }

    /// A spline from its parts as [`BSpline::degree`], [`BSpline::knots`],
    /// [`BSpline::ctrl_points`] and [`BSpline::dim`] give them (what a pickled spline is
    /// rebuilt from): an empty spline, knots without control points (after `setKnots`),
    /// or knots with the control points that fit them.
    ///
    /// # Errors
    /// Non-finite or decreasing knots, non-finite control points, or control points that
    /// do not fit the knots.
    pub fn from_parts(degree: usize, knots: Vec<f64>, ctrl: Vec<f64>, dim: usize) -> Result<BSpline> {
        check_times("BSpline (rebuilt)", &knots)?;
        check_degree("BSpline (rebuilt)", degree)?;
        check_finite("BSpline (rebuilt)", &ctrl)?;
        let spline = BSpline {
            degree,
            knots,
            ctrl,
            dim,
        };
        let ctrl_ok = if spline.dim == 0 || spline.ctrl.is_empty() {
            spline.ctrl.is_empty()
        } else {
            spline.ctrl.len().is_multiple_of(spline.dim) && spline.is_set()
        };
        if !ctrl_ok {
            return Err(SimError::invalid(
                "BSpline (rebuilt)",
                format!(
                    "{} control point values of dimension {} do not fit {} knots of degree {}",
                    spline.ctrl.len(),
                    spline.dim,
                    spline.knots.len(),
                    spline.degree
                ),
            ));
        }
        Ok(spline)
    }

    /// The degree.
    #[must_use]
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The dimension of the points (0 before control points are set).
    #[must_use]
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The knot vector.
    #[must_use]
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The control points, row-major (`ctrl_count() × dim()`).
    #[must_use]
    pub fn ctrl_points(&self) -> &[f64] {
        &self.ctrl
    }

    /// The number of control points.
    #[must_use]
    pub fn ctrl_count(&self) -> usize {
        self.ctrl.len().checked_div(self.dim).unwrap_or(0)
    }

    /// The first time of the spline (0 when not set).
    #[must_use]
    pub fn begin(&self) -> f64 {
        self.knots.first().copied().unwrap_or(0.0)
    }

    /// The last time of the spline (0 when not set).
    #[must_use]
    pub fn end(&self) -> f64 {
        self.knots.last().copied().unwrap_or(0.0)
    }

    fn pad(&self) -> usize {
        self.degree / 2
    }

    /// Whether knots and control points fit together (the spline can be evaluated).
    #[must_use]
    pub fn is_set(&self) -> bool {
        !self.knots.is_empty() && self.dim > 0 && self.knots.len() == self.ctrl_count() + self.degree + 1
    }

    fn ensure_set(&self, what: &str) -> Result<()> {
        if self.is_set() {
            Ok(())
        } else if self.knots.is_empty() {
            Err(SimError::invalid(what, "the spline is not set"))
        } else {
            Err(SimError::invalid(
                what,
                format!(
                    "{} control points do not fit {} knots of degree {} (expected {})",
                    self.ctrl_count(),
                    self.knots.len(),
                    self.degree,
                    self.knots.len().saturating_sub(self.degree + 1)
                ),
            ))
        }
    }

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

    /// The index of the last knot interval of positive length, if any.
    fn last_nonempty(&self) -> Option<usize> {
        self.knots.windows(2).rposition(|w| w[0] < w[1])
    }

    /// The values (or `derivative`-th derivatives) of all basis functions at a time in
    /// `[begin, end]` (the closed right end belongs to the last non-empty interval).
    fn basis(&self, t: f64, derivative: usize, out: &mut Vec<f64>) {
        let kn = &self.knots;
        let m = kn.len();
        let p = self.degree;
        out.clear();
        out.resize(m.saturating_sub(1), 0.0);
        let Some(last) = self.last_nonempty() else {
            return;
        };
        let span = if t >= kn[last + 1] {
            last
        } else {
            kn.partition_point(|&k| k <= t).saturating_sub(1).min(last)
        };
        out[span] = 1.0;
        let mut next = vec![0.0; out.len()];
        for level in 1..=p {
            let n = m - level - 1;
            let deriv = derivative + level > p;
            next.truncate(n);
            next.iter_mut().for_each(|x| *x = 0.0);
            let lo = span.saturating_sub(level);
            for j in lo..=span.min(n.saturating_sub(1)) {
                let d1 = kn[j + level] - kn[j];
                let d2 = kn[j + level + 1] - kn[j + 1];
                let a1 = if d1 > 0.0 { 1.0 / d1 } else { 0.0 };
                let a2 = if d2 > 0.0 { 1.0 / d2 } else { 0.0 };
                let (b0, b1) = (out[j], out.get(j + 1).copied().unwrap_or(0.0));
                next[j] = if deriv {
                    level as f64 * (b0 * a1 - b1 * a2)
                } else {
                    (t - kn[j]) * a1 * b0 + (kn[j + level + 1] - t) * a2 * b1
                };
            }
            std::mem::swap(out, &mut next);
        }
        out.truncate(m - p - 1);
    }

    /// The spline (or its `derivative`-th derivative) at time `t`, written into `out`
    /// (length `dim`).
    ///
    /// # Errors
    /// A spline that is not set, or `out` of the wrong length.
    pub fn eval_into(&self, t: f64, derivative: usize, out: &mut [f64]) -> Result<()> {
        self.ensure_set("BSpline.eval")?;
        if out.len() != self.dim {
            return Err(SimError::invalid(
                "BSpline.eval",
                format!("output of length {} for dimension {}", out.len(), self.dim),
            ));
        }
        out.iter_mut().for_each(|x| *x = 0.0);
        let (lo, hi) = (self.begin(), self.end());
        if derivative > self.degree || (derivative > 0 && !(t >= lo && t < hi)) || t.is_nan() {
            if t.is_nan() {
                out.iter_mut().for_each(|x| *x = f64::NAN);
            }
            return Ok(());
        }
        if self.last_nonempty().is_none() {
            // all knots equal: a constant spline at its first control point
            out.copy_from_slice(&self.ctrl[..self.dim]);
            return Ok(());
        }
        let mut b = Vec::new();
        self.basis(t.clamp(lo, hi), derivative, &mut b);
        for (j, w) in b.iter().enumerate() {
            if *w != 0.0 {
                let row = &self.ctrl[j * self.dim..(j + 1) * self.dim];
                for (o, c) in out.iter_mut().zip(row) {
                    *o += w * c;
                }
            }
        }
        Ok(())
    }

    /// The spline (or a derivative) at time `t`.
    ///
    /// # Errors
    /// As [`BSpline::eval_into`].
    pub fn eval(&self, t: f64, derivative: usize) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.dim];
        self.eval_into(t, derivative, &mut out)?;
        Ok(out)
    }

    /// The spline (or a derivative) at each time: row-major `times.len() × dim`.
    ///
    /// # Errors
    /// As [`BSpline::eval_into`].
    pub fn eval_many(&self, times: &[f64], derivative: usize) -> Result<Vec<f64>> {
        let mut out = vec![0.0; times.len() * self.dim];
        if self.dim == 0 {
            self.ensure_set("BSpline.eval")?;
        }
        for (t, row) in times.iter().zip(out.chunks_mut(self.dim.max(1))) {
            self.eval_into(*t, derivative, row)?;
        }
        Ok(out)
    }

    /// Position, velocity and acceleration at `t`: row-major `3 × dim` (RAI's `eval3`).
    ///
    /// # Errors
    /// As [`BSpline::eval_into`].
    pub fn eval3(&self, t: f64) -> Result<Vec<f64>> {
        self.ensure_set("BSpline.eval3")?;
        let mut out = vec![0.0; 3 * self.dim];
        for (derivative, row) in out.chunks_mut(self.dim).enumerate() {
            self.eval_into(t, derivative, row)?;
        }
        Ok(out)
    }

    /// The matrix B (row-major `times.len() × cols`) with `eval(times) = B · ctrlPoints`
    /// (RAI's `getBmatrix`). With `merge_start`/`merge_end` the columns of the boundary
    /// duplicates are summed into the column of the point they repeat, so B maps the
    /// points without duplicates (robotic 0.4.2's `startDuplicates`/`endDuplicates`).
    ///
    /// # Errors
    /// No knots.
    pub fn bmatrix(
        &self,
        times: &[f64],
        merge_start: bool,
        merge_end: bool,
    ) -> Result<(usize, usize, Vec<f64>)> {
        if self.knots.is_empty() {
            return Err(SimError::invalid("BSpline.getBmatrix", "the spline is not set"));
        }
        let n = self.knots.len().saturating_sub(self.degree + 1);
        let pad = self.pad();
        let first = if merge_start { pad } else { 0 };
        let last_dup = if merge_end { pad } else { 0 };
        let cols = n.saturating_sub(first + last_dup);
        let (lo, hi) = (self.begin(), self.end());
        let mut out = vec![0.0; times.len() * cols];
        let mut b = Vec::new();
        for (row, &t) in out.chunks_mut(cols.max(1)).zip(times) {
            if self.last_nonempty().is_none() {
                if let Some(x) = row.first_mut() {
                    *x = 1.0;
                }
                continue;
            }
            self.basis(t.clamp(lo, hi), 0, &mut b);
            for (j, w) in b.iter().enumerate() {
                let c = j.saturating_sub(first).min(cols.saturating_sub(1));
                if let Some(x) = row.get_mut(c) {
                    *x += w;
                }
            }
        }
        Ok((times.len(), cols, out))
    }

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

fn check_vel(what: &str, v: &[f64], dim: usize) -> Result<()> {
    if v.len() != dim {
        return Err(SimError::invalid(
            what,
            format!("expected {dim} values, given {}", v.len()),
        ));
    }
    check_finite(what, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_parts_gives_back_the_spline() {
        let mut b = BSpline::new();
        b.set(
            3,
            &[0.0, 1.0, 2.0, 0.5, 3.0, -1.0],
            2,
            &[0.0, 1.0, 3.0],
            None,
            None,
        )
        .unwrap();
        let c =
            BSpline::from_parts(b.degree(), b.knots().to_vec(), b.ctrl_points().to_vec(), b.dim()).unwrap();
        for t in [-1.0, 0.0, 0.3, 1.7, 3.0, 4.0] {
            assert_eq!(c.eval(t, 1).unwrap(), b.eval(t, 1).unwrap());
        }
        assert!(BSpline::from_parts(3, Vec::new(), Vec::new(), 0).is_ok());
        assert!(BSpline::from_parts(2, vec![0.0, 0.0, 1.0], Vec::new(), 0).is_ok());
        assert!(BSpline::from_parts(3, vec![0.0, 1.0, 0.5], Vec::new(), 0).is_err());
        assert!(BSpline::from_parts(3, b.knots().to_vec(), vec![1.0; 3], 2).is_err());
        assert!(BSpline::from_parts(3, b.knots().to_vec(), vec![f64::NAN; 14], 2).is_err());
    }

    fn close(a: &[f64], b: &[f64], tol: f64) {
        assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= tol, "{a:?} vs {b:?}");
        }
    }

    fn spline(degree: usize, points: &[f64], times: &[f64]) -> BSpline {
        let mut b = BSpline::new();
        b.set(degree, points, 1, times, None, None).unwrap();
        b
    }

    // Values recorded from robotic 0.4.2.
    #[test]
    fn cubic_matches_robotic() {
        let b = spline(3, &[0.0, 1.0, 2.0], &[0.0, 1.0, 2.0]);
        close(b.knots(), &[0., 0., 0., 0., 1., 2., 2., 2., 2.], 0.0);
        close(b.ctrl_points(), &[0., 0., 1., 2., 2.], 0.0);
        close(
            &b.eval_many(&[0.0, 0.5, 1.0, 1.5, 2.0], 0).unwrap(),
            &[0., 0.3125, 1., 1.6875, 2.],
            1e-12,
        );
        let b = spline(3, &[0.0, 1.0, 3.0, 2.0], &[0.0, 1.0, 2.0, 4.0]);
        close(
            &b.eval_many(&[0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0], 0).unwrap(),
            &[
                0.,
                0.3125,
                1.,
                1.715_277_777_777_777_7,
                2.222_222_222_222_222_3,
                2.277_777_777_777_777_7,
                2.,
            ],
            1e-12,
        );
        close(
            &b.eval_many(&[0.5, 2.0], 1).unwrap(),
            &[1.125, 0.666_666_666_666_666_6],
            1e-12,
        );
        close(&b.eval3(0.5).unwrap(), &[0.3125, 1.125, 1.5], 1e-12);
        // outside: the end points, derivatives 0 (also at t = end)
        close(&b.eval_many(&[-1.0, 5.0], 0).unwrap(), &[0., 2.], 0.0);
        close(&b.eval_many(&[-1.0, 4.0, 5.0], 1).unwrap(), &[0., 0., 0.], 0.0);
        let b = spline(2, &[0.0, 1.0, 3.0, 2.0], &[0.0, 1.0, 2.0, 4.0]);
        close(b.knots(), &[0., 0., 0., 0.5, 1.5, 3., 4., 4., 4.], 0.0);
    }

    #[test]
    fn boundary_velocities_and_single_points() {
        let mut b = BSpline::new();
        b.set(
            3,
            &[0.0, 1.0, 3.0],
            1,
            &[0.0, 1.0, 2.0],
            Some(&[2.0]),
            Some(&[-1.0]),
        )
        .unwrap();
        close(b.ctrl_points(), &[0., 2.0 / 3.0, 1., 10.0 / 3.0, 3.], 1e-12);
        close(&b.eval(0.0, 1).unwrap(), &[2.0], 1e-12);
        close(&b.eval(1.999_999, 1).unwrap(), &[-0.999_991], 1e-5);
        b.set(2, &[0.0, 1.0, 3.0], 1, &[0.0, 1.0, 2.0], Some(&[2.0]), None)
            .unwrap();
        close(b.ctrl_points(), &[0., 0.5, 1., 3., 3.], 1e-12);
        b.set(3, &[1.0, 2.0], 2, &[2.0], None, None).unwrap();
        close(b.knots(), &[2.0; 7], 0.0);
        close(
            &b.eval_many(&[1.0, 2.0, 3.0], 0).unwrap(),
            &[1., 2., 1., 2., 1., 2.],
            0.0,
        );
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let mut b = BSpline::new();
        b.set(
            3,
            &[0.0, 1.0, 1.0, -1.0, 3.0, 0.5, 2.0, 2.0],
            2,
            &[0.0, 1.0, 2.0, 4.0],
            None,
            None,
        )
        .unwrap();
        let h = 1e-6;
        for t in [0.3, 1.4, 2.7, 3.6] {
            let d = b.eval(t, 1).unwrap();
            let (p, m) = (b.eval(t + h, 0).unwrap(), b.eval(t - h, 0).unwrap());
            let fd: Vec<f64> = p.iter().zip(&m).map(|(a, c)| (a - c) / (2.0 * h)).collect();
            close(&d, &fd, 1e-6);
            let a = b.eval(t, 2).unwrap();
            let (p, m) = (b.eval(t + h, 1).unwrap(), b.eval(t - h, 1).unwrap());
            let fd: Vec<f64> = p.iter().zip(&m).map(|(x, c)| (x - c) / (2.0 * h)).collect();
            close(&a, &fd, 1e-5);
        }
    }

    #[test]
    fn bmatrix_matches_robotic() {
        let b = spline(3, &[0.0, 1.0, 3.0, 2.0], &[0.0, 1.0, 2.0, 4.0]);
        let (r, c, m) = b.bmatrix(&[0.0, 0.5], false, false).unwrap();
        assert_eq!((r, c), (2, 6));
        close(
            &m,
            &[1., 0., 0., 0., 0., 0., 0.125, 0.59375, 0.265625, 0.015625, 0., 0.],
            1e-12,
        );
        let (_, c, m) = b.bmatrix(&[0.5, 4.0], true, true).unwrap();
        assert_eq!(c, 4);
        close(&m, &[0.71875, 0.265625, 0.015625, 0., 0., 0., 0., 1.], 1e-12);
    }

    // Knots and control points recorded from robotic 0.4.2: [0, 1, 1.5] at [0, 1, 1.5],
    // then append([3, 2], [1, 2], inside).
    #[test]
    fn append_matches_robotic() {
        type Case<'a> = (usize, bool, &'a [f64], &'a [f64], &'a [f64]);
        let cases: [Case<'_>; 6] = [
            (
                1,
                false,
                &[0., 0., 1., 1.5, 2.5, 3.5, 3.5],
                &[0., 1., 1.5, 3., 2.],
                &[0.5, 1.2, 1.5],
            ),
            (
                2,
                false,
                &[0., 0., 0., 0.5, 1.25, 1.5, 2., 3., 3.5, 3.5, 3.5],
                &[0., 0., 1., 1.5, 1.5, 3., 2., 2.],
                &[0.4, 1.324, 1.5],
            ),
            (
                2,
                true,
                &[0., 0., 0., 0.5, 1.25, 1.875, 3., 3.5, 3.5, 3.5],
                &[0., 0., 1., 1.5, 3., 2., 2.],
                &[0.4, 1.234_909_09, 1.503_896_1],
            ),
            (
                3,
                false,
                &[0., 0., 0., 0., 1., 1.5, 1.5, 2.5, 3.5, 3.5, 3.5, 3.5],
                &[0., 0., 1., 1.5, 1.5, 3., 2., 2.],
                &[0.388_888_89, 1.344, 1.5],
            ),
            (
                3,
                true,
                &[0., 0., 0., 0., 1., 1.5, 2.5, 3.5, 3.5, 3.5, 3.5],
                &[0., 0., 1., 1.5, 3., 2., 2.],
                &[0.377_777_78, 1.207_466_67, 1.466_666_67],
            ),
            (
                5,
                true,
                &[0., 0., 0., 0., 0., 0., 1., 1.5, 2.5, 3.5, 3.5, 3.5, 3.5, 3.5, 3.5],
                &[0., 0., 0., 1., 1.5, 3., 2., 2., 2.],
                &[0.195_717_31, 1.096_210_39, 1.484_734_69],
            ),
        ];
        for (degree, inside, knots, ctrl, values) in cases {
            let mut b = spline(degree, &[0.0, 1.0, 1.5], &[0.0, 1.0, 1.5]);
            b.append(&[3.0, 2.0], 1, &[1.0, 2.0], inside).unwrap();
            close(b.knots(), knots, 1e-12);
            close(b.ctrl_points(), ctrl, 1e-12);
            close(&b.eval_many(&[0.5, 1.2, 1.5], 0).unwrap(), values, 1e-7);
        }
    }

    #[test]
    fn append_keeps_the_spline_before_the_old_end() {
        let mut b = spline(3, &[0.0, 1.0, 3.0], &[0.0, 1.0, 2.0]);
        let before = b.eval_many(&[0.0, 0.4, 1.3, 1.9, 2.0], 0).unwrap();
        b.append(&[2.0, -1.0], 1, &[0.5, 1.5], false).unwrap();
        close(
            &b.eval_many(&[0.0, 0.4, 1.3, 1.9, 2.0], 0).unwrap(),
            &before,
            1e-12,
        );
        close(&b.eval(2.0, 1).unwrap(), &[0.0], 1e-12);
        assert_eq!(b.end(), 3.5);
    }

    #[test]
    fn overwrite_smooth_matches_robotic() {
        let mut b = spline(3, &[0.0, 1.0, 3.0], &[0.0, 1.0, 2.0]);
        b.overwrite_smooth(&[2.0, 0.0], 1, &[0.5, 1.0], 0.5).unwrap();
        close(b.knots(), &[0.5, 0.5, 0.5, 0.5, 1., 1.5, 1.5, 1.5, 1.5], 0.0);
        close(b.ctrl_points(), &[0.34375, 0.5625, 2., 0., 0.], 1e-12);
        close(&b.eval(0.5, 1).unwrap(), &[1.3125], 1e-12);
        let mut b = spline(3, &[0.0, 1.0], &[0.0, 1.0]);
        b.overwrite_smooth(&[2.0], 1, &[1.0], 3.0).unwrap();
        close(b.knots(), &[3., 3., 3., 3., 4., 4., 4., 4.], 0.0);
        close(b.ctrl_points(), &[1., 1., 2., 2.], 0.0);
    }

    #[test]
    fn errors_instead_of_panics() {
        let b = BSpline::new();
        assert!(b.eval(0.0, 0).is_err());
        let mut b = BSpline::new();
        b.set_knots(3, &[0.0, 1.0, 2.0]).unwrap();
        assert!(b
            .set_ctrl_points(&[0.0, 1.0, 2.0], 1, false, false, None, None)
            .is_err());
        b.set_ctrl_points(&[0.0, 1.0, 2.0], 1, true, true, None, None)
            .unwrap();
        close(&b.eval(1.0, 0).unwrap(), &[1.0], 1e-12);
        assert!(b.set(3, &[0.0, 1.0], 1, &[1.0, 0.0], None, None).is_err());
        assert!(b.set(3, &[0.0, f64::NAN], 1, &[0.0, 1.0], None, None).is_err());
        assert!(b.set(3, &[0.0, 1.0, 2.0], 2, &[0.0], None, None).is_err());
        assert!(b.append(&[1.0, 2.0], 2, &[1.0], false).is_err());
    }
}
