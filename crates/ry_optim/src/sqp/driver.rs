//! The SQP iteration: model, step, line search on the ℓ1 merit, trust radius, stopping.
//!
//! [`solve`] starts a [`Run`] and repeats [`Run::iteration`] until it names a
//! [`StopReason`]. One iteration: the model at the iterate, the forced-residual check a
//! stall asked for ([`forced_residual_stop`]), the QP step fitted into the trust region
//! ([`fit_into_trust_region`]), the trial evaluation ([`Run::try_step`]), then either
//! the rejection ([`Run::reject`]) or the acceptance ([`Run::accept`]) with the stopping
//! rules that follow a taken step ([`Run::stop_after_accepted`]).

use std::collections::VecDeque;
use std::ops::ControlFlow;

use super::state::{
    Sqp, Step, BETA_REL_MAX, BETA_REL_MIN, CAP_MIN, NU_MIN, REJECT_SHRINK, STALL_FRACTION,
    STALL_WIDE_FRACTION, STALL_WINDOW,
};
use crate::eval::{Point, Problem};
use crate::linalg::abs_max;
use crate::penalty::non_finite_at_start;
use crate::solver::{MethodOutcome, StopReason};
use crate::{OptimError, SolverOptions};

/// Runs the SQP method from `x0`.
pub(crate) fn solve(
    prob: &mut Problem,
    opts: &SolverOptions,
    x0: &[f64],
    dual0: Option<&[f64]>,
) -> Result<MethodOutcome, OptimError> {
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
    let mut run = Run::new(pt, prob.n, opts);
    let stop = loop {
        if let ControlFlow::Break(stop) = run.iteration(&mut sqp, prob, opts)? {
            break stop;
        }
    };
    if opts.verbose > 1 {
        let (setups, updates) = sqp.engine.clarabel_stats();
        println!(
            "--sqp-- stop: {stop:?}  iterations: {}  equality steps: {}  qp solves: {}  clarabel setups: {setups}  updates: {updates}  dense not solved: {}  qp secs: {:.4}",
            run.iterations, sqp.eqp_steps, sqp.engine.solves, sqp.engine.dense_failures, sqp.engine.secs
        );
    }
    let done = !matches!(
        stop,
        StopReason::MaxEvals | StopReason::MaxIterations | StopReason::QpFailed
    );
    Ok(MethodOutcome {
        point: run.pt,
        dual: sqp.dual,
        done,
        stop,
        iterations: run.iterations,
        start_violation,
    })
}

/// What one run of the iteration keeps besides the working state [`Sqp`]: the iterate,
/// the trial point, and the counters of the stopping rules.
struct Run {
    /// The current iterate.
    pt: Point,
    /// The last trial point (`x + d`, clipped to the bounds).
    trial: Point,
    /// Buffer of the trial point's coordinates.
    y: Vec<f64>,
    iterations: usize,
    /// Consecutive tiny (or rejected) steps.
    tiny_x: usize,
    /// Consecutive accepted steps with a tiny merit decrease.
    tiny_f: usize,
    /// Consecutive failed QPs, unusable directions and rejected steps.
    failures: usize,
    /// A step at most this long ends the solve (`0.01 · stop_tolerance`).
    x_tol: f64,
    /// Cost and violation after each of the last accepted steps (oldest first).
    history: VecDeque<(f64, f64)>,
    /// Slow progress or a rejected step above the convergence gate: whether the residual
    /// is one the constraints force is checked at the top of the next iteration.
    check_residual: bool,
}

/// A QP step fitted into the trust region, measured on the ℓ1 merit at the iterate.
struct Measured {
    /// `max |d|`.
    dmax: f64,
    /// The step reaches (nearly) the trust radius.
    at_radius: bool,
    /// ℓ1 violation at the iterate.
    violation: f64,
    /// `F + ν V` at the iterate.
    merit: f64,
    /// The merit's slope along the step by the linearization.
    slope: f64,
    /// The merit decrease the model predicts.
    pred: f64,
}

impl Run {
    fn new(pt: Point, n: usize, opts: &SolverOptions) -> Self {
        Self {
            pt,
            trial: Point::default(),
            y: vec![0.0; n],
            iterations: 0,
            tiny_x: 0,
            tiny_f: 0,
            failures: 0,
            x_tol: 0.01 * opts.stop_tolerance,
            history: VecDeque::new(),
            check_residual: false,
        }
    }

    /// One SQP iteration: `Break` with the reason the solve stops, `Continue` otherwise.
    fn iteration(
        &mut self,
        sqp: &mut Sqp,
        prob: &mut Problem,
        opts: &SolverOptions,
    ) -> Result<ControlFlow<StopReason>, OptimError> {
        if self.iterations >= opts.stop_inners {
            return Ok(ControlFlow::Break(StopReason::MaxIterations));
        }
        self.iterations += 1;
        sqp.build_model(prob, &self.pt);
        if std::mem::take(&mut self.check_residual) {
            if let Some(stop) = forced_residual_stop(sqp, prob, &self.pt, opts) {
                return Ok(ControlFlow::Break(stop));
            }
            self.history.clear();
        }
        let Some(mut step) = sqp.compute_step(prob, &self.pt) else {
            // A failed QP is retried with much more damping; repeated failure ends the solve.
            return Ok(if self.damp_after_failure(sqp) {
                ControlFlow::Break(StopReason::QpFailed)
            } else {
                ControlFlow::Continue(())
            });
        };
        let dmax = fit_into_trust_region(sqp, &self.pt, &mut step);
        let at_radius = dmax >= 0.9 * sqp.cap;
        let v = self.pt.violation();
        let merit = self.pt.cost() + sqp.nu * v;
        if opts.verbose > 1 {
            println!(
                "--sqp-- it: {:4}  evals: {:4}  F: {:.6e}  V: {:.3e}  |d|: {:.3e}  nu: {:.2e}  beta: {:.2e}  r: {:.2e}",
                self.iterations,
                prob.evals,
                self.pt.cost(),
                v,
                dmax,
                sqp.nu,
                sqp.beta_rel,
                sqp.cap
            );
        }
        // A step this short ends the solve, unless it removes (most of) the remaining
        // violation: then it is taken.
        if dmax <= self.x_tol && (sqp.feasible(&self.pt) || step.v_lin > 0.5 * v) {
            return Ok(ControlFlow::Break(converged_or(
                sqp,
                &self.pt,
                StopReason::LocallyInfeasible,
            )));
        }
        let slope = step.gd + sqp.nu * (step.v_lin - v);
        let pred = -(step.gd + 0.5 * step.dbd) + sqp.nu * (v - step.v_lin);
        if slope >= 0.0 {
            // Not a descent direction for the merit: the QP answer is unusable.
            return Ok(if self.damp_after_failure(sqp) {
                ControlFlow::Break(converged_or(sqp, &self.pt, StopReason::QpFailed))
            } else {
                ControlFlow::Continue(())
            });
        }

        // Trust-region acceptance on the ℓ1 merit: the step is taken if the merit falls by
        // at least `wolfe` of what the model's slope promises. Otherwise the radius shrinks
        // to a quarter of the step and the QP is solved again, at no evaluation: on the
        // corpus of benches/corpus that needs fewer evaluations than backtracking along
        // the same direction or a second-order correction (each tried).
        if prob.evals >= opts.stop_evals {
            return Ok(ControlFlow::Break(StopReason::MaxEvals));
        }
        let merit_y = self.try_step(prob, sqp.nu, &step.d)?;
        // (A NaN merit is rejected too.)
        let accepted = merit_y <= merit + opts.wolfe * slope;
        if !accepted {
            return Ok(self.reject(sqp, opts, dmax));
        }
        let measured = Measured {
            dmax,
            at_radius,
            violation: v,
            merit,
            slope,
            pred,
        };
        self.accept(sqp, prob, opts, &step, &measured, merit_y);
        Ok(self.stop_after_accepted(sqp, opts, &measured, merit_y))
    }

    /// After a failed QP or an unusable direction: much more damping; whether failures
    /// have repeated too often to go on.
    fn damp_after_failure(&mut self, sqp: &mut Sqp) -> bool {
        sqp.beta_rel = (sqp.beta_rel * 100.0).min(BETA_REL_MAX);
        self.failures += 1;
        self.failures > 3
    }

    /// Evaluates `x + d` (clipped to the bounds) into the trial point: its merit at `nu`,
    /// NaN where the evaluation is not finite.
    fn try_step(&mut self, prob: &mut Problem, nu: f64, d: &[f64]) -> Result<f64, OptimError> {
        for ((yi, xi), di) in self.y.iter_mut().zip(&self.pt.x).zip(d) {
            *yi = xi + di;
        }
        prob.clip(&mut self.y);
        Ok(if prob.evaluate(&self.y, &mut self.trial)? {
            self.trial.cost() + nu * self.trial.violation()
        } else {
            f64::NAN
        })
    }

    /// A rejected step: more damping, the trust radius cut to a fraction of the step.
    fn reject(&mut self, sqp: &mut Sqp, opts: &SolverOptions, dmax: f64) -> ControlFlow<StopReason> {
        sqp.beta_rel = (sqp.beta_rel * 16.0).min(BETA_REL_MAX);
        sqp.cap = (REJECT_SHRINK * dmax).max(CAP_MIN);
        self.failures += 1;
        self.tiny_x += 1;
        // Within the flag's tolerance a rejected step may mean the linearization no
        // longer predicts what a step gains.
        self.check_residual |= sqp.flag_feasible(&self.pt) && !sqp.feasible(&self.pt);
        if self.failures > 3 || self.tiny_x > opts.stop_tiny_steps {
            ControlFlow::Break(StopReason::LineSearchFailed)
        } else {
            ControlFlow::Continue(())
        }
    }

    /// An accepted step: the trust radius from the model's quality, the secant update,
    /// the trial point becomes the iterate, the penalty follows the multipliers down.
    fn accept(
        &mut self,
        sqp: &mut Sqp,
        prob: &Problem,
        opts: &SolverOptions,
        step: &Step,
        measured: &Measured,
        merit_y: f64,
    ) {
        let just_rejected = self.failures > 0;
        self.failures = 0;
        let Measured {
            dmax,
            at_radius,
            violation: v,
            merit,
            slope,
            pred,
        } = *measured;
        let rho = if pred > 0.0 { (merit - merit_y) / pred } else { 0.0 };
        if opts.verbose > 2 {
            println!(
                "--sqp--   rho: {rho:.3}  v_lin: {:.3e}  slope: {slope:.3e}  pred: {pred:.3e}",
                step.v_lin
            );
        }
        // The trust radius from the model's quality; the damping decays to its floor.
        // Right after a rejection the radius does not grow: doubling it again would repeat
        // the rejected step's length.
        sqp.beta_rel = (sqp.beta_rel / 10.0).max(BETA_REL_MIN);
        if rho > 0.5 && at_radius && !just_rejected {
            sqp.cap = (2.0 * sqp.cap).min(sqp.cap_max);
        } else if rho < 0.25 {
            sqp.cap = (0.5 * dmax).max(CAP_MIN);
        }
        if step.v_lin <= 1e-9 + 1e-6 * v {
            // Multipliers of an elastic step sit at ±ν and say nothing about the curvature
            // near the solution.
            sqp.record_step(prob, &self.pt, &self.trial);
        }
        std::mem::swap(&mut self.pt, &mut self.trial);
        // A penalty far above the multipliers only makes the merit reject good steps
        // (Maratos); once feasible it follows the multipliers down.
        if sqp.feasible(&self.pt) && 4.0 * step.lambda_max < sqp.nu {
            sqp.nu = (2.0 * step.lambda_max).max(NU_MIN);
        }
    }

    /// The stopping rules after an accepted step (the new iterate is `self.pt`).
    fn stop_after_accepted(
        &mut self,
        sqp: &Sqp,
        opts: &SolverOptions,
        measured: &Measured,
        merit_y: f64,
    ) -> ControlFlow<StopReason> {
        let moved = measured.dmax;
        let decrease = measured.merit - merit_y;
        let feasible = sqp.feasible(&self.pt);
        // A full step this short, not cut by the trust region, into the feasible set
        // leaves the next one shorter still (superlinear local convergence): the solve is
        // done without another evaluation.
        if feasible && !measured.at_radius && moved <= self.x_tol {
            return ControlFlow::Break(StopReason::Converged);
        }
        self.tiny_x = if moved < 1e-2 * opts.stop_tolerance {
            self.tiny_x + 1
        } else {
            0
        };
        // Without feasibility, only a merit decrease at rounding level counts as tiny.
        let tiny_decrease = (feasible && opts.stop_f_tolerance > 0.0 && decrease < opts.stop_f_tolerance)
            || decrease <= 1e-12 * measured.merit.abs();
        self.tiny_f = if tiny_decrease { self.tiny_f + 1 } else { 0 };
        if self.tiny_x > opts.stop_tiny_steps {
            return ControlFlow::Break(StopReason::TinySteps);
        }
        self.check_stall(sqp);
        if self.tiny_f > opts.stop_tiny_steps {
            return ControlFlow::Break(StopReason::SmallImprovement);
        }
        ControlFlow::Continue(())
    }

    /// Stall: the merit (at today's ν) fell by less than [`STALL_FRACTION`] over the last
    /// [`STALL_WINDOW`] accepted steps; then the next iteration checks the residual.
    fn check_stall(&mut self, sqp: &Sqp) {
        self.history.push_back((self.pt.cost(), self.pt.violation()));
        if self.history.len() > STALL_WINDOW + 1 {
            self.history.pop_front();
            let merit_of = |&(f, v): &(f64, f64)| f + sqp.nu * v;
            let (old, new) = (
                self.history.front().map_or(f64::NAN, merit_of),
                merit_of(&(self.pt.cost(), self.pt.violation())),
            );
            if old - new < STALL_FRACTION * old.abs().max(1e-12) && !sqp.feasible(&self.pt) {
                self.check_residual = true;
            }
        }
    }
}

/// The forced-residual check: `Some` stop if no step of the largest radius could remove
/// most of the violation by the linearization.
///
/// The residual is forced if no step of the largest radius could remove most of it by
/// the linearization (a trust radius cut small far from the solution also makes progress
/// slow, but there a longer step would remove much more): within the flag's tolerance
/// that is a solution as good as more iterations would make it (fingers in contact with
/// what they grasp, a target inside an obstacle); outside it, a local least violation.
fn forced_residual_stop(
    sqp: &mut Sqp,
    prob: &Problem,
    pt: &Point,
    opts: &SolverOptions,
) -> Option<StopReason> {
    let v = pt.violation();
    let wide = sqp.least_linear_violation(prob, pt, sqp.cap_max);
    if opts.verbose > 1 {
        println!(
            "--sqp--   residual check: V {v:.3e}  least linearized within {:.2e}: {wide:?}",
            sqp.cap_max
        );
    }
    if wide.is_none_or(|w| w > STALL_WIDE_FRACTION * v) {
        return Some(if sqp.flag_feasible(pt) {
            StopReason::Converged
        } else {
            StopReason::LocallyInfeasible
        });
    }
    None
}

/// Pulls a step that leaves the trust region back onto it (only an inaccurate QP answer
/// does); its `max |d|` afterwards.
fn fit_into_trust_region(sqp: &Sqp, pt: &Point, step: &mut Step) -> f64 {
    let dmax = abs_max(&step.d);
    if dmax > sqp.cap {
        let s = sqp.cap / dmax;
        step.d.iter_mut().for_each(|v| *v *= s);
        step.gd *= s;
        step.dbd *= s * s;
        step.v_lin = sqp.linear_violation(pt, &step.d);
        return sqp.cap;
    }
    dmax
}

/// `Converged` if the iterate is within the convergence gate, `otherwise` if not.
fn converged_or(sqp: &Sqp, pt: &Point, otherwise: StopReason) -> StopReason {
    if sqp.feasible(pt) {
        StopReason::Converged
    } else {
        otherwise
    }
}
