//! Shapes made from data handed over by the caller: line segments, the convex hull of
//! points, a value grid shown as a density (`tensor`), the zero level set of a grid
//! (an implicit surface), and colors per vertex. Each setter checks all it is given
//! before it changes the frame.

use super::{Config, FrameId};
use crate::shape::{MeshData, Shape, ShapeKind};
use crate::{KinError, Result};
use nalgebra::Point3;
use ry_geo::Grid;
use std::sync::Arc;

/// Colors as the caller gives them (bytes 0–255): none, one color for the whole shape (1 to
/// 4 values), or one RGB triple per vertex.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum ColorData {
    /// No colors.
    None,
    /// One color (gray, gray + alpha, RGB or RGBA), in [0, 1].
    Uniform(Vec<f64>),
    /// One RGB color per vertex, in [0, 1].
    PerVertex(Vec<[f32; 3]>),
}

impl ColorData {
    /// Reads `bytes` (values 0–255) given for `vertices` vertices: 1 to 4 values are one
    /// color, `3 · vertices` values one color per vertex.
    ///
    /// # Errors
    /// [`KinError::Shape`] for any other count, [`KinError::InvalidArgument`] for a value
    /// outside 0–255.
    pub(crate) fn from_bytes(frame: &str, bytes: &[f64], vertices: usize) -> Result<ColorData> {
        if let Some(v) = bytes.iter().find(|v| !(0.0..=255.0).contains(*v)) {
            return Err(KinError::InvalidArgument {
                frame: frame.to_owned(),
                message: format!("colors are bytes 0-255, given {v}"),
            });
        }
        match bytes.len() {
            0 => Ok(ColorData::None),
            1..=4 => Ok(ColorData::Uniform(
                bytes.iter().map(|b| b.floor() / 255.0).collect(),
            )),
            n if n == 3 * vertices => Ok(ColorData::PerVertex(
                bytes
                    .chunks_exact(3)
                    .map(|c| [c[0], c[1], c[2]].map(|b| (b.floor() / 255.0) as f32))
                    .collect(),
            )),
            n => Err(KinError::Shape {
                what: format!("frame '{frame}': colors"),
                expected: format!("1 to 4 values or one RGB per vertex ({} values)", 3 * vertices),
                given: n,
            }),
        }
    }
}

fn points(frame: &str, what: &str, v: &[f64]) -> Result<Vec<Point3<f64>>> {
    if !v.len().is_multiple_of(3) {
        return Err(KinError::Shape {
            what: format!("frame '{frame}': {what}"),
            expected: "N × 3 numbers".into(),
            given: v.len(),
        });
    }
    crate::check_vector(&format!("frame '{frame}': {what}"), v, v.len())?;
    Ok(v.chunks_exact(3).map(|p| Point3::new(p[0], p[1], p[2])).collect())
}

fn grid(frame: &str, dims: [usize; 3], data: Vec<f32>, size: &[f64]) -> Result<(Grid, [f64; 3])> {
    let invalid = |message: String| KinError::InvalidArgument {
        frame: frame.to_owned(),
        message,
    };
    let size: [f64; 3] = size.try_into().map_err(|_| {
        invalid(format!(
            "the grid's box size needs 3 numbers, given {}",
            size.len()
        ))
    })?;
    if size.iter().any(|s| !s.is_finite() || *s <= 0.0) {
        return Err(invalid(format!(
            "the grid's box size must be positive, given {size:?}"
        )));
    }
    if let Some(v) = data.iter().find(|v| !v.is_finite()) {
        return Err(invalid(format!("grid values must be finite, given {v}")));
    }
    let g = Grid::new(dims, data).map_err(|e| invalid(e.to_string()))?;
    Ok((g, size))
}

impl Config {
    fn shape_mut(&mut self, id: FrameId, kind: ShapeKind) -> Result<&mut Shape> {
        let f = self.frame_mut(id)?;
        let s = f.shape.get_or_insert_with(|| Shape::new(kind, Vec::new()));
        s.kind = kind;
        s.mesh_file = None;
        s.tensor = None;
        s.core = None;
        Ok(s)
    }

    /// Makes the shape line segments (`lines`): vertex pairs (2i, 2i+1) of `vertices`
    /// (N × 3, row-major), or with `connected` the polyline through all of them (each
    /// inner vertex repeated). Colors as `ColorData::from_bytes` reads them.
    ///
    /// # Errors
    /// An odd vertex count (unconnected), fewer than 2 vertices (connected), a count
    /// that is not N × 3, non-finite numbers, colors of the wrong count.
    pub fn set_lines(
        &mut self,
        id: FrameId,
        vertices: &[f64],
        colors: &[f64],
        connected: bool,
    ) -> Result<()> {
        let name = self.frame(id)?.name.clone();
        let given = points(&name, "line vertices", vertices)?;
        let invalid = |message: String| KinError::InvalidArgument {
            frame: name.clone(),
            message,
        };
        let (verts, colors) = if connected {
            if given.len() < 2 {
                return Err(invalid(format!(
                    "a connected line needs 2 or more vertices, given {}",
                    given.len()
                )));
            }
            let c = ColorData::from_bytes(&name, colors, given.len())?;
            let verts: Vec<Point3<f64>> = given.windows(2).flat_map(|w| [w[0], w[1]]).collect();
            let c = match c {
                ColorData::PerVertex(cs) => {
                    ColorData::PerVertex(cs.windows(2).flat_map(|w| [w[0], w[1]]).collect())
                }
                other => other,
            };
            (verts, c)
        } else {
            if !given.len().is_multiple_of(2) {
                return Err(invalid(format!(
                    "line segments need an even number of vertices (pairs), given {}",
                    given.len()
                )));
            }
            let c = ColorData::from_bytes(&name, colors, given.len())?;
            (given, c)
        };
        let mesh = MeshData {
            vertices: verts,
            triangles: Vec::new(),
            colors: None,
        };
        self.set_data_mesh(id, ShapeKind::Lines, mesh, colors)
    }

    /// Makes the shape the convex hull of `points` (N × 3): a `mesh` when `radius` ≤ 0,
    /// else an `ssCvx` (the hull inflated by `radius`). The points are kept as the
    /// collision core.
    ///
    /// # Errors
    /// Non-finite points or a count that is not N × 3, no points, a non-finite radius,
    /// colors of the wrong count.
    pub fn set_convex_mesh(
        &mut self,
        id: FrameId,
        points_xyz: &[f64],
        colors: &[f64],
        radius: f64,
    ) -> Result<()> {
        let name = self.frame(id)?.name.clone();
        let pts = points(&name, "points", points_xyz)?;
        if pts.is_empty() || !radius.is_finite() {
            return Err(KinError::InvalidArgument {
                frame: name,
                message: format!(
                    "setConvexMesh needs points and a finite radius, given {} points, radius {radius}",
                    pts.len()
                ),
            });
        }
        let hull = MeshData {
            vertices: pts.clone(),
            triangles: Vec::new(),
            colors: None,
        }
        .convex_hull();
        let colors = match ColorData::from_bytes(&name, colors, hull.vertices.len())? {
            // RAI keeps a convex mesh's one color as RGBA
            ColorData::Uniform(c) => {
                let mut s = Shape::new(ShapeKind::Mesh, Vec::new());
                s.color = Some(c);
                ColorData::Uniform(s.rgba().to_vec())
            }
            other => other,
        };
        let kind = if radius > 0.0 {
            ShapeKind::SsCvx
        } else {
            ShapeKind::Mesh
        };
        self.set_data_mesh(id, kind, hull, colors)?;
        let s = self.shape_mut(id, kind)?;
        s.size = if radius > 0.0 { vec![radius] } else { Vec::new() };
        s.core = Some(pts.iter().map(|p| [p.x, p.y, p.z]).collect());
        Ok(())
    }

    /// Sets the mesh colors of a mesh-backed shape: one color for all, or one RGB per
    /// vertex (bytes, see `ColorData::from_bytes`).
    ///
    /// # Errors
    /// A count that is neither.
    pub fn set_mesh_colors(&mut self, id: FrameId, colors: &[f64]) -> Result<()> {
        let f = self.frame(id)?;
        let n = f
            .shape
            .as_ref()
            .and_then(|s| s.mesh.as_ref())
            .map_or(0, |m| m.vertices.len());
        let c = ColorData::from_bytes(&f.name, colors, n)?;
        let Some(s) = self.frame_mut(id)?.shape.as_mut() else {
            return Ok(());
        };
        apply_colors(s, c);
        Ok(())
    }

    /// The mesh colors as bytes: `(Some(V), V × 3 values)` per vertex, else `(None, the
    /// shape's 1 to 4 color values)`, or nothing.
    ///
    /// # Errors
    /// An unknown frame.
    pub fn mesh_color_bytes(&self, id: FrameId) -> Result<(Option<usize>, Vec<u8>)> {
        // truncating as RAI's byte conversion does, after absorbing the rounding of x/255
        let byte = |x: f64| (x * 255.0 + 1e-6).floor().clamp(0.0, 255.0) as u8;
        let Some(s) = &self.frame(id)?.shape else {
            return Ok((None, Vec::new()));
        };
        if let Some(cs) = s.mesh.as_ref().and_then(|m| m.colors.as_ref()) {
            let bytes = cs.iter().flatten().map(|&c| byte(f64::from(c))).collect();
            return Ok((Some(cs.len()), bytes));
        }
        Ok((None, s.color.iter().flatten().map(|&c| byte(c)).collect()))
    }

    /// Checks that the frame's shape is a mesh (for calls that only apply to one).
    ///
    /// # Errors
    /// [`KinError::Invalid`] naming `call` otherwise.
    pub fn require_mesh(&self, id: FrameId, call: &str) -> Result<()> {
        let f = self.frame(id)?;
        if f.shape.as_ref().is_some_and(|s| s.kind == ShapeKind::Mesh) {
            Ok(())
        } else {
            Err(KinError::Invalid {
                frame: f.name.clone(),
                message: format!("{call}: this frame's shape is not a mesh"),
            })
        }
    }

    /// The vertices of the shape's mesh, flat (x, y, z per vertex; empty without one).
    ///
    /// # Errors
    /// An unknown frame.
    pub fn mesh_vertex_rows(&self, id: FrameId) -> Result<Vec<f64>> {
        let f = self.frame(id)?;
        Ok(f.shape
            .as_ref()
            .and_then(|s| s.mesh.as_ref())
            .map(|m| m.vertices.iter().flat_map(|p| [p.x, p.y, p.z]).collect())
            .unwrap_or_default())
    }

    /// The index rows of the shape's mesh, flat, with their width: triangles (3), or for
    /// `lines` the vertex pairs (2) of its segments.
    ///
    /// # Errors
    /// An unknown frame.
    pub fn mesh_index_rows(&self, id: FrameId) -> Result<(usize, Vec<u32>)> {
        let Some(s) = &self.frame(id)?.shape else {
            return Ok((3, Vec::new()));
        };
        let Some(m) = &s.mesh else {
            return Ok((3, Vec::new()));
        };
        if s.kind == ShapeKind::Lines {
            let n = u32::try_from(m.vertices.len() / 2).unwrap_or(u32::MAX);
            return Ok((2, (0..n).flat_map(|i| [2 * i, 2 * i + 1]).collect()));
        }
        Ok((3, m.triangles.iter().flatten().copied().collect()))
    }

    /// Makes the shape a `tensor`: the grid (`dims`, values in C order) shown as a
    /// density over the box `size` centred at the frame.
    ///
    /// # Errors
    /// A value count other than the product of `dims`, non-finite values, a size that is not
    /// 3 positive numbers.
    pub fn set_tensor_shape(
        &mut self,
        id: FrameId,
        dims: [usize; 3],
        data: Vec<f32>,
        size: &[f64],
    ) -> Result<()> {
        let name = self.frame(id)?.name.clone();
        let (g, size) = grid(&name, dims, data, size)?;
        let s = self.shape_mut(id, ShapeKind::Tensor)?;
        s.size = size.to_vec();
        s.mesh = None;
        s.tensor = Some(Arc::new(g));
        Ok(())
    }

    /// Makes the shape the zero level set of the grid (values < 0 inside) over the box
    /// `size`, after `blur` passes of the 3 × 3 × 3 box mean and, with `resample` > 0, a
    /// trilinear resampling to that spacing: a `mesh` (RAI's `setImplicitSurface`).
    ///
    /// # Errors
    /// As [`Config::set_tensor_shape`]; a resample spacing that is not finite or would
    /// give more than 2^24 grid points.
    pub fn set_implicit_surface(
        &mut self,
        id: FrameId,
        dims: [usize; 3],
        data: Vec<f32>,
        size: &[f64],
        blur: usize,
        resample: f64,
    ) -> Result<()> {
        let name = self.frame(id)?.name.clone();
        let (mut g, size) = grid(&name, dims, data, size)?;
        if blur > 0 {
            g.smooth(blur);
        }
        if resample > 0.0 {
            let n: f64 = size.iter().map(|s| (s / resample).floor() + 1.0).product();
            if !resample.is_finite() || n > f64::from(1u32 << 24) {
                return Err(KinError::InvalidArgument {
                    frame: name,
                    message: format!("resample spacing {resample} gives too many grid points ({n})"),
                });
            }
            g = g.resampled(&size, resample);
        }
        let mesh = g.zero_surface(&size);
        self.set_data_mesh(id, ShapeKind::Mesh, mesh, ColorData::None)?;
        self.shape_mut(id, ShapeKind::Mesh)?.size = Vec::new();
        Ok(())
    }

    fn set_data_mesh(
        &mut self,
        id: FrameId,
        kind: ShapeKind,
        mesh: MeshData,
        colors: ColorData,
    ) -> Result<()> {
        let name = self.frame(id)?.name.clone();
        mesh.validate().map_err(|e| KinError::InvalidArgument {
            frame: name,
            message: e.to_string(),
        })?;
        let s = self.shape_mut(id, kind)?;
        s.size = Vec::new();
        s.mesh = Some(Arc::new(mesh));
        apply_colors(s, colors);
        Ok(())
    }
}

fn apply_colors(s: &mut Shape, colors: ColorData) {
    match colors {
        ColorData::None => {
            if let Some(m) = s.mesh.as_mut() {
                if m.colors.is_some() {
                    Arc::make_mut(m).colors = None;
                }
            }
        }
        ColorData::Uniform(c) => s.color = Some(c),
        ColorData::PerVertex(cs) => {
            if let Some(m) = s.mesh.as_mut() {
                Arc::make_mut(m).colors = Some(cs);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_frame() -> (Config, FrameId) {
        let mut c = Config::new();
        let id = c.add_frame("f", None).unwrap();
        (c, id)
    }

    #[test]
    fn lines_are_vertex_pairs_or_a_polyline() {
        let (mut c, f) = one_frame();
        let v = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0];
        c.set_lines(f, &v, &[255.0, 0.0, 0.0], false).unwrap();
        let s = c.frame(f).unwrap().shape.clone().unwrap();
        assert_eq!(s.kind, ShapeKind::Lines);
        assert_eq!(s.mesh.as_ref().unwrap().vertices.len(), 4);
        assert_eq!(s.color, Some(vec![1.0, 0.0, 0.0]));
        c.set_lines(f, &v, &[], true).unwrap();
        let m = c.frame(f).unwrap().shape.clone().unwrap().mesh.unwrap();
        assert_eq!(m.vertices.len(), 6);
        assert_eq!(m.vertices[1], m.vertices[2]);
        let e = c.set_lines(f, &v[..9], &[], false).unwrap_err().to_string();
        assert!(e.contains("even number of vertices"), "{e}");
        assert!(c.set_lines(f, &v[..8], &[], false).is_err());
        let e = c.set_lines(f, &v, &[1.0; 5], false).unwrap_err().to_string();
        assert!(e.contains("colors"), "{e}");
    }

    #[test]
    fn a_convex_mesh_is_the_hull_of_its_points() {
        let (mut c, f) = one_frame();
        let mut pts = Vec::new();
        for x in [0.0, 1.0] {
            for y in [0.0, 1.0] {
                for z in [0.0, 1.0] {
                    pts.extend([x, y, z]);
                }
            }
        }
        pts.extend([0.5, 0.5, 0.5]);
        c.set_convex_mesh(f, &pts, &[], 0.0).unwrap();
        let s = c.frame(f).unwrap().shape.clone().unwrap();
        assert_eq!(s.kind, ShapeKind::Mesh);
        assert_eq!(s.mesh.as_ref().unwrap().vertices.len(), 8);
        assert_eq!(s.mesh.as_ref().unwrap().triangles.len(), 12);
        c.set_convex_mesh(f, &pts, &[], 0.05).unwrap();
        let s = c.frame(f).unwrap().shape.clone().unwrap();
        assert_eq!((s.kind, s.size), (ShapeKind::SsCvx, vec![0.05]));
        assert!(c.set_convex_mesh(f, &[], &[], 0.0).is_err());
    }

    #[test]
    fn tensors_and_implicit_surfaces_check_their_grid() {
        let (mut c, f) = one_frame();
        let e = c
            .set_tensor_shape(f, [2, 2, 2], vec![0.0; 7], &[1.0; 3])
            .unwrap_err()
            .to_string();
        assert!(e.contains("needs 8 values, given 7"), "{e}");
        assert!(c
            .set_tensor_shape(f, [2, 2, 2], vec![0.0; 8], &[1.0, 1.0])
            .is_err());
        c.set_tensor_shape(f, [2, 2, 2], vec![0.5; 8], &[1.0, 2.0, 3.0])
            .unwrap();
        let s = c.frame(f).unwrap().shape.clone().unwrap();
        assert_eq!((s.kind, s.size.clone()), (ShapeKind::Tensor, vec![1.0, 2.0, 3.0]));
        // a plane x = 0.1 through a 5³ grid: its mesh lies on the plane
        let mut data = Vec::new();
        for i in 0..5 {
            for _ in 0..25 {
                data.push((f64::from(i) / 4.0 - 0.5 - 0.1) as f32);
            }
        }
        c.set_implicit_surface(f, [5, 5, 5], data, &[1.0; 3], 0, -1.0)
            .unwrap();
        let m = c.frame(f).unwrap().shape.clone().unwrap().mesh.unwrap();
        assert!(!m.triangles.is_empty());
        assert!(m.vertices.iter().all(|v| (v.x - 0.1).abs() < 1e-6));
    }
}
