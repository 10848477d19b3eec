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
//!
//! Map: this file holds the type, its parts and the input checks; `construction` (RAI's
//! rule: knots from times, control points, boundary velocities), `evaluation` (the
//! Cox–de Boor basis, values and derivatives, the basis matrix), `editing` (a running
//! path: `append`, `overwriteSmooth`).

mod construction;
mod editing;
mod evaluation;
#[cfg(test)]
mod tests;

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

fn check_vel(what: &str, v: &[f64], dim: usize) -> Result<()> {
    if v.len() != dim {
        return Err(SimError::invalid(
            what,
            format!("expected {dim} values, given {}", v.len()),
        ));
    }
    check_finite(what, v)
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
}
