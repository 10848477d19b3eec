//! Evaluation: the Cox–de Boor basis on the span of `t`, values and derivatives at one or
//! many times, and the basis matrix.

use super::BSpline;
use crate::error::{Result, SimError};

impl BSpline {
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
}
