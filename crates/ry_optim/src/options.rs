//! Solver options ([`SolverOptions`], RAI's `NLP_SolverOptions` plus a few of ours),
//! the method choice ([`Method`], RAI's `OptMethod`), the QP engine ([`QpBackend`]) and
//! the stop request a caller can give a running solve ([`Interrupt`]).

use std::sync::Arc;

/// A question the solver asks before every evaluation of the problem (so at least once
/// per iteration): `true` stops the solve with [`OptimError::Interrupted`](crate::OptimError::Interrupted).
/// The Python binding answers it from Ctrl-C; it must be cheap (it is asked often) and
/// may be asked from the thread that runs the solve.
///
/// ```
/// use std::sync::atomic::{AtomicBool, Ordering};
/// use std::sync::Arc;
/// let stop = Arc::new(AtomicBool::new(false));
/// let flag = Arc::clone(&stop);
/// let interrupt = ry_optim::Interrupt::new(move || flag.load(Ordering::Relaxed));
/// assert!(!interrupt.requested());
/// stop.store(true, Ordering::Relaxed);
/// assert!(interrupt.requested());
/// ```
#[derive(Clone)]
pub struct Interrupt(Arc<dyn Fn() -> bool + Send + Sync>);

impl Interrupt {
    /// Wraps the question.
    pub fn new(requested: impl Fn() -> bool + Send + Sync + 'static) -> Self {
        Self(Arc::new(requested))
    }

    /// Whether a stop is requested now.
    #[must_use]
    pub fn requested(&self) -> bool {
        (self.0)()
    }
}

impl std::fmt::Debug for Interrupt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Interrupt")
    }
}

/// The optimization method (RAI's `OptMethod`; discriminants are RAI's values, except
/// [`Method::Sqp`], which RAI does not have).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Method {
    /// No method (RAI `none`); solving with it is an error.
    None = 0,
    /// RAI `GradientDescent` (not available).
    GradientDescent = 1,
    /// RAI `Rprop` (not available).
    Rprop = 2,
    /// RAI `LBFGS` (not available).
    Lbfgs = 3,
    /// Damped Gauss-Newton with line search; unconstrained problems only.
    Newton = 4,
    /// Augmented Lagrangian with an inner damped Gauss-Newton loop, as RAI's default.
    #[default]
    AugmentedLag = 5,
    /// Log barrier for inequalities, squared penalty for equalities.
    LogBarrier = 6,
    /// RAI `slackGN_logBarrier` (not available).
    SlackGnLogBarrier = 7,
    /// Squared penalties with increasing weight, no multipliers.
    SquaredPenalty = 8,
    /// One Gauss-Newton run on the squared-penalty function with `mu = mu_init`.
    SingleSquaredPenalty = 9,
    /// RAI `slackGN` (not available).
    SlackGn = 10,
    /// RAI `NLopt` (not available).
    NLopt = 11,
    /// RAI `Ipopt` (not available).
    Ipopt = 12,
    /// RAI `slackGN_Ipopt` (not available).
    SlackGnIpopt = 13,
    /// RAI `Ceres` (not available).
    Ceres = 14,
    /// RAI `LSBO` (not available).
    Lsbo = 15,
    /// RAI `greedy` (not available).
    Greedy = 16,
    /// RAI `NelderMead` (not available).
    NelderMead = 17,
    /// RAI `CMA` (not available).
    Cma = 18,
    /// RAI `LS_CMA` (not available).
    LsCma = 19,
    /// RAI `ES` (not available).
    Es = 20,
    /// Sequential quadratic programming (robotic-rs): Gauss-Newton Hessian of the cost,
    /// linearized constraints and bounds in an elastic (ℓ1) QP solved by Clarabel or,
    /// for small problems, a dense interior-point solver; ℓ1-merit line search.
    Sqp = 100,
    /// RAI's augmented Lagrangian ([`Method::AugmentedLag`]); where it stops short of
    /// [`SolverOptions::constraint_tolerance`], a few [`Method::Sqp`] iterations from its
    /// point and multipliers finish the constraints (robotic-rs; the binding's default).
    AugmentedLagSqp = 101,
}

impl Method {
    /// Every method, in the order of their values.
    pub const ALL: [Method; 23] = [
        Method::None,
        Method::GradientDescent,
        Method::Rprop,
        Method::Lbfgs,
        Method::Newton,
        Method::AugmentedLag,
        Method::LogBarrier,
        Method::SlackGnLogBarrier,
        Method::SquaredPenalty,
        Method::SingleSquaredPenalty,
        Method::SlackGn,
        Method::NLopt,
        Method::Ipopt,
        Method::SlackGnIpopt,
        Method::Ceres,
        Method::Lsbo,
        Method::Greedy,
        Method::NelderMead,
        Method::Cma,
        Method::LsCma,
        Method::Es,
        Method::Sqp,
        Method::AugmentedLagSqp,
    ];

    /// The method's value.
    #[must_use]
    pub fn value(self) -> i64 {
        self as i64
    }

    /// RAI's enum name (`"AugmentedLag"`, `"slackGN"`, ...; `"SQP"` and
    /// `"AugmentedLag+SQP"` for ours).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Method::None => "none",
            Method::GradientDescent => "GradientDescent",
            Method::Rprop => "Rprop",
            Method::Lbfgs => "LBFGS",
            Method::Newton => "Newton",
            Method::AugmentedLag => "AugmentedLag",
            Method::LogBarrier => "LogBarrier",
            Method::SlackGnLogBarrier => "slackGN_logBarrier",
            Method::SquaredPenalty => "SquaredPenalty",
            Method::SingleSquaredPenalty => "singleSquaredPenalty",
            Method::SlackGn => "slackGN",
            Method::NLopt => "NLopt",
            Method::Ipopt => "Ipopt",
            Method::SlackGnIpopt => "slackGN_Ipopt",
            Method::Ceres => "Ceres",
            Method::Lsbo => "LSBO",
            Method::Greedy => "greedy",
            Method::NelderMead => "NelderMead",
            Method::Cma => "CMA",
            Method::LsCma => "LS_CMA",
            Method::Es => "ES",
            Method::Sqp => "SQP",
            Method::AugmentedLagSqp => "AugmentedLag+SQP",
        }
    }

    /// True for the methods this crate implements.
    #[must_use]
    pub fn is_available(self) -> bool {
        matches!(
            self,
            Method::Newton
                | Method::AugmentedLag
                | Method::LogBarrier
                | Method::SquaredPenalty
                | Method::SingleSquaredPenalty
                | Method::Sqp
                | Method::AugmentedLagSqp
        )
    }
}

/// The method with RAI's `OptMethod` value (100 for `Sqp`, 101 for `AugmentedLagSqp`); the value itself when it
/// names none.
impl TryFrom<i64> for Method {
    type Error = i64;

    fn try_from(value: i64) -> Result<Method, i64> {
        Method::ALL
            .iter()
            .copied()
            .find(|m| m.value() == value)
            .ok_or(value)
    }
}

/// Which QP engine [`Method::Sqp`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum QpBackend {
    /// First an exact active-set shortcut: the QP with the previous iteration's active
    /// inequalities and bounds as equalities, solved by a sparse Cholesky and a Schur
    /// complement, accepted only if it satisfies all of the QP's optimality conditions.
    /// Otherwise the dense interior point for small QPs (at most [`DENSE_QP_MAX_VARS`]
    /// variables and [`DENSE_QP_MAX_ROWS`] inequality rows) and Clarabel for all others.
    #[default]
    Auto,
    /// Every QP by Clarabel (sparse; reuses its equilibration and symbolic factorization
    /// across iterations while the sparsity pattern is unchanged).
    Clarabel,
    /// Every QP by the dense interior point (cost grows with the cube of the size).
    Dense,
}

/// Largest number of QP variables (`n` plus one elastic variable per constraint entry)
/// that [`QpBackend::Auto`] hands to the dense solver.
pub const DENSE_QP_MAX_VARS: usize = 40;
/// Largest number of QP inequality rows that [`QpBackend::Auto`] hands to the dense solver.
pub const DENSE_QP_MAX_ROWS: usize = 120;

/// Options of [`Solver`](crate::Solver). `Default` gives RAI's defaults
/// (`NLP_SolverOptions`), plus the defaults of the robotic-rs additions at the end.
///
/// Options RAI's AugmentedLag/Newton use and that [`Method::Sqp`] reads differently are
/// noted per field.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverOptions {
    /// Printing: 0 silent, 1 one line per outer iteration, 2 per inner step, more: details.
    pub verbose: i32,
    /// Step-size tolerance on `max |Δx|` (RAI `stopTolerance`). Sqp: converged when the
    /// QP step is below `0.01 * stop_tolerance` and the constraints are within
    /// `constraint_tolerance`.
    pub stop_tolerance: f64,
    /// Tolerance on the decrease of the objective per step (RAI `stopFTolerance`); Sqp
    /// stops after more than `stop_tiny_steps` feasible steps each improving its merit
    /// by less.
    pub stop_f_tolerance: f64,
    /// If `> 0`, the penalty methods also require `ineq + eq < stop_g_tolerance` to stop.
    pub stop_g_tolerance: f64,
    /// Maximal number of problem evaluations.
    pub stop_evals: usize,
    /// Maximal number of inner (Newton, SQP) iterations.
    pub stop_inners: usize,
    /// Maximal number of outer (penalty/multiplier update) iterations.
    pub stop_outers: usize,
    /// A line search gives up after more than this many rejected trials.
    pub stop_line_steps: usize,
    /// Stop after more than this many successive tiny steps.
    pub stop_tiny_steps: usize,
    /// Initial line-search step size.
    pub step_init: f64,
    /// Unused (RAI `stepMin`).
    pub step_min: f64,
    /// Newton: largest `max |Δx|` per step. Sqp: the ℓ∞ trust radius starts at twice
    /// this and never exceeds ten times it (`<= 0`: no trust region).
    pub step_max: f64,
    /// Factor on the step size after an accepted step.
    pub step_inc: f64,
    /// Factor on the step size after a rejected trial.
    pub step_dec: f64,
    /// Levenberg-Marquardt damping added to the Hessian diagonal of the Newton steps
    /// (Sqp controls its steps by a trust region and ignores it).
    pub damping: f64,
    /// Sufficient-decrease (Armijo) constant of the line search.
    pub wolfe: f64,
    /// Initial squared-penalty weight.
    pub mu_init: f64,
    /// Factor on the penalty weight per outer iteration.
    pub mu_inc: f64,
    /// Largest penalty weight.
    pub mu_max: f64,
    /// Initial log-barrier weight.
    pub mu_lb_init: f64,
    /// Factor on the log-barrier weight per outer iteration.
    pub mu_lb_dec: f64,
    /// If `> 0`, multipliers are clipped to `[-lambda_max, lambda_max]`.
    pub lambda_max: f64,
    /// Unused (RAI `interiorPadding`).
    pub interior_padding: f64,
    /// Respect the variable bounds (clip steps, decouple bound-active coordinates).
    pub bounded_newton: bool,
    /// The method.
    pub method: Method,
    /// If `> 0`, Jacobians are replaced by forward differences with this step.
    pub finite_difference: f64,
    /// robotic-rs: the result is `feasible` iff `eq <= constraint_tolerance` and
    /// `ineq <= constraint_tolerance` (the summed errors of the returned `x`: `Σ|h|` over
    /// equality entries, `Σ max(0, g)` over inequality entries). The default `1e-2` is ten
    /// times tighter than RAI's `0.1`; Sqp's solutions usually end near `1e-6`, and the
    /// penalty methods stop by RAI's rules whatever this is. Sqp also uses it as the
    /// feasibility gate of its convergence test. `<= 0` restores RAI's
    /// `feasible = ineq < 0.1 && eq < 0.1`.
    pub constraint_tolerance: f64,
    /// robotic-rs: the QP engine of [`Method::Sqp`].
    pub qp_backend: QpBackend,
    /// robotic-rs: [`Method::Sqp`] only. A solve that gets stuck infeasible after removing
    /// most of the start's violation (a local trap: a joint limit, a contact) is run again
    /// from the start point plus deterministic noise, at most this many times; the best
    /// result (feasible, else least violation) is returned. All runs share `stop_evals`.
    pub restarts: usize,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            verbose: 1,
            stop_tolerance: 0.01,
            stop_f_tolerance: 1e-4,
            stop_g_tolerance: -1.0,
            stop_evals: 1000,
            stop_inners: 1000,
            stop_outers: 1000,
            stop_line_steps: 10,
            stop_tiny_steps: 4,
            step_init: 1.0,
            step_min: -1.0,
            step_max: 0.2,
            step_inc: 1.5,
            step_dec: 0.5,
            damping: 1.0,
            wolfe: 0.01,
            mu_init: 1.0,
            mu_inc: 5.0,
            mu_max: 1e4,
            mu_lb_init: 0.1,
            mu_lb_dec: 0.2,
            lambda_max: -1.0,
            interior_padding: 0.01,
            bounded_newton: true,
            method: Method::AugmentedLag,
            finite_difference: -1.0,
            constraint_tolerance: 1e-2,
            qp_backend: QpBackend::Auto,
            restarts: 5,
        }
    }
}

impl SolverOptions {
    /// The defaults with `verbose = 0` (RAI's `NLP_Solver(problem)` constructor).
    #[must_use]
    pub fn quiet() -> Self {
        Self {
            verbose: 0,
            ..Self::default()
        }
    }

    /// The defaults with another method.
    #[must_use]
    pub fn with_method(method: Method) -> Self {
        Self {
            method,
            ..Self::default()
        }
    }
}
