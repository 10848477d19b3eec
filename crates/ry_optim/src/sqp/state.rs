//! The SQP's working state ([`Sqp`]), its tuning constants, and the QP step ([`Step`]).

use super::secant::BlockSecant;
use crate::eval::{Point, Problem};
use crate::linalg::{Csr, Skyline, SymUpper};
use crate::nlp::ObjectiveType;
use crate::qp::{Qp, QpEngine, QpSolution};
use crate::{QpBackend, SolverOptions};

pub(super) const NU_MIN: f64 = 1e-6;
pub(super) const NU_MAX: f64 = 1e9;
pub(super) const BETA_REL_MIN: f64 = 1e-10;
/// Regularization `β` of the QP Hessian relative to its largest diagonal entry; the
/// trust region controls the steps, `β` only grows to recover from failures.
pub(super) const BETA_REL_INIT: f64 = 1e-8;
pub(super) const BETA_REL_MAX: f64 = 1e8;
pub(super) const BETA_FLOOR: f64 = 1e-6;
pub(super) const CAP_MIN: f64 = 1e-8;
/// Largest block of the secant estimate. 64 halves the evaluations of a 50-hinge IK but
/// doubles its time (dense factorizations per iteration); 40 is the faster compromise.
pub(super) const BLOCK_MAX: usize = 40;
/// Most working rows of the equality-only step (its cost is linear in them on paths).
pub(super) const EQP_MAX_ROWS: usize = 2000;
/// Largest envelope (stored entries) of the equality-only step's KKT factorization.
pub(super) const KKT_MAX_ENVELOPE: usize = 4_000_000;
/// Most factorizations of the equality-only step's inertia correction.
pub(super) const EQP_SHIFTS: usize = 8;
/// First shift of the equality-only step's model, relative to its largest diagonal entry.
pub(super) const SHIFT_INIT: f64 = 1e-4;
/// Most KKT solves of the active-set iterations of the equality-only step.
pub(super) const ACTIVE_SET_ITERS: usize = 4;
/// Longest equality-only step, relative to a shrunk trust radius, that is scaled back into
/// it rather than left to the QP engine.
pub(super) const SCALE_BACK_MAX: f64 = 4.0;
/// Largest factor by which a shifted equality-only step's tangential part is extended.
pub(super) const EXTEND_MAX: f64 = 10.0;
/// Accepted steps over which progress is judged for the stall test.
pub(super) const STALL_WINDOW: usize = 4;
/// A merit decrease below this fraction over [`STALL_WINDOW`] accepted steps is a stall:
/// a superlinearly converging SQP gains far more, so slow linear progress means a
/// nonsmooth residual (a contact the linearization does not see coming) or an
/// inconsistent linearization, where further iterations buy little.
pub(super) const STALL_FRACTION: f64 = 0.02;
/// A stall outside the tolerance ends the solve unless a step of the largest trust radius
/// could, by the linearization, leave less than this fraction of the violation.
pub(super) const STALL_WIDE_FRACTION: f64 = 0.5;
/// Largest trust radius in units of `step_max`.
pub(super) const CAP_MAX_STEPS: f64 = 2.0;
/// First trust radius in units of `step_max`.
pub(super) const CAP_INIT_STEPS: f64 = 2.0;
/// A rejected step shrinks the trust radius to this fraction of its length.
pub(super) const REJECT_SHRINK: f64 = 0.25;

/// A row `±d_i <= h` of the elastic QP's box: the trust region intersected with the
/// variable bounds.
#[derive(Clone, Copy, Debug)]
pub(super) struct BoxRow {
    /// The coordinate.
    pub(super) var: usize,
    /// -1 for the lower side, +1 for the upper one (as `Sqp::bound_active`).
    pub(super) side: i8,
    /// The variable bound is nearer than the trust radius (the row can make the bound
    /// active, not only the trust region).
    pub(super) is_bound: bool,
}

/// A coordinate at its bound, added to the convexification as `weight (x_i + d_i - b_i)²`.
#[derive(Clone, Copy, Debug)]
pub(super) struct BoundTerm {
    /// The coordinate.
    pub(super) var: usize,
    /// `x_i - b_i`.
    pub(super) offset: f64,
    /// The term's weight.
    pub(super) weight: f64,
}

pub(super) struct Sqp {
    pub(super) n: usize,
    pub(super) backend: QpBackend,
    pub(super) eq_rows: Vec<usize>,
    pub(super) in_rows: Vec<usize>,
    /// Gauss-Newton weight of each feature row: 2 for sos, 0 otherwise.
    pub(super) weight: Vec<f64>,
    pub(super) engine: QpEngine,
    pub(super) qp: Qp,
    pub(super) sol: QpSolution,
    pub(super) jt: Csr,
    /// The model Hessian `B` (not necessarily positive definite).
    pub(super) hess: SymUpper,
    /// `B` convexified, the Hessian the QP uses (before damping).
    pub(super) hess_qp: SymUpper,
    pub(super) grad: Vec<f64>,
    /// `grad` plus the linear part of the convexification term.
    pub(super) grad_qp: Vec<f64>,
    /// Weight and rows of the augmented-Lagrangian convexification term.
    pub(super) sigma: f64,
    pub(super) sigma_rows: Vec<usize>,
    pub(super) zeros: Vec<f64>,
    pub(super) nu: f64,
    pub(super) beta_rel: f64,
    /// ℓ∞ trust radius.
    pub(super) cap: f64,
    pub(super) cap_max: f64,
    pub(super) tol_c: f64,
    /// The tolerance of the result's `feasible` flag (RAI's 0.1 when not set).
    pub(super) tol_flag: f64,
    pub(super) dual: Vec<f64>,
    pub(super) secant: BlockSecant,
    /// The box rows of the elastic QP, in their order.
    pub(super) box_rows: Vec<BoxRow>,
    /// Bounds active in the last QP: -1 lower, +1 upper, 0 none.
    pub(super) bound_active: Vec<i8>,
    pub(super) sky: Skyline,
    /// Steps taken by the equality-only shortcut (statistics).
    pub(super) eqp_steps: usize,
    /// The bound terms of the convexification.
    pub(super) sigma_bounds: Vec<BoundTerm>,
    /// `S + H_f` of the current model, the active bound per coordinate, and
    /// whether `hess_qp`/`grad_qp` are up to date (see `ensure_convex`).
    pub(super) extra: Option<Csr>,
    pub(super) at_bound: Vec<Option<f64>>,
    pub(super) convex: bool,
    /// The shift δ the last equality-only step needed (the next one starts below it).
    pub(super) shift: f64,
    /// Detailed tracing of the equality-only steps (`verbose > 3`).
    pub(super) trace: bool,
}

/// The step of one QP solve and what the line search needs of it.
pub(super) struct Step {
    pub(super) d: Vec<f64>,
    /// Linearized ℓ1 violation at `x + d`.
    pub(super) v_lin: f64,
    /// `gᵀd`.
    pub(super) gd: f64,
    /// `dᵀ B d` (the model, without convexification and damping).
    pub(super) dbd: f64,
    /// Largest multiplier magnitude.
    pub(super) lambda_max: f64,
}

impl Sqp {
    pub(super) fn new(prob: &Problem, opts: &SolverOptions) -> Self {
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
        // The convergence gate stays at least as tight as 1e-3 whatever the tolerance of
        // the `feasible` flag: tiny steps above it are a stall, not a solution.
        let tol_c = if opts.constraint_tolerance > 0.0 {
            opts.constraint_tolerance.min(1e-3)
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
                CAP_INIT_STEPS * opts.step_max
            } else {
                f64::INFINITY
            },
            cap_max: if opts.step_max > 0.0 {
                CAP_MAX_STEPS * opts.step_max
            } else {
                f64::INFINITY
            },
            tol_c,
            tol_flag: if opts.constraint_tolerance > 0.0 {
                opts.constraint_tolerance
            } else {
                0.1
            },
            dual: vec![0.0; prob.m],
            secant: BlockSecant::default(),
            box_rows: Vec::new(),
            bound_active: vec![0; prob.n],
            sigma_bounds: Vec::new(),
            sky: Skyline::default(),
            eqp_steps: 0,
            extra: None,
            at_bound: Vec::new(),
            convex: false,
            shift: 0.0,
            trace: opts.verbose > 3,
        }
    }

    pub(super) fn feasible(&self, pt: &Point) -> bool {
        pt.errs[2] <= self.tol_c && pt.errs[3] <= self.tol_c
    }

    /// Feasible by the result's own rule (the `feasible` flag's tolerance).
    pub(super) fn flag_feasible(&self, pt: &Point) -> bool {
        pt.errs[2] <= self.tol_flag && pt.errs[3] <= self.tol_flag
    }
}
