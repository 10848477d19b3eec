//! Mesh files for shapes (`.stl`, `.obj`, `.ply`, `.dae`, read by `ry_geo`), scaled, and
//! shared: a process-wide cache keyed by path, scale, file size and modification time,
//! so a scene that uses the same mesh many times (two Pandas, many copies of an object)
//! reads and parses each file once, and a file changed on disk is read again.

use crate::shape::MeshData;
use nalgebra::Vector3;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::SystemTime;

type Key = (PathBuf, [u64; 3], u64, Option<SystemTime>);

static CACHE: Mutex<Option<HashMap<Key, Arc<MeshData>>>> = Mutex::new(None);

/// Loads a mesh file (through the cache) and scales its vertices.
///
/// # Errors
/// A non-finite or zero scale; the file cannot be read or parsed (the message names the
/// path and where in the file).
pub fn load_mesh(path: &Path, scale: [f64; 3]) -> Result<Arc<MeshData>, String> {
    // A NaN or zero scale would give a mesh that every collision query then rejects.
    if scale.iter().any(|s| !s.is_finite() || *s == 0.0) {
        return Err(format!(
            "mesh file '{}': the mesh scale {scale:?} must be finite and non-zero",
            path.display()
        ));
    }
    let meta =
        std::fs::metadata(path).map_err(|e| format!("could not open mesh file '{}': {e}", path.display()))?;
    let key: Key = (
        path.to_path_buf(),
        scale.map(f64::to_bits),
        meta.len(),
        meta.modified().ok(),
    );
    if let Some(m) = CACHE
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .as_ref()
        .and_then(|c| c.get(&key))
    {
        return Ok(m.clone());
    }
    let mut m = ry_geo::load_mesh(path).map_err(|e| e.to_string())?;
    if scale != [1.0; 3] {
        m.scale(Vector3::new(scale[0], scale[1], scale[2]));
    }
    let m = Arc::new(m);
    let mut cache = CACHE.lock().unwrap_or_else(PoisonError::into_inner);
    let cache = cache.get_or_insert_with(HashMap::new);
    // Bounded: a long session loading many distinct meshes keeps at most this many.
    if cache.len() >= 512 {
        cache.clear();
    }
    cache.insert(key, m.clone());
    Ok(m)
}
