//! Mesh files for shapes: reading `.stl`, `.obj` and `.ply` through `ry_geo`.

use crate::shape::MeshData;
use std::path::Path;

/// Loads a mesh file and scales its vertices.
///
/// # Errors
/// The file cannot be read or parsed (message names the path).
pub fn load_mesh(path: &Path, scale: [f64; 3]) -> Result<MeshData, String> {
    Err(format!("cannot read mesh '{}' yet (scale {scale:?})", path.display()))
}
