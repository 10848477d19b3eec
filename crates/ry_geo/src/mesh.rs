//! Triangle meshes: vertices, triangles, optional per-vertex colors, and their convex hull.

use crate::error::GeoError;
use nalgebra::{Isometry3, Point3, Vector3};
use std::collections::HashMap;

/// An indexed triangle mesh in a shape's local frame.
///
/// `triangles` index into `vertices`; `colors`, when present, holds one RGB color in [0, 1]
/// per vertex. The fields are public so that callers can build meshes directly; the loaders
/// and [`Mesh::new`] guarantee that indices are in range and coordinates finite, and
/// [`Mesh::validate`] checks a hand-built one.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// The vertex positions.
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as triples of vertex indices, in the file's order (counter-clockwise seen
    /// from outside for well-formed closed meshes).
    pub triangles: Vec<[u32; 3]>,
    /// One color per vertex, if the file had any.
    pub colors: Option<Vec<[f32; 3]>>,
}

impl Mesh {
    /// A mesh from vertices and triangles, without colors.
    ///
    /// # Errors
    /// [`GeoError::InvalidMesh`] if an index is out of range or a coordinate is not finite.
    pub fn new(vertices: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> Result<Self, GeoError> {
        let mesh = Self {
            vertices,
            triangles,
            colors: None,
        };
        mesh.validate()?;
        Ok(mesh)
    }

    /// Checks that every triangle index is in range, every coordinate finite and that
    /// `colors` (if any) has one entry per vertex.
    ///
    /// # Errors
    /// [`GeoError::InvalidMesh`] naming the first problem found.
    pub fn validate(&self) -> Result<(), GeoError> {
        if let Some(i) = self
            .vertices
            .iter()
            .position(|v| !v.coords.iter().all(|c| c.is_finite()))
        {
            return Err(GeoError::InvalidMesh {
                reason: format!("vertex {i} has a non-finite coordinate"),
            });
        }
        let n = self.vertices.len();
        for (t, tri) in self.triangles.iter().enumerate() {
            if let Some(&bad) = tri.iter().find(|&&i| i as usize >= n) {
                return Err(GeoError::InvalidMesh {
                    reason: format!("the triangles refer to vertex {bad} (in triangle {t}), but the mesh has {n} vertices"),
                });
            }
        }
        if let Some(colors) = &self.colors {
            if colors.len() != n {
                return Err(GeoError::InvalidMesh {
                    reason: format!("{} colors for {n} vertices", colors.len()),
                });
            }
        }
        Ok(())
    }

    /// Whether the mesh has no vertices.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// The axis-aligned bounding box `(min, max)` of the vertices, `None` for an empty mesh.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use ry_geo::Mesh;
    /// let m = Mesh::new(vec![Point3::new(1.0, -2.0, 0.0), Point3::new(-1.0, 3.0, 0.5)], vec![]).unwrap();
    /// assert_eq!(m.bounding_box(), Some((Point3::new(-1.0, -2.0, 0.0), Point3::new(1.0, 3.0, 0.5))));
    /// ```
    #[must_use]
    pub fn bounding_box(&self) -> Option<(Point3<f64>, Point3<f64>)> {
        let first = *self.vertices.first()?;
        Some(
            self.vertices
                .iter()
                .fold((first, first), |(lo, hi), v| (lo.inf(v), hi.sup(v))),
        )
    }

    /// Scales every vertex component-wise by `s` (RAI's `meshscale`). A negative factor
    /// mirrors the mesh; triangle orientation is then flipped so normals stay outward.
    pub fn scale(&mut self, s: Vector3<f64>) {
        for v in &mut self.vertices {
            v.coords.component_mul_assign(&s);
        }
        if s.x * s.y * s.z < 0.0 {
            for tri in &mut self.triangles {
                tri.swap(1, 2);
            }
        }
    }

    /// A copy scaled by `s`, see [`Mesh::scale`].
    #[must_use]
    pub fn scaled(&self, s: Vector3<f64>) -> Self {
        let mut mesh = self.clone();
        mesh.scale(s);
        mesh
    }

    /// Moves every vertex by the rigid transform `pose` (e.g. a mesh's `Q` offset).
    pub fn transform(&mut self, pose: &Isometry3<f64>) {
        for v in &mut self.vertices {
            *v = pose * *v;
        }
    }

    /// The convex hull of the vertices, as a closed triangle mesh without colors.
    ///
    /// # Behavior
    /// Uses parry's quickhull. Inputs it cannot triangulate (fewer than 3 distinct points,
    /// collinear or numerically degenerate sets) give the distinct vertices and no
    /// triangles instead; that still describes the same convex set as a point cloud.
    #[must_use]
    pub fn convex_hull(&self) -> Self {
        let distinct = distinct_points(&self.vertices);
        hull_of(&distinct).unwrap_or(Self {
            vertices: distinct,
            triangles: Vec::new(),
            colors: None,
        })
    }
}

/// The points with exact duplicates removed, in order of first appearance.
pub(crate) fn distinct_points(points: &[Point3<f64>]) -> Vec<Point3<f64>> {
    let mut seen = HashMap::with_capacity(points.len());
    let mut out = Vec::with_capacity(points.len());
    for p in points {
        // +0.0 and -0.0 are the same point: normalize before hashing the bits.
        let key = p.coords.map(|c| if c == 0.0 { 0u64 } else { c.to_bits() });
        if seen.insert((key.x, key.y, key.z), ()).is_none() {
            out.push(*p);
        }
    }
    out
}

/// Parry's convex hull with its failure modes (errors, and panics on degenerate input inside
/// the third-party code) turned into `None`; a hull with no triangles is also `None`.
pub(crate) fn hull_of(points: &[Point3<f64>]) -> Option<Mesh> {
    if points.len() < 4 {
        return None;
    }
    let result = std::panic::catch_unwind(|| parry3d_f64::transformation::try_convex_hull(points));
    match result {
        Ok(Ok((vertices, triangles))) if !triangles.is_empty() && !vertices.is_empty() => {
            let n = vertices.len();
            let in_range = triangles.iter().all(|t| t.iter().all(|&i| (i as usize) < n));
            in_range.then_some(Mesh {
                vertices,
                triangles,
                colors: None,
            })
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_scale_flips_orientation() {
        let mut m = Mesh::new(
            vec![
                Point3::origin(),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        m.scale(Vector3::new(-1.0, 1.0, 1.0));
        assert_eq!(m.triangles, vec![[0, 2, 1]]);
        assert_eq!(m.vertices[1], Point3::new(-1.0, 0.0, 0.0));
    }

    #[test]
    fn distinct_points_merges_signed_zero() {
        let pts = [
            Point3::new(0.0, 1.0, 2.0),
            Point3::new(-0.0, 1.0, 2.0),
            Point3::new(0.0, 1.0, 3.0),
        ];
        assert_eq!(distinct_points(&pts).len(), 2);
    }

    #[test]
    fn validate_rejects_bad_index() {
        assert!(Mesh::new(vec![Point3::origin()], vec![[0, 0, 1]]).is_err());
    }
}
