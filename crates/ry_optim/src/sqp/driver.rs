//! The SQP iteration: model, step, line search on the ℓ1 merit, trust radius, stopping.

use super::state::{Sqp, BETA_REL_MAX, BETA_REL_MIN, CAP_MIN, NU_MIN, STALL_FRACTION, STALL_WIDE_FRACTION, STALL_WINDOW, LINE_STEPS_MAX};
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
    let mut stalled_infeasible = false;

    let stop = loop {
        if iterations >= opts.stop_inners {
            break StopReason::MaxIterations;
        }
        iterations += 1;
        sqp.build_model(prob, &pt);
        if stalled_infeasible {
            // Slow progress outside the tolerance: a local least violation only if no
            // longer step could remove much more of it either (a tiny trust radius far
            // from the solution also makes progress slow).
            stalled_infeasible = false;
            let v = pt.violation();
            let wide = sqp.least_linear_violation(prob, &pt, sqp.cap_max);
            if wide.is_none_or(|w| w > STALL_WIDE_FRACTION * v) {
                break StopReason::LocallyInfeasible;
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

        // Backtracking line search on the ℓ1 merit. With a residual violation within the
        // flag's tolerance but above the convergence gate (a contact the constraints
        // force), one backtrack: a point that good whose linearization no longer predicts
        // what a step gains is as good as more evaluations would make it.
        let within = sqp.flag_feasible(&pt) && !sqp.feasible(&pt);
        let max_back = if within { 1 } else { LINE_STEPS_MAX };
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
            // Few backtracks: beyond them the QP within a smaller trust radius (no
            // evaluation) gives a better step than the same direction shortened further.
            if line_steps > opts.stop_line_steps.min(max_back) {
                break;
            }
            alpha *= opts.step_dec;
        }
        if out_of_evals {
            break StopReason::MaxEvals;
        }
        if !accepted {
            sqp.beta_rel = (sqp.beta_rel * 16.0).min(BETA_REL_MAX);
            sqp.cap = (alpha * dmax).max(CAP_MIN);
            failures += 1;
            tiny_x += 1;
            if within {
                break StopReason::Converged;
            }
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
        // Stall: the merit (at today's ν) fell by less than STALL_FRACTION over the last
        // STALL_WINDOW accepted steps. Within the feasibility tolerance that is a solution
        // as good as more iterations would give; outside it, a local least violation.
        history.push_back((pt.cost(), pt.violation()));
        if history.len() > STALL_WINDOW + 1 {
            history.pop_front();
            let merit_of = |&(f, v): &(f64, f64)| f + sqp.nu * v;
            let (old, new) = (history.front().map_or(f64::NAN, merit_of), merit_of(&(pt.cost(), pt.violation())));
            if old - new < STALL_FRACTION * old.abs().max(1e-12) && !sqp.feasible(&pt) {
                if sqp.flag_feasible(&pt) {
                    break StopReason::Converged;
                }
                stalled_infeasible = true;
            }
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
