//! The crate's one error type.

/// Everything that can go wrong building or querying a configuration.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum KinError {
    /// Reading or parsing a `.g` file failed.
    #[error(transparent)]
    Graph(#[from] ry_graph::GraphError),
    /// A frame name that is not in the configuration.
    #[error("frame name '{name}' doesn't exist")]
    FrameNotFound {
        /// The name asked for.
        name: String,
    },
    /// A frame handle whose frame was deleted.
    #[error("the frame (id {id}) was deleted from its configuration")]
    FrameDeleted {
        /// The stale handle.
        id: u64,
    },
    /// An array of the wrong length.
    #[error("{what}: expected {expected}, given {given}")]
    Shape {
        /// What the array is for.
        what: String,
        /// The expected length (or a description of it).
        expected: String,
        /// The given length.
        given: usize,
    },
    /// A NaN or infinite value where a finite number is required.
    #[error("{what}: value {index} is {value} (finite numbers required)")]
    NotFinite {
        /// What the array is for.
        what: String,
        /// Index of the offending entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A frame attribute that cannot be interpreted.
    #[error("{location}frame '{frame}': {message}")]
    Attribute {
        /// `file:line:col: ` of the frame node, or empty.
        location: String,
        /// The frame.
        frame: String,
        /// What is wrong.
        message: String,
    },
    /// A transformation string that does not parse.
    #[error("transformation '{text}': {message}")]
    Transform {
        /// The text.
        text: String,
        /// What is wrong, with the character position.
        message: String,
    },
    /// A value given for a frame that it cannot take: NaN, a zero joint scale, a name or
    /// attribute the `.g` format cannot write back.
    #[error("frame '{frame}': {message}")]
    InvalidArgument {
        /// The frame.
        frame: String,
        /// What is wrong.
        message: String,
    },
    /// An operation that is not allowed on this frame.
    #[error("frame '{frame}': {message}")]
    Invalid {
        /// The frame.
        frame: String,
        /// What is wrong.
        message: String,
    },
    /// A feature or request that is not possible in this context.
    #[error("{0}")]
    Unsupported(String),
}

/// Result alias of this crate.
pub type Result<T, E = KinError> = std::result::Result<T, E>;
