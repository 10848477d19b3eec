//! The crate's one error type.

use crate::Method;

/// Everything that can make [`Solver::solve`](crate::Solver::solve) or
/// [`check_jacobian`](crate::check_jacobian) fail.
///
/// A solve that merely does not converge is *not* an error: it returns a
/// [`SolverReturn`](crate::SolverReturn) with `feasible == false` or `done == false`.
/// Errors are reserved for problems that are malformed (wrong sizes, Jacobian
/// entries outside the matrix), start points where the problem cannot be
/// evaluated, methods that do not apply, and failures reported by the problem itself.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OptimError {
    /// A vector returned by (or given to) the problem has the wrong length.
    #[error("{what} has {got} entries, expected {expected}")]
    DimensionMismatch {
        /// Which vector: `"phi"`, `"bounds (lower)"`, `"start point"`, ...
        what: &'static str,
        /// The length the problem signature implies.
        expected: usize,
        /// The length that was found.
        got: usize,
    },
    /// A Jacobian (or Hessian) triplet addresses an entry outside the matrix.
    #[error("{what} entry ({row}, {col}) lies outside the {rows} x {cols} matrix")]
    SparseIndex {
        /// `"Jacobian"` or `"f-Hessian"`.
        what: &'static str,
        /// Row index of the offending triplet.
        row: usize,
        /// Column index of the offending triplet.
        col: usize,
        /// Number of rows of the matrix.
        rows: usize,
        /// Number of columns of the matrix.
        cols: usize,
    },
    /// The problem produced NaN or infinite values where the solver cannot step back
    /// (at the start point).
    #[error("non-finite {what} at index {index} at the start point")]
    NonFinite {
        /// `"phi"`, `"Jacobian"`, `"f-Hessian"` or `"start point"`.
        what: &'static str,
        /// Index of the first non-finite entry.
        index: usize,
    },
    /// [`Method::Newton`] was asked to solve a problem with constraints
    /// (RAI: `this must be an unconstrained problem!`).
    #[error("this must be an unconstrained problem! ({count} constraint entries)")]
    NotUnconstrained {
        /// Number of eq/ineq/ineqB/ineqP entries of the problem.
        count: usize,
    },
    /// The log barrier needs a start point that strictly satisfies every inequality.
    #[error("the log barrier needs a strictly feasible start: inequality {index} has value {value}")]
    InfeasibleStart {
        /// Index (in phi) of the violated inequality.
        index: usize,
        /// Its value at the start point.
        value: f64,
    },
    /// The method exists in RAI's `OptMethod` but is not implemented here.
    #[error("solver method {method:?} is not available")]
    MethodNotAvailable {
        /// The requested method.
        method: Method,
    },
    /// An option has a value the solver cannot work with.
    #[error("invalid option {name} = {value}")]
    InvalidOption {
        /// The option's field name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The problem's own evaluation failed; implementors of [`Nlp`](crate::Nlp) return
    /// this to pass their error up.
    #[error("problem evaluation failed: {message}")]
    Evaluation {
        /// The implementor's error message.
        message: String,
    },
    /// The caller's [`Interrupt`](crate::Interrupt) asked the solve to stop.
    #[error("the solve was interrupted after {evals} evaluations")]
    Interrupted {
        /// Evaluations done before the stop.
        evals: usize,
    },
    /// Clarabel rejected the QP data (never expected for the QPs this crate builds).
    #[error(transparent)]
    Clarabel(#[from] clarabel::solver::SolverError),
}
