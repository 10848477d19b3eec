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
    /// An argument with NaN or infinite entries.
    #[error("{what} must be finite numbers, given {given}")]
    NotFinite {
        /// What the argument is.
        what: String,
        /// The values given.
        given: String,
    },
    /// A problem whose time slices would not fit in memory.
    #[error(
        "KOMO with {phases} phases × {slices_per_phase} slices per phase and kOrder {k_order} has {slices} time slices, each a copy of the configuration of at least {bytes_per_slice} bytes: it would need at least {} of memory, more than the limit of {} (ry_komo::MAX_SLICE_BYTES)",
        format_bytes(*bytes),
        format_bytes(*limit as f64)
    )]
    TooLarge {
        /// As given.
        phases: f64,
        /// As given.
        slices_per_phase: usize,
        /// As given.
        k_order: usize,
        /// `kOrder + ceil(phases · slicesPerPhase)`.
        slices: f64,
        /// The estimated total.
        bytes: f64,
        /// The estimate per slice.
        bytes_per_slice: usize,
        /// The limit.
        limit: usize,
    },
    /// Anything else that is invalid.
    #[error("{0}")]
    Invalid(String),
}

/// `1.5 GB`-style sizes for messages.
fn format_bytes(bytes: f64) -> String {
    const UNITS: [&str; 6] = ["bytes", "kB", "MB", "GB", "TB", "PB"];
    let mut value = bytes;
    let mut unit = 0;
    while value >= 1000.0 && unit + 1 < UNITS.len() {
        value /= 1000.0;
        unit += 1;
    }
    format!("{value:.1} {}", UNITS.get(unit).copied().unwrap_or("bytes"))
}
