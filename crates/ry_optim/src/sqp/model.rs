//! The quadratic model at an iterate: gradient, Gauss-Newton Hessian plus the secant
//! estimate, and its convexification for the QP engine.

use super::state::{BoundTerm, Sqp};
use crate::eval::{Point, Problem};
use crate::linalg::{Csr, Skyline, SymUpper};
use crate::nlp::ObjectiveType;

impl Sqp {
    /// Gradient and model Hessian at `pt` (the convexified QP Hessian follows on demand,
    /// [`ensure_convex`](Self::ensure_convex)).
    pub(super) fn build_model(&mut self, prob: &Problem, pt: &Point) {
        let n = self.n;
        let base = pt.f_hess.as_ref();
        self.grad.iter_mut().for_each(|g| *g = 0.0);
        let coeff: Vec<f64> = prob
            .types
            .iter()
            .zip(&pt.phi)
            .map(|(&t, &p)| match t {
                ObjectiveType::Sos => 2.0 * p,
                ObjectiveType::F => 1.0,
                _ => 0.0,
            })
            .collect();
        pt.jac.add_transpose_times(&coeff, &mut self.grad);
        pt.jac.transpose_into(&mut self.jt);

        let constraint_rows: Vec<usize> = self.eq_rows.iter().chain(&self.in_rows).copied().collect();
        self.secant.sync_blocks(&pt.jac, &constraint_rows, n);
        if let Some((s, y_l)) = self.secant.pending.take() {
            // The curvature B_GN(x+) does not explain is what S must learn.
            self.hess
                .assign_gauss_newton(&pt.jac, &self.jt, &self.weight, base, &self.zeros);
            let mut bs = vec![0.0; n];
            self.hess.mul(&s, &mut bs);
            let y_sharp: Vec<f64> = y_l.iter().zip(&bs).map(|(a, b)| a - b).collect();
            self.secant.update(&s, &y_sharp);
        }
        // Active bound per coordinate: from the last QP, or by proximity.
        let at_bound: Vec<Option<f64>> = (0..n)
            .map(|i| {
                if !prob.bounded[i] {
                    None
                } else if self.bound_active[i] < 0 || pt.x[i] <= prob.lo[i] + 1e-6 * (1.0 + prob.lo[i].abs())
                {
                    Some(prob.lo[i])
                } else if self.bound_active[i] > 0 || pt.x[i] >= prob.hi[i] - 1e-6 * (1.0 + prob.hi[i].abs())
                {
                    Some(prob.hi[i])
                } else {
                    None
                }
            })
            .collect();
        self.extra = self.secant.with_f_hessian(n, base);
        self.hess
            .assign_gauss_newton(&pt.jac, &self.jt, &self.weight, self.extra.as_ref(), &self.zeros);
        self.at_bound = at_bound;
        self.convex = false;
    }

    /// Makes `hess_qp`, `grad_qp` the convexified model the QP engine needs (once per
    /// model: only when the equality-only step does not apply).
    pub(super) fn ensure_convex(&mut self, pt: &Point) {
        if self.convex {
            return;
        }
        self.convex = true;
        let n = self.n;
        let at_bound = std::mem::take(&mut self.at_bound);
        let extra = self.extra.take();
        let shifted = self.convexify(pt, extra.as_ref(), &at_bound);
        let mut extra = extra;
        if shifted && !self.secant.is_zero() {
            // The model is indefinite on the active constraints' null space. A secant
            // estimate that causes this is distrusted: restart it from zero (the model
            // the line search predicts with becomes Gauss-Newton too).
            self.secant.reset();
            extra = self.secant.with_f_hessian(n, pt.f_hess.as_ref());
            self.hess
                .assign_gauss_newton(&pt.jac, &self.jt, &self.weight, extra.as_ref(), &self.zeros);
            self.convexify(pt, extra.as_ref(), &at_bound);
        }
        // The linear part of σ|c + ∇c d|².
        self.grad_qp.clone_from(&self.grad);
        if self.sigma > 0.0 {
            let mut coeff = vec![0.0; pt.phi.len()];
            for &r in &self.sigma_rows {
                coeff[r] = self.sigma * pt.phi[r];
            }
            pt.jac.add_transpose_times(&coeff, &mut self.grad_qp);
            for t in &self.sigma_bounds {
                self.grad_qp[t.var] += self.sigma * t.weight * t.offset;
            }
        }
        self.extra = extra;
        self.at_bound = at_bound;
    }

    /// True if `a + 1e-12·scale·I` has a Cholesky factorization.
    pub(super) fn is_pd(sky: &mut Skyline, a: &SymUpper, scale: f64) -> bool {
        sky.assign_sym_upper(a);
        sky.add_diag(1e-12 * scale);
        sky.factor()
    }

    /// Sets `hess_qp` to the model `hess` made positive definite: first
    /// `+ σ Σ ∇c_iᵀ∇c_i` over the equalities and the inequalities that are violated or
    /// have a positive multiplier, plus the bound-active coordinates (the QP then also
    /// gets `+ σ Σ c_i ∇c_i` in its linear term, so that it adds the augmented-Lagrangian
    /// term `σ |c + ∇c d|²`, zero on the linearized constraints), then `+ δ I`.
    /// Returns true if the `δ` shift was needed.
    pub(super) fn convexify(&mut self, pt: &Point, extra: Option<&Csr>, at_bound: &[Option<f64>]) -> bool {
        self.sigma = 0.0;
        self.sigma_rows.clear();
        self.sigma_bounds.clear();
        let n = self.n;
        let scale = (0..n)
            .map(|j| self.hess.val[self.hess.diag_pos(j)].abs())
            .fold(1e-12, f64::max);
        let mut sky = std::mem::take(&mut self.sky);
        if Self::is_pd(&mut sky, &self.hess, scale) {
            self.hess_qp.clone_from(&self.hess);
            self.sky = sky;
            return false;
        }
        let active: Vec<usize> = self
            .eq_rows
            .iter()
            .chain(self.in_rows.iter().filter(|&&r| {
                pt.phi.get(r).is_some_and(|&p| p > 0.0) || self.dual.get(r).is_some_and(|&l| l > 0.0)
            }))
            .copied()
            .collect();
        let mut c_diag = vec![0.0; n];
        for &r in &active {
            let (idx, val) = pt.jac.row(r);
            for (&i, &a) in idx.iter().zip(val) {
                c_diag[i] += a * a;
            }
        }
        let c_scale = c_diag.iter().copied().fold(0.0, f64::max).max(1.0);
        // Coordinates at a bound are active constraints too: + c_scale (x_i + d_i − b_i)².
        let bound_terms: Vec<BoundTerm> = at_bound
            .iter()
            .enumerate()
            .filter_map(|(i, b)| {
                b.map(|b| BoundTerm {
                    var: i,
                    offset: pt.x[i] - b,
                    weight: c_scale,
                })
            })
            .collect();
        self.hess_qp.clone_from(&self.hess);
        if !active.is_empty() || !bound_terms.is_empty() {
            let mut w_c = vec![0.0; self.weight.len()];
            for &r in &active {
                w_c[r] = 1.0;
            }
            let mut diag_c = vec![0.0; n];
            for t in &bound_terms {
                diag_c[t.var] = t.weight;
            }
            let mut base = SymUpper::default();
            let c_vals = base.assign_split(&pt.jac, &self.jt, &self.weight, &w_c, extra, &diag_c);
            let mut sigma = 1e-2 * scale / c_scale;
            self.hess_qp.clone_from(&base);
            for _ in 0..8 {
                for ((v, b), c) in self.hess_qp.val.iter_mut().zip(&base.val).zip(&c_vals) {
                    *v = b + sigma * c;
                }
                self.sigma = sigma;
                if Self::is_pd(&mut sky, &self.hess_qp, scale) {
                    self.sigma_rows = active;
                    self.sigma_bounds = bound_terms;
                    self.sky = sky;
                    return false;
                }
                sigma *= 10.0;
            }
            self.sigma_rows = active;
            self.sigma_bounds = bound_terms;
        }
        // Still indefinite on the constraints' null space: shift the diagonal.
        let base: Vec<f64> = (0..n)
            .map(|j| self.hess_qp.val[self.hess_qp.diag_pos(j)])
            .collect();
        let mut delta = 1e-8 * scale;
        for _ in 0..30 {
            for (j, b) in base.iter().enumerate() {
                let pos = self.hess_qp.diag_pos(j);
                self.hess_qp.val[pos] = b + delta;
            }
            if Self::is_pd(&mut sky, &self.hess_qp, scale) {
                break;
            }
            delta *= 4.0;
        }
        self.sky = sky;
        true
    }

    /// `∇_x (f + sos + Σ λ_i φ_i)` at `pt` for the multipliers `dual`.
    pub(super) fn lagrangian_gradient(prob: &Problem, pt: &Point, dual: &[f64]) -> Vec<f64> {
        let coeff: Vec<f64> = prob
            .types
            .iter()
            .zip(&pt.phi)
            .zip(dual)
            .map(|((&t, &p), &l)| match t {
                ObjectiveType::Sos => 2.0 * p,
                ObjectiveType::F => 1.0,
                ObjectiveType::None => 0.0,
                _ => l,
            })
            .collect();
        let mut g = vec![0.0; prob.n];
        pt.jac.add_transpose_times(&coeff, &mut g);
        g
    }

    /// Records the secant pair of the accepted step `from → to` (multipliers of the QP
    /// that produced it).
    pub(super) fn record_step(&mut self, prob: &Problem, from: &Point, to: &Point) {
        if self.secant.blocks.is_empty() {
            return;
        }
        let s: Vec<f64> = to.x.iter().zip(&from.x).map(|(a, b)| a - b).collect();
        let g1 = Self::lagrangian_gradient(prob, to, &self.dual);
        let g0 = Self::lagrangian_gradient(prob, from, &self.dual);
        let y: Vec<f64> = g1.iter().zip(&g0).map(|(a, b)| a - b).collect();
        self.secant.pending = Some((s, y));
    }
}
