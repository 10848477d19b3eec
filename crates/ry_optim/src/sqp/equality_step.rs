//! The equality-only shortcut: the QP on a working set solved through one KKT
//! factorization, with inertia correction and a few active-set iterations.

use super::state::{
    Sqp, Step, ACTIVE_SET_ITERS, BETA_FLOOR, EQP_MAX_ROWS, EQP_SHIFTS, EXTEND_MAX, KKT_MAX_ENVELOPE, NU_MAX,
    SCALE_BACK_MAX, SHIFT_INIT,
};
use crate::eval::{Point, Problem};
use crate::linalg::{abs_max, dot};

/// A row of the equality-only step's working set, held as an equality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum WorkRow {
    /// An equality feature (its row of φ).
    Eq(usize),
    /// An inequality feature held active (its row of φ).
    Ineq(usize),
    /// The bound of coordinate `var` held active: `side` -1 the lower, +1 the upper one
    /// (the convention of `Sqp::bound_active`).
    Bound { var: usize, side: i8 },
}

impl WorkRow {
    /// The row of φ, for a feature row.
    fn feature_row(self) -> Option<usize> {
        match self {
            WorkRow::Eq(r) | WorkRow::Ineq(r) => Some(r),
            WorkRow::Bound { .. } => None,
        }
    }
}

impl Sqp {
    /// The QP's solution by a few active-set iterations: first the inequality features
    /// and bounds active in the previous QP (plus coordinates sitting on a bound) are
    /// treated as equalities with the equality features, and the equality-constrained QP
    /// `min ½dᵀBd + gᵀd s.t. a_kᵀd = r_k` is solved through its KKT system by one
    /// envelope `L D Lᵀ` factorization (banded paths factor in `O(n b²)` however many
    /// rows are working; no dense Schur complement). A working bound or inequality whose
    /// multiplier has the wrong sign is released, a bound or inequality the step violates
    /// is added, and the system solved again (at most [`ACTIVE_SET_ITERS`] times).
    /// The result satisfies every other inequality (trust region included) and its
    /// multipliers have the right signs and stay below `ν`: then it is the solution of
    /// the elastic QP (for the shifted model, when `B` needed a shift). Otherwise (or for
    /// an inconsistent linearization) `None`, and the general QP engine decides.
    pub(super) fn try_equality_step(&mut self, prob: &Problem, pt: &Point, diag_add: f64) -> Option<Step> {
        let n = self.n;
        let mut work: Vec<WorkRow> = self.eq_rows.iter().map(|&r| WorkRow::Eq(r)).collect();
        for &r in &self.in_rows {
            if self.dual[r] > 0.0 {
                work.push(WorkRow::Ineq(r));
            }
        }
        for i in 0..n {
            if !prob.bounded[i] {
                continue;
            }
            let at_lo = pt.x[i] <= prob.lo[i] + 1e-12 * (1.0 + prob.lo[i].abs());
            let at_hi = pt.x[i] >= prob.hi[i] - 1e-12 * (1.0 + prob.hi[i].abs());
            if self.bound_active[i] < 0 || (at_lo && self.bound_active[i] == 0) {
                work.push(WorkRow::Bound { var: i, side: -1 });
            } else if self.bound_active[i] > 0 || at_hi {
                work.push(WorkRow::Bound { var: i, side: 1 });
            }
        }
        // A feature row without Jacobian entries (a collision pair out of range) only
        // constrains d if it is violated, and then inconsistently.
        let mut inconsistent = false;
        work.retain(|wk| {
            let Some(idx) = wk.feature_row() else { return true };
            if !pt.jac.row(idx).0.is_empty() {
                return true;
            }
            inconsistent |= pt.phi[idx] != 0.0;
            false
        });
        let mw = work.len();
        if inconsistent || mw > EQP_MAX_ROWS {
            return None;
        }
        let mut active_iter = 0;
        let (d, lambda) = loop {
            active_iter += 1;
            let (mut d, lambda) = self.solve_working_set(prob, pt, &work, diag_add)?;
            // Far beyond the trust radius (nearly dependent rows near a singularity, an
            // unreachable target), the scaled-back Newton step is dominated by the
            // near-null-space direction the linearization cannot be trusted with; the
            // elastic QP within the radius makes the most of the region instead.
            let dmax = abs_max(&d);
            if dmax > SCALE_BACK_MAX * self.cap && pt.violation() > self.tol_c {
                return None;
            }
            // Multiplier signs (λ ≥ 0 for ineq and upper bounds, ≤ 0 for lower bounds).
            let wrong: Vec<usize> = work
                .iter()
                .zip(&lambda)
                .enumerate()
                .filter(|(_, (wk, &l))| match **wk {
                    WorkRow::Ineq(_) => l < 0.0,
                    WorkRow::Bound { side, .. } => f64::from(side) * l < 0.0,
                    WorkRow::Eq(_) => false,
                })
                .map(|(k, _)| k)
                .collect();
            if !wrong.is_empty() {
                if active_iter >= ACTIVE_SET_ITERS {
                    return None;
                }
                // Release them all (most QPs here change their active set little).
                work = work
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| !wrong.contains(k))
                    .map(|(_, &wk)| wk)
                    .collect();
                continue;
            }
            // Beyond the trust region the step is scaled back (as RAI's Newton steps
            // are): then no longer the QP's solution, but still a descent direction of the
            // merit for ν > |λ|.
            let dmax = abs_max(&d);
            if dmax > self.cap {
                let s = self.cap / dmax;
                d.iter_mut().for_each(|v| *v *= s);
            }
            // Every other bound and inequality must hold strictly; violated ones join.
            let mut fixed = vec![false; n];
            let mut in_work = vec![false; pt.phi.len()];
            for wk in &work {
                match *wk {
                    WorkRow::Bound { var, .. } => fixed[var] = true,
                    WorkRow::Eq(r) | WorkRow::Ineq(r) => in_work[r] = true,
                }
            }
            let mut added = false;
            for (i, &di) in d.iter().enumerate() {
                if fixed[i] || !prob.bounded[i] {
                    continue;
                }
                // (A NaN step component counts as violating.)
                if di.is_nan() || di <= prob.lo[i] - pt.x[i] {
                    work.push(WorkRow::Bound { var: i, side: -1 });
                    added = true;
                } else if di >= prob.hi[i] - pt.x[i] {
                    work.push(WorkRow::Bound { var: i, side: 1 });
                    added = true;
                }
            }
            for &r in &self.in_rows {
                if in_work[r] {
                    continue;
                }
                let g = pt.phi[r] + pt.jac.row_dot(r, &d);
                if g.is_nan() {
                    return None;
                }
                if g >= 0.0 {
                    if pt.jac.row(r).0.is_empty() {
                        return None;
                    }
                    work.push(WorkRow::Ineq(r));
                    added = true;
                }
            }
            if added {
                if active_iter >= ACTIVE_SET_ITERS || work.len() > EQP_MAX_ROWS {
                    return None;
                }
                continue;
            }
            break (d, lambda);
        };
        let mut lambda_max: f64 = 0.0;
        for (wk, &l) in work.iter().zip(&lambda) {
            if wk.feature_row().is_some() {
                lambda_max = lambda_max.max(l.abs());
            }
        }
        if self.trace {
            println!(
                "--sqp--   eqp: rows {}  active-set solves {active_iter}  |d|: {:.3e}  |λ|: {lambda_max:.3e}  shift: {:.2e}",
                work.len(),
                abs_max(&d),
                self.shift
            );
        }
        // The elastic QP has this solution iff |λ| <= ν; raise ν where needed.
        if lambda_max >= self.nu {
            self.nu = (2.0 * lambda_max).min(NU_MAX);
            if lambda_max >= self.nu {
                return None;
            }
        }
        self.dual.iter_mut().for_each(|x| *x = 0.0);
        self.bound_active.iter_mut().for_each(|b| *b = 0);
        for (wk, &l) in work.iter().zip(&lambda) {
            match *wk {
                WorkRow::Eq(r) | WorkRow::Ineq(r) => self.dual[r] = l,
                WorkRow::Bound { var, side } => {
                    if l != 0.0 {
                        self.bound_active[var] = side;
                    }
                }
            }
        }
        let v_lin = self.linear_violation(pt, &d);
        let gd = dot(&self.grad, &d);
        let dbd = self.hess.quad(&d);
        Some(Step {
            d,
            v_lin,
            gd,
            dbd,
            lambda_max,
        })
    }
    /// The equality-constrained QP step for the working set `work` (see
    /// [`try_equality_step`](Self::try_equality_step)): `(d, λ)`, or `None` if its KKT
    /// system cannot be solved accurately. A shifted model's step is extended along its
    /// tangential part (see the module doc).
    pub(super) fn solve_working_set(
        &mut self,
        prob: &Problem,
        pt: &Point,
        work: &[WorkRow],
        diag_add: f64,
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let n = self.n;
        let mw = work.len();
        let row_rhs = |wk: &WorkRow| -> f64 {
            match *wk {
                WorkRow::Eq(r) | WorkRow::Ineq(r) => -pt.phi[r],
                WorkRow::Bound { var, side } if side < 0 => prob.lo[var] - pt.x[var],
                WorkRow::Bound { var, .. } => prob.hi[var] - pt.x[var],
            }
        };
        let row_dot = |wk: &WorkRow, v: &[f64]| -> f64 {
            match *wk {
                WorkRow::Bound { var, .. } => v[var],
                WorkRow::Eq(r) | WorkRow::Ineq(r) => pt.jac.row_dot(r, v),
            }
        };
        // The KKT system [B + δI, Aᵀ; A, −εI] [d; λ] = [−g; r] of the model B itself (not
        // convexified). Each multiplier is placed right after the last variable its row
        // touches, which keeps the envelope of a banded path banded (one `O(n b²)`
        // factorization however many rows are working). The signs of the `L D Lᵀ` pivots
        // are the inertia (Sylvester): n positive ones iff B is positive definite on the
        // working rows' null space (for rows of full rank); otherwise the shift δ grows.
        // The −εI regularization is removed by iterative refinement against the exact
        // system.
        let p = &self.hess;
        let grad = &self.grad;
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
        let mut env = vec![0usize; nk];
        for j in 0..n {
            let f = p.rowidx.get(p.colptr[j]).copied().unwrap_or(j).min(j);
            env[pos_var[j]] = pos_var[f];
        }
        for k in 0..mw {
            env[pos_row[k]] = pos_var[first_col[k]];
        }
        // Dense working rows make the envelope (and the factorization) large: then the
        // QP engine is cheaper.
        let envelope_size: usize = env.iter().enumerate().map(|(i, &f)| i + 1 - f.min(i)).sum();
        if envelope_size > KKT_MAX_ENVELOPE {
            return None;
        }
        let p_scale = p.max_diag().max(BETA_FLOOR);
        // IPOPT's inertia correction: first unshifted, then from a third of the last shift
        // (or a small multiple of the model's scale) up by factors of 8.
        let mut delta = 0.0;
        let mut kkt = std::mem::take(&mut self.sky);
        let mut d = vec![0.0; n];
        let mut lambda = vec![0.0; mw];
        let mut residual: f64 = f64::NAN;
        let mut solved = false;
        for _attempt in 0..EQP_SHIFTS {
            let diag = diag_add + delta;
            kkt.envelope(&env);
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
            for (k, wk) in work.iter().enumerate() {
                if let WorkRow::Bound { var, .. } = *wk {
                    *kkt.at(pos_row[k], pos_var[var]) += 1.0;
                    row_norm_max = row_norm_max.max(1.0);
                } else if let Some(r) = wk.feature_row() {
                    let (idx, val) = pt.jac.row(r);
                    for (&c, &a) in idx.iter().zip(val) {
                        *kkt.at(pos_row[k], pos_var[c]) += a;
                    }
                    row_norm_max = row_norm_max.max(dot(val, val));
                }
            }
            let eps = 1e-12 * (1.0 + row_norm_max / p_diag_min);
            for &pr in &pos_row {
                *kkt.at(pr, pr) -= eps;
            }
            // Sylvester: the pivots' signs, wherever they sit, are the inertia.
            let inertia_ok = kkt.factor_ldl() && (0..nk).filter(|&q| kkt.diag(q) > 0.0).count() == n;
            if !inertia_ok {
                delta = if delta > 0.0 {
                    8.0 * delta
                } else if self.shift > 0.0 {
                    (self.shift / 3.0).max(SHIFT_INIT * p_scale * 1e-4)
                } else {
                    SHIFT_INIT * p_scale
                };
                continue;
            }
            // Right-hand side and residual of the exact KKT system, in the permuted order.
            let kkt_residual = |d: &[f64], lambda: &[f64]| -> (Vec<f64>, f64) {
                let mut r = vec![0.0; nk];
                let mut pd = vec![0.0; n];
                p.mul(d, &mut pd);
                for j in 0..n {
                    r[pos_var[j]] = -grad[j] - pd[j] - diag * d[j];
                }
                for (k, wk) in work.iter().enumerate() {
                    let l = lambda[k];
                    if let WorkRow::Bound { var, .. } = *wk {
                        r[pos_var[var]] -= l;
                    } else if let Some(row) = wk.feature_row() {
                        let (idx, val) = pt.jac.row(row);
                        for (&c, &a) in idx.iter().zip(val) {
                            r[pos_var[c]] -= a * l;
                        }
                    }
                }
                let mut res: f64 = 0.0;
                for (k, wk) in work.iter().enumerate() {
                    let e = row_rhs(wk) - row_dot(wk, d);
                    r[pos_row[k]] = e;
                    res += e.abs();
                }
                (r, res)
            };
            d.iter_mut().for_each(|v| *v = 0.0);
            lambda.iter_mut().for_each(|v| *v = 0.0);
            for pass in 0..4 {
                let (mut r, res) = kkt_residual(&d, &lambda);
                residual = res;
                if pass > 0 && (pass == 3 || mw == 0 || residual <= 1e-12 * (1.0 + pt.errs[2] + pt.errs[3])) {
                    break;
                }
                kkt.solve_ldl(&mut r);
                for j in 0..n {
                    d[j] += r[pos_var[j]];
                }
                for k in 0..mw {
                    lambda[k] += r[pos_row[k]];
                }
            }
            if !d.iter().chain(&lambda).all(|v| v.is_finite()) {
                break;
            }
            solved = true;
            if delta > 0.0 && abs_max(&d) < self.cap {
                // The shift that made the model convex on the working rows' null space also
                // shortens the step there, though the model (negative curvature, or
                // curvature below δ) predicts more decrease further on. Split d into the
                // normal part d_r (the rows' right-hand side) and the tangential part d_g
                // (from −g alone, in the rows' null space), and extend d_g to the model's
                // minimizer along it, at most to the trust radius (a trust-region step).
                let mut rg = vec![0.0; nk];
                for j in 0..n {
                    rg[pos_var[j]] = -grad[j];
                }
                kkt.solve_ldl(&mut rg);
                let dg: Vec<f64> = (0..n).map(|j| rg[pos_var[j]]).collect();
                let dr: Vec<f64> = d.iter().zip(&dg).map(|(a, b)| a - b).collect();
                let mut bg = vec![0.0; n];
                p.mul(&dg, &mut bg);
                let a = 0.5 * dot(&dg, &bg);
                let b = dot(grad, &dg) + dot(&dr, &bg);
                // Largest α with |d_r + α d_g|∞ <= cap.
                let mut alpha_max = f64::INFINITY;
                for (r, g) in dr.iter().zip(&dg) {
                    if g.abs() > 0.0 {
                        let lim = (self.cap - r * g.signum()) / g.abs();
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
            break;
        }
        self.sky = kkt;
        if !solved {
            return None;
        }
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
