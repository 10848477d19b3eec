//! Mesh files for shapes: `.stl`, `.obj` and `.ply` read by `ry_geo`, scaled.

use crate::shape::MeshData;
use nalgebra::Vector3;
use std::path::Path;

/// Loads a mesh file and scales its vertices.
///
/// # Errors
/// The file cannot be read or parsed (the message names the path).
pub fn load_mesh(path: &Path, scale: [f64; 3]) -> Result<MeshData, String> {
    let mut m = ry_geo::load_mesh(path).map_err(|e| e.to_string())?;
    if scale != [1.0; 3] {
        m.scale(Vector3::new(scale[0], scale[1], scale[2]));
    }
    Ok(m)
}
