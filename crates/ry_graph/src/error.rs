//! The crate's one error type.

use crate::Location;
use std::path::PathBuf;

/// Everything that can go wrong reading or parsing a `.g` graph.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GraphError {
    /// The text does not follow the grammar.
    #[error("{location}: {message}")]
    Syntax {
        /// Where the offending character is.
        location: Location,
        /// What was expected and what was found.
        message: String,
    },
    /// A file (the top-level one or an `Include`) could not be read.
    #[error("could not open file '{}'{}: {source}", path.display(), included_from.as_ref().map(|l| format!(" (included at {l})")).unwrap_or_default())]
    Io {
        /// The path that was tried (after resolving relative paths).
        path: PathBuf,
        /// The `Include` that asked for it, if any.
        included_from: Option<Location>,
        /// The OS error.
        source: std::io::Error,
    },
    /// A directive is malformed (e.g. `Include: "x.g"` with a string instead of `<x.g>`).
    #[error("{location}: {message}")]
    Directive {
        /// Where the directive was written.
        location: Location,
        /// What is wrong.
        message: String,
    },
    /// Includes nest too deeply (a file including itself).
    #[error("{location}: includes nest deeper than {max} levels (does a file include itself?)")]
    IncludeDepth {
        /// Where the innermost include was written.
        location: Location,
        /// The limit.
        max: usize,
    },
}
