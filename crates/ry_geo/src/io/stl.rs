//! STL: binary (80-byte header, u32 count, 50 bytes per triangle) and ASCII
//! (`facet … outer loop / vertex x y z … endloop endfacet`).

use super::{numbered_lines, parse_f64, push_fan, ParseError, VertexWelder};
use crate::mesh::Mesh;

const HEADER: usize = 80;
const RECORD: usize = 50;

pub(super) fn parse(bytes: &[u8]) -> Result<Mesh, ParseError> {
    // A binary file's size is fixed by its triangle count; that test comes first because
    // many exporters also start binary headers with "solid".
    let binary_count = bytes
        .get(HEADER..HEADER + 4)
        .and_then(|b| <[u8; 4]>::try_from(b).ok())
        .map(|b| u32::from_le_bytes(b) as usize);
    if let Some(n) = binary_count {
        if n.checked_mul(RECORD).and_then(|s| s.checked_add(HEADER + 4)) == Some(bytes.len()) {
            return parse_binary(bytes, n);
        }
    }
    let text_start = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(bytes.len());
    if bytes
        .get(text_start..)
        .is_some_and(|rest| rest.starts_with(b"solid"))
    {
        return parse_ascii(bytes);
    }
    match binary_count {
        Some(n) => Err(ParseError::byte(
            HEADER,
            format!(
                "binary STL announces {n} triangles ({} bytes) but the file has {} bytes",
                n.saturating_mul(RECORD).saturating_add(HEADER + 4),
                bytes.len()
            ),
        )),
        None => Err(ParseError::byte(
            0,
            "neither a binary STL (too short) nor an ASCII one (no 'solid')",
        )),
    }
}

fn parse_binary(bytes: &[u8], count: usize) -> Result<Mesh, ParseError> {
    let mut welder = VertexWelder::default();
    let mut triangles = Vec::with_capacity(count);
    for t in 0..count {
        let start = HEADER + 4 + t * RECORD;
        let mut tri = [0u32; 3];
        for (corner, id) in tri.iter_mut().enumerate() {
            // Skip the 12-byte facet normal: RAI recomputes normals from the corners.
            let at = start + 12 + corner * 12;
            let mut p = [0.0f64; 3];
            for (k, c) in p.iter_mut().enumerate() {
                let off = at + 4 * k;
                let raw = bytes
                    .get(off..off + 4)
                    .and_then(|b| <[u8; 4]>::try_from(b).ok())
                    .ok_or_else(|| ParseError::byte(off, "unexpected end of file"))?;
                let v = f32::from_le_bytes(raw);
                if !v.is_finite() {
                    return Err(ParseError::byte(off, format!("coordinate {v} is not finite")));
                }
                *c = f64::from(v);
            }
            *id = welder
                .id(p)
                .ok_or_else(|| ParseError::byte(at, "more than 2^32 vertices"))?;
        }
        triangles.push(tri);
    }
    Ok(Mesh {
        vertices: welder.vertices,
        triangles,
        colors: None,
    })
}

fn parse_ascii(bytes: &[u8]) -> Result<Mesh, ParseError> {
    let mut welder = VertexWelder::default();
    let mut triangles = Vec::new();
    let mut polygon: Vec<u32> = Vec::with_capacity(3);
    let mut facet_line = 0;
    for (line_no, line) in numbered_lines(bytes) {
        let mut tokens = line.split_whitespace();
        match tokens.next() {
            Some("facet") => {
                polygon.clear();
                facet_line = line_no;
            }
            Some("vertex") => {
                let mut p = [0.0; 3];
                for c in &mut p {
                    let token = tokens
                        .next()
                        .ok_or_else(|| ParseError::line(line_no, "'vertex' needs 3 coordinates"))?;
                    *c = parse_f64(token, line_no, "coordinate")?;
                }
                let id = welder
                    .id(p)
                    .ok_or_else(|| ParseError::line(line_no, "more than 2^32 vertices"))?;
                polygon.push(id);
            }
            Some("endfacet") => {
                if polygon.len() < 3 {
                    return Err(ParseError::line(
                        facet_line,
                        format!("facet has {} vertices, needs at least 3", polygon.len()),
                    ));
                }
                push_fan(&mut triangles, &polygon);
                polygon.clear();
            }
            _ => {}
        }
    }
    Ok(Mesh {
        vertices: welder.vertices,
        triangles,
        colors: None,
    })
}
