//! RAI's penalty family: [`Method::AugmentedLag`], [`Method::SquaredPenalty`],
//! [`Method::LogBarrier`], [`Method::SingleSquaredPenalty`] and the unconstrained
//! [`Method::Newton`].
//!
//! All of them minimize a scalar function `L(x)` (the Lagrangian of
//! [`Lagrangian::value`]) with a damped Gauss-Newton loop ([`Newton`]) and update the
//! multipliers and penalty weights between runs (the outer loop of [`solve`]), as
//! RAI specifies them (docs/behaviour.md, "The augmented Lagrangian"), stopping rules
//! included: these methods reproduce RAI's iterates and evaluation counts. Whether the
//! result is `feasible` is decided afterwards by the solver's tolerance
//! ([`SolverOptions::constraint_tolerance`]), not by a longer outer loop.

use crate::eval::{Point, Problem};
use crate::linalg::{abs_max, dot, Csr, Skyline, SymUpper};
use crate::nlp::ObjectiveType;
use crate::solver::{MethodOutcome, StopReason};
use crate::{Method, OptimError, SolverOptions};

/// Parameters of the unconstrained surrogate `L(x)`.
#[derive(Clone, Debug)]
pub(crate) struct Lagrangian {
    pub(crate) mu: f64,
    pub(crate) mu_lb: f64,
    pub(crate) lambda: Vec<f64>,
    pub(crate) use_lb: bool,
}

impl Lagrangian {
    /// The value
    /// `L = Σ_f φ + Σ_sos φ² + Σ_eq (μh² + λh) + Σ_ineq ([active] μg² + [λ > 0] λg)`
    /// `+ Σ_ineqP [g > 0] μg² + Σ_ineqB −μ_LB log(−g)`, where an inequality is active if
    /// `g > 0` or `λ > 0`; with `use_lb`, plain inequalities take the log barrier too.
    /// NaN where a barrier is violated.
    pub(crate) fn value(&self, types: &[ObjectiveType], phi: &[f64]) -> f64 {
        let mut l = 0.0;
        for (i, (&t, &p)) in types.iter().zip(phi).enumerate() {
            let lam = self.lambda.get(i).copied().unwrap_or(0.0);
            match t {
                ObjectiveType::F => l += p,
                ObjectiveType::Sos => l += p * p,
                ObjectiveType::Ineq => {
                    if self.use_lb {
                        if p > 0.0 {
                            return f64::NAN;
                        }
                        l -= self.mu_lb * (-p).ln();
                    } else if p > 0.0 || lam > 0.0 {
                        l += self.mu * p * p;
                    }
                    if lam > 0.0 {
                        l += lam * p;
                    }
                }
                ObjectiveType::IneqP => {
                    if p > 0.0 {
                        l += self.mu * p * p;
                    }
                }
                ObjectiveType::IneqB => {
                    if p > 0.0 {
                        return f64::NAN;
                    }
                    l -= self.mu_lb * (-p).ln();
                    if lam > 0.0 {
                        l += lam * p;
                    }
                }
                ObjectiveType::Eq => l += self.mu * p * p + lam * p,
                ObjectiveType::None => {}
            }
        }
        l
    }

    /// Gradient coefficients `c` (`∇L = Jᵀc`) and Gauss-Newton weights `w`
    /// (`∇²L ≈ Jᵀ diag(w) J + H_f`).
    pub(crate) fn coefficients(
        &self,
        types: &[ObjectiveType],
        phi: &[f64],
        c: &mut Vec<f64>,
        w: &mut Vec<f64>,
    ) {
        c.clear();
        w.clear();
        for (i, (&t, &p)) in types.iter().zip(phi).enumerate() {
            let lam = self.lambda.get(i).copied().unwrap_or(0.0);
            let (ci, wi) = match t {
                ObjectiveType::F => (1.0, 0.0),
                ObjectiveType::Sos => (2.0 * p, 2.0),
                ObjectiveType::Ineq => {
                    let (mut ci, wi) = if self.use_lb {
                        (-self.mu_lb / p, self.mu_lb / (p * p))
                    } else if p > 0.0 || lam > 0.0 {
                        (2.0 * self.mu * p, 2.0 * self.mu)
                    } else {
                        (0.0, 0.0)
                    };
                    if lam > 0.0 {
                        ci += lam;
                    }
                    (ci, wi)
                }
                ObjectiveType::IneqP => {
                    if p > 0.0 {
                        (2.0 * self.mu * p, 2.0 * self.mu)
                    } else {
                        (0.0, 0.0)
                    }
                }
                ObjectiveType::IneqB => {
                    let mut ci = -self.mu_lb / p;
                    if lam > 0.0 {
                        ci += lam;
                    }
                    (ci, self.mu_lb / (p * p))
                }
                ObjectiveType::Eq => (2.0 * self.mu * p + lam, 2.0 * self.mu),
                ObjectiveType::None => (0.0, 0.0),
            };
            c.push(ci);
            w.push(wi);
        }
    }
}

/// Why a Newton step ended its run (RAI's `OptNewton::StopCriterion`); `None` = go on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum NewtonStop {
    None,
    DeltaConverge,
    TinyFSteps,
    TinyXSteps,
    CritEvals,
    LineSearchSteps,
}

/// RAI's damped Gauss-Newton loop with bound clipping and a persistent step size.
pub(crate) struct Newton {
    pub(crate) pt: Point,
    pub(crate) fx: f64,
    g: Vec<f64>,
    h: SymUpper,
    pub(crate) alpha: f64,
    beta: f64,
    pub(crate) stop_tolerance: f64,
    pub(crate) stop_f_tolerance: f64,
    pub(crate) inner_iters: usize,
    num_tiny_f: usize,
    num_tiny_x: usize,
    use_bounds: bool,
    trial: Point,
    jt: Csr,
    sky: Skyline,
    coeff: Vec<f64>,
    weight: Vec<f64>,
    delta: Vec<f64>,
    y: Vec<f64>,
    zeros: Vec<f64>,
    active: Vec<bool>,
}

impl Newton {
    pub(crate) fn new(pt: Point, opts: &SolverOptions, use_bounds: bool) -> Self {
        let n = pt.x.len();
        Self {
            pt,
            fx: f64::NAN,
            g: vec![0.0; n],
            h: SymUpper::default(),
            alpha: opts.step_init,
            beta: opts.damping,
            stop_tolerance: opts.stop_tolerance,
            stop_f_tolerance: opts.stop_f_tolerance,
            inner_iters: 0,
            num_tiny_f: 0,
            num_tiny_x: 0,
            use_bounds,
            trial: Point::default(),
            jt: Csr::default(),
            sky: Skyline::default(),
            coeff: Vec::new(),
            weight: Vec::new(),
            delta: vec![0.0; n],
            y: vec![0.0; n],
            zeros: vec![0.0; n],
            active: vec![false; n],
        }
    }

    /// Recomputes `L`, its gradient and Gauss-Newton Hessian at the current point
    /// (after a multiplier update no new evaluation is needed).
    pub(crate) fn refresh(&mut self, prob: &Problem, lag: &Lagrangian) {
        self.fx = lag.value(&prob.types, &self.pt.phi);
        lag.coefficients(&prob.types, &self.pt.phi, &mut self.coeff, &mut self.weight);
        self.g.iter_mut().for_each(|v| *v = 0.0);
        self.pt.jac.add_transpose_times(&self.coeff, &mut self.g);
        self.pt.jac.transpose_into(&mut self.jt);
        self.h.assign_gauss_newton(
            &self.pt.jac,
            &self.jt,
            &self.weight,
            self.pt.f_hess.as_ref(),
            &self.zeros,
        );
    }

    /// One Newton step with line search (RAI's `OptNewton::step`).
    pub(crate) fn step(
        &mut self,
        prob: &mut Problem,
        lag: &Lagrangian,
        opts: &SolverOptions,
    ) -> Result<NewtonStop, OptimError> {
        self.inner_iters += 1;
        let max_delta = self.direction(prob, opts);
        if max_delta < 0.1 * self.stop_tolerance {
            return Ok(NewtonStop::DeltaConverge);
        }
        let line_steps = self.line_search(prob, lag, opts)?;
        if opts.verbose > 1 {
            println!(
                "--newton-- it: {:4}  |Delta|: {:.4e}  alpha: {:.4e}  evals: {:4}  f(x): {:.6e}",
                self.inner_iters, max_delta, self.alpha, prob.evals, self.fx
            );
        }
        Ok(self.stop_criterion(prob, opts, max_delta, line_steps))
    }

    /// The Newton direction `Δ = -(H + βI)⁻¹ g` into `self.delta` (the gradient
    /// direction of length `step_max` where that fails or does not descend), capped at
    /// `step_max`; its `max |Δ|`.
    fn direction(&mut self, prob: &Problem, opts: &SolverOptions) -> f64 {
        let mut ok = self.factor_hessian(prob);
        if ok {
            for (d, g) in self.delta.iter_mut().zip(&self.g) {
                *d = -g;
            }
            self.sky.solve(&mut self.delta);
            ok = self.delta.iter().all(|v| v.is_finite()) && dot(&self.delta, &self.g) <= 0.0;
        }
        if !ok {
            let len = dot(&self.g, &self.g).sqrt();
            let s = if len > 0.0 { -opts.step_max / len } else { 0.0 };
            for (d, g) in self.delta.iter_mut().zip(&self.g) {
                *d = s * g;
            }
            if opts.verbose > 1 {
                println!("** hessian inversion failed ... using gradient descent direction");
            }
        }
        let mut max_delta = abs_max(&self.delta);
        if opts.step_max > 0.0 && max_delta > opts.step_max {
            let s = opts.step_max / max_delta;
            self.delta.iter_mut().for_each(|d| *d *= s);
            max_delta = opts.step_max;
        }
        max_delta
    }

    /// Factors the Hessian with the damping on its diagonal, the coordinates at an active
    /// bound decoupled from the others; whether the factorization succeeded.
    fn factor_hessian(&mut self, prob: &Problem) -> bool {
        let n = prob.n;
        self.sky.assign_sym_upper(&self.h);
        if self.use_bounds {
            for i in 0..n {
                self.active[i] = prob.bounded[i]
                    && prob.hi[i] > prob.lo[i]
                    && (self.pt.x[i] >= prob.hi[i] - 1e-10 || self.pt.x[i] <= prob.lo[i] + 1e-10);
            }
            if self.active.iter().any(|&a| a) {
                let mut hh = self.h.clone();
                for j in 0..n {
                    for p in hh.colptr[j]..hh.colptr[j + 1] {
                        let i = hh.rowidx[p];
                        if i != j && (self.active[i] || self.active[j]) {
                            hh.val[p] = 0.0;
                        }
                    }
                }
                self.sky.assign_sym_upper(&hh);
            }
        }
        if self.beta != 0.0 {
            self.sky.add_diag(self.beta);
        }
        self.sky.factor()
    }

    /// The backtracking line search along `self.delta` from the persistent step size:
    /// the first point meeting the Wolfe (Armijo) condition becomes the iterate. The
    /// number of step-size decreases.
    fn line_search(
        &mut self,
        prob: &mut Problem,
        lag: &Lagrangian,
        opts: &SolverOptions,
    ) -> Result<usize, OptimError> {
        let n = prob.n;
        let mut line_steps = 0;
        loop {
            if self.alpha > 1.0 {
                self.alpha = 1.0;
            }
            for i in 0..n {
                self.y[i] = self.pt.x[i] + self.alpha * self.delta[i];
            }
            if self.use_bounds {
                prob.clip(&mut self.y);
            }
            let finite = prob.evaluate(&self.y, &mut self.trial)?;
            let fy = if finite {
                lag.value(&prob.types, &self.trial.phi)
            } else {
                f64::NAN
            };
            let mut dir = 0.0;
            for i in 0..n {
                dir += (self.y[i] - self.pt.x[i]) * self.g[i];
            }
            let wolfe = fy <= self.fx + opts.wolfe * dir;
            if opts.verbose > 2 {
                println!(
                    "--newton-- alpha: {} evals: {} f(y): {fy}",
                    self.alpha, prob.evals
                );
            }
            if !fy.is_nan() && wolfe {
                self.take_trial(prob, lag, opts, fy);
                break;
            }
            if prob.evals >= opts.stop_evals || line_steps > opts.stop_line_steps {
                self.num_tiny_x += 1;
                break;
            }
            self.alpha *= opts.step_dec;
            line_steps += 1;
        }
        Ok(line_steps)
    }

    /// The trial point (of value `fy`) becomes the iterate: the tiny-step counters, the
    /// refreshed model, a larger step size.
    fn take_trial(&mut self, prob: &Problem, lag: &Lagrangian, opts: &SolverOptions, fy: f64) {
        // The relative test (not RAI's) ends inner loops that crawl on a huge
        // penalty value, as for infeasible problems.
        let tiny_f = (opts.stop_f_tolerance > 0.0 && self.fx - fy < self.stop_f_tolerance)
            || self.fx - fy < 1e-9 * self.fx.abs();
        if tiny_f {
            self.num_tiny_f += 1;
        } else {
            self.num_tiny_f = 0;
        }
        let moved = self
            .y
            .iter()
            .zip(&self.pt.x)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        if moved < 1e-2 * self.stop_tolerance {
            self.num_tiny_x += 1;
        } else {
            self.num_tiny_x = 0;
        }
        std::mem::swap(&mut self.pt, &mut self.trial);
        self.refresh(prob, lag);
        self.alpha *= opts.step_inc;
    }

    /// Why the run ends after this step, if it does (RAI's stop criteria, in RAI's order).
    fn stop_criterion(
        &mut self,
        prob: &Problem,
        opts: &SolverOptions,
        max_delta: f64,
        line_steps: usize,
    ) -> NewtonStop {
        if max_delta < self.stop_tolerance {
            NewtonStop::DeltaConverge
        } else if self.num_tiny_f > opts.stop_tiny_steps {
            self.num_tiny_f = 0;
            NewtonStop::TinyFSteps
        } else if self.num_tiny_x > opts.stop_tiny_steps {
            self.num_tiny_x = 0;
            NewtonStop::TinyXSteps
        } else if prob.evals >= opts.stop_evals || self.inner_iters >= opts.stop_inners {
            NewtonStop::CritEvals
        } else if line_steps > opts.stop_line_steps {
            NewtonStop::LineSearchSteps
        } else {
            NewtonStop::None
        }
    }
}

/// Runs one of the penalty methods (or plain Newton) from `x0`.
pub(crate) fn solve(
    prob: &mut Problem,
    opts: &SolverOptions,
    x0: &[f64],
    dual0: Option<&[f64]>,
) -> Result<MethodOutcome, OptimError> {
    let m = prob.m;
    let (method, mut lag) = method_and_lagrangian(prob, opts, dual0)?;
    let single = matches!(method, Method::Newton | Method::SingleSquaredPenalty);
    let mut newton = start(prob, opts, x0, &lag)?;
    if !single {
        newton.stop_tolerance = 3.0 * opts.stop_tolerance;
        let f = 3.0 * opts.stop_f_tolerance;
        newton.stop_f_tolerance = if f > 0.0 { f } else { 1e-3 };
    }

    let mut outer = OuterLoop {
        x_before: newton.pt.x.clone(),
        count: 0,
        num_bad: 0,
        single,
    };
    let stop = loop {
        let crit = newton.step(prob, &lag, opts)?;
        if crit == NewtonStop::None {
            continue;
        }
        if let Some(stop) = outer.end_of_run(&mut newton, prob, opts, crit) {
            break stop;
        }
        outer.count += 1;
        update_multipliers(&mut lag, prob, &newton.pt.phi, opts, method);
        newton.refresh(prob, &lag);
        outer.x_before.clone_from(&newton.pt.x);
        newton.alpha = newton.alpha.clamp(0.01, 1.0);
        newton.stop_tolerance = opts.stop_tolerance;
        newton.stop_f_tolerance = opts.stop_f_tolerance;
    };
    let dual = if method == Method::AugmentedLag {
        lag.lambda
    } else {
        vec![0.0; m]
    };
    Ok(MethodOutcome {
        point: newton.pt,
        dual,
        done: !matches!(stop, StopReason::MaxEvals | StopReason::MaxOuters),
        stop,
        iterations: outer.count + 1,
        start_violation: f64::NAN,
    })
}

/// The method that runs (a penalty method without hard constraints is a single squared
/// penalty run) and its surrogate's first parameters (multipliers from `dual0`).
fn method_and_lagrangian(
    prob: &Problem,
    opts: &SolverOptions,
    dual0: Option<&[f64]>,
) -> Result<(Method, Lagrangian), OptimError> {
    let m = prob.m;
    let n_constraints = prob.count(ObjectiveType::is_constraint);
    let mut method = opts.method;
    if method == Method::Newton && n_constraints > 0 {
        return Err(OptimError::NotUnconstrained { count: n_constraints });
    }
    let use_lb = method == Method::LogBarrier;
    let mut lag = Lagrangian {
        mu: opts.mu_init,
        mu_lb: opts.mu_lb_init,
        lambda: vec![0.0; m],
        use_lb,
    };
    if let Some(d) = dual0 {
        if d.len() == m {
            lag.lambda.copy_from_slice(d);
        }
    }
    // RAI counts only ineq, ineqB and eq here: ineqP alone is a plain penalty.
    let has_hard = prob
        .types
        .iter()
        .any(|t| matches!(t, ObjectiveType::Ineq | ObjectiveType::IneqB | ObjectiveType::Eq));
    if method != Method::Newton && !has_hard {
        method = Method::SingleSquaredPenalty;
    }
    Ok((method, lag))
}

/// The Newton loop at `x0` (clipped to the bounds for the bounded variant), after
/// checking that the start is finite and inside every barrier.
fn start(
    prob: &mut Problem,
    opts: &SolverOptions,
    x0: &[f64],
    lag: &Lagrangian,
) -> Result<Newton, OptimError> {
    let mut start = Point::default();
    let mut x = x0.to_vec();
    let use_bounds = opts.bounded_newton;
    if use_bounds {
        prob.clip(&mut x);
    }
    if !prob.evaluate(&x, &mut start)? {
        return Err(non_finite_at_start(&start));
    }
    let l0 = lag.value(&prob.types, &start.phi);
    if l0.is_nan() || l0 == f64::INFINITY {
        if let Some((index, value)) = barrier_violation(&prob.types, &start.phi, lag.use_lb) {
            return Err(OptimError::InfeasibleStart { index, value });
        }
    }
    let mut newton = Newton::new(start, opts, use_bounds);
    newton.refresh(prob, lag);
    Ok(newton)
}

/// The outer loop's state: runs of the Newton loop between multiplier updates.
struct OuterLoop {
    /// The iterate at the start of the current run.
    x_before: Vec<f64>,
    /// Completed outer iterations.
    count: usize,
    /// Consecutive runs that ended other than by a converged step.
    num_bad: usize,
    /// One run only (Newton, single squared penalty).
    single: bool,
}

impl OuterLoop {
    /// After a run of the Newton loop that ended with `crit`: the reason to stop, if any.
    fn end_of_run(
        &mut self,
        newton: &mut Newton,
        prob: &Problem,
        opts: &SolverOptions,
        crit: NewtonStop,
    ) -> Option<StopReason> {
        let outer = self.count;
        let errs = newton.pt.errs;
        let step = newton
            .pt
            .x
            .iter()
            .zip(&self.x_before)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        self.num_bad = if crit > NewtonStop::DeltaConverge {
            self.num_bad + 1
        } else {
            0
        };
        if opts.verbose > 0 {
            println!(
                "==nlp== it: {outer:4}  evals: {:4}  A(x): {:.6e}  f: {:.6e}  g: {:.6e}  h: {:.6e}  |x-x'|: {:.4e}  stop: {crit:?}",
                prob.evals,
                newton.fx,
                errs[0] + errs[1],
                errs[2],
                errs[3],
                step
            );
        }
        if self.single {
            return Some(if crit == NewtonStop::CritEvals {
                StopReason::MaxEvals
            } else {
                StopReason::Converged
            });
        }
        if outer >= 1 && step < opts.stop_tolerance {
            let g_ok = opts.stop_g_tolerance < 0.0 || errs[2] + errs[3] < opts.stop_g_tolerance;
            if g_ok {
                return Some(StopReason::Converged);
            } else if self.num_bad > 6 {
                return Some(StopReason::Stalled);
            }
        }
        if opts.stop_evals > 0 && prob.evals >= opts.stop_evals {
            return Some(StopReason::MaxEvals);
        }
        if opts.stop_inners > 0 && newton.inner_iters >= opts.stop_inners {
            newton.inner_iters = 0;
        }
        if opts.stop_outers > 0 && outer >= opts.stop_outers {
            return Some(StopReason::MaxOuters);
        }
        None
    }
}

/// RAI's `aulaUpdate`: multipliers (augmented Lagrangian only), then the penalty weights.
fn update_multipliers(
    lag: &mut Lagrangian,
    prob: &Problem,
    phi: &[f64],
    opts: &SolverOptions,
    method: Method,
) {
    if method == Method::AugmentedLag {
        for (i, (&t, &p)) in prob.types.iter().zip(phi).enumerate() {
            if let Some(l) = lag.lambda.get_mut(i) {
                match t {
                    ObjectiveType::Eq => *l += 2.0 * lag.mu * p,
                    ObjectiveType::Ineq => *l = (*l + 2.0 * lag.mu * p).max(0.0),
                    _ => {}
                }
            }
        }
    }
    if opts.mu_inc > 0.0 {
        lag.mu = (lag.mu * opts.mu_inc).min(opts.mu_max);
    }
    if opts.mu_lb_dec > 0.0 && lag.mu_lb > 1e-8 {
        lag.mu_lb *= opts.mu_lb_dec;
    }
    if opts.lambda_max > 0.0 {
        for l in &mut lag.lambda {
            *l = l.clamp(-opts.lambda_max, opts.lambda_max);
        }
    }
}

fn barrier_violation(types: &[ObjectiveType], phi: &[f64], use_lb: bool) -> Option<(usize, f64)> {
    types.iter().zip(phi).enumerate().find_map(|(i, (&t, &p))| {
        let barrier = t == ObjectiveType::IneqB || (use_lb && t == ObjectiveType::Ineq);
        (barrier && p >= 0.0).then_some((i, p))
    })
}

/// The error for a start point whose evaluation is not finite.
pub(crate) fn non_finite_at_start(pt: &Point) -> OptimError {
    if let Some(i) = pt.phi.iter().position(|v| !v.is_finite()) {
        return OptimError::NonFinite {
            what: "phi",
            index: i,
        };
    }
    if let Some(i) = pt.jac.first_non_finite() {
        return OptimError::NonFinite {
            what: "Jacobian",
            index: i,
        };
    }
    OptimError::NonFinite {
        what: "f-Hessian",
        index: 0,
    }
}
