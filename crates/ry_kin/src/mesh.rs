//! Mesh files for shapes (`.stl`, `.obj`, `.ply`, `.dae`, read by `ry_geo`), scaled, and
//! shared: a process-wide cache keyed by path, scale, file size and modification time,
//! so a scene that uses the same mesh many times (two Pandas, many copies of an object)
//! reads and parses each file once, and a file changed on disk is read again.
//!
//! RAI's own models refer to `.h5` meshes, which are not read here: a `.h5` name loads
//! the `.ply` of the same name beside it (the form the shipped models use). Writing:
//! [`crate::Config::write_meshes`] saves every file mesh as PLY and points its frames there.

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
    let ply;
    let path = if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("h5")) {
        ply = path.with_extension("ply");
        if !ply.is_file() {
            return Err(format!(
                "mesh file '{}': HDF5 meshes are not read by robotic-rs, and there is no '{}' beside it",
                path.display(),
                ply.display()
            ));
        }
        ply.as_path()
    } else {
        path
    };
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

impl crate::Config {
    /// Writes every mesh read from a file as `<prefix><name>.ply` (binary PLY, scale
    /// applied; `name` the file's stem, numbered `<k>_<name>` with `enumerate`, or when two
    /// files share a stem) and points the frames that use it at the new file. A prefix
    /// ending in `/` is a directory, created if missing. RAI writes `.h5` files here;
    /// PLY is what this package reads.
    ///
    /// # Errors
    /// [`crate::KinError::Unsupported`] when a directory or file cannot be written.
    pub fn write_meshes(&mut self, prefix: &str, enumerate: bool) -> crate::Result<Vec<PathBuf>> {
        let io_err = |what: &Path, e: std::io::Error| {
            crate::KinError::Unsupported(format!("writeMeshes: cannot write '{}': {e}", what.display()))
        };
        if prefix.ends_with('/') {
            std::fs::create_dir_all(prefix).map_err(|e| io_err(Path::new(prefix), e))?;
        }
        // distinct meshes in frame order: (the shared mesh, its new file)
        let mut written: Vec<(Arc<MeshData>, PathBuf)> = Vec::new();
        let mut used = std::collections::HashSet::new();
        let mut updates = Vec::new();
        for (i, f) in self.frames().iter().enumerate() {
            let Some(s) = &f.shape else { continue };
            let (Some(mesh), Some((file, _))) = (&s.mesh, &s.mesh_file) else {
                continue;
            };
            if let Some((_, p)) = written.iter().find(|(m, _)| Arc::ptr_eq(m, mesh)) {
                updates.push((i, p.clone()));
                continue;
            }
            let stem = file
                .file_stem()
                .map_or_else(|| "mesh".to_owned(), |s| s.to_string_lossy().into_owned());
            let k = written.len();
            let mut name = if enumerate {
                format!("{k}_{stem}")
            } else {
                stem.clone()
            };
            if !used.insert(name.clone()) {
                name = format!("{k}_{stem}");
                used.insert(name.clone());
            }
            let path = PathBuf::from(format!("{prefix}{name}.ply"));
            std::fs::write(&path, ry_geo::ply_bytes(mesh)).map_err(|e| io_err(&path, e))?;
            written.push((mesh.clone(), path.clone()));
            updates.push((i, path));
        }
        for (i, path) in updates {
            if let Some(s) = self.frames_mut()[i].shape.as_mut() {
                s.mesh_file = Some((path, [1.0; 3]));
            }
        }
        Ok(written.into_iter().map(|(_, p)| p).collect())
    }
}
