//! Wavefront OBJ: `v x y z [w]` or `v x y z r g b` vertices and `f` polygons whose corners
//! are `i`, `i/t`, `i//n` or `i/t/n` (1-based; negative = relative to the end). Every other
//! record (normals, texture coordinates, groups, materials) is ignored.

use super::{numbered_lines, parse_f64, push_fan, ParseError};
use crate::mesh::Mesh;
use nalgebra::Point3;

pub(super) fn parse(bytes: &[u8]) -> Result<Mesh, ParseError> {
    let mut vertices = Vec::new();
    let mut colors: Vec<[f32; 3]> = Vec::new();
    let mut all_colored = true;
    let mut triangles = Vec::new();
    // Face corners may name vertices defined later in the file, so indices are checked at the end.
    let mut corner_lines: Vec<(usize, i64)> = Vec::new();
    let mut polygon: Vec<u32> = Vec::new();
    for (line_no, line) in numbered_lines(bytes) {
        let line = line.split('#').next().unwrap_or_default();
        let mut tokens = line.split_whitespace();
        match tokens.next() {
            Some("v") => {
                let values = tokens
                    .map(|t| parse_f64(t, line_no, "vertex coordinate"))
                    .collect::<Result<Vec<_>, _>>()?;
                match values.as_slice() {
                    &[x, y, z] | &[x, y, z, _] => {
                        vertices.push(Point3::new(x, y, z));
                        all_colored = false;
                    }
                    &[x, y, z, r, g, b] | &[x, y, z, r, g, b, _] => {
                        vertices.push(Point3::new(x, y, z));
                        colors.push([r as f32, g as f32, b as f32]);
                    }
                    _ => {
                        return Err(ParseError::line(
                            line_no,
                            format!("'v' needs 3, 4, 6 or 7 numbers, found {}", values.len()),
                        ))
                    }
                }
            }
            Some("f") => {
                polygon.clear();
                for corner in tokens {
                    let index_text = corner.split('/').next().unwrap_or_default();
                    let index: i64 = index_text.parse().map_err(|_| {
                        ParseError::line(
                            line_no,
                            format!("face corner '{corner}' does not start with an index"),
                        )
                    })?;
                    let resolved = match index {
                        0 => return Err(ParseError::line(line_no, "face index 0 (OBJ indices start at 1)")),
                        i if i > 0 => i - 1,
                        i => vertices.len() as i64 + i,
                    };
                    if resolved < 0 {
                        return Err(ParseError::line(
                            line_no,
                            format!("relative face index {index} points before the first vertex"),
                        ));
                    }
                    let id = u32::try_from(resolved)
                        .map_err(|_| ParseError::line(line_no, format!("face index {index} is too large")))?;
                    corner_lines.push((line_no, resolved));
                    polygon.push(id);
                }
                if polygon.len() < 3 {
                    return Err(ParseError::line(
                        line_no,
                        format!("face has {} corners, needs at least 3", polygon.len()),
                    ));
                }
                push_fan(&mut triangles, &polygon);
            }
            _ => {}
        }
    }
    if let Some(&(line_no, index)) = corner_lines.iter().find(|(_, i)| *i as usize >= vertices.len()) {
        return Err(ParseError::line(
            line_no,
            format!(
                "face index {} but the file has {} vertices",
                index + 1,
                vertices.len()
            ),
        ));
    }
    let colors = (all_colored && !vertices.is_empty()).then_some(colors);
    Ok(Mesh {
        vertices,
        triangles,
        colors,
    })
}
