//! A dense primal-dual interior-point method (Mehrotra predictor-corrector) for small
//! inequality-form QPs. Each iteration factors the `n x n` matrix `P + Gᵀ diag(λ/s) G`
//! by Cholesky; `G` is used row-sparse.

use super::{Qp, QpSolution, QpStatus};
use crate::linalg::{abs_max, Skyline};

const MAX_ITERATIONS: usize = 60;
const TOLERANCE: f64 = 1e-9;

/// Workspace of the dense interior point.
#[derive(Debug, Default)]
pub(crate) struct DenseIpm {
    kkt: Skyline,
    /// Objective scale: the QP is solved for `c·P, c·q`, multipliers are `c·λ`.
    c: f64,
    last_it: usize,
    s: Vec<f64>,
    gz: Vec<f64>,
    rd: Vec<f64>,
    rp: Vec<f64>,
    dz: Vec<f64>,
    ds: Vec<f64>,
    dl: Vec<f64>,
    dz_aff: Vec<f64>,
    ds_aff: Vec<f64>,
    dl_aff: Vec<f64>,
    rc: Vec<f64>,
    tmp: Vec<f64>,
}

impl DenseIpm {
    /// Solves `qp` into `sol` (`sol.z`, `sol.lambda`).
    pub(crate) fn solve(&mut self, qp: &Qp, sol: &mut QpSolution) -> QpStatus {
        let status = self.solve_scaled(qp, sol);
        if status != QpStatus::Solved && std::env::var("RY_SQP_DEBUG").is_ok() {
            println!("dense qp {status:?}: n {} m {} c {:.3e} it {}", qp.n(), qp.m(), self.c, self.last_it);
        }
        let c = self.c;
        sol.lambda.iter_mut().for_each(|l| *l /= c);
        status
    }

    fn solve_scaled(&mut self, qp: &Qp, sol: &mut QpSolution) -> QpStatus {
        let n = qp.n();
        let m = qp.m();
        sol.z.clear();
        sol.z.resize(n, 0.0);
        sol.lambda.clear();
        sol.lambda.resize(m, 0.0);
        for v in [&mut self.rd, &mut self.dz, &mut self.dz_aff, &mut self.tmp] {
            v.clear();
            v.resize(n, 0.0);
        }
        for v in [
            &mut self.s,
            &mut self.gz,
            &mut self.rp,
            &mut self.ds,
            &mut self.dl,
            &mut self.ds_aff,
            &mut self.dl_aff,
            &mut self.rc,
        ] {
            v.clear();
            v.resize(m, 0.0);
        }
        let pmax = qp.p.val.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        self.c = 1.0 / abs_max(&qp.q).max(pmax).max(1.0);
        if m == 0 {
            // Unconstrained: P z = -q.
            if !self.factor(qp, &[], 0.0) {
                return QpStatus::Failed;
            }
                for (z, q) in sol.z.iter_mut().zip(&qp.q) {
                *z = -self.c * q;
            }
            self.kkt.solve(&mut sol.z);
            return if sol.z.iter().all(|v| v.is_finite()) { QpStatus::Solved } else { QpStatus::Failed };
        }

        // Start: the solution of the equality-relaxed KKT system with unit weights
        // (P + GᵀG) z = -q + Gᵀh, then s and λ shifted into the positive orthant.
        let ones = vec![1.0; m];
        if !self.factor(qp, &ones, 0.0) {
            return QpStatus::Failed;
        }
        for (t, q) in self.tmp.iter_mut().zip(&qp.q) {
            *t = -self.c * q;
        }
        qp.g.add_transpose_times(&qp.h, &mut self.tmp);
        sol.z.copy_from_slice(&self.tmp);
        self.kkt.solve(&mut sol.z);
        for i in 0..m {
            self.gz[i] = qp.g.row_dot(i, &sol.z);
            self.s[i] = qp.h[i] - self.gz[i];
            sol.lambda[i] = -self.s[i];
        }
        shift_positive(&mut self.s);
        shift_positive(&mut sol.lambda);

        let scale_q = 1.0 + self.c * abs_max(&qp.q);
        let scale_h = 1.0 + abs_max(&qp.h);
        let m_f = m as f64;
        let mut status = QpStatus::Failed;
        for it in 0..MAX_ITERATIONS {
            self.last_it = it;
            // Residuals.
            qp.p.mul(&sol.z, &mut self.rd);
            for (r, q) in self.rd.iter_mut().zip(&qp.q) {
                *r = self.c * (*r + q);
            }
            qp.g.add_transpose_times(&sol.lambda, &mut self.rd);
            for i in 0..m {
                self.gz[i] = qp.g.row_dot(i, &sol.z);
                self.rp[i] = self.gz[i] + self.s[i] - qp.h[i];
            }
            let gap: f64 = self.s.iter().zip(&sol.lambda).map(|(s, l)| s * l).sum();
            let mu = gap / m_f;
            let pobj = self.c * (0.5 * qp.p.quad(&sol.z) + crate::linalg::dot(&qp.q, &sol.z));
            let rd_n = abs_max(&self.rd);
            let rp_n = abs_max(&self.rp);
            if !(rd_n.is_finite() && rp_n.is_finite() && gap.is_finite()) {
                return QpStatus::Failed;
            }
            if std::env::var("RY_QP_TRACE").is_ok() {
                println!("  ipm it {it}: rd {rd_n:.2e} rp {rp_n:.2e} gap {gap:.2e} pobj {pobj:.4e}");
            }
            if rd_n <= TOLERANCE * scale_q && rp_n <= TOLERANCE * scale_h && gap <= TOLERANCE * (1.0 + pobj.abs()) {
                return QpStatus::Solved;
            }
            status = if rd_n <= 1e-6 * scale_q && rp_n <= 1e-6 * scale_h && gap <= 1e-6 * (1.0 + pobj.abs()) {
                QpStatus::Inaccurate
            } else {
                QpStatus::Failed
            };
            // Once complementarity has collapsed, further iterations only amplify the
            // rounding errors of the normal equations.
            if gap <= 1e-14 * (1.0 + pobj.abs()) {
                return status;
            }

            for i in 0..m {
                self.rc[i] = sol.lambda[i] / self.s[i];
            }
            let weights = std::mem::take(&mut self.rc);
            let factored = self.factor(qp, &weights, 1e-14) || self.factor(qp, &weights, 1e-9);
            self.rc = weights;
            if !factored {
                return status;
            }

            // Predictor (affine scaling).
            for i in 0..m {
                self.rc[i] = self.s[i] * sol.lambda[i];
            }
            self.direction(qp, sol, true);
            let a_aff = max_step(&self.s, &self.ds_aff).min(max_step(&sol.lambda, &self.dl_aff)).min(1.0);
            let mut mu_aff = 0.0;
            for i in 0..m {
                mu_aff += (self.s[i] + a_aff * self.ds_aff[i]) * (sol.lambda[i] + a_aff * self.dl_aff[i]);
            }
            mu_aff /= m_f;
            let sigma = (mu_aff / mu).clamp(0.0, 1.0).powi(3);

            // Corrector.
            for i in 0..m {
                self.rc[i] = self.s[i] * sol.lambda[i] + self.ds_aff[i] * self.dl_aff[i] - sigma * mu;
            }
            self.direction(qp, sol, false);
            let a_max = max_step(&self.s, &self.ds).min(max_step(&sol.lambda, &self.dl));
            let alpha = (0.99 * a_max).min(1.0);
            for (z, d) in sol.z.iter_mut().zip(&self.dz) {
                *z += alpha * d;
            }
            for i in 0..m {
                self.s[i] += alpha * self.ds[i];
                sol.lambda[i] += alpha * self.dl[i];
            }
        }
        status
    }

    /// Factors `P + Gᵀ diag(w) G + reg·(1 + max diag) I`.
    fn factor(&mut self, qp: &Qp, w: &[f64], reg: f64) -> bool {
        let n = qp.n();
        self.kkt.dense(n);
        for j in 0..n {
            for p in qp.p.colptr[j]..qp.p.colptr[j + 1] {
                let i = qp.p.rowidx[p];
                *self.kkt.at(j, i) += self.c * qp.p.val[p];
            }
        }
        for (r, &wr) in w.iter().enumerate() {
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

    /// Newton direction for the complementarity residual in `self.rc`, into the
    /// affine (`aff`) or the final buffers.
    fn direction(&mut self, qp: &Qp, sol: &QpSolution, aff: bool) {
        let m = qp.m();
        // rhs = -rd - Gᵀ[(-rc + λ∘rp)/s]
        for (t, r) in self.tmp.iter_mut().zip(&self.rd) {
            *t = -r;
        }
        let mut coeff = std::mem::take(&mut self.gz);
        for i in 0..m {
            coeff[i] = -(-self.rc[i] + sol.lambda[i] * self.rp[i]) / self.s[i];
        }
        qp.g.add_transpose_times(&coeff, &mut self.tmp);
        self.gz = coeff;
        let (dz, ds, dl) = if aff {
            (&mut self.dz_aff, &mut self.ds_aff, &mut self.dl_aff)
        } else {
            (&mut self.dz, &mut self.ds, &mut self.dl)
        };
        dz.copy_from_slice(&self.tmp);
        self.kkt.solve(dz);
        for i in 0..m {
            let gdz = qp.g.row_dot(i, dz);
            ds[i] = -self.rp[i] - gdz;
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
