//! The crate's one error type.

/// What can go wrong setting up or evaluating a KOMO problem.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum KomoError {
    /// A kinematic error (unknown frame, bad feature arguments, ...).
    #[error(transparent)]
    Kin(#[from] ry_kin::KinError),
    /// A solver error.
    #[error(transparent)]
    Optim(#[from] ry_optim::OptimError),
    /// An objective whose order exceeds the problem's k-order.
    #[error("objective '{name}' has order {order} but the KOMO problem was built with kOrder {k_order} (task requires larger k-order)")]
    Order {
        /// The objective.
        name: String,
        /// Its order.
        order: usize,
        /// The problem's k.
        k_order: usize,
    },
    /// Arguments of the wrong shape.
    #[error("{what}: expected {expected}, given {given}")]
    Shape {
        /// What the argument is.
        what: String,
        /// Expected shape.
        expected: String,
        /// Given shape.
        given: String,
    },
    /// Anything else that is invalid.
    #[error("{0}")]
    Invalid(String),
}
