//! [`Solver`] (RAI's `NLP_Solver`): runs the chosen [`Method`] on an [`Nlp`], keeps the
//! evaluation traces, and reports a [`SolverReturn`].

use std::fmt;
use std::time::Instant;

use ry_rand::SplitMix64;

use crate::eval::{Point, Problem};
use crate::fmt::format_g;
use crate::{
    penalty, sqp, Interrupt, Method, Nlp, ObjectiveType, OptimError, SolverOptions, SparseJacobian,
    SparseMatrix,
};

/// Why a solve stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum StopReason {
    /// The method's convergence test passed.
    Converged,
    /// Several successive steps moved `x` by (almost) nothing.
    TinySteps,
    /// Several successive steps improved the objective by less than `stop_f_tolerance`.
    SmallImprovement,
    /// The line search found no acceptable point.
    LineSearchFailed,
    /// The constraints cannot be satisfied locally: `x` is a stationary point of the
    /// constraint violation.
    LocallyInfeasible,
    /// The penalty method's outer loop made no more progress on the constraints.
    Stalled,
    /// `stop_evals` reached.
    MaxEvals,
    /// `stop_inners` reached.
    MaxIterations,
    /// `stop_outers` reached.
    MaxOuters,
    /// The QP subproblem could not be solved, even with more damping.
    QpFailed,
    /// The problem has no variables.
    Trivial,
}

/// What a method hands back to [`Solver::solve`].
pub(crate) struct MethodOutcome {
    pub(crate) point: Point,
    pub(crate) dual: Vec<f64>,
    pub(crate) done: bool,
    pub(crate) stop: StopReason,
    pub(crate) iterations: usize,
    /// `ineq + eq` at the start point.
    pub(crate) start_violation: f64,
}

/// Result of a solve (RAI's `SolverReturn`). `f`, `sos`, `ineq`, `eq` are the sums of
/// [`summarize_errors`](crate::summarize_errors) at `x`.
///
/// `Display` prints exactly as RAI:
/// `{ time: 0.000824, evals: 6, done: 1, feasible: 1, eq: 0.00180398, ineq: 0, sos: 0.00675523, f: 0, x-dim: [7] }`.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverReturn {
    /// The solution (the best point found).
    pub x: Vec<f64>,
    /// Lagrange multipliers, one per feature entry (0 for cost entries), with
    /// `∇(f + sos) + Σ dual_i ∇phi_i = 0` at a solution; inequality multipliers are `>= 0`.
    pub dual: Vec<f64>,
    /// `Σ_f phi`.
    pub f: f64,
    /// `Σ_sos phi²`.
    pub sos: f64,
    /// `Σ_eq |phi|`.
    pub eq: f64,
    /// `Σ_ineq max(0, phi)` (ineq, ineqB, ineqP).
    pub ineq: f64,
    /// `eq <= tol && ineq <= tol` with `tol = constraint_tolerance` (RAI, for
    /// `constraint_tolerance <= 0`: `eq < 0.1 && ineq < 0.1`).
    pub feasible: bool,
    /// The method ended by its own stopping rules (not by an evaluation/iteration cap
    /// or a QP failure).
    pub done: bool,
    /// Number of problem evaluations.
    pub evals: usize,
    /// Wall-clock seconds of the solve.
    pub time_secs: f64,
    /// Inner iterations (Sqp) or outer iterations (penalty methods).
    pub iterations: usize,
    /// Why the solve stopped.
    pub stop_reason: StopReason,
}

impl fmt::Display for SolverReturn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{{ time: {}, evals: {}, done: {}, feasible: {}, eq: {}, ineq: {}, sos: {}, f: {}, x-dim: [{}] }}",
            format_g(self.time_secs),
            self.evals,
            u8::from(self.done),
            u8::from(self.feasible),
            format_g(self.eq),
            format_g(self.ineq),
            format_g(self.sos),
            format_g(self.f),
            self.x.len()
        )
    }
}

/// Solves [`Nlp`]s with the configured method, recording evaluation traces.
///
/// `Solver` holds no reference to a problem; [`solve`](Self::solve) borrows one, so a
/// solver (and the problem) can be moved to another thread.
///
/// ```
/// use ry_optim::{Nlp, ObjectiveType, OptimError, Solver, SolverOptions, SparseJacobian};
///
/// /// min (x-1)² + (y-1)²  s.t.  x + y - 1 <= 0,  x - y - 0.2 = 0,  -2 <= x, y <= 2
/// struct Textbook;
/// impl Nlp for Textbook {
///     fn dimension(&self) -> usize { 2 }
///     fn bounds(&self) -> (Vec<f64>, Vec<f64>) { (vec![-2.0; 2], vec![2.0; 2]) }
///     fn feature_types(&self) -> Vec<ObjectiveType> {
///         use ObjectiveType::*;
///         vec![Sos, Sos, Ineq, Eq]
///     }
///     fn evaluate(&mut self, x: &[f64], phi: &mut Vec<f64>, jac: &mut SparseJacobian) -> Result<(), OptimError> {
///         phi.extend([x[0] - 1.0, x[1] - 1.0, x[0] + x[1] - 1.0, x[0] - x[1] - 0.2]);
///         for (r, c, v) in [(0, 0, 1.0), (1, 1, 1.0), (2, 0, 1.0), (2, 1, 1.0), (3, 0, 1.0), (3, 1, -1.0)] {
///             jac.push(r, c, v);
///         }
///         Ok(())
///     }
///     fn initialization(&mut self) -> Vec<f64> { vec![0.0, 0.0] }
/// }
///
/// let mut solver = Solver::new(SolverOptions::quiet());
/// let ret = solver.solve(&mut Textbook, None).unwrap();
/// assert!(ret.feasible);
/// assert!((ret.x[0] - 0.6).abs() < 2e-3 && (ret.x[1] - 0.4).abs() < 2e-3);
/// ```
#[derive(Clone, Debug, Default)]
pub struct Solver {
    options: SolverOptions,
    trace_x: Vec<Vec<f64>>,
    trace_errs: Vec<[f64; 4]>,
    tracing_x: bool,
    tracing_errs: bool,
    interrupt: Option<Interrupt>,
}

impl Solver {
    /// A solver with the given options; tracing of `x` and of the error sums is on.
    #[must_use]
    pub fn new(options: SolverOptions) -> Self {
        Self {
            options,
            trace_x: Vec::new(),
            trace_errs: Vec::new(),
            tracing_x: true,
            tracing_errs: true,
            interrupt: None,
        }
    }

    /// Asks `interrupt` before every evaluation of the problem; a `true` answer ends the
    /// solve with [`OptimError::Interrupted`]. `None` removes it.
    pub fn set_interrupt(&mut self, interrupt: Option<Interrupt>) {
        self.interrupt = interrupt;
    }

    /// The options.
    #[must_use]
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// Mutable access to the options.
    pub fn options_mut(&mut self) -> &mut SolverOptions {
        &mut self.options
    }

    /// Replaces all options.
    pub fn set_options(&mut self, options: SolverOptions) {
        self.options = options;
    }

    /// Switches recording of the evaluated `x` and of `[f, sos, ineq, eq]` per evaluation.
    pub fn set_tracing(&mut self, trace_x: bool, trace_errs: bool) {
        self.tracing_x = trace_x;
        self.tracing_errs = trace_errs;
    }

    /// Every evaluated `x` since the last [`clear_tracing`](Self::clear_tracing), in order.
    #[must_use]
    pub fn trace_x(&self) -> &[Vec<f64>] {
        &self.trace_x
    }

    /// `[f, sos, ineq, eq]` of every evaluation since the last clear, in order.
    #[must_use]
    pub fn trace_errs(&self) -> &[[f64; 4]] {
        &self.trace_errs
    }

    /// Empties the traces.
    pub fn clear_tracing(&mut self) {
        self.trace_x.clear();
        self.trace_errs.clear();
    }

    /// Solves `nlp` from `x0` (or from [`Nlp::initialization`] if `None`). The start
    /// point is clipped into the bounds.
    ///
    /// # Errors
    /// See [`OptimError`]: malformed problems, non-finite values at the start point,
    /// [`Method::Newton`] on a constrained problem, unavailable methods, and errors the
    /// problem's evaluation returns. Non-convergence is not an error.
    pub fn solve(&mut self, nlp: &mut dyn Nlp, x0: Option<&[f64]>) -> Result<SolverReturn, OptimError> {
        self.solve_with_dual(nlp, x0, None)
    }

    /// [`solve`](Self::solve) with initial multipliers (one per feature entry; used by
    /// the augmented Lagrangian and as Sqp's first multiplier estimate) to warm-start a
    /// repeated solve.
    ///
    /// # Errors
    /// As [`solve`](Self::solve).
    pub fn solve_with_dual(
        &mut self,
        nlp: &mut dyn Nlp,
        x0: Option<&[f64]>,
        dual0: Option<&[f64]>,
    ) -> Result<SolverReturn, OptimError> {
        let start = Instant::now();
        let opts = self.options.clone();
        if !opts.method.is_available() {
            return Err(OptimError::MethodNotAvailable { method: opts.method });
        }
        check_options(&opts)?;
        let trace_x = self.tracing_x.then_some(&mut self.trace_x);
        let trace_errs = self.tracing_errs.then_some(&mut self.trace_errs);
        let mut interruptible;
        let nlp: &mut dyn Nlp = match &self.interrupt {
            Some(interrupt) => {
                interruptible = Interruptible {
                    inner: nlp,
                    interrupt,
                    evals: 0,
                };
                &mut interruptible
            }
            None => nlp,
        };
        let mut prob = Problem::new(nlp, opts.finite_difference, trace_x, trace_errs)?;
        let x0 = match x0 {
            Some(x) => x.to_vec(),
            None => prob.initialization()?,
        };
        if x0.len() != prob.n {
            return Err(OptimError::DimensionMismatch {
                what: "start point",
                expected: prob.n,
                got: x0.len(),
            });
        }
        if let Some(i) = x0.iter().position(|v| !v.is_finite()) {
            return Err(OptimError::NonFinite {
                what: "start point",
                index: i,
            });
        }
        let outcome = if prob.n == 0 {
            trivial(&mut prob, &x0)?
        } else if opts.method == Method::Sqp {
            solve_sqp_with_restarts(&mut prob, &opts, &x0, dual0)?
        } else if opts.method == Method::AugmentedLagSqp {
            solve_augmented_lag_then_sqp(&mut prob, &opts, &x0, dual0)?
        } else {
            penalty::solve(&mut prob, &opts, &x0, dual0)?
        };
        let errs = outcome.point.errs;
        let feasible = meets_tolerance(&opts, &errs);
        let ret = SolverReturn {
            x: outcome.point.x,
            dual: outcome.dual,
            f: errs[0],
            sos: errs[1],
            ineq: errs[2],
            eq: errs[3],
            feasible,
            done: outcome.done,
            evals: prob.evals,
            time_secs: start.elapsed().as_secs_f64(),
            iterations: outcome.iterations,
            stop_reason: outcome.stop,
        };
        if opts.verbose > 0 {
            println!("==nlp== {} ({} {:?})", ret, opts.method.name(), ret.stop_reason);
        }
        Ok(ret)
    }
}

/// A restart runs only after a solve that ended infeasible at a point whose violation is
/// at most this fraction of the start's: most of it was removed, the rest is held by a
/// local obstacle (an unreachable target leaves far more).
const RESTART_VIOLATION_FRACTION: f64 = 0.05;
/// Standard deviation of a restart's noise per bounded coordinate, relative to the width
/// of its bounds (unbounded: relative to `1 + |x0_i|`).
const RESTART_NOISE: f64 = 0.05;
/// All restarts together may spend at most this multiple of the first solve's evaluations.
const RESTART_BUDGET: f64 = 1.0;

/// [`sqp::solve`], restarted from perturbed start points while it ends stuck infeasible
/// near feasibility ([`SolverOptions::restarts`]).
fn solve_sqp_with_restarts(
    prob: &mut Problem,
    opts: &SolverOptions,
    x0: &[f64],
    dual0: Option<&[f64]>,
) -> Result<MethodOutcome, OptimError> {
    let first = sqp::solve(prob, opts, x0, dual0)?;
    restart_while_stuck(prob, opts, x0, first)
}

/// Restarts [`sqp::solve`] from `x0` plus seeded noise while `best` ended stuck
/// infeasible near feasibility, at most [`SolverOptions::restarts`] times and within
/// [`RESTART_BUDGET`] times the evaluations spent so far; keeps the best result.
fn restart_while_stuck(
    prob: &mut Problem,
    opts: &SolverOptions,
    x0: &[f64],
    mut best: MethodOutcome,
) -> Result<MethodOutcome, OptimError> {
    // The result's own feasibility rule decides whether a restart is needed.
    let feasible = |p: &Point| meets_tolerance(opts, &p.errs);
    let start_violation = best.start_violation;
    let budget_end = prob.evals + (RESTART_BUDGET * prob.evals as f64).ceil() as usize;
    let limited = SolverOptions {
        stop_evals: opts.stop_evals.min(budget_end),
        ..opts.clone()
    };
    let mut rng = SplitMix64::new(0x0005_EED0_F5A9);
    let mut iterations = best.iterations;
    for _ in 0..opts.restarts {
        let stuck = matches!(
            best.stop,
            StopReason::LocallyInfeasible
                | StopReason::LineSearchFailed
                | StopReason::TinySteps
                | StopReason::SmallImprovement
        );
        if feasible(&best.point)
            || !stuck
            || prob.evals >= limited.stop_evals
            || best.point.violation() > RESTART_VIOLATION_FRACTION * start_violation
        {
            break;
        }
        let x: Vec<f64> = x0
            .iter()
            .enumerate()
            .map(|(i, &v)| {
                let width = prob.hi[i] - prob.lo[i];
                let sigma = if prob.bounded[i] && width.is_finite() {
                    RESTART_NOISE * width
                } else {
                    2.0 * RESTART_NOISE * (1.0 + v.abs())
                };
                v + sigma * restart_gaussian(&mut rng)
            })
            .collect();
        let again = sqp::solve(prob, &limited, &x, None)?;
        iterations += again.iterations;
        let better = (feasible(&again.point) && !feasible(&best.point))
            || (feasible(&again.point) == feasible(&best.point)
                && again.point.violation() < best.point.violation());
        if better {
            best = again;
        }
    }
    best.iterations = iterations;
    // A restart cut short by the restarts' own budget (not by stop_evals) still ends a
    // finished solve.
    if best.stop == StopReason::MaxEvals && prob.evals < opts.stop_evals {
        best.done = true;
    }
    Ok(best)
}

/// The SQP finish of [`Method::AugmentedLagSqp`] may spend at most this multiple of the
/// augmented Lagrangian's evaluations (and at least [`FINISH_MIN_EVALS`]).
const FINISH_BUDGET: f64 = 0.9;
/// Smallest evaluation budget of the SQP finish.
const FINISH_MIN_EVALS: usize = 3;
/// The SQP finish runs only where the augmented Lagrangian's point violates the
/// constraints by at most this multiple of the tolerance: near feasibility, where its
/// steps converge fast. Farther out the augmented Lagrangian stopped at a residual it
/// could not reduce, which the SQP (costlier per iteration on long paths) rarely removes.
/// On the optimizer corpus 20 (0.2 at the default tolerance) makes more problems
/// feasible than 10 (contact 47 -> 53 %, paths 93 -> 100 %, infeasible targets ending
/// within robotic's 0.1 5 -> 8 %, as often as robotic) at the same median times; 50
/// gains nothing more.
const FINISH_NEAR: f64 = 20.0;

/// [`Method::AugmentedLagSqp`]: RAI's augmented Lagrangian, then, only if its point misses
/// the constraint tolerance, SQP from that point and its multipliers. The augmented
/// Lagrangian is cheap per evaluation and stops by RAI's rules near `eq ~ 1e-2`; from
/// there the SQP's Gauss-Newton steps on the linearized constraints converge in a few
/// evaluations. Where they stall at once, the rest of the finish's budget goes to the SQP
/// from the caller's start. The finish is kept only where it is better.
fn solve_augmented_lag_then_sqp(
    prob: &mut Problem,
    opts: &SolverOptions,
    x0: &[f64],
    dual0: Option<&[f64]>,
) -> Result<MethodOutcome, OptimError> {
    let feasible = |p: &Point| meets_tolerance(opts, &p.errs);
    let tol = if opts.constraint_tolerance > 0.0 {
        opts.constraint_tolerance
    } else {
        0.1
    };
    let al_opts = SolverOptions {
        method: Method::AugmentedLag,
        ..opts.clone()
    };
    let al = penalty::solve(prob, &al_opts, x0, dual0)?;
    let near = al.point.errs[2] <= FINISH_NEAR * tol && al.point.errs[3] <= FINISH_NEAR * tol;
    if feasible(&al.point) || !near || prob.evals >= opts.stop_evals {
        return Ok(al);
    }
    let budget = ((FINISH_BUDGET * prob.evals as f64).floor() as usize).max(FINISH_MIN_EVALS);
    let sqp_opts = SolverOptions {
        method: Method::Sqp,
        stop_evals: opts.stop_evals.min(prob.evals + budget),
        ..opts.clone()
    };
    let better = |a: &Point, b: &Point| {
        (feasible(a) && !feasible(b)) || (feasible(a) == feasible(b) && a.violation() < b.violation())
    };
    let dual = (al.dual.len() == prob.m).then_some(al.dual.as_slice());
    let mut finish = sqp::solve(prob, &sqp_opts, &al.point.x, dual)?;
    if !feasible(&finish.point)
        && finish.stop == StopReason::LineSearchFailed
        && prob.evals < sqp_opts.stop_evals
    {
        // From the augmented Lagrangian's point the SQP can stall at once (measured: a
        // skeleton's touch constraint whose linearization there the steps cannot follow,
        // four rejected steps); from the caller's start it takes its own route (27
        // evaluations on that problem), within what is left of the same budget. Not after
        // a forced residual (a contact the SQP found it cannot remove): there the retry
        // only spent evaluations (measured on the corpus's contact class).
        let retry = sqp::solve(prob, &sqp_opts, x0, dual0)?;
        if better(&retry.point, &finish.point) {
            finish = MethodOutcome {
                iterations: finish.iterations + retry.iterations,
                ..retry
            };
        }
    }
    finish.iterations += al.iterations;
    finish.start_violation = al.start_violation;
    if !better(&finish.point, &al.point) {
        // The augmented Lagrangian's point, with the reason the finish could not improve it.
        finish = MethodOutcome {
            iterations: finish.iterations,
            stop: finish.stop,
            ..al
        };
    }
    // A finish cut short by its own budget (not by stop_evals) still ends a finished solve.
    if finish.stop == StopReason::MaxEvals && prob.evals < opts.stop_evals {
        finish.done = true;
    }
    // No restarts here: measured on the corpus they doubled the evaluations on forced
    // contacts and freed one grasp in 250 (Method::Sqp restarts).
    Ok(finish)
}

/// A standard normal sample of the restarts' deterministic noise (Box–Muller on the
/// workspace's SplitMix64; the first draw is clamped away from 0, not offset, as it
/// always was here).
fn restart_gaussian(rng: &mut SplitMix64) -> f64 {
    let u1 = rng.unit().max(1e-300);
    let u2 = rng.unit();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The problem with the caller's [`Interrupt`] asked before each evaluation.
struct Interruptible<'a> {
    inner: &'a mut dyn Nlp,
    interrupt: &'a Interrupt,
    evals: usize,
}

impl Nlp for Interruptible<'_> {
    fn dimension(&self) -> usize {
        self.inner.dimension()
    }

    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.inner.bounds()
    }

    fn feature_types(&self) -> Vec<ObjectiveType> {
        self.inner.feature_types()
    }

    fn evaluate(
        &mut self,
        x: &[f64],
        phi: &mut Vec<f64>,
        jac: &mut SparseJacobian,
    ) -> Result<(), OptimError> {
        if self.interrupt.requested() {
            return Err(OptimError::Interrupted { evals: self.evals });
        }
        self.evals += 1;
        self.inner.evaluate(x, phi, jac)
    }

    fn initialization(&mut self) -> Vec<f64> {
        self.inner.initialization()
    }

    fn f_hessian(&mut self, x: &[f64]) -> Option<SparseMatrix> {
        self.inner.f_hessian(x)
    }
}

fn trivial(prob: &mut Problem, x0: &[f64]) -> Result<MethodOutcome, OptimError> {
    let mut pt = Point::default();
    if !prob.evaluate(x0, &mut pt)? {
        return Err(penalty::non_finite_at_start(&pt));
    }
    Ok(MethodOutcome {
        point: pt,
        dual: vec![0.0; prob.m],
        done: true,
        stop: StopReason::Trivial,
        iterations: 0,
        start_violation: 0.0,
    })
}

fn check_options(o: &SolverOptions) -> Result<(), OptimError> {
    let checks: [(&'static str, f64, bool); 6] = [
        ("step_dec", o.step_dec, o.step_dec > 0.0 && o.step_dec < 1.0),
        ("step_inc", o.step_inc, o.step_inc > 0.0),
        ("wolfe", o.wolfe, (0.0..1.0).contains(&o.wolfe)),
        ("mu_init", o.mu_init, o.mu_init > 0.0),
        ("damping", o.damping, o.damping >= 0.0),
        ("stop_tolerance", o.stop_tolerance, o.stop_tolerance >= 0.0),
    ];
    for (name, value, ok) in checks {
        if !ok || value.is_nan() {
            return Err(OptimError::InvalidOption { name, value });
        }
    }
    Ok(())
}

/// The result's `feasible` rule: eq and ineq errors (`errs[2]`, `errs[3]`) at most the
/// constraint tolerance, or below RAI's 0.1 when none is set.
fn meets_tolerance(opts: &SolverOptions, errs: &[f64; 4]) -> bool {
    if opts.constraint_tolerance > 0.0 {
        errs[2] <= opts.constraint_tolerance && errs[3] <= opts.constraint_tolerance
    } else {
        errs[2] < 0.1 && errs[3] < 0.1
    }
}
