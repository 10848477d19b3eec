//! The KKT system of the equality-only step's working set: its ordering (each
//! multiplier right after the last variable its row touches, so a banded path stays
//! banded), the inertia-corrected `L D Lᵀ` factorization, the iterative refinement
//! against the exact system, and the extension of a shifted step's tangential part.

use super::equality_step::WorkRow;
use super::state::{Sqp, BETA_FLOOR, EQP_SHIFTS, EXTEND_MAX, KKT_MAX_ENVELOPE, SHIFT_INIT};
use crate::eval::{Point, Problem};
use crate::linalg::{abs_max, dot, Skyline, SymUpper};

impl WorkRow {
    /// The row's right-hand side `r_k` in `a_kᵀd = r_k` (`lo`, `hi` the bounds).
    fn rhs(self, lo: &[f64], hi: &[f64], pt: &Point) -> f64 {
        match self {
            WorkRow::Eq(r) | WorkRow::Ineq(r) => -pt.phi[r],
            WorkRow::Bound { var, side } if side < 0 => lo[var] - pt.x[var],
            WorkRow::Bound { var, .. } => hi[var] - pt.x[var],
        }
    }

    /// `a_kᵀv`.
    fn dot(self, pt: &Point, v: &[f64]) -> f64 {
        match self {
            WorkRow::Bound { var, .. } => v[var],
            WorkRow::Eq(r) | WorkRow::Ineq(r) => pt.jac.row_dot(r, v),
        }
    }
}

/// The KKT system `[B + δI, Aᵀ; A, −εI] [d; λ] = [−g; r]` of a working set, with the
/// model `B` itself (not convexified), in its permuted order.
struct WorkingSetKkt<'a> {
    hess: &'a SymUpper,
    grad: &'a [f64],
    /// The variable bounds.
    lo: &'a [f64],
    hi: &'a [f64],
    pt: &'a Point,
    work: &'a [WorkRow],
    /// Variables.
    n: usize,
    /// Position of each variable in the permuted system.
    pos_var: Vec<usize>,
    /// Position of each working row's multiplier in the permuted system.
    pos_row: Vec<usize>,
    /// The first column of each row of the envelope.
    env: Vec<usize>,
}

impl<'a> WorkingSetKkt<'a> {
    /// The ordering and envelope; `None` if a feature row has no Jacobian entries.
    fn new(
        hess: &'a SymUpper,
        grad: &'a [f64],
        prob: &'a Problem<'_>,
        pt: &'a Point,
        work: &'a [WorkRow],
        n: usize,
    ) -> Option<Self> {
        let mw = work.len();
        let mut last = Vec::with_capacity(mw);
        let mut first_col = Vec::with_capacity(mw);
        for wk in work {
            if let WorkRow::Bound { var, .. } = *wk {
                first_col.push(var);
                last.push(var);
            } else if let Some(r) = wk.feature_row() {
                let (idx, _) = pt.jac.row(r);
                let (Some(&f), Some(&l)) = (idx.first(), idx.last()) else {
                    return None;
                };
                first_col.push(f);
                last.push(l);
            }
        }
        let mut order: Vec<usize> = (0..mw).collect();
        order.sort_by_key(|&k| (last[k], k));
        let nk = n + mw;
        let mut pos_var = vec![0usize; n];
        let mut pos_row = vec![0usize; mw];
        {
            let mut next = 0;
            let mut o = 0;
            for (i, pv) in pos_var.iter_mut().enumerate() {
                *pv = next;
                next += 1;
                while o < mw && last[order[o]] == i {
                    pos_row[order[o]] = next;
                    next += 1;
                    o += 1;
                }
            }
        }
        let p = hess;
        let mut env = vec![0usize; nk];
        for j in 0..n {
            let f = p.rowidx.get(p.colptr[j]).copied().unwrap_or(j).min(j);
            env[pos_var[j]] = pos_var[f];
        }
        for k in 0..mw {
            env[pos_row[k]] = pos_var[first_col[k]];
        }
        Some(Self {
            hess,
            grad,
            lo: &prob.lo,
            hi: &prob.hi,
            pt,
            work,
            n,
            pos_var,
            pos_row,
            env,
        })
    }

    /// Unknowns of the system.
    fn size(&self) -> usize {
        self.n + self.work.len()
    }

    /// Stored entries of the factorization's envelope.
    fn envelope_size(&self) -> usize {
        self.env.iter().enumerate().map(|(i, &f)| i + 1 - f.min(i)).sum()
    }

    /// Assembles the system with the shift `diag` on `B` into `kkt` and factors it;
    /// whether the factorization succeeded with the inertia of `B` positive definite on
    /// the working rows' null space (n positive pivots, by Sylvester's law of inertia).
    fn assemble_and_factor(&self, kkt: &mut Skyline, diag: f64, p_scale: f64) -> bool {
        let (n, p, pos_var, pos_row) = (self.n, self.hess, &self.pos_var, &self.pos_row);
        kkt.envelope(&self.env);
        let mut row_norm_max: f64 = 0.0;
        for j in 0..n {
            for q in p.colptr[j]..p.colptr[j + 1] {
                let i = p.rowidx[q];
                *kkt.at(pos_var[j], pos_var[i]) += p.val[q];
            }
            *kkt.at(pos_var[j], pos_var[j]) += diag;
        }
        let p_diag_min = (0..n)
            .map(|j| (p.val[p.diag_pos(j)] + diag).abs())
            .fold(f64::INFINITY, f64::min)
            .max(1e-12 * p_scale);
        for (k, wk) in self.work.iter().enumerate() {
            if let WorkRow::Bound { var, .. } = *wk {
                *kkt.at(pos_row[k], pos_var[var]) += 1.0;
                row_norm_max = row_norm_max.max(1.0);
            } else if let Some(r) = wk.feature_row() {
                let (idx, val) = self.pt.jac.row(r);
                for (&c, &a) in idx.iter().zip(val) {
                    *kkt.at(pos_row[k], pos_var[c]) += a;
                }
                row_norm_max = row_norm_max.max(dot(val, val));
            }
        }
        let eps = 1e-12 * (1.0 + row_norm_max / p_diag_min);
        for &pr in pos_row {
            *kkt.at(pr, pr) -= eps;
        }
        // Sylvester: the pivots' signs, wherever they sit, are the inertia.
        kkt.factor_ldl() && (0..self.size()).filter(|&q| kkt.diag(q) > 0.0).count() == n
    }

    /// Right-hand side and ℓ1 residual of the rows of the exact system (shift `diag`, no
    /// `−εI`) at `(d, λ)`, in the permuted order.
    fn residual(&self, d: &[f64], lambda: &[f64], diag: f64) -> (Vec<f64>, f64) {
        let (n, p, pos_var) = (self.n, self.hess, &self.pos_var);
        let mut r = vec![0.0; self.size()];
        let mut pd = vec![0.0; n];
        p.mul(d, &mut pd);
        for j in 0..n {
            r[pos_var[j]] = -self.grad[j] - pd[j] - diag * d[j];
        }
        for (k, wk) in self.work.iter().enumerate() {
            let l = lambda[k];
            if let WorkRow::Bound { var, .. } = *wk {
                r[pos_var[var]] -= l;
            } else if let Some(row) = wk.feature_row() {
                let (idx, val) = self.pt.jac.row(row);
                for (&c, &a) in idx.iter().zip(val) {
                    r[pos_var[c]] -= a * l;
                }
            }
        }
        let mut res: f64 = 0.0;
        for (k, wk) in self.work.iter().enumerate() {
            let e = wk.rhs(self.lo, self.hi, self.pt) - wk.dot(self.pt, d);
            r[self.pos_row[k]] = e;
            res += e.abs();
        }
        (r, res)
    }

    /// `(d, λ)` from the factored (regularized) system, refined against the exact one;
    /// with the residual of the last refinement.
    fn refined_solve(&self, kkt: &Skyline, diag: f64) -> (Vec<f64>, Vec<f64>, f64) {
        let (n, mw) = (self.n, self.work.len());
        let mut d = vec![0.0; n];
        let mut lambda = vec![0.0; mw];
        let mut residual: f64 = f64::NAN;
        for pass in 0..4 {
            let (mut r, res) = self.residual(&d, &lambda, diag);
            residual = res;
            if pass > 0
                && (pass == 3 || mw == 0 || residual <= 1e-12 * (1.0 + self.pt.errs[2] + self.pt.errs[3]))
            {
                break;
            }
            kkt.solve_ldl(&mut r);
            for j in 0..n {
                d[j] += r[self.pos_var[j]];
            }
            for k in 0..mw {
                lambda[k] += r[self.pos_row[k]];
            }
        }
        (d, lambda, residual)
    }

    /// The shift that made the model convex on the working rows' null space also
    /// shortens the step there, though the model (negative curvature, or curvature below
    /// δ) predicts more decrease further on. Splits d into the normal part d_r (the rows'
    /// right-hand side) and the tangential part d_g (from −g alone, in the rows' null
    /// space), and extends d_g to the model's minimizer along it, at most to the trust
    /// radius `cap` (a trust-region step).
    fn extend_tangential(&self, kkt: &Skyline, cap: f64, d: &mut [f64]) {
        let (n, p, grad) = (self.n, self.hess, self.grad);
        let mut rg = vec![0.0; self.size()];
        for j in 0..n {
            rg[self.pos_var[j]] = -grad[j];
        }
        kkt.solve_ldl(&mut rg);
        let dg: Vec<f64> = (0..n).map(|j| rg[self.pos_var[j]]).collect();
        let dr: Vec<f64> = d.iter().zip(&dg).map(|(a, b)| a - b).collect();
        let mut bg = vec![0.0; n];
        p.mul(&dg, &mut bg);
        let a = 0.5 * dot(&dg, &bg);
        let b = dot(grad, &dg) + dot(&dr, &bg);
        // Largest α with |d_r + α d_g|∞ <= cap.
        let mut alpha_max = f64::INFINITY;
        for (r, g) in dr.iter().zip(&dg) {
            if g.abs() > 0.0 {
                let lim = (cap - r * g.signum()) / g.abs();
                alpha_max = alpha_max.min(lim);
            }
        }
        let alpha_max = alpha_max.min(EXTEND_MAX);
        let alpha = if a <= 0.0 {
            alpha_max
        } else {
            (-b / (2.0 * a)).min(alpha_max)
        };
        if alpha.is_finite() && alpha > 1.0 {
            for j in 0..n {
                d[j] = dr[j] + alpha * dg[j];
            }
        }
    }
}

impl Sqp {
    /// The equality-constrained QP step for the working set `work` (see
    /// [`try_equality_step`](Self::try_equality_step)): `(d, λ)`, or `None` if its KKT
    /// system cannot be solved accurately. A shifted model's step is extended along its
    /// tangential part (see the module doc).
    ///
    /// The signs of the `L D Lᵀ` pivots are the inertia (Sylvester): n positive ones iff
    /// B is positive definite on the working rows' null space (for rows of full rank);
    /// otherwise the shift δ grows. The −εI regularization is removed by iterative
    /// refinement against the exact system.
    pub(super) fn solve_working_set(
        &mut self,
        prob: &Problem,
        pt: &Point,
        work: &[WorkRow],
        diag_add: f64,
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let system = WorkingSetKkt::new(&self.hess, &self.grad, prob, pt, work, self.n)?;
        // Dense working rows make the envelope (and the factorization) large: then the
        // QP engine is cheaper.
        if system.envelope_size() > KKT_MAX_ENVELOPE {
            return None;
        }
        let mut kkt = std::mem::take(&mut self.sky);
        let solved = shifted_solve(&system, &mut kkt, diag_add, self.shift, self.cap);
        self.sky = kkt;
        let (d, lambda, residual, delta) = solved?;
        if delta > 0.0 {
            self.shift = delta;
        }
        let scale = 1.0 + pt.errs[2] + pt.errs[3] + abs_max(&d);
        if residual.is_nan() || residual > 1e-9 * scale {
            return None;
        }
        Some((d, lambda))
    }
}

/// IPOPT's inertia correction: the system first unshifted, then from a third of the last
/// step's shift `last_shift` (or a small multiple of the model's scale) up by factors of
/// 8, at most [`EQP_SHIFTS`] factorizations. `(d, λ, residual, δ)`, or `None` if no
/// shift gave the right inertia or the solution is not finite.
fn shifted_solve(
    system: &WorkingSetKkt<'_>,
    kkt: &mut Skyline,
    diag_add: f64,
    last_shift: f64,
    cap: f64,
) -> Option<(Vec<f64>, Vec<f64>, f64, f64)> {
    let p_scale = system.hess.max_diag().max(BETA_FLOOR);
    let mut delta = 0.0;
    for _attempt in 0..EQP_SHIFTS {
        let diag = diag_add + delta;
        if !system.assemble_and_factor(kkt, diag, p_scale) {
            delta = if delta > 0.0 {
                8.0 * delta
            } else if last_shift > 0.0 {
                (last_shift / 3.0).max(SHIFT_INIT * p_scale * 1e-4)
            } else {
                SHIFT_INIT * p_scale
            };
            continue;
        }
        let (mut d, lambda, residual) = system.refined_solve(kkt, diag);
        if !d.iter().chain(&lambda).all(|v| v.is_finite()) {
            return None;
        }
        if delta > 0.0 && abs_max(&d) < cap {
            system.extend_tangential(kkt, cap, &mut d);
        }
        return Some((d, lambda, residual, delta));
    }
    None
}
