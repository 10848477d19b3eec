//! A dense primal-dual interior-point method (Mehrotra predictor-corrector) for small
//! inequality-form QPs. Each iteration factors the `n x n` matrix `P + Gᵀ diag(λ/s) G`
//! by Cholesky (`G` used row-sparse); the Newton directions are refined against the
//! unassembled system, since the normal equations lose accuracy as complementarity
//! goes to zero. The best iterate is returned.

use super::{Qp, QpSolution, QpStatus};
use crate::linalg::{abs_max, dot, Skyline};

const MAX_ITERATIONS: usize = 50;
const TOLERANCE: f64 = 1e-9;

/// Workspace of the dense interior point.
#[derive(Debug, Default)]
pub(crate) struct DenseIpm {
    kkt: Skyline,
    /// Objective scale: the QP is solved for `c·P, c·q`, multipliers are `c·λ`.
    c: f64,
    s: Vec<f64>,
    rd: Vec<f64>,
    rp: Vec<f64>,
    rc: Vec<f64>,
    w: Vec<f64>,
    dz: Vec<f64>,
    ds: Vec<f64>,
    dl: Vec<f64>,
    dz_aff: Vec<f64>,
    ds_aff: Vec<f64>,
    dl_aff: Vec<f64>,
    tmp: Vec<f64>,
    tmp_m: Vec<f64>,
    best_z: Vec<f64>,
    best_l: Vec<f64>,
}

fn reset(v: &mut Vec<f64>, len: usize) {
    v.clear();
    v.resize(len, 0.0);
}

impl DenseIpm {
    /// Solves `qp` into `sol` (`sol.z`, `sol.lambda`).
    pub(crate) fn solve(&mut self, qp: &Qp, sol: &mut QpSolution) -> QpStatus {
        let status = self.solve_scaled(qp, sol);
        let c = self.c;
        sol.lambda.iter_mut().for_each(|l| *l /= c);
        status
    }

    /// Solves the QP scaled by `self.c` (set here): the unconstrained case directly,
    /// otherwise from CVXOPT's start by predictor-corrector iterations; the best iterate
    /// ends in `sol`.
    fn solve_scaled(&mut self, qp: &Qp, sol: &mut QpSolution) -> QpStatus {
        self.prepare(qp, sol);
        if qp.m() == 0 {
            return self.solve_unconstrained(qp, sol);
        }
        if !self.start(qp, sol) {
            return QpStatus::Failed;
        }
        let best = self.iterate(qp, sol);
        sol.z.clone_from(&self.best_z);
        sol.lambda.clone_from(&self.best_l);
        if best <= TOLERANCE {
            QpStatus::Solved
        } else if best <= 1e-6 {
            QpStatus::Inaccurate
        } else {
            QpStatus::Failed
        }
    }

    /// Sizes the workspace and `sol` for `qp` (all zero) and sets the objective scale.
    fn prepare(&mut self, qp: &Qp, sol: &mut QpSolution) {
        let n = qp.n();
        let m = qp.m();
        reset(&mut sol.z, n);
        reset(&mut sol.lambda, m);
        for v in [&mut self.rd, &mut self.dz, &mut self.dz_aff, &mut self.tmp] {
            reset(v, n);
        }
        for v in [
            &mut self.s,
            &mut self.rp,
            &mut self.rc,
            &mut self.w,
            &mut self.ds,
            &mut self.dl,
            &mut self.ds_aff,
            &mut self.dl_aff,
            &mut self.tmp_m,
        ] {
            reset(v, m);
        }
        let pmax = qp.p.val.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        self.c = 1.0 / abs_max(&qp.q).max(pmax).max(1.0);
    }

    /// Without inequality rows: `P z = -q`.
    fn solve_unconstrained(&mut self, qp: &Qp, sol: &mut QpSolution) -> QpStatus {
        if !self.factor(qp, 0.0) {
            return QpStatus::Failed;
        }
        for (z, q) in sol.z.iter_mut().zip(&qp.q) {
            *z = -self.c * q;
        }
        self.kkt.solve(&mut sol.z);
        if sol.z.iter().all(|v| v.is_finite()) {
            QpStatus::Solved
        } else {
            QpStatus::Failed
        }
    }

    /// The start (as CVXOPT): the solution of the KKT system with unit weights,
    /// `(P + GᵀG) z = -q + Gᵀh`, then `s = h - Gz` and `λ = -s` shifted to be positive.
    /// `false` if that system cannot be factored.
    fn start(&mut self, qp: &Qp, sol: &mut QpSolution) -> bool {
        self.w.iter_mut().for_each(|w| *w = 1.0);
        if !self.factor(qp, 0.0) {
            return false;
        }
        for (t, q) in self.tmp.iter_mut().zip(&qp.q) {
            *t = -self.c * q;
        }
        qp.g.add_transpose_times(&qp.h, &mut self.tmp);
        sol.z.copy_from_slice(&self.tmp);
        self.kkt.solve(&mut sol.z);
        for i in 0..qp.m() {
            self.s[i] = qp.h[i] - qp.g.row_dot(i, &sol.z);
            sol.lambda[i] = -self.s[i];
        }
        shift_positive(&mut self.s);
        shift_positive(&mut sol.lambda);
        true
    }

    /// The interior-point iterations from the start in `sol`, keeping the iterate of
    /// least error in `best_z`, `best_l`; that error.
    fn iterate(&mut self, qp: &Qp, sol: &mut QpSolution) -> f64 {
        let scale_q = 1.0 + self.c * abs_max(&qp.q);
        let scale_h = 1.0 + abs_max(&qp.h);
        let m_f = qp.m() as f64;
        let mut best = f64::INFINITY;
        self.best_z.clone_from(&sol.z);
        self.best_l.clone_from(&sol.lambda);
        for _ in 0..MAX_ITERATIONS {
            self.residuals(qp, sol);
            let gap = dot(&self.s, &sol.lambda);
            let mu = gap / m_f;
            let pobj = self.c * (0.5 * qp.p.quad(&sol.z) + dot(&qp.q, &sol.z));
            let err = (abs_max(&self.rd) / scale_q)
                .max(abs_max(&self.rp) / scale_h)
                .max(gap / (1.0 + pobj.abs()));
            if !err.is_finite() {
                break;
            }
            if err < best {
                best = err;
                self.best_z.clone_from(&sol.z);
                self.best_l.clone_from(&sol.lambda);
            }
            // Stop at convergence, and once complementarity has collapsed (further
            // iterations then only amplify rounding errors).
            if err <= TOLERANCE || gap <= 1e-14 * (1.0 + pobj.abs()) {
                break;
            }
            if !self.predictor_corrector(qp, sol, mu) {
                break;
            }
        }
        best
    }

    /// One Mehrotra predictor-corrector step at complementarity `mu` (the residuals are
    /// current); `false` if the scaled system cannot be factored.
    fn predictor_corrector(&mut self, qp: &Qp, sol: &mut QpSolution, mu: f64) -> bool {
        let m = qp.m();
        for i in 0..m {
            self.w[i] = sol.lambda[i] / self.s[i];
        }
        if !(self.factor(qp, 1e-14) || self.factor(qp, 1e-9)) {
            return false;
        }

        // Predictor (affine scaling).
        for i in 0..m {
            self.rc[i] = self.s[i] * sol.lambda[i];
        }
        let (mut dz, mut ds, mut dl) = (
            std::mem::take(&mut self.dz_aff),
            std::mem::take(&mut self.ds_aff),
            std::mem::take(&mut self.dl_aff),
        );
        self.direction(qp, sol, &mut dz, &mut ds, &mut dl);
        let a_aff = max_step(&self.s, &ds).min(max_step(&sol.lambda, &dl)).min(1.0);
        let mut mu_aff = 0.0;
        for i in 0..m {
            mu_aff += (self.s[i] + a_aff * ds[i]) * (sol.lambda[i] + a_aff * dl[i]);
        }
        mu_aff /= m as f64;
        let sigma = (mu_aff / mu).clamp(0.0, 1.0).powi(3);
        // Corrector.
        for i in 0..m {
            self.rc[i] = self.s[i] * sol.lambda[i] + ds[i] * dl[i] - sigma * mu;
        }
        (self.dz_aff, self.ds_aff, self.dl_aff) = (dz, ds, dl);
        let (mut dz, mut ds, mut dl) = (
            std::mem::take(&mut self.dz),
            std::mem::take(&mut self.ds),
            std::mem::take(&mut self.dl),
        );
        self.direction(qp, sol, &mut dz, &mut ds, &mut dl);
        let a_max = max_step(&self.s, &ds).min(max_step(&sol.lambda, &dl));
        let alpha = (0.99 * a_max).min(1.0);
        for (z, d) in sol.z.iter_mut().zip(&dz) {
            *z += alpha * d;
        }
        for i in 0..m {
            self.s[i] += alpha * ds[i];
            sol.lambda[i] += alpha * dl[i];
        }
        (self.dz, self.ds, self.dl) = (dz, ds, dl);
        true
    }

    /// `rd = c(Pz + q) + Gᵀλ`, `rp = Gz + s - h`.
    fn residuals(&mut self, qp: &Qp, sol: &QpSolution) {
        qp.p.mul(&sol.z, &mut self.rd);
        for (r, q) in self.rd.iter_mut().zip(&qp.q) {
            *r = self.c * (*r + q);
        }
        qp.g.add_transpose_times(&sol.lambda, &mut self.rd);
        for i in 0..qp.m() {
            self.rp[i] = qp.g.row_dot(i, &sol.z) + self.s[i] - qp.h[i];
        }
    }

    /// Factors `c P + Gᵀ diag(w) G + reg·(1 + max diag) I`.
    fn factor(&mut self, qp: &Qp, reg: f64) -> bool {
        let n = qp.n();
        self.kkt.dense(n);
        for j in 0..n {
            for p in qp.p.colptr[j]..qp.p.colptr[j + 1] {
                let i = qp.p.rowidx[p];
                *self.kkt.at(j, i) += self.c * qp.p.val[p];
            }
        }
        for (r, &wr) in self.w.iter().enumerate() {
            let (idx, val) = qp.g.row(r);
            for (a, (&i, &gi)) in idx.iter().zip(val).enumerate() {
                let wgi = wr * gi;
                for (&k, &gk) in idx[..=a].iter().zip(&val[..=a]) {
                    *self.kkt.at(i, k) += wgi * gk;
                }
            }
        }
        if reg > 0.0 {
            let d = reg * (1.0 + self.kkt.max_diag());
            self.kkt.add_diag(d);
        }
        self.kkt.factor()
    }

    /// Newton direction for the complementarity residual `self.rc`:
    /// `P Δz + Gᵀ Δλ = -rd`, `G Δz + Δs = -rp`, `λ∘Δs + s∘Δλ = -rc`, solved through the
    /// normal equations and refined twice on the first equation.
    fn direction(&mut self, qp: &Qp, sol: &QpSolution, dz: &mut [f64], ds: &mut [f64], dl: &mut [f64]) {
        let m = qp.m();
        // rhs = -rd - Gᵀ[(-rc + λ∘rp)/s]
        for (t, r) in self.tmp.iter_mut().zip(&self.rd) {
            *t = -r;
        }
        for i in 0..m {
            self.tmp_m[i] = -(-self.rc[i] + sol.lambda[i] * self.rp[i]) / self.s[i];
        }
        qp.g.add_transpose_times(&self.tmp_m, &mut self.tmp);
        dz.copy_from_slice(&self.tmp);
        self.kkt.solve(dz);
        self.complete(qp, sol, dz, ds, dl);
        for _ in 0..2 {
            // e = -rd - c P Δz - Gᵀ Δλ, evaluated without the assembled matrix.
            qp.p.mul(dz, &mut self.tmp);
            for (t, r) in self.tmp.iter_mut().zip(&self.rd) {
                *t = -r - self.c * *t;
            }
            for (t, l) in self.tmp_m.iter_mut().zip(dl.iter()) {
                *t = -l;
            }
            qp.g.add_transpose_times(&self.tmp_m, &mut self.tmp);
            if abs_max(&self.tmp) <= 1e-15 * (1.0 + abs_max(&self.rd)) {
                break;
            }
            self.kkt.solve(&mut self.tmp);
            for (d, e) in dz.iter_mut().zip(&self.tmp) {
                *d += e;
            }
            self.complete(qp, sol, dz, ds, dl);
        }
    }

    /// `Δs` and `Δλ` from `Δz` (the second and third Newton equations, exactly).
    fn complete(&self, qp: &Qp, sol: &QpSolution, dz: &[f64], ds: &mut [f64], dl: &mut [f64]) {
        for i in 0..qp.m() {
            ds[i] = -self.rp[i] - qp.g.row_dot(i, dz);
            dl[i] = (-self.rc[i] - sol.lambda[i] * ds[i]) / self.s[i];
        }
    }
}

/// Largest `a` in `(0, ∞)` with `v + a dv >= 0` (∞ if no entry decreases).
fn max_step(v: &[f64], dv: &[f64]) -> f64 {
    let mut a = f64::INFINITY;
    for (&x, &d) in v.iter().zip(dv) {
        if d < 0.0 {
            a = a.min(-x / d);
        }
    }
    a
}

/// Moves `v` into the positive orthant as CVXOPT's initialization does.
fn shift_positive(v: &mut [f64]) {
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    let norm = abs_max(v).max(1.0);
    if min <= 1e-8 * norm {
        let shift = 1.0 - min.min(0.0);
        for x in v.iter_mut() {
            *x += shift;
        }
    }
    for x in v.iter_mut() {
        if *x <= 0.0 {
            *x = 1.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_qp() {
        // min ½(z0² + z1²) - 2 z0 - z1  s.t. z0 <= 1, z1 <= 2, -z0 <= 0  → z = (1, 1)
        let mut qp = Qp::default();
        let mut j = crate::linalg::Csr::default();
        j.assign_triplets("t", 2, 2, &[(0, 0, 1.0), (1, 1, 1.0)]).unwrap();
        let mut jt = crate::linalg::Csr::default();
        j.transpose_into(&mut jt);
        qp.p.assign_gauss_newton(&j, &jt, &[1.0, 1.0], None, &[0.0, 0.0]);
        qp.q = vec![-2.0, -1.0];
        qp.g.clear_rows(2);
        qp.g.push_entry(0, 1.0);
        qp.g.end_row();
        qp.g.push_entry(1, 1.0);
        qp.g.end_row();
        qp.g.push_entry(0, -1.0);
        qp.g.end_row();
        qp.h = vec![1.0, 2.0, 0.0];
        let mut sol = QpSolution::default();
        let st = DenseIpm::default().solve(&qp, &mut sol);
        assert_eq!(st, QpStatus::Solved);
        assert!((sol.z[0] - 1.0).abs() < 1e-8 && (sol.z[1] - 1.0).abs() < 1e-8);
        assert!((sol.lambda[0] - 1.0).abs() < 1e-7 && sol.lambda[1].abs() < 1e-7);
    }
}
