//! The crate's error type.

/// Failures of camera set-up and rendering.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// A camera attribute or argument that cannot describe a camera.
    #[error("camera '{camera}': {message}")]
    InvalidCamera {
        /// The camera frame's name (or `"viewer"`).
        camera: String,
        /// What is wrong.
        message: String,
    },
    /// A frame that is not in the configuration.
    #[error(transparent)]
    Kin(#[from] ry_kin::KinError),
}

/// Result of this crate.
pub type Result<T> = std::result::Result<T, RenderError>;
