//! Wavefront OBJ through `tobj`, with `.mtl` diffuse colors.
//!
//! The text is checked and reduced here first (see the parent module): `v x y z [w]` or
//! `v x y z r g b` vertices (finite; `w`, a weight for rational curves, is ignored),
//! `f` polygons whose corners are `i`, `i/t`, `i//n` or `i/t/n` (1-based, negative =
//! relative to the vertices so far; checked against the vertex count, forward references
//! allowed), and the `o`, `g`, `usemtl` and `mtllib` records; everything else (texture
//! coordinates, normals, lines, points, smoothing groups) is dropped, one empty line per
//! dropped line so that line numbers stay. tobj then splits objects and materials and
//! triangulates. Colors: the vertex colors if every vertex has one; otherwise the diffuse
//! color (`Kd`) of each face's material, gray 0.8 for faces without one; none if no
//! face has a colored material.

use super::{file, line_spans, ParseError, DEFAULT_GRAY, MAX_MESH_FILE_BYTES};
use crate::mesh::Mesh;
use nalgebra::Point3;
use std::fmt::Write as _;
use std::path::Path;

pub(super) fn parse(bytes: &[u8], dir: Option<&Path>) -> Result<Mesh, ParseError> {
    let clean = sanitize(bytes)?;
    if !clean.has_faces {
        // A point set: tobj keeps only vertices that faces use.
        return Ok(Mesh {
            vertices: clean.points,
            triangles: Vec::new(),
            colors: None,
        });
    }
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..tobj::LoadOptions::default()
    };
    let mut reader = LineCounter {
        bytes: clean.text.as_bytes(),
        position: 0,
    };
    let (models, materials) = tobj::load_obj_buf(&mut reader, &options, |name| load_mtl(dir, name))
        .map_err(|e| ParseError::line(reader.line(), format!("OBJ: {e}")))?;
    // A missing or unreadable `.mtl` leaves the faces uncolored, as in RAI.
    let materials = materials.unwrap_or_default();
    let mut vertices = Vec::new();
    let mut vertex_colors: Vec<[f32; 3]> = Vec::new();
    let mut material_colors: Vec<[f32; 3]> = Vec::new();
    let mut any_material_color = false;
    let mut triangles = Vec::new();
    for model in &models {
        let mesh = &model.mesh;
        let base = vertices.len();
        vertices.extend(
            mesh.positions
                .chunks_exact(3)
                .map(|p| Point3::new(p[0], p[1], p[2])),
        );
        vertex_colors.extend(
            mesh.vertex_color
                .chunks_exact(3)
                .map(|c| [c[0] as f32, c[1] as f32, c[2] as f32]),
        );
        let diffuse = mesh
            .material_id
            .and_then(|id| materials.get(id))
            .and_then(|m| m.diffuse);
        any_material_color |= diffuse.is_some();
        let color = diffuse.map_or(DEFAULT_GRAY, |d| [d[0] as f32, d[1] as f32, d[2] as f32]);
        material_colors.resize(vertices.len(), color);
        for tri in mesh.indices.chunks_exact(3) {
            let mut out = [0u32; 3];
            for (o, &i) in out.iter_mut().zip(tri) {
                *o = u32::try_from(base + i as usize)
                    .map_err(|_| ParseError::line(1, "more than 2^32 vertices"))?;
            }
            triangles.push(out);
        }
    }
    let colors = if clean.colored && vertex_colors.len() == vertices.len() {
        Some(vertex_colors)
    } else {
        any_material_color.then_some(material_colors)
    };
    Ok(Mesh {
        vertices,
        triangles,
        colors,
    })
}

/// The OBJ text as handed to tobj.
struct Clean {
    text: String,
    /// Every vertex has a color.
    colored: bool,
    has_faces: bool,
    /// The vertices in file order (for files without faces).
    points: Vec<Point3<f64>>,
}

/// 1-based column of `token`, a slice of `line`.
fn column(line: &str, token: &str) -> usize {
    (token.as_ptr() as usize).saturating_sub(line.as_ptr() as usize) + 1
}

fn sanitize(bytes: &[u8]) -> Result<Clean, ParseError> {
    let lines: Vec<String> = line_spans(bytes)
        .map(|(line, _)| {
            let line = String::from_utf8_lossy(line);
            match line.split_once('#') {
                Some((before, _)) => before.to_owned(),
                None => line.into_owned(),
            }
        })
        .collect();
    let is_vertex = |l: &String| l.split_whitespace().next() == Some("v");
    let colored = lines
        .iter()
        .filter(|l| is_vertex(l))
        .all(|l| l.split_whitespace().count() >= 7);
    let mut text = String::with_capacity(bytes.len() + bytes.len() / 4);
    let mut points = Vec::new();
    let mut has_faces = false;
    // Face corners that name a vertex not read yet: checked once the count is known.
    let mut forward: Vec<(usize, usize, u64)> = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let line_no = i + 1;
        if i > 0 {
            text.push('\n');
        }
        let mut tokens = line.split_whitespace();
        match tokens.next() {
            Some("v") => {
                let values: Vec<&str> = tokens.collect();
                points.push(vertex(&values, line, line_no)?);
                let keep = if colored { 6 } else { 3 };
                text.push('v');
                for token in values.iter().take(keep) {
                    text.push(' ');
                    text.push_str(token);
                }
            }
            Some("f") => {
                has_faces = true;
                text.push('f');
                let mut corners = 0;
                for corner in tokens {
                    let col = column(line, corner);
                    let resolved = face_index(corner, line_no, col, points.len())?;
                    if resolved >= points.len() as u64 {
                        forward.push((line_no, col, resolved));
                    }
                    // Infallible: writing to a String.
                    let _ = write!(text, " {}", resolved + 1);
                    corners += 1;
                }
                if corners < 3 {
                    return Err(ParseError::at(
                        line_no,
                        1,
                        format!("face has {corners} corners, needs at least 3"),
                    ));
                }
            }
            Some(keyword @ ("o" | "g" | "usemtl" | "mtllib")) => {
                // tobj splits the name off at the first space (names may contain spaces).
                let name = line.trim_start().get(keyword.len()..).unwrap_or_default().trim();
                text.push_str(keyword);
                text.push(' ');
                text.push_str(name);
            }
            _ => {}
        }
    }
    if let Some(&(line, col, index)) = forward.iter().find(|(_, _, i)| *i >= points.len() as u64) {
        return Err(ParseError::at(
            line,
            col,
            format!(
                "face index {} but the file has {} vertices",
                index + 1,
                points.len()
            ),
        ));
    }
    Ok(Clean {
        text,
        colored: colored && !points.is_empty(),
        has_faces,
        points,
    })
}

/// The position of a `v` line's numbers (3, 4, 6 or 7 of them: x y z, w, colors).
fn vertex(values: &[&str], line: &str, line_no: usize) -> Result<Point3<f64>, ParseError> {
    if !matches!(values.len(), 3 | 4 | 6 | 7) {
        return Err(ParseError::at(
            line_no,
            1,
            format!("'v' needs 3, 4, 6 or 7 numbers, found {}", values.len()),
        ));
    }
    let mut p = [0.0; 3];
    for (k, token) in values.iter().enumerate() {
        let v = finite(token, line, line_no, "vertex coordinate")?;
        if let Some(c) = p.get_mut(k) {
            *c = v;
        }
    }
    Ok(Point3::new(p[0], p[1], p[2]))
}

/// The 0-based vertex a face corner (`i`, `i/t`, `i/t/n`; negative: relative to the
/// `seen` vertices read so far) names; whether it exists is checked once all are read.
fn face_index(corner: &str, line_no: usize, col: usize, seen: usize) -> Result<u64, ParseError> {
    let index_text = corner.split('/').next().unwrap_or_default();
    let index: i64 = index_text.parse().map_err(|_| {
        ParseError::at(
            line_no,
            col,
            format!("face corner '{corner}' does not start with a vertex index"),
        )
    })?;
    let seen = seen as i64;
    let resolved = match index {
        0 => {
            return Err(ParseError::at(
                line_no,
                col,
                "face index 0 (OBJ indices start at 1)",
            ))
        }
        i if i > 0 => i - 1,
        i => seen.saturating_add(i),
    };
    if resolved < 0 {
        return Err(ParseError::at(
            line_no,
            col,
            format!("relative face index {index} points before the first vertex ({seen} read so far)"),
        ));
    }
    let resolved = resolved as u64;
    if resolved > u64::from(u32::MAX) {
        return Err(ParseError::at(
            line_no,
            col,
            format!("face index {index} is too large"),
        ));
    }
    Ok(resolved)
}

fn finite(token: &str, line: &str, line_no: usize, what: &str) -> Result<f64, ParseError> {
    match token.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(ParseError::at(
            line_no,
            column(line, token),
            format!("{what} '{token}' is not finite"),
        )),
        Err(_) => Err(ParseError::at(
            line_no,
            column(line, token),
            format!("{what} '{token}' is not a number"),
        )),
    }
}

/// Reads a `.mtl` file named by `mtllib`, beside the OBJ file; only `newmtl` and valid
/// `Kd` lines reach tobj (its `Kd` reader panics on fewer than 3 numbers).
fn load_mtl(dir: Option<&Path>, name: &Path) -> tobj::MTLLoadResult {
    let dir = dir.ok_or(tobj::LoadError::OpenFileFailed)?;
    let bytes = file::read_regular_file(&dir.join(name), MAX_MESH_FILE_BYTES)
        .map_err(|_| tobj::LoadError::OpenFileFailed)?;
    let mut text = String::new();
    for (line, _) in line_spans(&bytes) {
        let line = String::from_utf8_lossy(line);
        let mut tokens = line.split_whitespace();
        match tokens.next() {
            Some("newmtl") => {
                let name = line.trim_start().get("newmtl".len()..).unwrap_or_default().trim();
                if !name.is_empty() {
                    text.push_str("newmtl ");
                    text.push_str(name);
                    text.push('\n');
                }
            }
            Some("Kd") => {
                let rgb: Vec<f64> = tokens.take(3).filter_map(|t| t.parse().ok()).collect();
                if let [r, g, b] = rgb[..] {
                    if [r, g, b].iter().all(|c| c.is_finite()) {
                        let _ = writeln!(text, "Kd {r} {g} {b}");
                    }
                }
            }
            _ => {}
        }
    }
    tobj::load_mtl_buf(&mut text.as_bytes())
}

/// A `BufRead` over bytes that knows the line it is on (tobj reports no lines).
struct LineCounter<'a> {
    bytes: &'a [u8],
    position: usize,
}

impl LineCounter<'_> {
    /// The line of the last byte consumed (tobj stops right after the line it rejects).
    fn line(&self) -> usize {
        let upto = self
            .bytes
            .get(..self.position.saturating_sub(1))
            .unwrap_or_default();
        1 + upto.iter().filter(|&&b| b == b'\n').count()
    }
}

impl std::io::Read for LineCounter<'_> {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        let rest = self.bytes.get(self.position..).unwrap_or_default();
        let n = rest.len().min(out.len());
        if let (Some(dst), Some(src)) = (out.get_mut(..n), rest.get(..n)) {
            dst.copy_from_slice(src);
        }
        self.position += n;
        Ok(n)
    }
}

impl std::io::BufRead for LineCounter<'_> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        Ok(self.bytes.get(self.position..).unwrap_or_default())
    }

    fn consume(&mut self, amount: usize) {
        self.position = (self.position + amount).min(self.bytes.len());
    }
}
