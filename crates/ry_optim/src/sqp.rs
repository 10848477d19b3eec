//! [`Method::Sqp`](crate::Method::Sqp): sequential quadratic programming with a
//! Gauss-Newton model and an elastic (ℓ1) QP, globalized by a trust region and an
//! ℓ1-merit line search with second-order correction.
//!
//! At an iterate `x` with features `φ`, Jacobian `J`, the step `d` solves
//!
//! ```text
//!   min_{d, s, t}  ½ dᵀ(B + βI)d + gᵀd + ν (Σ s_j + Σ t_i)
//!   s.t.  |h_j + ∇h_j d| <= s_j                     (eq)
//!         g_i + ∇g_i d   <= t_i,  t_i >= 0            (ineq, ineqB, ineqP)
//!         max(lo - x, -r) <= d <= min(hi - x, r)      (bounds, trust region)
//! ```
//!
//! with `g = ∇(f + sos)` and `B = 2 J_sosᵀ J_sos + H_f + S`. `S` is a structured secant
//! estimate (NL2SOL-style PSB updates) of the curvature Gauss-Newton misses, chiefly
//! multipliers times constraint curvature; it is block diagonal over the groups of
//! variables that constraint features couple (blocks of at most 40 variables), so it
//! stays sparse on KOMO paths. Without it, weakly weighted costs next to curved
//! constraints (IK, waypoints) converge only linearly.
//!
//! Solving the QP: first an active-set shortcut, the equality-constrained QP on a working
//! set (the equality features, the previous QP's active inequalities and bounds, and
//! coordinates sitting on a bound) solved through its KKT system by one `L D Lᵀ`
//! factorization, each multiplier ordered after the last variable of its row, so banded
//! paths stay banded and cost `O(T)` in the number of slices. The KKT matrix holds `B`
//! itself; the factorization's inertia says whether `B` is positive definite on the
//! working rows' null space, and if not `B + δI` is factored, `δ` raised as IPOPT does;
//! since such a shift also shortens the step where the model still descends, the step's
//! tangential part (from `−g` alone) is then extended to the model's minimizer along it,
//! within the trust radius. A working bound or inequality with a multiplier of the wrong
//! sign is released, one the step violates joins, and the system is solved again (at
//! most four solves). The result is accepted if it is then the elastic QP's solution, or
//! scaled back into the trust region. Only otherwise, or when a step far beyond a
//! collapsed trust radius would make no progress scaled back (small QPs only), the QP
//! engine ([`QpBackend`](crate::QpBackend): Clarabel, or the dense interior point for
//! small QPs) solves the elastic QP; it needs a convex model, so then (and only then)
//! `B` is convexified by `σ Σ_active ∇c_iᵀ∇c_i` plus the matching linear term (the
//! augmented-Lagrangian term `σ|c + ∇c d|²`, zero on the linearized constraints), and
//! only if that fails by `δI` (then the secant estimate is restarted).
//!
//! The QP is always feasible, so inconsistent linearizations (unreachable targets, rank
//! loss at singularities) need no special mode: the step then reduces the linearized
//! violation as far as the trust region allows. `ν` is raised while that removes
//! linearized violation a feasibility QP shows to be removable (Byrd-Nocedal-Waltz
//! steering) and follows the multipliers down once `x` is feasible. The trust radius
//! `r` starts at `2 · step_max`, is at most `10 · step_max`, and follows the ratio of
//! actual to predicted merit reduction. The line search backtracks on `F + ν V`
//! (`V` = ℓ1 violation) with the Armijo constant `wolfe`; a rejected full step first
//! gets a second-order correction (least-norm step removing `c(x + d)`, through the
//! Jacobian at `x + d`, which also sees contacts that start there), against the Maratos
//! effect. A solve that ends stuck infeasible near feasibility is restarted by the
//! solver ([`SolverOptions::restarts`](crate::SolverOptions::restarts)).
//!
//! Convergence: `max |d| <= 0.01 · stop_tolerance` with `eq` and `ineq` within
//! `constraint_tolerance` (`1e-3` if that is not positive), or an accepted full step as
//! short inside the trust region that ends feasible; the other stopping rules are those
//! of [`StopReason`].

use crate::eval::{Point, Problem};
use crate::linalg::{abs_max, dot, Csr, Skyline, SymUpper};
use crate::nlp::ObjectiveType;
use crate::penalty::non_finite_at_start;
use crate::qp::{Qp, QpEngine, QpSolution, QpStatus};
use crate::solver::{MethodOutcome, StopReason};
use crate::{OptimError, QpBackend, SolverOptions};

const NU_MIN: f64 = 1e-6;
const NU_MAX: f64 = 1e9;
const BETA_REL_MIN: f64 = 1e-10;
/// Regularization `β` of the QP Hessian relative to its largest diagonal entry; the
/// trust region controls the steps, `β` only grows to recover from failures.
const BETA_REL_INIT: f64 = 1e-8;
const BETA_REL_MAX: f64 = 1e8;
const BETA_FLOOR: f64 = 1e-6;
const CAP_MIN: f64 = 1e-8;
/// Largest block of the secant estimate. 64 halves the evaluations of a 50-hinge IK but
/// doubles its time (dense factorizations per iteration); 40 is the faster compromise.
const BLOCK_MAX: usize = 40;
/// Most working rows of the equality-only step (its cost is linear in them on paths).
const EQP_MAX_ROWS: usize = 2000;
/// Largest envelope (stored entries) of the equality-only step's KKT factorization.
const KKT_MAX_ENVELOPE: usize = 4_000_000;
/// Most factorizations of the equality-only step's inertia correction.
const EQP_SHIFTS: usize = 8;
/// First shift of the equality-only step's model, relative to its largest diagonal entry.
const SHIFT_INIT: f64 = 1e-4;
/// Most KKT solves of the active-set iterations of the equality-only step.
const ACTIVE_SET_ITERS: usize = 4;
/// Longest equality-only step, relative to a shrunk trust radius, that is scaled back into
/// it rather than left to the QP engine.
const SCALE_BACK_MAX: f64 = 4.0;
/// A trust radius below this fraction of the first one has collapsed.
const COLLAPSED: f64 = 0.1;
/// A scaled-back step that removes less than this fraction of the linearized violation
/// makes no real progress.
const POOR_PROGRESS: f64 = 0.1;
/// Largest factor by which a shifted equality-only step's tangential part is extended.
const EXTEND_MAX: f64 = 10.0;
/// Most rows for which the second-order correction forms a dense Gram matrix.
const SOC_MAX_ROWS: usize = 200;

struct Sqp {
    n: usize,
    backend: QpBackend,
    eq_rows: Vec<usize>,
    in_rows: Vec<usize>,
    /// Gauss-Newton weight of each feature row: 2 for sos, 0 otherwise.
    weight: Vec<f64>,
    engine: QpEngine,
    qp: Qp,
    sol: QpSolution,
    jt: Csr,
    /// The model Hessian `B` (not necessarily positive definite).
    hess: SymUpper,
    /// `B` convexified, the Hessian the QP uses (before damping).
    hess_qp: SymUpper,
    grad: Vec<f64>,
    /// `grad` plus the linear part of the convexification term.
    grad_qp: Vec<f64>,
    /// Weight and rows of the augmented-Lagrangian convexification term.
    sigma: f64,
    sigma_rows: Vec<usize>,
    zeros: Vec<f64>,
    nu: f64,
    beta_rel: f64,
    /// ℓ∞ trust radius.
    cap: f64,
    cap_max: f64,
    /// The first trust radius.
    cap_init: f64,
    tol_c: f64,
    dual: Vec<f64>,
    secant: BlockSecant,
    /// Coordinate and "is a variable bound (not only the trust region)" of each box row.
    box_rows: Vec<(usize, i8, bool)>,
    /// Bounds active in the last QP: -1 lower, +1 upper, 0 none.
    bound_active: Vec<i8>,
    sky: Skyline,
    /// Steps taken by the equality-only shortcut (statistics).
    eqp_steps: usize,
    /// Accepted second-order corrections (statistics).
    soc_steps: usize,
    /// `(coordinate, x_i - bound_i, weight)` of bound terms in the convexification.
    sigma_bounds: Vec<(usize, f64, f64)>,
    /// `S + H_f` of the current model, the active bound per coordinate, and
    /// whether `hess_qp`/`grad_qp` are up to date (see `ensure_convex`).
    extra: Option<Csr>,
    at_bound: Vec<Option<f64>>,
    convex: bool,
    /// The shift δ the last equality-only step needed (the next one starts below it).
    shift: f64,
    /// Detailed tracing of the equality-only steps (`verbose > 3`).
    trace: bool,
}

/// The step of one QP solve and what the line search needs of it.
struct Step {
    d: Vec<f64>,
    /// Linearized ℓ1 violation at `x + d`.
    v_lin: f64,
    /// `gᵀd`.
    gd: f64,
    /// `dᵀ B d` (the model, without convexification and damping).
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
        let tol_c = if opts.constraint_tolerance > 0.0 {
            opts.constraint_tolerance
        } else {
            1e-3
        };
        Self {
            n: prob.n,
            backend: opts.qp_backend,
            eq_rows,
            in_rows,
            weight,
            engine: QpEngine::new(opts.qp_backend),
            qp: Qp::default(),
            sol: QpSolution::default(),
            jt: Csr::default(),
            hess: SymUpper::default(),
            hess_qp: SymUpper::default(),
            grad: vec![0.0; prob.n],
            grad_qp: vec![0.0; prob.n],
            sigma: 0.0,
            sigma_rows: Vec::new(),
            zeros: vec![0.0; prob.n],
            nu: 1.0,
            beta_rel: BETA_REL_INIT,
            cap: if opts.step_max > 0.0 {
                2.0 * opts.step_max
            } else {
                f64::INFINITY
            },
            cap_max: if opts.step_max > 0.0 {
                10.0 * opts.step_max
            } else {
                f64::INFINITY
            },
            cap_init: if opts.step_max > 0.0 {
                2.0 * opts.step_max
            } else {
                f64::INFINITY
            },
            tol_c,
            dual: vec![0.0; prob.m],
            secant: BlockSecant::default(),
            box_rows: Vec::new(),
            bound_active: vec![0; prob.n],
            sigma_bounds: Vec::new(),
            sky: Skyline::default(),
            eqp_steps: 0,
            soc_steps: 0,
            extra: None,
            at_bound: Vec::new(),
            convex: false,
            shift: 0.0,
            trace: opts.verbose > 3,
        }
    }

    fn feasible(&self, pt: &Point) -> bool {
        pt.errs[2] <= self.tol_c && pt.errs[3] <= self.tol_c
    }

    /// Gradient and model Hessian at `pt` (the convexified QP Hessian follows on demand,
    /// [`ensure_convex`](Self::ensure_convex)).
    fn build_model(&mut self, prob: &Problem, pt: &Point) {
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
    fn ensure_convex(&mut self, pt: &Point) {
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
            for &(i, off, w) in &self.sigma_bounds {
                self.grad_qp[i] += self.sigma * w * off;
            }
        }
        self.extra = extra;
        self.at_bound = at_bound;
    }

    /// True if `a + 1e-12·scale·I` has a Cholesky factorization.
    fn is_pd(sky: &mut Skyline, a: &SymUpper, scale: f64) -> bool {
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
    fn convexify(&mut self, pt: &Point, extra: Option<&Csr>, at_bound: &[Option<f64>]) -> bool {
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
        let bound_terms: Vec<(usize, f64, f64)> = at_bound
            .iter()
            .enumerate()
            .filter_map(|(i, b)| b.map(|b| (i, pt.x[i] - b, c_scale)))
            .collect();
        self.hess_qp.clone_from(&self.hess);
        if !active.is_empty() || !bound_terms.is_empty() {
            let mut w_c = vec![0.0; self.weight.len()];
            for &r in &active {
                w_c[r] = 1.0;
            }
            let mut diag_c = vec![0.0; n];
            for &(i, _, w) in &bound_terms {
                diag_c[i] = w;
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
    fn lagrangian_gradient(prob: &Problem, pt: &Point, dual: &[f64]) -> Vec<f64> {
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
    fn record_step(&mut self, prob: &Problem, from: &Point, to: &Point) {
        if self.secant.blocks.is_empty() {
            return;
        }
        let s: Vec<f64> = to.x.iter().zip(&from.x).map(|(a, b)| a - b).collect();
        let g1 = Self::lagrangian_gradient(prob, to, &self.dual);
        let g0 = Self::lagrangian_gradient(prob, from, &self.dual);
        let y: Vec<f64> = g1.iter().zip(&g0).map(|(a, b)| a - b).collect();
        self.secant.pending = Some((s, y));
    }

    /// Assembles the elastic QP at `pt` with penalty `nu` and damping `diag_add`; with
    /// `feasibility` the cost terms are dropped (the QP then minimizes the linearized
    /// violation, regularized by `diag_add`).
    fn assemble(&mut self, prob: &Problem, pt: &Point, diag_add: f64, nu: f64, feasibility: bool) {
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
                self.box_rows.push((i, -1, below < self.cap));
            }
            if above.is_finite() {
                g.push_entry(i, 1.0);
                g.end_row();
                h.push(above);
                self.box_rows.push((i, 1, above < self.cap));
            }
        }
    }

    /// Whether the QP engine takes this problem's QPs to the dense interior point.
    fn engine_is_dense(&self) -> bool {
        let (ne, ni) = (self.eq_rows.len(), self.in_rows.len());
        // As the QP `assemble` builds: n + ne + ni variables, two rows per constraint
        // entry and up to two box rows per coordinate.
        self.backend != QpBackend::Clarabel
            && (self.backend == QpBackend::Dense
                || (self.n + ne + ni <= crate::DENSE_QP_MAX_VARS
                    && 2 * (ne + ni + self.n) <= crate::DENSE_QP_MAX_ROWS))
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
    fn try_equality_step(&mut self, prob: &Problem, pt: &Point, diag_add: f64) -> Option<Step> {
        let n = self.n;
        // Working set: (kind, index, sign) with kind 0 = eq feature, 1 = ineq feature,
        // 2 = bound of coordinate `index` (sign -1 lower, +1 upper).
        let mut work: Vec<(u8, usize, i8)> = self.eq_rows.iter().map(|&r| (0, r, 0)).collect();
        for &r in &self.in_rows {
            if self.dual[r] > 0.0 {
                work.push((1, r, 0));
            }
        }
        for i in 0..n {
            if !prob.bounded[i] {
                continue;
            }
            let at_lo = pt.x[i] <= prob.lo[i] + 1e-12 * (1.0 + prob.lo[i].abs());
            let at_hi = pt.x[i] >= prob.hi[i] - 1e-12 * (1.0 + prob.hi[i].abs());
            if self.bound_active[i] < 0 || (at_lo && self.bound_active[i] == 0) {
                work.push((2, i, -1));
            } else if self.bound_active[i] > 0 || at_hi {
                work.push((2, i, 1));
            }
        }
        // A feature row without Jacobian entries (a collision pair out of range) only
        // constrains d if it is violated, and then inconsistently.
        let mut inconsistent = false;
        work.retain(|&(kind, idx, _)| {
            if kind == 2 || !pt.jac.row(idx).0.is_empty() {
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
            // Far beyond a trust radius that has collapsed (a linearization asking for much
            // more than the model can be trusted with: an unreachable target, nearly
            // dependent rows), scaling the step back shrinks every row's progress alike,
            // to next to nothing; the elastic QP within the radius makes the most of it.
            // Only where the QP engine is the dense interior point: Clarabel would cost
            // more than the evaluations it saves.
            let dmax = abs_max(&d);
            if dmax > SCALE_BACK_MAX * self.cap
                && self.cap < COLLAPSED * self.cap_init
                && self.engine_is_dense()
            {
                let v = pt.violation();
                let scaled: Vec<f64> = d.iter().map(|x| x * self.cap / dmax).collect();
                if v > self.tol_c && self.linear_violation(pt, &scaled) > (1.0 - POOR_PROGRESS) * v {
                    return None;
                }
            }
            // Multiplier signs (λ ≥ 0 for ineq and upper bounds, ≤ 0 for lower bounds).
            let wrong: Vec<usize> = work
                .iter()
                .zip(&lambda)
                .enumerate()
                .filter(|(_, (wk, &l))| match wk.0 {
                    1 => l < 0.0,
                    2 => f64::from(wk.2) * l < 0.0,
                    _ => false,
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
                if wk.0 == 2 {
                    fixed[wk.1] = true;
                } else {
                    in_work[wk.1] = true;
                }
            }
            let mut added = false;
            for (i, &di) in d.iter().enumerate() {
                if fixed[i] || !prob.bounded[i] {
                    continue;
                }
                // (A NaN step component counts as violating.)
                if di.is_nan() || di <= prob.lo[i] - pt.x[i] {
                    work.push((2, i, -1));
                    added = true;
                } else if di >= prob.hi[i] - pt.x[i] {
                    work.push((2, i, 1));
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
                    work.push((1, r, 0));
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
            if wk.0 < 2 {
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
            match wk.0 {
                0 | 1 => self.dual[wk.1] = l,
                _ => {
                    if l != 0.0 {
                        self.bound_active[wk.1] = wk.2;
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
    fn solve_working_set(
        &mut self,
        prob: &Problem,
        pt: &Point,
        work: &[(u8, usize, i8)],
        diag_add: f64,
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let n = self.n;
        let mw = work.len();
        let row_rhs = |&(kind, idx, sign): &(u8, usize, i8)| -> f64 {
            match kind {
                0 | 1 => -pt.phi[idx],
                _ if sign < 0 => prob.lo[idx] - pt.x[idx],
                _ => prob.hi[idx] - pt.x[idx],
            }
        };
        let row_dot = |&(kind, idx, _): &(u8, usize, i8), v: &[f64]| -> f64 {
            if kind == 2 {
                v[idx]
            } else {
                pt.jac.row_dot(idx, v)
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
            if wk.0 == 2 {
                first_col.push(wk.1);
                last.push(wk.1);
            } else {
                let (idx, _) = pt.jac.row(wk.1);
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
                if wk.0 == 2 {
                    *kkt.at(pos_row[k], pos_var[wk.1]) += 1.0;
                    row_norm_max = row_norm_max.max(1.0);
                } else {
                    let (idx, val) = pt.jac.row(wk.1);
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
                    if wk.0 == 2 {
                        r[pos_var[wk.1]] -= l;
                    } else {
                        let (idx, val) = pt.jac.row(wk.1);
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

    /// Second-order correction for the trial point `trial = x + d`: the least-norm
    /// `ĉ` with `∇c(x + d) ĉ = -c(x + d)` over the equality features and the inequality
    /// features that are violated at `trial` or active in the QP, so that `x + d + ĉ`
    /// removes the violation the constraints' curvature added. The trial's own
    /// Jacobian (evaluated anyway) rather than `∇c(x)`: a feature that is only piecewise
    /// smooth (a sum of penetrations, where a new contact starts at `x + d`) gets its
    /// new gradient, which `∇c(x)` does not have.
    fn second_order_correction(&self, trial: &Point) -> Option<Vec<f64>> {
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

    /// Solves the QP at `pt`, raising `ν` while that removes linearized violation that
    /// the linearization allows to remove (compared with the least violation within the
    /// trust region, found by a feasibility QP). `None` if the QP engine fails.
    fn compute_step(&mut self, prob: &Problem, pt: &Point) -> Option<Step> {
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
            for (k, &(i, side, is_bound)) in self.box_rows.iter().enumerate() {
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

/// One dense block of the secant estimate, over the variables `vars` (sorted).
struct Block {
    vars: Vec<usize>,
    s: Vec<f64>,
}

/// Structured secant estimate `S ≈ ∇²L − B_GN` of the curvature Gauss-Newton misses
/// (NL2SOL-style: PSB updates with Dennis-Welsch sizing). `S` is block diagonal over the
/// connected groups of variables that constraint features couple (a KOMO waypoint
/// constraint couples the dofs of one slice), since multipliers times constraint
/// curvature live there; blocks larger than [`BLOCK_MAX`] variables get none.
#[derive(Default)]
struct BlockSecant {
    blocks: Vec<Block>,
    pending: Option<(Vec<f64>, Vec<f64>)>,
}

impl BlockSecant {
    /// Recomputes the blocks from the constraint rows' sparsity; blocks whose variable
    /// set is unchanged keep their estimate.
    fn sync_blocks(&mut self, jac: &Csr, rows: &[usize], n: usize) {
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        let mut used = vec![false; n];
        for &r in rows {
            let (idx, _) = jac.row(r);
            if let Some(&first) = idx.first() {
                used[first] = true;
                for &c in &idx[1..] {
                    used[c] = true;
                    let (a, b) = (root(&mut parent, first), root(&mut parent, c));
                    if a != b {
                        parent[a.max(b)] = a.min(b);
                    }
                }
            }
        }
        let mut groups: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (i, &u) in used.iter().enumerate() {
            if u {
                let r = root(&mut parent, i);
                groups[r].push(i);
            }
        }
        let mut old = std::mem::take(&mut self.blocks);
        for vars in groups
            .into_iter()
            .filter(|g| !g.is_empty() && g.len() <= BLOCK_MAX)
        {
            let b = vars.len();
            let s = match old.iter().position(|o| o.vars == vars) {
                Some(k) => old.swap_remove(k).s,
                None => vec![0.0; b * b],
            };
            self.blocks.push(Block { vars, s });
        }
    }

    fn is_zero(&self) -> bool {
        self.blocks.iter().all(|b| b.s.iter().all(|&v| v == 0.0))
    }

    fn reset(&mut self) {
        for b in &mut self.blocks {
            b.s.iter_mut().for_each(|v| *v = 0.0);
        }
    }

    /// The upper triangle of `S + H_f` as one CSR row per column (the layout
    /// [`SymUpper::assign_gauss_newton`] takes), or `None` if both are zero.
    fn with_f_hessian(&self, n: usize, f_hess: Option<&Csr>) -> Option<Csr> {
        let mut trip = Vec::new();
        if let Some(h) = f_hess {
            for j in 0..h.rows {
                let (idx, val) = h.row(j);
                trip.extend(idx.iter().zip(val).map(|(&i, &v)| (j, i, v)));
            }
        }
        for blk in &self.blocks {
            let b = blk.vars.len();
            for (q, &j) in blk.vars.iter().enumerate() {
                for (p, &i) in blk.vars.iter().enumerate().take(q + 1) {
                    let v = blk.s[p * b + q];
                    if v != 0.0 {
                        trip.push((j, i, v));
                    }
                }
            }
        }
        if trip.is_empty() {
            return None;
        }
        let mut csr = Csr::default();
        csr.assign_triplets("secant", n, n, &trip).ok()?;
        Some(csr)
    }

    fn update(&mut self, s: &[f64], y: &[f64]) {
        for blk in &mut self.blocks {
            let sb: Vec<f64> = blk.vars.iter().map(|&i| s[i]).collect();
            let yb: Vec<f64> = blk.vars.iter().map(|&i| y[i]).collect();
            psb_update(&mut blk.s, &sb, &yb);
        }
    }
}

/// PSB update of the dense symmetric `m` (`n x n`) towards `m s = y`, after shrinking
/// `m` when the observed curvature along `s` is smaller than it predicts.
fn psb_update(m: &mut [f64], s: &[f64], y: &[f64]) {
    let n = s.len();
    let ss = dot(s, s);
    if ss <= 1e-24 || !y.iter().all(|v| v.is_finite()) {
        return;
    }
    let mut ms = vec![0.0; n];
    for (i, v) in ms.iter_mut().enumerate() {
        *v = dot(&m[i * n..(i + 1) * n], s);
    }
    let sms = dot(s, &ms);
    if sms != 0.0 {
        let tau = (dot(s, y).abs() / sms.abs()).min(1.0);
        m.iter_mut().for_each(|v| *v *= tau);
        ms.iter_mut().for_each(|v| *v *= tau);
    }
    let r: Vec<f64> = y.iter().zip(&ms).map(|(a, b)| a - b).collect();
    let rs = dot(&r, s);
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] += (r[i] * s[j] + s[i] * r[j]) / ss - rs * s[i] * s[j] / (ss * ss);
        }
    }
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
    let start_violation = pt.violation();
    let mut trial = Point::default();
    let mut y = vec![0.0; n];
    let mut iterations = 0;
    let mut tiny_x = 0;
    let mut tiny_f = 0;
    let mut failures = 0;
    let x_tol = 0.01 * opts.stop_tolerance;

    let stop = loop {
        if iterations >= opts.stop_inners {
            break StopReason::MaxIterations;
        }
        iterations += 1;
        sqp.build_model(prob, &pt);
        let Some(mut step) = sqp.compute_step(prob, &pt) else {
            // A failed QP is retried with much more damping; repeated failure ends the solve.
            sqp.beta_rel = (sqp.beta_rel * 100.0).min(BETA_REL_MAX);
            failures += 1;
            if failures > 3 {
                break StopReason::QpFailed;
            }
            continue;
        };
        let mut dmax = abs_max(&step.d);
        if dmax > sqp.cap {
            // Only an inaccurate QP answer leaves the trust region; pull it back.
            let s = sqp.cap / dmax;
            step.d.iter_mut().for_each(|v| *v *= s);
            step.gd *= s;
            step.dbd *= s * s;
            step.v_lin = sqp.linear_violation(&pt, &step.d);
            dmax = sqp.cap;
        }
        let at_radius = dmax >= 0.9 * sqp.cap;
        let v = pt.violation();
        let merit = pt.cost() + sqp.nu * v;
        if opts.verbose > 1 {
            println!(
                "--sqp-- it: {iterations:4}  evals: {:4}  F: {:.6e}  V: {:.3e}  |d|: {:.3e}  nu: {:.2e}  beta: {:.2e}  r: {:.2e}",
                prob.evals,
                pt.cost(),
                v,
                dmax,
                sqp.nu,
                sqp.beta_rel,
                sqp.cap
            );
        }
        // A step this short ends the solve, unless it removes (most of) the remaining
        // violation: then it is taken.
        if dmax <= x_tol && (sqp.feasible(&pt) || step.v_lin > 0.5 * v) {
            break if sqp.feasible(&pt) {
                StopReason::Converged
            } else {
                StopReason::LocallyInfeasible
            };
        }
        let slope = step.gd + sqp.nu * (step.v_lin - v);
        let pred = -(step.gd + 0.5 * step.dbd) + sqp.nu * (v - step.v_lin);
        if slope >= 0.0 {
            // Not a descent direction for the merit: the QP answer is unusable.
            sqp.beta_rel = (sqp.beta_rel * 100.0).min(BETA_REL_MAX);
            failures += 1;
            if failures > 3 {
                break if sqp.feasible(&pt) {
                    StopReason::Converged
                } else {
                    StopReason::QpFailed
                };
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
            for ((yi, xi), di) in y.iter_mut().zip(&pt.x).zip(&step.d) {
                *yi = xi + alpha * di;
            }
            prob.clip(&mut y);
            let finite = prob.evaluate(&y, &mut trial)?;
            merit_y = if finite {
                trial.cost() + sqp.nu * trial.violation()
            } else {
                f64::NAN
            };
            if merit_y <= merit + opts.wolfe * alpha * slope {
                accepted = true;
                break;
            }
            // Maratos effect: a full step that the constraints' curvature makes look bad
            // gets a second-order correction before any backtracking.
            if alpha >= 1.0 && finite && trial.violation() > step.v_lin && prob.evals < opts.stop_evals {
                if let Some(corr) = sqp.second_order_correction(&trial) {
                    for (i, yi) in y.iter_mut().enumerate() {
                        *yi = pt.x[i] + step.d[i] + corr[i];
                    }
                    prob.clip(&mut y);
                    let finite = prob.evaluate(&y, &mut trial)?;
                    merit_y = if finite {
                        trial.cost() + sqp.nu * trial.violation()
                    } else {
                        f64::NAN
                    };
                    if merit_y <= merit + opts.wolfe * slope {
                        sqp.soc_steps += 1;
                        accepted = true;
                        break;
                    }
                }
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
            sqp.cap = (0.25 * dmax).max(CAP_MIN);
            failures += 1;
            tiny_x += 1;
            if failures > 3 || tiny_x > opts.stop_tiny_steps {
                break StopReason::LineSearchFailed;
            }
            continue;
        }
        failures = 0;
        let rho = if pred > 0.0 { (merit - merit_y) / pred } else { 0.0 };
        if opts.verbose > 2 {
            println!(
                "--sqp--   alpha: {alpha}  rho: {rho:.3}  v_lin: {:.3e}  slope: {slope:.3e}  pred: {pred:.3e}",
                step.v_lin
            );
        }
        // The trust radius from the model's quality; the damping decays to its floor.
        if alpha >= 1.0 {
            sqp.beta_rel = (sqp.beta_rel / 10.0).max(BETA_REL_MIN);
            if rho > 0.5 && at_radius {
                sqp.cap = (2.0 * sqp.cap).min(sqp.cap_max);
            } else if rho < 0.25 {
                sqp.cap = (0.5 * dmax).max(CAP_MIN);
            }
        } else {
            sqp.cap = (alpha * dmax).max(CAP_MIN);
        }
        let moved = alpha * dmax;
        let decrease = merit - merit_y;
        if step.v_lin <= 1e-9 + 1e-6 * v {
            // Multipliers of an elastic step sit at ±ν and say nothing about the curvature
            // near the solution.
            sqp.record_step(prob, &pt, &trial);
        }
        std::mem::swap(&mut pt, &mut trial);
        let feasible = sqp.feasible(&pt);
        // A penalty far above the multipliers only makes the merit reject good steps
        // (Maratos); once feasible it follows the multipliers down.
        if feasible && 4.0 * step.lambda_max < sqp.nu {
            sqp.nu = (2.0 * step.lambda_max).max(NU_MIN);
        }
        // A full step this short, not cut by the trust region, into the feasible set
        // leaves the next one shorter still (superlinear local convergence): the solve is
        // done without another evaluation.
        if feasible && alpha >= 1.0 && !at_radius && moved <= x_tol {
            break StopReason::Converged;
        }
        tiny_x = if moved < 1e-2 * opts.stop_tolerance {
            tiny_x + 1
        } else {
            0
        };
        // Without feasibility, only a merit decrease at rounding level counts as tiny.
        let tiny_decrease = (feasible && opts.stop_f_tolerance > 0.0 && decrease < opts.stop_f_tolerance)
            || decrease <= 1e-12 * merit.abs();
        tiny_f = if tiny_decrease { tiny_f + 1 } else { 0 };
        if tiny_x > opts.stop_tiny_steps {
            break StopReason::TinySteps;
        }
        if tiny_f > opts.stop_tiny_steps {
            break StopReason::SmallImprovement;
        }
    };
    if opts.verbose > 1 {
        let (setups, updates) = sqp.engine.clarabel_stats();
        println!(
            "--sqp-- stop: {stop:?}  soc: {}  equality steps: {}  clarabel setups: {setups}  updates: {updates}  dense not solved: {}  qp secs: {:.4}",
            sqp.soc_steps, sqp.eqp_steps, sqp.engine.dense_failures, sqp.engine.secs
        );
    }
    let done = !matches!(
        stop,
        StopReason::MaxEvals | StopReason::MaxIterations | StopReason::QpFailed
    );
    Ok(MethodOutcome {
        point: pt,
        dual: sqp.dual,
        done,
        stop,
        iterations,
        start_violation,
    })
}
