//! STL through `mesh-loader`: binary (80-byte header, u32 count, 50 bytes per triangle)
//! and ASCII (`solid … facet … outer loop / vertex x y z … endloop endfacet … endsolid`,
//! several solids merged). Here: welding the corners into shared vertices, finiteness, and
//! error locations.

use super::{line_spans, ParseError, VertexWelder};
use crate::error::MeshLocation;
use crate::mesh::Mesh;

const HEADER: usize = 80;
const RECORD: usize = 50;

pub(super) fn parse(bytes: &[u8]) -> Result<Mesh, ParseError> {
    let scene = match mesh_loader::stl::from_slice(bytes) {
        Ok(scene) => scene,
        // A binary header may be a whole `solid name` line followed by bytes that are not
        // `facet`; mesh-loader then reports the ASCII error. If the size is that of a
        // binary file, read it as one (the header carries no geometry).
        Err(e) if starts_with_solid(bytes) && binary_size_matches(bytes) => {
            let mut copy = bytes.to_vec();
            if let Some(header) = copy.get_mut(..HEADER) {
                header.fill(b' ');
            }
            mesh_loader::stl::from_slice(&copy).map_err(|_| library_error(bytes, &e))?
        }
        Err(e) => return Err(library_error(bytes, &e)),
    };
    let mut welder = VertexWelder::default();
    let mut triangles = Vec::new();
    let mut corner_index = 0usize;
    for mesh in &scene.meshes {
        triangles.reserve(mesh.faces.len());
        for face in &mesh.faces {
            let mut tri = [0u32; 3];
            for (id, &v) in tri.iter_mut().zip(face) {
                let p = mesh
                    .vertices
                    .get(v as usize)
                    .ok_or_else(|| ParseError::byte(0, format!("corner {corner_index} has no vertex")))?;
                if let Some(bad) = p.iter().find(|c| !c.is_finite()) {
                    return Err(non_finite(bytes, corner_index, *bad));
                }
                *id = welder
                    .id(p.map(f64::from))
                    .ok_or_else(|| ParseError::byte(0, "more than 2^32 vertices"))?;
                corner_index += 1;
            }
            triangles.push(tri);
        }
    }
    if triangles.is_empty() {
        return Err(ParseError::byte(0, "the STL file holds no triangles"));
    }
    Ok(Mesh {
        vertices: welder.vertices,
        triangles,
        colors: None,
    })
}

/// Whether the size is 84 + 50·n bytes, allowing a trailing line end as mesh-loader does.
fn binary_size_matches(bytes: &[u8]) -> bool {
    let Some(body) = bytes.len().checked_sub(HEADER + 4) else {
        return false;
    };
    match body % RECORD {
        0 => true,
        1 => bytes.ends_with(b"\n"),
        2 => bytes.ends_with(b"\r\n"),
        _ => false,
    }
}

fn starts_with_solid(bytes: &[u8]) -> bool {
    let start = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(bytes.len());
    bytes.get(start..).is_some_and(|rest| rest.starts_with(b"solid"))
}

/// The error for a non-finite coordinate of the `corner`-th triangle corner: at its
/// `vertex` line when the file was read as ASCII, else at its bytes.
fn non_finite(bytes: &[u8], corner: usize, value: f32) -> ParseError {
    let (triangle, k) = (corner / 3, corner % 3);
    let message = format!("triangle {triangle}, corner {k}: coordinate {value} is not finite");
    let vertex_line = starts_with_solid(bytes)
        .then(|| {
            line_spans(bytes)
                .enumerate()
                .filter(|(_, (line, _))| line.trim_ascii_start().starts_with(b"vertex"))
                .nth(corner)
        })
        .flatten();
    match vertex_line {
        Some((i, _)) => ParseError::line(i + 1, message),
        None => ParseError::byte(HEADER + 4 + triangle * RECORD + 12 + 12 * k, message),
    }
}

/// mesh-loader's error as ours: its message ends in ` (line:column)`; the line is kept as
/// the location (its column counts from the start of the file, so it is dropped).
fn library_error(bytes: &[u8], error: &std::io::Error) -> ParseError {
    let text = error.to_string();
    let (message, line) = match text.rsplit_once(" (") {
        Some((message, position)) => {
            let line = position
                .trim_end_matches(')')
                .split(':')
                .next()
                .and_then(|l| l.parse::<usize>().ok());
            (message.to_owned(), line)
        }
        None => (text.clone(), None),
    };
    if message.contains("binary STL") {
        // Neither ASCII (no `solid`, or an ASCII error the reader then took for binary data)
        // nor binary (the size is not 84 + 50·n bytes).
        let announced = bytes
            .get(HEADER..HEADER + 4)
            .and_then(|b| <[u8; 4]>::try_from(b).ok())
            .map(u32::from_le_bytes);
        let detail = match announced {
            Some(n) => format!(
                "as binary STL the header announces {n} triangles ({} bytes) but the file has {} bytes",
                (n as u64) * RECORD as u64 + (HEADER as u64 + 4),
                bytes.len()
            ),
            None => format!(
                "as binary STL the file is too short ({} bytes, the header alone takes 84)",
                bytes.len()
            ),
        };
        return ParseError {
            location: MeshLocation::Byte(HEADER as u64),
            message: format!("neither ASCII STL nor binary STL: {detail}"),
        };
    }
    ParseError {
        location: line.map_or(MeshLocation::Byte(0), MeshLocation::Line),
        message: format!("ASCII STL: {message}"),
    }
}
