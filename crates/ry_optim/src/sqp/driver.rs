//! The SQP iteration: model, step, line search on the ℓ1 merit, trust radius, stopping.

use super::state::{
    Sqp, BETA_REL_MAX, BETA_REL_MIN, CAP_MIN, NU_MIN, REJECT_SHRINK, STALL_FRACTION, STALL_WIDE_FRACTION,
    STALL_WINDOW,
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
    // Cost and violation after each of the last accepted steps (oldest first).
    let mut history: std::collections::VecDeque<(f64, f64)> = std::collections::VecDeque::new();
    // Slow progress or a rejected step above the convergence gate: whether the residual
    // is one the constraints force is checked at the top of the next iteration.
    let mut check_residual = false;

    let stop = loop {
        if iterations >= opts.stop_inners {
            break StopReason::MaxIterations;
        }
        iterations += 1;
        sqp.build_model(prob, &pt);
        if std::mem::take(&mut check_residual) {
            // The residual is forced if no step of the largest radius could remove most
            // of it by the linearization (a trust radius cut small far from the solution
            // also makes progress slow, but there a longer step would remove much more):
            // within the flag's tolerance that is a solution as good as more iterations
            // would make it (fingers in contact with what they grasp, a target inside an
            // obstacle); outside it, a local least violation.
            let v = pt.violation();
            let wide = sqp.least_linear_violation(prob, &pt, sqp.cap_max);
            if opts.verbose > 1 {
                println!(
                    "--sqp--   residual check: V {v:.3e}  least linearized within {:.2e}: {wide:?}",
                    sqp.cap_max
                );
            }
            if wide.is_none_or(|w| w > STALL_WIDE_FRACTION * v) {
                break if sqp.flag_feasible(&pt) {
                    StopReason::Converged
                } else {
                    StopReason::LocallyInfeasible
                };
            }
            history.clear();
        }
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

        // Trust-region acceptance on the ℓ1 merit: the step is taken if the merit falls by
        // at least `wolfe` of what the model's slope promises. Otherwise the radius shrinks
        // to a quarter of the step and the QP is solved again, at no evaluation: on the
        // corpus of benches/corpus that needs fewer evaluations than backtracking along
        // the same direction or a second-order correction (each tried).
        if prob.evals >= opts.stop_evals {
            break StopReason::MaxEvals;
        }
        for ((yi, xi), di) in y.iter_mut().zip(&pt.x).zip(&step.d) {
            *yi = xi + di;
        }
        prob.clip(&mut y);
        let merit_y = if prob.evaluate(&y, &mut trial)? {
            trial.cost() + sqp.nu * trial.violation()
        } else {
            f64::NAN
        };
        // (A NaN merit is rejected too.)
        let accepted = merit_y <= merit + opts.wolfe * slope;
        if !accepted {
            sqp.beta_rel = (sqp.beta_rel * 16.0).min(BETA_REL_MAX);
            sqp.cap = (REJECT_SHRINK * dmax).max(CAP_MIN);
            failures += 1;
            tiny_x += 1;
            // Within the flag's tolerance a rejected step may mean the linearization no
            // longer predicts what a step gains.
            check_residual |= sqp.flag_feasible(&pt) && !sqp.feasible(&pt);
            if failures > 3 || tiny_x > opts.stop_tiny_steps {
                break StopReason::LineSearchFailed;
            }
            continue;
        }
        let just_rejected = failures > 0;
        failures = 0;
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
        let moved = dmax;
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
        if feasible && !at_radius && moved <= x_tol {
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
        // Stall: the merit (at today's ν) fell by less than STALL_FRACTION over the last
        // STALL_WINDOW accepted steps.
        history.push_back((pt.cost(), pt.violation()));
        if history.len() > STALL_WINDOW + 1 {
            history.pop_front();
            let merit_of = |&(f, v): &(f64, f64)| f + sqp.nu * v;
            let (old, new) = (
                history.front().map_or(f64::NAN, merit_of),
                merit_of(&(pt.cost(), pt.violation())),
            );
            if old - new < STALL_FRACTION * old.abs().max(1e-12) && !sqp.feasible(&pt) {
                check_residual = true;
            }
        }
        if tiny_f > opts.stop_tiny_steps {
            break StopReason::SmallImprovement;
        }
    };
    if opts.verbose > 1 {
        let (setups, updates) = sqp.engine.clarabel_stats();
        println!(
            "--sqp-- stop: {stop:?}  iterations: {iterations}  equality steps: {}  qp solves: {}  clarabel setups: {setups}  updates: {updates}  dense not solved: {}  qp secs: {:.4}",
            sqp.eqp_steps, sqp.engine.solves, sqp.engine.dense_failures, sqp.engine.secs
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
