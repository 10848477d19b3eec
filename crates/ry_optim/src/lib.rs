//! `ry_optim`: nonlinear programs and their solvers. Knows no robotics.
//!
//! Example (`cargo run -p ry_optim --example solve_nlp`):
//!
//! ```no_run
#![doc = include_str!("../examples/solve_nlp.rs")]
//! ```
//!
//! A problem implements [`Nlp`]: a decision vector `x` (with box bounds) maps to a
//! feature vector `phi(x)` whose entries are typed ([`ObjectiveType`]: `f` and `sos`
//! costs, `eq` and `ineq` constraints), with a sparse Jacobian ([`SparseJacobian`],
//! triplets). [`Solver`] minimizes it and returns a [`SolverReturn`].
//!
//! Map of the crate:
//! - [`nlp`](Nlp): the problem interface, [`summarize_errors`], [`check_jacobian`].
//! - [`analysis`]: inspecting a problem or a solution: [`analysis::eval_scalar`],
//!   [`analysis::check_hessian`], [`analysis::lagrange_gradients`], and
//!   [`analysis::Traced`], which records every evaluation a solve makes.
//! - [`SolverOptions`], [`Method`], [`QpBackend`]: RAI's `NLP_SolverOptions` and
//!   `OptMethod`, plus our additions (`constraint_tolerance`, `qp_backend`, `Method::Sqp`).
//! - [`Solver`], [`SolverReturn`], [`StopReason`]: running a method, traces, results.
//! - Methods: [`Method::AugmentedLag`] (RAI's default, reproduced: damped Gauss-Newton
//!   inner loop, multiplier and penalty updates between runs), [`Method::SquaredPenalty`],
//!   [`Method::LogBarrier`], [`Method::SingleSquaredPenalty`], [`Method::Newton`]
//!   (unconstrained), [`Method::Sqp`]: Gauss-Newton SQP whose elastic QP steps are
//!   solved by Clarabel (sparse; small problems by a dense interior point), and
//!   [`Method::AugmentedLagSqp`]: the augmented Lagrangian, finished by SQP steps where
//!   it stops short of the feasibility tolerance.
//! - [`format_g`]: numbers printed like C++ iostreams, for RAI-identical output.
//!
//! Which method to use: [`Method::AugmentedLagSqp`] (the Python binding's default). On
//! the optimizer corpus (`benches/corpus/`: grasps in contact, IK, paths, pick-and-place,
//! pushes, infeasible targets) it needs as many evaluations as RAI (it runs RAI's
//! algorithm, whose evaluations are cheap here) and reaches the 1e-2 tolerance on the
//! problems where RAI stops between 1e-2 and 0.2. [`Method::Sqp`] reaches tight errors
//! (typically 1e-6) and reports infeasible problems in fewer evaluations, but its
//! iterations cost a QP each, which makes it slower than the augmented Lagrangian on
//! grasps and long paths. [`Method::AugmentedLag`] stays the default of
//! [`SolverOptions`] because it is RAI's, and reproduces RAI's iterates (the textbook
//! problem to 6 digits, in 9 evaluations).
//!
//! Everything is deterministic (no randomness, no hashing) and `Send`; a solve never
//! panics on user input: malformed problems give [`OptimError`], NaN evaluations are
//! rejected by the line searches, and evaluation counts are capped by `stop_evals`.

#![warn(missing_docs)]

pub mod analysis;
mod error;
mod eval;
mod fmt;
mod linalg;
mod nlp;
mod options;
mod penalty;
mod qp;
mod solver;
mod sqp;

pub use error::OptimError;
pub use fmt::{format_g, format_g_precision};
pub use nlp::{
    check_jacobian, summarize_errors, JacobianCheck, Nlp, ObjectiveType, SparseJacobian, SparseMatrix,
};
pub use options::{Interrupt, Method, QpBackend, SolverOptions, DENSE_QP_MAX_ROWS, DENSE_QP_MAX_VARS};
pub use solver::{Solver, SolverReturn, StopReason};
