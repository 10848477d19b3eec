//! Mesh file readers: STL (binary and ASCII), Wavefront OBJ, PLY (ASCII and binary) and
//! COLLADA (`.dae`).
//!
//! The readers are written here rather than taken from a crate: each format needs only
//! vertices, faces and (PLY, OBJ, DAE) vertex colors, the readers are small, keep `f64`
//! precision for text formats, report errors with a line or byte offset, and add no
//! dependency (nothing that needs a system library in the Python wheel). COLLADA is
//! XML; `dae` scans the small subset it needs itself rather than pulling an XML crate
//! into `ry_geo`.
//!
//! - [`load_mesh`]: a file, format chosen by its extension (case-insensitive).
//! - [`parse_mesh`]: bytes already in memory, format given explicitly.
//!
//! Polygons are fan-triangulated. STL stores each triangle's corners separately; the
//! reader merges bit-identical corners into shared vertices.

mod dae;
mod obj;
mod ply;
mod stl;

use crate::error::{GeoError, MeshLocation};
use crate::mesh::Mesh;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A mesh file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum MeshFormat {
    /// STL, binary or ASCII (detected from the content).
    Stl,
    /// Wavefront OBJ (`v` and `f` records; materials and texture coordinates ignored).
    Obj,
    /// Stanford PLY, ASCII or binary little/big endian.
    Ply,
    /// COLLADA: the triangles of the visual scene under their node transforms, in meters,
    /// Z up, with material diffuse colors per vertex.
    Dae,
}

impl MeshFormat {
    /// The format named by a path's extension (`.stl`, `.obj`, `.ply`, `.dae`, any case).
    ///
    /// # Errors
    /// [`GeoError::UnsupportedExtension`] for any other extension or none.
    pub fn from_path(path: &Path) -> Result<Self, GeoError> {
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or_default();
        match extension.to_ascii_lowercase().as_str() {
            "stl" => Ok(Self::Stl),
            "obj" => Ok(Self::Obj),
            "ply" => Ok(Self::Ply),
            "dae" => Ok(Self::Dae),
            _ => Err(GeoError::UnsupportedExtension {
                path: path.to_path_buf(),
                extension: extension.to_owned(),
            }),
        }
    }
}

/// Reads a mesh file; the format is chosen by the extension.
///
/// # Errors
/// [`GeoError::UnsupportedExtension`], [`GeoError::MeshUnreadable`] (with the OS error) or
/// [`GeoError::MeshParse`] (with the line or byte offset of the problem).
///
/// # Example
/// ```no_run
/// let mesh = ry_geo::load_mesh(std::path::Path::new("models/meshes/link0.ply"))?;
/// println!("{} vertices", mesh.vertices.len());
/// # Ok::<(), ry_geo::GeoError>(())
/// ```
pub fn load_mesh(path: &Path) -> Result<Mesh, GeoError> {
    let format = MeshFormat::from_path(path)?;
    let bytes = std::fs::read(path).map_err(|source| GeoError::MeshUnreadable {
        path: path.to_path_buf(),
        source,
    })?;
    parse_at(&bytes, format, path)
}

/// Parses mesh bytes of a known format (errors name the path `<memory>`).
///
/// # Errors
/// [`GeoError::MeshParse`] with the line or byte offset of the problem.
pub fn parse_mesh(bytes: &[u8], format: MeshFormat) -> Result<Mesh, GeoError> {
    parse_at(bytes, format, Path::new("<memory>"))
}

fn parse_at(bytes: &[u8], format: MeshFormat, path: &Path) -> Result<Mesh, GeoError> {
    let parsed = match format {
        MeshFormat::Stl => stl::parse(bytes),
        MeshFormat::Obj => obj::parse(bytes),
        MeshFormat::Ply => ply::parse(bytes),
        MeshFormat::Dae => dae::parse(bytes),
    };
    let mesh = parsed.map_err(|e| GeoError::MeshParse {
        path: path.to_path_buf(),
        location: e.location,
        message: e.message,
    })?;
    mesh.validate().map_err(|e| GeoError::MeshParse {
        path: PathBuf::from(path),
        location: MeshLocation::Byte(0),
        message: e.to_string(),
    })?;
    Ok(mesh)
}

/// A parse failure before the path is attached.
#[derive(Debug)]
struct ParseError {
    location: MeshLocation,
    message: String,
}

impl ParseError {
    fn line(line: usize, message: impl Into<String>) -> Self {
        Self {
            location: MeshLocation::Line(line),
            message: message.into(),
        }
    }

    fn byte(offset: usize, message: impl Into<String>) -> Self {
        Self {
            location: MeshLocation::Byte(offset as u64),
            message: message.into(),
        }
    }
}

/// Appends the fan triangulation of a polygon (`poly[0]`, `poly[i]`, `poly[i+1]`).
fn push_fan(triangles: &mut Vec<[u32; 3]>, poly: &[u32]) {
    if let Some((&first, rest)) = poly.split_first() {
        for pair in rest.windows(2) {
            if let [b, c] = *pair {
                triangles.push([first, b, c]);
            }
        }
    }
}

/// Builds shared vertices from a soup of corners: bit-identical positions get one index.
#[derive(Debug, Default)]
struct VertexWelder {
    index: HashMap<[u64; 3], u32>,
    vertices: Vec<nalgebra::Point3<f64>>,
}

impl VertexWelder {
    fn id(&mut self, p: [f64; 3]) -> Option<u32> {
        let key = p.map(|c| if c == 0.0 { 0 } else { c.to_bits() });
        if let Some(&i) = self.index.get(&key) {
            return Some(i);
        }
        let i = u32::try_from(self.vertices.len()).ok()?;
        self.vertices.push(nalgebra::Point3::new(p[0], p[1], p[2]));
        self.index.insert(key, i);
        Some(i)
    }
}

/// Splits text into lines with 1-based numbers, accepting `\n`, `\r\n` and non-UTF-8 bytes.
fn numbered_lines(bytes: &[u8]) -> impl Iterator<Item = (usize, std::borrow::Cow<'_, str>)> {
    bytes.split(|&b| b == b'\n').enumerate().map(|(i, line)| {
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        (i + 1, String::from_utf8_lossy(line))
    })
}

fn parse_f64(token: &str, line: usize, what: &str) -> Result<f64, ParseError> {
    match token.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(ParseError::line(line, format!("{what} '{token}' is not finite"))),
        Err(_) => Err(ParseError::line(
            line,
            format!("{what} '{token}' is not a number"),
        )),
    }
}
