//! The crate's one error type.

/// Everything that can go wrong in a simulation, its reference or its control loop.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// An error of the configuration (unknown frame, invalid joint state, ...).
    #[error(transparent)]
    Kin(#[from] ry_kin::KinError),
    /// An argument of the wrong shape or value (the message names it).
    #[error("{what}: {message}")]
    Invalid {
        /// The call or argument.
        what: String,
        /// What is wrong.
        message: String,
    },
    /// A gripper that the scene does not have.
    #[error("no gripper '{name}' (known: {known})")]
    NoGripper {
        /// The name or index asked for.
        name: String,
        /// The grippers there are, comma separated.
        known: String,
    },
    /// A lock whose holder panicked: the shared state may be inconsistent.
    #[error("the control loop's shared state is poisoned (a thread panicked while holding it)")]
    Poisoned,
    /// The control thread could not be started or has stopped with an error.
    #[error("control loop: {0}")]
    Thread(String),
}

impl SimError {
    pub(crate) fn invalid(what: &str, message: impl Into<String>) -> SimError {
        SimError::Invalid {
            what: what.to_string(),
            message: message.into(),
        }
    }
}

/// Result of this crate.
pub type Result<T, E = SimError> = std::result::Result<T, E>;
