//! The elastic QP: assembling it for the QP engine, and the step with `ν` steering.

use super::state::{BoxRow, Sqp, Step, BETA_FLOOR, NU_MAX};
use crate::eval::{Point, Problem};
use crate::linalg::{abs_max, dot};
use crate::qp::QpStatus;
use crate::QpBackend;

impl Sqp {
    /// Assembles the elastic QP at `pt` with penalty `nu` and damping `diag_add`; with
    /// `feasibility` the cost terms are dropped (the QP then minimizes the linearized
    /// violation, regularized by `diag_add`).
    pub(super) fn assemble(&mut self, prob: &Problem, pt: &Point, diag_add: f64, nu: f64, feasibility: bool) {
        let n = self.n;
        let (ne, ni) = (self.eq_rows.len(), self.in_rows.len());
        let nz = n + ne + ni;
        self.qp.p.clone_from(&self.hess_qp);
        if feasibility {
            self.qp.p.val.iter_mut().for_each(|v| *v = 0.0);
        }
        for j in 0..n {
            let pos = self.qp.p.diag_pos(j);
            self.qp.p.val[pos] += diag_add;
        }
        self.qp.p.extend_zero_diag(ne + ni);
        self.qp.q.clear();
        if feasibility {
            self.qp.q.resize(n, 0.0);
        } else {
            self.qp.q.extend_from_slice(&self.grad_qp);
        }
        self.qp.q.resize(nz, nu);
        let (g, h) = (&mut self.qp.g, &mut self.qp.h);
        g.clear_rows(nz);
        h.clear();
        for (k, &r) in self.eq_rows.iter().enumerate() {
            let (idx, val) = pt.jac.row(r);
            for sign in [1.0, -1.0] {
                for (&c, &v) in idx.iter().zip(val) {
                    g.push_entry(c, sign * v);
                }
                g.push_entry(n + k, -1.0);
                g.end_row();
                h.push(-sign * pt.phi[r]);
            }
        }
        for (k, &r) in self.in_rows.iter().enumerate() {
            let (idx, val) = pt.jac.row(r);
            for (&c, &v) in idx.iter().zip(val) {
                g.push_entry(c, v);
            }
            g.push_entry(n + ne + k, -1.0);
            g.end_row();
            h.push(-pt.phi[r]);
            g.push_entry(n + ne + k, -1.0);
            g.end_row();
            h.push(0.0);
        }
        // The trust region |d_i| <= cap, intersected with the variable bounds.
        self.box_rows.clear();
        for i in 0..n {
            let (mut below, mut above) = (self.cap, self.cap);
            if prob.bounded[i] {
                below = below.min((pt.x[i] - prob.lo[i]).max(0.0));
                above = above.min((prob.hi[i] - pt.x[i]).max(0.0));
            }
            if below.is_finite() {
                g.push_entry(i, -1.0);
                g.end_row();
                h.push(below);
                self.box_rows.push(BoxRow {
                    var: i,
                    side: -1,
                    is_bound: below < self.cap,
                });
            }
            if above.is_finite() {
                g.push_entry(i, 1.0);
                g.end_row();
                h.push(above);
                self.box_rows.push(BoxRow {
                    var: i,
                    side: 1,
                    is_bound: above < self.cap,
                });
            }
        }
    }

    /// Linearized violation `Σ |h + ∇h d| + Σ max(0, g + ∇g d)` at `pt`.
    pub(super) fn linear_violation(&self, pt: &Point, d: &[f64]) -> f64 {
        let mut v = 0.0;
        for &r in &self.eq_rows {
            v += (pt.phi[r] + pt.jac.row_dot(r, d)).abs();
        }
        for &r in &self.in_rows {
            v += (pt.phi[r] + pt.jac.row_dot(r, d)).max(0.0);
        }
        v
    }
    /// The least linearized violation within the ℓ∞ radius `radius` (a feasibility QP),
    /// `None` if the QP engine fails. A model built at `pt` is required.
    pub(super) fn least_linear_violation(&mut self, prob: &Problem, pt: &Point, radius: f64) -> Option<f64> {
        self.ensure_convex(pt);
        let scale = self.hess_qp.max_diag().max(BETA_FLOOR);
        let cap = std::mem::replace(&mut self.cap, radius);
        let lambda = std::mem::take(&mut self.sol.lambda);
        self.assemble(prob, pt, 1e-6 * scale, 1.0, true);
        self.cap = cap;
        let solved = self.engine.solve(&self.qp, &mut self.sol) != QpStatus::Failed;
        let v = if solved {
            let d: Vec<f64> = self.sol.z.get(..self.n)?.to_vec();
            Some(self.linear_violation(pt, &d))
        } else {
            None
        };
        self.sol.lambda = lambda;
        v
    }

    /// Solves the QP at `pt`, raising `ν` while that removes linearized violation that
    /// the linearization allows to remove (compared with the least violation within the
    /// trust region, found by a feasibility QP). `None` if the QP engine fails.
    pub(super) fn compute_step(&mut self, prob: &Problem, pt: &Point) -> Option<Step> {
        let n = self.n;
        let v = pt.violation();
        let shortcut = self.backend == QpBackend::Auto;
        let eqp_scale = self.hess.max_diag().max(BETA_FLOOR);
        if let Some(step) = shortcut
            .then(|| self.try_equality_step(prob, pt, self.beta_rel * eqp_scale))
            .flatten()
        {
            self.eqp_steps += 1;
            return Some(step);
        }
        self.ensure_convex(pt);
        let scale = self.hess_qp.max_diag().max(BETA_FLOOR);
        let mut v_feas: Option<f64> = None;
        let mut raises = 0;
        loop {
            self.assemble(prob, pt, self.beta_rel * scale, self.nu, false);
            if self.engine.solve(&self.qp, &mut self.sol) == QpStatus::Failed {
                return None;
            }
            let d: Vec<f64> = self.sol.z.get(..n)?.to_vec();
            let v_lin = self.linear_violation(pt, &d);
            let eps = 1e-9 + 1e-6 * v;
            if v_lin > eps && self.nu < NU_MAX && raises < 12 {
                let best = match v_feas {
                    Some(b) => b,
                    None => {
                        let lambda = std::mem::take(&mut self.sol.lambda);
                        self.assemble(prob, pt, 1e-6 * scale, 1.0, true);
                        let b = if self.engine.solve(&self.qp, &mut self.sol) == QpStatus::Failed {
                            0.0
                        } else {
                            let df: Vec<f64> = self.sol.z.get(..n)?.to_vec();
                            self.linear_violation(pt, &df)
                        };
                        self.sol.lambda = lambda;
                        v_feas = Some(b);
                        b
                    }
                };
                if v_lin > best + 0.1 * (v - best).max(0.0) + eps {
                    self.nu = (self.nu * 10.0).min(NU_MAX);
                    raises += 1;
                    continue;
                }
            }
            // Multipliers per feature entry: eq = λ⁺ − λ⁻, ineq = λ.
            let mut lambda_max: f64 = 0.0;
            self.dual.iter_mut().for_each(|x| *x = 0.0);
            for (k, &r) in self.eq_rows.iter().enumerate() {
                let l = self.sol.lambda.get(2 * k).copied().unwrap_or(0.0)
                    - self.sol.lambda.get(2 * k + 1).copied().unwrap_or(0.0);
                self.dual[r] = l;
                lambda_max = lambda_max.max(l.abs());
            }
            let off = 2 * self.eq_rows.len();
            for (k, &r) in self.in_rows.iter().enumerate() {
                let l = self.sol.lambda.get(off + 2 * k).copied().unwrap_or(0.0).max(0.0);
                self.dual[r] = l;
                lambda_max = lambda_max.max(l);
            }
            // Bounds whose rows carry a multiplier are active (the next model treats them
            // as constraints when convexifying).
            let box_off = off + 2 * self.in_rows.len();
            let l_tol = 1e-6 * (1.0 + abs_max(&self.sol.lambda));
            self.bound_active.iter_mut().for_each(|b| *b = 0);
            for (
                k,
                &BoxRow {
                    var: i,
                    side,
                    is_bound,
                },
            ) in self.box_rows.iter().enumerate()
            {
                let row = box_off + k;
                let Some(&hb) = self.qp.h.get(row) else { continue };
                // The step must reach the bound and the bound must carry a multiplier.
                let slack = hb - f64::from(side) * d[i];
                let reaches = slack <= 1e-4 * (1.0 + hb.abs());
                if is_bound && reaches && self.sol.lambda.get(row).is_some_and(|&l| l > l_tol) {
                    self.bound_active[i] = side;
                }
            }
            let gd = dot(&self.grad, &d);
            let dbd = self.hess.quad(&d);
            return Some(Step {
                d,
                v_lin,
                gd,
                dbd,
                lambda_max,
            });
        }
    }
}
