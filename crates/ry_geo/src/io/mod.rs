//! Mesh file readers: STL (binary and ASCII), Wavefront OBJ (with `.mtl` colors), PLY
//! (ASCII and binary) and COLLADA (`.dae`).
//!
//! - [`load_mesh`]: a file, format chosen by its extension (case-insensitive).
//! - [`parse_mesh`]: bytes already in memory, format given explicitly.
//! - [`ply_bytes`]: the one writer, a mesh as binary PLY (`Config.writeMesh(es)`).
//!
//! Who reads what, and why:
//!
//! | format | reader | why |
//! |---|---|---|
//! | STL | `mesh-loader` (`stl` feature only) | tells binary from ASCII by content, also for binary files whose 80-byte header starts with `solid` (many CAD exporters write that), takes the triangle count from the file size; binary STL stores `f32`, so its `f32` loses nothing |
//! | OBJ | `tobj` (`use_f64`) | objects, groups, `usemtl` and `.mtl` diffuse colors (`Kd`), polygons triangulated; `f64` coordinates |
//! | PLY | ours (`ply`) | the maintained crates reserve memory for the element counts of the header; ours checks each count against the bytes that remain before allocating |
//! | DAE | `roxmltree` for the XML, ours (`dae`) for COLLADA | a read-only DOM with source positions for error lines, DTDs (and so entity expansion) refused; one small crate. The interpretation (scene graph, units, up axis, materials) is ours, with a budget on instanced work |
//!
//! Text handed to a library is first checked and reduced by us to what we use (OBJ:
//! `v`, `f`, `o`, `g`, `usemtl`, `mtllib`, face corners as plain vertex indices; MTL:
//! `newmtl`, `Kd`), so every error carries a line and column, every number is finite and
//! every index in range before the library sees it, and the library's texture and normal
//! index arithmetic is never reached.
//!
//! Limits: a file must be a regular file (no pipe, device or directory, also behind a
//! symbolic link) of at most [`MAX_MESH_FILE_BYTES`]; a mesh must have vertices (an STL
//! triangles). Polygons are fan-triangulated. STL stores each triangle's corners
//! separately; the reader merges bit-identical corners into shared vertices.

mod dae;
mod file;
mod obj;
mod ply;
mod ply_write;
mod stl;

pub use file::MAX_MESH_FILE_BYTES;
pub use ply_write::ply_bytes;

use crate::error::{GeoError, MeshLocation};
use crate::mesh::Mesh;
use std::collections::HashMap;
use std::path::Path;

/// Vertex color of faces without a material color in a file where other faces have one
/// (RAI's default gray).
const DEFAULT_GRAY: [f32; 3] = [0.8; 3];

/// A mesh file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum MeshFormat {
    /// STL, binary or ASCII (detected from the content).
    Stl,
    /// Wavefront OBJ (`v` and `f` records, objects and groups, `usemtl` diffuse colors
    /// from the `.mtl` files named by `mtllib`; texture coordinates and normals ignored).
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

/// Reads a mesh file; the format is chosen by the extension. An OBJ's `mtllib` files are
/// looked up beside it.
///
/// # Errors
/// [`GeoError::UnsupportedExtension`]; [`GeoError::MeshUnreadable`] (with the OS error),
/// [`GeoError::NotARegularFile`] or [`GeoError::FileTooLarge`] for a file that cannot be
/// read; [`GeoError::MeshParse`] (with the line and column or byte offset of the problem)
/// for malformed content, non-finite numbers, indices out of range and meshes without
/// vertices.
///
/// # Example
/// ```no_run
/// let mesh = ry_geo::load_mesh(std::path::Path::new("models/meshes/link0.ply"))?;
/// println!("{} vertices", mesh.vertices.len());
/// # Ok::<(), ry_geo::GeoError>(())
/// ```
pub fn load_mesh(path: &Path) -> Result<Mesh, GeoError> {
    let format = MeshFormat::from_path(path)?;
    let bytes = file::read_regular_file(path, MAX_MESH_FILE_BYTES)?;
    parse_at(&bytes, format, path, path.parent())
}

/// Parses mesh bytes of a known format (errors name the path `<memory>`; an OBJ's
/// `mtllib` is not followed).
///
/// # Errors
/// [`GeoError::MeshParse`] with the line and column or byte offset of the problem.
pub fn parse_mesh(bytes: &[u8], format: MeshFormat) -> Result<Mesh, GeoError> {
    parse_at(bytes, format, Path::new("<memory>"), None)
}

fn parse_at(bytes: &[u8], format: MeshFormat, path: &Path, dir: Option<&Path>) -> Result<Mesh, GeoError> {
    let parsed = match format {
        MeshFormat::Stl => stl::parse(bytes),
        MeshFormat::Obj => obj::parse(bytes, dir),
        MeshFormat::Ply => ply::parse(bytes),
        MeshFormat::Dae => dae::parse(bytes),
    };
    let mesh = parsed.map_err(|e| GeoError::MeshParse {
        path: path.to_path_buf(),
        location: e.location,
        message: e.message,
    })?;
    let invalid = |message: String| GeoError::MeshParse {
        path: path.to_path_buf(),
        location: MeshLocation::Byte(0),
        message,
    };
    if mesh.vertices.is_empty() {
        return Err(invalid("the file holds no vertices".to_owned()));
    }
    // The readers check as they go; this catches what a library might let through.
    mesh.validate().map_err(|e| invalid(e.to_string()))?;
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

    fn at(line: usize, column: usize, message: impl Into<String>) -> Self {
        Self {
            location: MeshLocation::LineColumn(line, column),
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

/// Splits text into lines with 1-based numbers, accepting `\n`, `\r\n`, a lone `\r`
/// (old Mac line ends) and non-UTF-8 bytes.
fn numbered_lines(bytes: &[u8]) -> impl Iterator<Item = (usize, std::borrow::Cow<'_, str>)> {
    line_spans(bytes)
        .enumerate()
        .map(|(i, (line, _))| (i + 1, String::from_utf8_lossy(line)))
}

/// The lines of `bytes` without their terminators (`\n`, `\r\n` or `\r`), each with the
/// offset where the next line starts.
fn line_spans(bytes: &[u8]) -> impl Iterator<Item = (&[u8], usize)> {
    let mut start = Some(0usize);
    std::iter::from_fn(move || {
        let at = start?;
        let text = bytes.get(at..)?;
        match text.iter().position(|&b| b == b'\n' || b == b'\r') {
            Some(end) => {
                let skip = if text.get(end..end + 2) == Some(b"\r\n") {
                    2
                } else {
                    1
                };
                start = Some(at + end + skip);
                Some((text.get(..end)?, at + end + skip))
            }
            None => {
                start = None;
                Some((text, bytes.len()))
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_spans_accept_every_line_end() {
        let lines: Vec<(&[u8], usize)> = line_spans(b"a\nb\r\nc\rd\r\r\ne").collect();
        let expected: [(&[u8], usize); 6] =
            [(b"a", 2), (b"b", 5), (b"c", 7), (b"d", 9), (b"", 11), (b"e", 12)];
        assert_eq!(lines, expected);
        assert_eq!(line_spans(b"").count(), 1);
        let expected: [(&[u8], usize); 2] = [(b"x", 2), (b"", 2)];
        assert_eq!(line_spans(b"x\n").collect::<Vec<_>>(), expected);
    }
}
