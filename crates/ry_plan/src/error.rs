//! The crate's one error type.

/// Everything that can go wrong when setting up or solving a path-finding problem.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// An error of the configuration (unknown frame, invalid joint state, bad geometry).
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
}

impl PlanError {
    pub(crate) fn invalid(what: &str, message: impl Into<String>) -> PlanError {
        PlanError::Invalid {
            what: what.to_string(),
            message: message.into(),
        }
    }
}

/// Result of this crate.
pub type Result<T, E = PlanError> = std::result::Result<T, E>;
