//! The crate's one error type.

use crate::shape::ShapeKind;
use std::fmt;
use std::path::PathBuf;

/// Where in a mesh file a parse error was found: text formats report lines, binary ones bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum MeshLocation {
    /// A 1-based line number (ASCII STL, ASCII PLY and every PLY header).
    Line(usize),
    /// A 1-based line and column (OBJ records, COLLADA elements).
    LineColumn(usize, usize),
    /// A 0-based byte offset (binary STL and binary PLY bodies).
    Byte(u64),
}

impl fmt::Display for MeshLocation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Line(line) => write!(f, "line {line}"),
            Self::LineColumn(line, column) => write!(f, "line {line}, column {column}"),
            Self::Byte(offset) => write!(f, "byte {offset}"),
        }
    }
}

/// Everything that can go wrong building shapes, colliders and meshes.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GeoError {
    /// A mesh file could not be opened or read.
    #[error("cannot read mesh file '{}': {source}", path.display())]
    MeshUnreadable {
        /// The path that was tried.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A mesh file (or an OBJ's `.mtl`) is not a regular file: a directory, a named pipe,
    /// a device such as `/dev/zero` (also behind a symbolic link), a socket.
    #[error("cannot read mesh file '{}': it is a {kind}, not a regular file", path.display())]
    NotARegularFile {
        /// The path that was given.
        path: PathBuf,
        /// What it is instead.
        kind: &'static str,
    },
    /// A mesh file is larger than [`crate::MAX_MESH_FILE_BYTES`].
    #[error("mesh file '{}' has {size} bytes, more than the limit of {limit} bytes", path.display())]
    FileTooLarge {
        /// The file.
        path: PathBuf,
        /// Its size (at least this many bytes).
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// A mesh file was read but its content is malformed.
    #[error("cannot parse mesh file '{}' at {location}: {message}", path.display())]
    MeshParse {
        /// The file.
        path: PathBuf,
        /// Where the problem is.
        location: MeshLocation,
        /// What was expected and what was found.
        message: String,
    },
    /// The file extension names no format this crate reads.
    #[error("unsupported mesh file extension '{extension}' of '{}' (expected .stl, .obj, .ply or .dae)", path.display())]
    UnsupportedExtension {
        /// The file.
        path: PathBuf,
        /// The extension as written (empty if there is none).
        extension: String,
    },
    /// A `size` attribute has the wrong number of entries for its shape type.
    #[error("wrong size attribute for shape {kind}: expected {expected} numbers, given {given}")]
    WrongSize {
        /// The shape type.
        kind: ShapeKind,
        /// How many numbers the type needs.
        expected: usize,
        /// How many were given.
        given: usize,
    },
    /// A `size` attribute has the right length but impossible values.
    #[error("invalid size {size:?} for shape {kind}: {reason}")]
    InvalidSize {
        /// The shape type.
        kind: ShapeKind,
        /// The size as given.
        size: Vec<f64>,
        /// Which constraint is violated (e.g. `ssBox needs s_i > 2r`).
        reason: String,
    },
    /// A shape that is the hull of a mesh (mesh, pointCloud, ssCvx) was given no mesh.
    #[error("shape {kind} needs a mesh (or ssCvx core points), none was given")]
    MissingMesh {
        /// The shape type.
        kind: ShapeKind,
    },
    /// A shape that is the hull of a mesh was given a mesh without vertices.
    #[error("the mesh of shape {kind} has no vertices")]
    EmptyMesh {
        /// The shape type.
        kind: ShapeKind,
    },
    /// A mesh is inconsistent: a non-finite coordinate or a triangle index out of range.
    #[error("invalid mesh: {reason}")]
    InvalidMesh {
        /// What is wrong.
        reason: String,
    },
    /// The shape type has no collision geometry here (currently only `sdf`).
    #[error("shape {kind} has no collision geometry")]
    UnsupportedShape {
        /// The shape type.
        kind: ShapeKind,
    },
    /// A broadphase slot that was never pushed.
    #[error("broadphase slot {slot} does not exist (the broadphase holds {len} entries)")]
    UnknownSlot {
        /// The slot asked for.
        slot: usize,
        /// How many slots exist.
        len: usize,
    },
}
