//! The equality-only shortcut: the QP on a working set solved through one KKT
//! factorization (`working_set_kkt`), with inertia correction and a few active-set
//! iterations.
//!
//! [`Sqp::try_equality_step`] builds the first working set
//! ([`Sqp::initial_working_set`]), runs the active-set iterations
//! ([`Sqp::active_set_iterations`]: release rows of wrong multiplier sign, add rows the
//! step violates) and takes the multipliers if they make the result the elastic QP's
//! solution ([`Sqp::take_multipliers`]).

use super::state::{Sqp, Step, ACTIVE_SET_ITERS, EQP_MAX_ROWS, NU_MAX, SCALE_BACK_MAX};
use crate::eval::{Point, Problem};
use crate::linalg::{abs_max, dot};

/// A row of the equality-only step's working set, held as an equality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum WorkRow {
    /// An equality feature (its row of φ).
    Eq(usize),
    /// An inequality feature held active (its row of φ).
    Ineq(usize),
    /// The bound of coordinate `var` held active: `side` -1 the lower, +1 the upper one
    /// (the convention of `Sqp::bound_active`).
    Bound { var: usize, side: i8 },
}

impl WorkRow {
    /// The row of φ, for a feature row.
    pub(super) fn feature_row(self) -> Option<usize> {
        match self {
            WorkRow::Eq(r) | WorkRow::Ineq(r) => Some(r),
            WorkRow::Bound { .. } => None,
        }
    }
}

/// The working set the active-set iterations ended with, and its step.
struct ActiveSet {
    work: Vec<WorkRow>,
    d: Vec<f64>,
    lambda: Vec<f64>,
    /// KKT solves it took.
    solves: usize,
}

impl Sqp {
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
    pub(super) fn try_equality_step(&mut self, prob: &Problem, pt: &Point, diag_add: f64) -> Option<Step> {
        let work = self.initial_working_set(prob, pt)?;
        let ActiveSet {
            work,
            d,
            lambda,
            solves,
        } = self.active_set_iterations(prob, pt, work, diag_add)?;
        let mut lambda_max: f64 = 0.0;
        for (wk, &l) in work.iter().zip(&lambda) {
            if wk.feature_row().is_some() {
                lambda_max = lambda_max.max(l.abs());
            }
        }
        if self.trace {
            println!(
                "--sqp--   eqp: rows {}  active-set solves {solves}  |d|: {:.3e}  |λ|: {lambda_max:.3e}  shift: {:.2e}",
                work.len(),
                abs_max(&d),
                self.shift
            );
        }
        self.take_multipliers(&work, &lambda, lambda_max)?;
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

    /// The first working set: the equality features, the inequalities with a positive
    /// multiplier, the bounds active in the last QP or sitting at the iterate. `None` if
    /// the linearization is inconsistent or the set too large for the shortcut.
    fn initial_working_set(&self, prob: &Problem, pt: &Point) -> Option<Vec<WorkRow>> {
        let mut work: Vec<WorkRow> = self.eq_rows.iter().map(|&r| WorkRow::Eq(r)).collect();
        for &r in &self.in_rows {
            if self.dual[r] > 0.0 {
                work.push(WorkRow::Ineq(r));
            }
        }
        for i in 0..self.n {
            if !prob.bounded[i] {
                continue;
            }
            let at_lo = pt.x[i] <= prob.lo[i] + 1e-12 * (1.0 + prob.lo[i].abs());
            let at_hi = pt.x[i] >= prob.hi[i] - 1e-12 * (1.0 + prob.hi[i].abs());
            if self.bound_active[i] < 0 || (at_lo && self.bound_active[i] == 0) {
                work.push(WorkRow::Bound { var: i, side: -1 });
            } else if self.bound_active[i] > 0 || at_hi {
                work.push(WorkRow::Bound { var: i, side: 1 });
            }
        }
        // A feature row without Jacobian entries (a collision pair out of range) only
        // constrains d if it is violated, and then inconsistently.
        let mut inconsistent = false;
        work.retain(|wk| {
            let Some(idx) = wk.feature_row() else { return true };
            if !pt.jac.row(idx).0.is_empty() {
                return true;
            }
            inconsistent |= pt.phi[idx] != 0.0;
            false
        });
        if inconsistent || work.len() > EQP_MAX_ROWS {
            return None;
        }
        Some(work)
    }

    /// The active-set iterations from `work`: solve, release the rows of wrong multiplier
    /// sign, or add the bounds and inequalities the step violates, until neither happens
    /// (then the step, scaled back into the trust region), at most [`ACTIVE_SET_ITERS`]
    /// solves.
    fn active_set_iterations(
        &mut self,
        prob: &Problem,
        pt: &Point,
        mut work: Vec<WorkRow>,
        diag_add: f64,
    ) -> Option<ActiveSet> {
        let mut solves = 0;
        loop {
            solves += 1;
            let (mut d, lambda) = self.solve_working_set(prob, pt, &work, diag_add)?;
            // Far beyond the trust radius (nearly dependent rows near a singularity, an
            // unreachable target), the scaled-back Newton step is dominated by the
            // near-null-space direction the linearization cannot be trusted with; the
            // elastic QP within the radius makes the most of the region instead.
            let dmax = abs_max(&d);
            if dmax > SCALE_BACK_MAX * self.cap && pt.violation() > self.tol_c {
                return None;
            }
            let wrong = wrong_sign_rows(&work, &lambda);
            if !wrong.is_empty() {
                if solves >= ACTIVE_SET_ITERS {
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
            if self.add_violated_rows(prob, pt, &mut work, &d)? {
                if solves >= ACTIVE_SET_ITERS || work.len() > EQP_MAX_ROWS {
                    return None;
                }
                continue;
            }
            return Some(ActiveSet {
                work,
                d,
                lambda,
                solves,
            });
        }
    }

    /// Every bound and inequality outside `work` must hold strictly at `x + d`: the
    /// violated ones join `work` (`true` if any did). `None` if an inequality's value is
    /// NaN or a violated one has no Jacobian entries.
    fn add_violated_rows(
        &self,
        prob: &Problem,
        pt: &Point,
        work: &mut Vec<WorkRow>,
        d: &[f64],
    ) -> Option<bool> {
        let mut fixed = vec![false; self.n];
        let mut in_work = vec![false; pt.phi.len()];
        for wk in work.iter() {
            match *wk {
                WorkRow::Bound { var, .. } => fixed[var] = true,
                WorkRow::Eq(r) | WorkRow::Ineq(r) => in_work[r] = true,
            }
        }
        let mut added = false;
        for (i, &di) in d.iter().enumerate() {
            if fixed[i] || !prob.bounded[i] {
                continue;
            }
            // (A NaN step component counts as violating.)
            if di.is_nan() || di <= prob.lo[i] - pt.x[i] {
                work.push(WorkRow::Bound { var: i, side: -1 });
                added = true;
            } else if di >= prob.hi[i] - pt.x[i] {
                work.push(WorkRow::Bound { var: i, side: 1 });
                added = true;
            }
        }
        for &r in &self.in_rows {
            if in_work[r] {
                continue;
            }
            let g = pt.phi[r] + pt.jac.row_dot(r, d);
            if g.is_nan() {
                return None;
            }
            if g >= 0.0 {
                if pt.jac.row(r).0.is_empty() {
                    return None;
                }
                work.push(WorkRow::Ineq(r));
                added = true;
            }
        }
        Some(added)
    }

    /// The working set's multipliers become the QP's duals and active bounds, if the
    /// elastic QP has this solution: iff `|λ| <= ν`, so `ν` is raised where needed
    /// (`None` if it cannot be raised far enough).
    fn take_multipliers(&mut self, work: &[WorkRow], lambda: &[f64], lambda_max: f64) -> Option<()> {
        if lambda_max >= self.nu {
            self.nu = (2.0 * lambda_max).min(NU_MAX);
            if lambda_max >= self.nu {
                return None;
            }
        }
        self.dual.iter_mut().for_each(|x| *x = 0.0);
        self.bound_active.iter_mut().for_each(|b| *b = 0);
        for (wk, &l) in work.iter().zip(lambda) {
            match *wk {
                WorkRow::Eq(r) | WorkRow::Ineq(r) => self.dual[r] = l,
                WorkRow::Bound { var, side } => {
                    if l != 0.0 {
                        self.bound_active[var] = side;
                    }
                }
            }
        }
        Some(())
    }
}

/// The positions in `work` whose multiplier has the wrong sign (`λ ≥ 0` for
/// inequalities and upper bounds, `≤ 0` for lower bounds).
fn wrong_sign_rows(work: &[WorkRow], lambda: &[f64]) -> Vec<usize> {
    work.iter()
        .zip(lambda)
        .enumerate()
        .filter(|(_, (wk, &l))| match **wk {
            WorkRow::Ineq(_) => l < 0.0,
            WorkRow::Bound { side, .. } => f64::from(side) * l < 0.0,
            WorkRow::Eq(_) => false,
        })
        .map(|(k, _)| k)
        .collect()
}
