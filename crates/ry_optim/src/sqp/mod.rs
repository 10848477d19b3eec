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
//! of [`StopReason`](crate::StopReason).
//!
//! Map: `state` (the working state [`Sqp`](state::Sqp), the step, the tuning constants),
//! `model` (gradient, Gauss-Newton Hessian plus secant estimate, convexification),
//! `secant` (the block-diagonal secant estimate), `equality_step` (the working-set KKT
//! shortcut), `elastic_qp` (the elastic QP for the QP engine and the `ν` steering),
//! `correction` (the second-order correction), `driver` (the iteration: line search,
//! trust radius, stopping).

mod correction;
mod driver;
mod elastic_qp;
mod equality_step;
mod model;
mod secant;
mod state;

pub(crate) use driver::solve;
