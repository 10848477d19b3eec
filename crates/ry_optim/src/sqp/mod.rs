//! [`Method::Sqp`](crate::Method::Sqp): sequential quadratic programming with a
//! Gauss-Newton model and an elastic (ℓ1) QP, globalized by an ℓ∞ trust region on the
//! ℓ1 merit.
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
//! scaled back into the trust region if it leaves it by less than 4x. Only otherwise
//! (a Newton step far beyond the radius is dominated by nearly dependent rows near a
//! singularity, and scaling it back wastes the region), the QP engine ([`QpBackend`](crate::QpBackend): Clarabel, or the dense interior point for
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
//! `r` starts at and is at most `2 · step_max` (RAI's largest Newton step is `step_max`),
//! and follows the ratio of actual to predicted merit reduction, not growing right after
//! a rejection. A step is accepted if the
//! merit `F + ν V` (`V` = ℓ1 violation) falls by the Armijo fraction `wolfe` of the
//! model's slope; a rejected one shrinks `r` to a quarter of its length and the QP is
//! solved again, at no evaluation. (Backtracking along the rejected direction and a
//! second-order correction both cost more evaluations on the corpus of
//! `benches/corpus`; a radius of 10 `step_max` made steps of 2 rad that failed.)
//! A solve that ends stuck infeasible near feasibility is restarted by the solver
//! ([`SolverOptions::restarts`](crate::SolverOptions::restarts)), within a budget of the
//! first solve's evaluations.
//!
//! Convergence, with `tol` = the `feasible` flag's tolerance
//! ([`SolverOptions::constraint_tolerance`](crate::SolverOptions::constraint_tolerance))
//! and the gate `min(tol, 1e-3)`:
//! - `max |d| <= 0.01 · stop_tolerance` with `eq` and `ineq` within the gate, or an
//!   accepted step as short inside the trust region that ends within the gate;
//! - a forced residual: after a stall (the merit fell by less than 2% over 4 accepted
//!   steps) above the gate, or a rejected step within `tol` but above the gate, a
//!   feasibility QP of the largest radius checks whether the linearization could remove
//!   at least half of the violation. If not, the residual is one the constraints force
//!   (a target inside an obstacle, fingers pressing on what they grasp): within `tol`
//!   the solve has converged, outside it is locally infeasible. (A small radius far from
//!   the solution also makes progress slow; there a longer step would remove much more.)
//! - the other rules of [`StopReason`](crate::StopReason).
//!
//! Map: `state` (the working state [`Sqp`](state::Sqp), the step, the tuning constants),
//! `model` (gradient, Gauss-Newton Hessian plus secant estimate, convexification),
//! `secant` (the block-diagonal secant estimate), `equality_step` (the working-set
//! shortcut and its active-set iterations), `working_set_kkt` (the shortcut's KKT system:
//! ordering, inertia-corrected factorization, refinement, tangential extension),
//! `elastic_qp` (the elastic QP for the QP engine, the `ν` steering, the feasibility QP),
//! `driver` (the iteration: acceptance, trust radius, stopping).

mod driver;
mod elastic_qp;
mod equality_step;
mod model;
mod secant;
mod state;
mod working_set_kkt;

pub(crate) use driver::solve;
