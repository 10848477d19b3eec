//! Second-order correction of a rejected full step (against the Maratos effect).

use super::state::{Sqp, SOC_MAX_ROWS};
use crate::eval::Point;
use crate::linalg::Skyline;

impl Sqp {
    /// Second-order correction for the trial point `trial = x + d`: the least-norm
    /// `ĉ` with `∇c(x + d) ĉ = -c(x + d)` over the equality features and the inequality
    /// features that are violated at `trial` or active in the QP, so that `x + d + ĉ`
    /// removes the violation the constraints' curvature added. The trial's own
    /// Jacobian (evaluated anyway) rather than `∇c(x)`: a feature that is only piecewise
    /// smooth (a sum of penetrations, where a new contact starts at `x + d`) gets its
    /// new gradient, which `∇c(x)` does not have.
    pub(super) fn second_order_correction(&self, trial: &Point) -> Option<Vec<f64>> {
        let n = self.n;
        let rows: Vec<usize> = self
            .eq_rows
            .iter()
            .copied()
            .chain(
                self.in_rows
                    .iter()
                    .copied()
                    .filter(|&r| trial.phi[r] > 0.0 || self.dual[r] > 0.0),
            )
            .collect();
        let mw = rows.len();
        let jc = &trial.jac;
        if mw == 0 || mw > SOC_MAX_ROWS {
            return None;
        }
        let mut gram = Skyline::default();
        gram.dense(mw);
        for (k, &rk) in rows.iter().enumerate() {
            let (ik, vk) = jc.row(rk);
            for (l, &rl) in rows.iter().enumerate().take(k + 1) {
                let (il, vl) = jc.row(rl);
                // Sparse dot product of two sorted rows.
                let (mut a, mut b, mut sum) = (0, 0, 0.0);
                while a < ik.len() && b < il.len() {
                    match ik[a].cmp(&il[b]) {
                        std::cmp::Ordering::Less => a += 1,
                        std::cmp::Ordering::Greater => b += 1,
                        std::cmp::Ordering::Equal => {
                            sum += vk[a] * vl[b];
                            a += 1;
                            b += 1;
                        }
                    }
                }
                *gram.at(k, l) = sum;
            }
        }
        let max_diag = gram.max_diag();
        gram.add_diag(1e-10 * (1.0 + max_diag));
        if !gram.factor() {
            return None;
        }
        let mut mu: Vec<f64> = rows.iter().map(|&r| -trial.phi[r]).collect();
        gram.solve(&mut mu);
        let mut corr = vec![0.0; n];
        for (&r, &m) in rows.iter().zip(&mu) {
            let (idx, val) = jc.row(r);
            for (&c, &v) in idx.iter().zip(val) {
                corr[c] += m * v;
            }
        }
        corr.iter().all(|v| v.is_finite()).then_some(corr)
    }
}
