//! [`Method::Sqp`](crate::Method::Sqp): sequential quadratic programming with a
//! Gauss-Newton model and an elastic (ℓ1) QP, globalized by an ℓ1-merit line search.
//!
//! At an iterate `x` with features `φ`, Jacobian `J`, the step `d` solves
//!
//! ```text
//!   min_{d, s, t}  ½ dᵀ(B + βI)d + gᵀd + ν (Σ s_j + Σ t_i)
//!   s.t.  |h_j + ∇h_j d| <= s_j         (eq)
//!         g_i + ∇g_i d   <= t_i, t_i >= 0 (ineq, ineqB, ineqP)
//!         lo - x <= d <= hi - x        (only rows of coordinates within reach of a bound)
//! ```
//!
//! with `B = 2 J_sosᵀ J_sos + H_f` (the f-Hessian shifted to be positive semidefinite
//! if needed), `g = ∇(f + sos)`. The QP is always feasible, so inconsistent
//! linearizations (unreachable targets, rank loss at singularities) need no special
//! mode: the step then minimizes the linearized violation. `ν` is raised when the QP
//! leaves a linearized violation that a larger `ν` could remove, and lowered towards
//! the multipliers once `x` is feasible; `β` follows the model's prediction quality
//! (Levenberg-Marquardt / Nielsen). Steps longer than `5 · step_max` in any coordinate
//! are scaled down. The line search backtracks on `F + ν V` (`V` = ℓ1 violation) with
//! the Armijo constant `wolfe`.
//!
//! Convergence: `max |d| <= 0.1 · stop_tolerance` with `eq` and `ineq` within
//! `constraint_tolerance` (if `constraint_tolerance <= 0`: within `1e-3`); the other
//! stopping rules are those of [`StopReason`].

use crate::eval::{Point, Problem};
use crate::linalg::{abs_max, dot, Csr, Skyline, SymUpper};
use crate::nlp::ObjectiveType;
use crate::options::DENSE_QP_MAX_VARS;
use crate::penalty::non_finite_at_start;
use crate::qp::{Qp, QpEngine, QpSolution, QpStatus};
use crate::solver::{MethodOutcome, StopReason};
use crate::{OptimError, SolverOptions};

const NU_MIN: f64 = 1e-6;
const NU_MAX: f64 = 1e9;
const BETA_REL_MIN: f64 = 1e-9;
const BETA_REL_MAX: f64 = 1e8;
const BETA_FLOOR: f64 = 1e-6;

struct Sqp {
    n: usize,
    eq_rows: Vec<usize>,
    in_rows: Vec<usize>,
    /// Gauss-Newton weight of each feature row: 2 for sos, 0 otherwise.
    weight: Vec<f64>,
    engine: QpEngine,
    qp: Qp,
    sol: QpSolution,
    jt: Csr,
    hess: SymUpper,
    grad: Vec<f64>,
    zeros: Vec<f64>,
    nu: f64,
    beta_rel: f64,
    cap: f64,
    tol_c: f64,
    dual: Vec<f64>,
}

/// The step of one QP solve and what the line search needs of it.
struct Step {
    d: Vec<f64>,
    /// Linearized ℓ1 violation at `x + d`.
    v_lin: f64,
    /// `gᵀd`.
    gd: f64,
    /// `dᵀ B d` (without damping).
    dbd: f64,
    /// Largest multiplier magnitude.
    lambda_max: f64,
}

impl Sqp {
    fn new(prob: &Problem, opts: &SolverOptions) -> Self {
        let mut eq_rows = Vec::new();
        let mut in_rows = Vec::new();
        let mut weight = vec![0.0; prob.m];
        for (i, t) in prob.types.iter().enumerate() {
            match t {
                ObjectiveType::Eq => eq_rows.push(i),
                t if t.is_inequality() => in_rows.push(i),
                ObjectiveType::Sos => weight[i] = 2.0,
                _ => {}
            }
        }
        let tol_c = if opts.constraint_tolerance > 0.0 { opts.constraint_tolerance } else { 1e-3 };
        Self {
            n: prob.n,
            eq_rows,
            in_rows,
            weight,
            engine: QpEngine::new(opts.qp_backend),
            qp: Qp::default(),
            sol: QpSolution::default(),
            jt: Csr::default(),
            hess: SymUpper::default(),
            grad: vec![0.0; prob.n],
            zeros: vec![0.0; prob.n],
            nu: 1.0,
            beta_rel: (1e-3 * opts.damping).clamp(BETA_REL_MIN, BETA_REL_MAX),
            cap: if opts.step_max > 0.0 { 5.0 * opts.step_max } else { f64::INFINITY },
            tol_c,
            dual: vec![0.0; prob.m],
        }
    }

    fn feasible(&self, pt: &Point) -> bool {
        pt.errs[2] <= self.tol_c && pt.errs[3] <= self.tol_c
    }

    /// Gradient and Gauss-Newton Hessian of `f + sos` at `pt`; returns the shift that
    /// makes the Hessian positive semidefinite (0 without f-Hessian).
    fn build_model(&mut self, prob: &Problem, pt: &Point) -> f64 {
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
        self.hess.assign_gauss_newton(&pt.jac, &self.jt, &self.weight, pt.f_hess.as_ref(), &self.zeros);
        pt.f_hess.as_ref().map_or(0.0, |_| convexify_shift(&self.hess))
    }

    /// Assembles the elastic QP at `pt` for the current `ν` and damping `diag_add`.
    fn assemble(&mut self, prob: &Problem, pt: &Point, diag_add: f64) {
        let n = self.n;
        let (ne, ni) = (self.eq_rows.len(), self.in_rows.len());
        let nz = n + ne + ni;
        // P: the model Hessian plus damping, zero on the elastic variables.
        self.qp.p.n = n;
        self.qp.p.colptr.clone_from(&self.hess.colptr);
        self.qp.p.rowidx.clone_from(&self.hess.rowidx);
        self.qp.p.val.clone_from(&self.hess.val);
        for j in 0..n {
            let pos = self.qp.p.diag_pos(j);
            self.qp.p.val[pos] += diag_add;
        }
        self.qp.p.extend_zero_diag(ne + ni);
        self.qp.q.clear();
        self.qp.q.extend_from_slice(&self.grad);
        self.qp.q.resize(nz, self.nu);
        let g = &mut self.qp.g;
        let h = &mut self.qp.h;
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
        for i in 0..n {
            if !prob.bounded[i] {
                continue;
            }
            let below = pt.x[i] - prob.lo[i];
            let above = prob.hi[i] - pt.x[i];
            if below < self.cap {
                g.push_entry(i, -1.0);
                g.end_row();
                h.push(below.max(0.0));
            }
            if above < self.cap {
                g.push_entry(i, 1.0);
                g.end_row();
                h.push(above.max(0.0));
            }
        }
    }

    /// Linearized violation `Σ |h + ∇h d| + Σ max(0, g + ∇g d)` at `pt`.
    fn linear_violation(&self, pt: &Point, d: &[f64]) -> f64 {
        let mut v = 0.0;
        for &r in &self.eq_rows {
            v += (pt.phi[r] + pt.jac.row_dot(r, d)).abs();
        }
        for &r in &self.in_rows {
            v += (pt.phi[r] + pt.jac.row_dot(r, d)).max(0.0);
        }
        v
    }

    /// Solves the QP at `pt` (raising `ν` while that removes linearized violation).
    /// `None` if the QP engine fails.
    fn compute_step(&mut self, prob: &Problem, pt: &Point, shift: f64) -> Option<Step> {
        let n = self.n;
        let scale = (self.hess.max_diag() + shift).max(BETA_FLOOR);
        let v = pt.violation();
        let mut raises = 0;
        loop {
            let diag_add = shift + self.beta_rel * scale;
            self.assemble(prob, pt, diag_add);
            let status = self.engine.solve(&self.qp, &mut self.sol);
            if status == QpStatus::Failed {
                return None;
            }
            let d: Vec<f64> = self.sol.z.get(..n)?.to_vec();
            let v_lin = self.linear_violation(pt, &d);
            if v_lin > 1e-9 + 1e-6 * v && self.nu < NU_MAX && raises < 12 {
                self.nu = (self.nu * 10.0).min(NU_MAX);
                raises += 1;
                continue;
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
            let gd = dot(&self.grad, &d);
            let dbd = self.hess.quad(&d) + shift * dot(&d, &d);
            return Some(Step { d, v_lin, gd, dbd, lambda_max });
        }
    }
}

/// Shift `σ >= 0` such that `H + σI` is positive semidefinite: the smallest of
/// `0, 1e-8·s, 1e-6·s, …` that lets a Cholesky succeed for small `n`, the Gershgorin
/// bound otherwise.
fn convexify_shift(h: &SymUpper) -> f64 {
    let gersh = h.gershgorin_min();
    if gersh >= 0.0 {
        return 0.0;
    }
    let bound = -gersh;
    if h.n <= DENSE_QP_MAX_VARS {
        let s = h.max_diag().abs().max(bound).max(1e-12);
        let mut sky = Skyline::default();
        let mut shift = 0.0;
        while shift < bound {
            sky.assign_sym_upper(h);
            sky.add_diag(shift);
            if sky.factor() {
                return shift;
            }
            shift = if shift == 0.0 { 1e-8 * s } else { shift * 10.0 };
        }
    }
    bound
}

/// Runs the SQP method from `x0`.
pub(crate) fn solve(
    prob: &mut Problem,
    opts: &SolverOptions,
    x0: &[f64],
    dual0: Option<&[f64]>,
) -> Result<MethodOutcome, OptimError> {
    let n = prob.n;
    let mut sqp = Sqp::new(prob, opts);
    if let Some(d) = dual0 {
        if d.len() == prob.m {
            sqp.nu = sqp.nu.max(2.0 * abs_max(d));
            sqp.dual.copy_from_slice(d);
        }
    }
    let mut x = x0.to_vec();
    prob.clip(&mut x);
    let mut pt = Point::default();
    if !prob.evaluate(&x, &mut pt)? {
        return Err(non_finite_at_start(&pt));
    }
    let mut trial = Point::default();
    let mut y = vec![0.0; n];
    let mut iterations = 0;
    let mut tiny_x = 0;
    let mut tiny_f = 0;
    let mut failures = 0;
    let x_tol = 0.1 * opts.stop_tolerance;

    let stop = loop {
        if iterations >= opts.stop_inners {
            break StopReason::MaxIterations;
        }
        iterations += 1;
        let shift = sqp.build_model(prob, &pt);
        let Some(mut step) = sqp.compute_step(prob, &pt, shift) else {
            // A failed QP is retried with much more damping; repeated failure ends the solve.
            sqp.beta_rel = (sqp.beta_rel * 100.0).min(BETA_REL_MAX);
            failures += 1;
            if failures > 3 {
                break StopReason::QpFailed;
            }
            continue;
        };
        // Scale overly long steps; the linearized violation is re-evaluated for the
        // scaled step (by convexity it is at most the interpolation).
        let dmax = abs_max(&step.d);
        if dmax > sqp.cap {
            let s = sqp.cap / dmax;
            step.d.iter_mut().for_each(|v| *v *= s);
            step.gd *= s;
            step.dbd *= s * s;
            step.v_lin = sqp.linear_violation(&pt, &step.d);
        }
        let dmax = abs_max(&step.d);
        let v = pt.violation();
        let merit = pt.cost() + sqp.nu * v;
        if opts.verbose > 1 {
            println!(
                "--sqp-- it: {iterations:4}  evals: {:4}  F: {:.6e}  V: {:.3e}  |d|: {:.3e}  nu: {:.2e}  beta: {:.2e}",
                prob.evals,
                pt.cost(),
                v,
                dmax,
                sqp.nu,
                sqp.beta_rel
            );
        }
        if dmax <= x_tol {
            break if sqp.feasible(&pt) { StopReason::Converged } else { StopReason::LocallyInfeasible };
        }
        let slope = step.gd + sqp.nu * (step.v_lin - v);
        let pred = -(step.gd + 0.5 * step.dbd) + sqp.nu * (v - step.v_lin);
        if slope >= 0.0 || pred <= 0.0 {
            // Not a descent direction for the merit: the QP answer is unusable.
            sqp.beta_rel = (sqp.beta_rel * 100.0).min(BETA_REL_MAX);
            failures += 1;
            if failures > 3 {
                break if sqp.feasible(&pt) { StopReason::Converged } else { StopReason::QpFailed };
            }
            continue;
        }

        // Backtracking line search on the ℓ1 merit.
        let mut alpha = 1.0;
        let mut line_steps = 0;
        let mut accepted = false;
        let mut out_of_evals = false;
        let mut merit_y = f64::NAN;
        loop {
            if prob.evals >= opts.stop_evals {
                out_of_evals = true;
                break;
            }
            for i in 0..n {
                y[i] = pt.x[i] + alpha * step.d[i];
            }
            prob.clip(&mut y);
            let finite = prob.evaluate(&y, &mut trial)?;
            merit_y = if finite { trial.cost() + sqp.nu * trial.violation() } else { f64::NAN };
            if merit_y <= merit + opts.wolfe * alpha * slope {
                accepted = true;
                break;
            }
            line_steps += 1;
            if line_steps > opts.stop_line_steps {
                break;
            }
            alpha *= opts.step_dec;
        }
        if out_of_evals {
            break StopReason::MaxEvals;
        }
        if !accepted {
            sqp.beta_rel = (sqp.beta_rel * 16.0).min(BETA_REL_MAX);
            failures += 1;
            tiny_x += 1;
            if failures > 3 || tiny_x > opts.stop_tiny_steps {
                break StopReason::LineSearchFailed;
            }
            continue;
        }
        failures = 0;
        // Levenberg-Marquardt damping from the model's prediction quality.
        if alpha >= 1.0 {
            let rho = (merit - merit_y) / pred;
            let factor = (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
            sqp.beta_rel = (sqp.beta_rel * factor.min(4.0)).clamp(BETA_REL_MIN, BETA_REL_MAX);
        } else {
            sqp.beta_rel = (sqp.beta_rel * 4.0).min(BETA_REL_MAX);
        }
        let moved = alpha * dmax;
        let decrease = merit - merit_y;
        std::mem::swap(&mut pt, &mut trial);
        let feasible = sqp.feasible(&pt);
        if feasible && 100.0 * step.lambda_max < sqp.nu {
            sqp.nu = (10.0 * step.lambda_max).max(NU_MIN);
        }
        tiny_x = if moved < 1e-2 * opts.stop_tolerance { tiny_x + 1 } else { 0 };
        tiny_f = if feasible && opts.stop_f_tolerance > 0.0 && decrease < opts.stop_f_tolerance {
            tiny_f + 1
        } else {
            0
        };
        if tiny_x > opts.stop_tiny_steps {
            break StopReason::TinySteps;
        }
        if tiny_f > opts.stop_tiny_steps {
            break StopReason::SmallImprovement;
        }
    };
    if opts.verbose > 1 {
        let (setups, updates) = sqp.engine.clarabel_stats();
        println!("--sqp-- stop: {stop:?}  clarabel setups: {setups}  updates: {updates}");
    }
    let done = !matches!(stop, StopReason::MaxEvals | StopReason::MaxIterations | StopReason::QpFailed);
    Ok(MethodOutcome { point: pt, dual: sqp.dual, done, stop, iterations })
}
