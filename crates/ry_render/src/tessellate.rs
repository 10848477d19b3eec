//! Triangle meshes of RAI's shapes, shared by the renderer and the web viewer (so both
//! draw the same geometry).
//!
//! - [`tessellate`]: the surface of a [`Shape`] in its frame's coordinates, or `None` for
//!   shapes without a surface (`marker`, `camera`, `pointCloud`, `sdf`) and sizes that do
//!   not describe one.
//! - [`marker_axes`]: the three colored axes a `marker` is drawn as.
//! - [`TriMesh`]: positions, normals, triangles and optional per-vertex colors, `f32`.
//!
//! Sizes follow RAI (behaviour.md §K): `box [sx sy sz]` full edges; `sphere [r]`;
//! `capsule [L r]` a segment of length L along z swept by a ball of radius r;
//! `cylinder [h r]` along z; `ssBox [sx sy sz r]` outer extents with edges rounded by r;
//! `ssCylinder [h R r]` outer height and radius, rounded by r; `quad [w h]` in the xy
//! plane. `ssBoxElip` is drawn as the ssBox of its first three sizes and its radius, and
//! `ssCvx` as its mesh (or core hull) without the inflation radius.
//!
//! Spheres, capsules, boxes and ssBoxes come from one generator: a sphere of radius r
//! split into its eight octants, each moved out to a corner of the core box; the strips
//! between the split rings and columns become the flat faces. Cylinders are surfaces of
//! revolution of a profile.

use nalgebra::{Point3, Vector3};
use ry_kin::{Shape, ShapeKind};
use std::f64::consts::{FRAC_PI_2, PI};

/// An indexed triangle mesh, counter-clockwise seen from outside.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions in the shape frame.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals.
    pub normals: Vec<[f32; 3]>,
    /// Vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// One RGB color in [0, 1] per vertex, if the mesh has its own colors.
    pub colors: Option<Vec<[f32; 3]>>,
}

/// How finely curved surfaces are divided: vertices around a full circle.
pub const SEGMENTS: usize = 32;

#[derive(Default)]
struct Builder {
    positions: Vec<Point3<f64>>,
    normals: Vec<Vector3<f64>>,
    triangles: Vec<[u32; 3]>,
}

impl Builder {
    fn vertex(&mut self, p: Point3<f64>, n: Vector3<f64>) -> u32 {
        self.positions.push(p);
        self.normals
            .push(n.try_normalize(1e-12).unwrap_or_else(Vector3::z));
        (self.positions.len() - 1) as u32
    }

    /// Adds a triangle unless its area is (numerically) zero.
    fn triangle(&mut self, a: u32, b: u32, c: u32) {
        let (Some(pa), Some(pb), Some(pc)) = (
            self.positions.get(a as usize),
            self.positions.get(b as usize),
            self.positions.get(c as usize),
        ) else {
            return;
        };
        if (pb - pa).cross(&(pc - pa)).norm() > 1e-14 {
            self.triangles.push([a, b, c]);
        }
    }

    fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.triangle(a, b, c);
        self.triangle(a, c, d);
    }

    /// Drops vertices no triangle uses and converts to `f32`.
    fn finish(self) -> TriMesh {
        let mut remap = vec![u32::MAX; self.positions.len()];
        let mut mesh = TriMesh::default();
        for tri in &self.triangles {
            let mut out = [0u32; 3];
            for (k, &i) in tri.iter().enumerate() {
                let slot = &mut remap[i as usize];
                if *slot == u32::MAX {
                    *slot = mesh.positions.len() as u32;
                    let p = self.positions[i as usize];
                    let n = self.normals[i as usize];
                    mesh.positions.push([p.x as f32, p.y as f32, p.z as f32]);
                    mesh.normals.push([n.x as f32, n.y as f32, n.z as f32]);
                }
                out[k] = *slot;
            }
            mesh.triangles.push(out);
        }
        mesh
    }
}

/// A box of half extents `a` with every edge and corner rounded by radius `r`
/// (`a = 0`: a sphere; `a = (0, 0, L/2)`: a capsule; `r = 0`: a plain box).
#[must_use]
pub fn rounded_box(a: [f64; 3], r: f64, segments: usize) -> TriMesh {
    let k = (segments / 4).max(1);
    let a = a.map(|x| x.max(0.0));
    let r = r.max(0.0);
    let mut b = Builder::default();
    // Rings: θ from the +z pole to the equator (upper half), then equator to −z pole.
    let mut rings: Vec<(f64, f64)> = Vec::new();
    for half in 0..2 {
        for i in 0..=k {
            let theta = (half as f64 + i as f64 / k as f64) * FRAC_PI_2;
            rings.push((theta, if half == 0 { 1.0 } else { -1.0 }));
        }
    }
    // Columns: each quadrant of φ with its own (x, y) corner signs.
    let signs = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];
    let mut cols: Vec<(f64, f64, f64)> = Vec::new();
    for (q, &(sx, sy)) in signs.iter().enumerate() {
        for j in 0..=k {
            cols.push(((q as f64 + j as f64 / k as f64) * FRAC_PI_2, sx, sy));
        }
    }
    let nc = cols.len();
    let mut index = Vec::with_capacity(rings.len() * nc);
    for &(theta, sz) in &rings {
        for &(phi, sx, sy) in &cols {
            let n = Vector3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
            let p = Point3::new(sx * a[0], sy * a[1], sz * a[2]) + r * n;
            index.push(b.vertex(p, n));
        }
    }
    for i in 0..rings.len() - 1 {
        for j in 0..nc {
            let j2 = (j + 1) % nc;
            let (p, q) = (index[i * nc + j], index[i * nc + j2]);
            let (s, t) = (index[(i + 1) * nc + j], index[(i + 1) * nc + j2]);
            b.triangle(p, s, t);
            b.triangle(p, t, q);
        }
    }
    // The flat top and bottom faces between the four pole corners.
    for (z, n) in [(a[2] + r, 1.0), (-a[2] - r, -1.0)] {
        let corner: Vec<u32> = signs
            .iter()
            .map(|&(sx, sy)| b.vertex(Point3::new(sx * a[0], sy * a[1], z), Vector3::new(0.0, 0.0, n)))
            .collect();
        if n > 0.0 {
            b.quad(corner[0], corner[1], corner[2], corner[3]);
        } else {
            b.quad(corner[0], corner[3], corner[2], corner[1]);
        }
    }
    b.finish()
}

/// A surface of revolution about z of a profile of `(ρ, z, normal ρ, normal z)` points
/// listed from the top down.
fn revolve(profile: &[(f64, f64, f64, f64)], segments: usize) -> TriMesh {
    let s = segments.max(3);
    let mut b = Builder::default();
    let mut index = Vec::with_capacity(profile.len() * s);
    for &(rho, z, nr, nz) in profile {
        for j in 0..s {
            let phi = 2.0 * PI * j as f64 / s as f64;
            let (c, si) = (phi.cos(), phi.sin());
            index.push(b.vertex(
                Point3::new(rho * c, rho * si, z),
                Vector3::new(nr * c, nr * si, nz),
            ));
        }
    }
    for i in 0..profile.len().saturating_sub(1) {
        for j in 0..s {
            let j2 = (j + 1) % s;
            let (p, q) = (index[i * s + j], index[i * s + j2]);
            let (u, t) = (index[(i + 1) * s + j], index[(i + 1) * s + j2]);
            b.triangle(p, u, t);
            b.triangle(p, t, q);
        }
    }
    b.finish()
}

/// A cylinder of height h and radius r along z, centred at the origin.
#[must_use]
pub fn cylinder(h: f64, r: f64, segments: usize) -> TriMesh {
    let z = h / 2.0;
    revolve(
        &[
            (0.0, z, 0.0, 1.0),
            (r, z, 0.0, 1.0),
            (r, z, 1.0, 0.0),
            (r, -z, 1.0, 0.0),
            (r, -z, 0.0, -1.0),
            (0.0, -z, 0.0, -1.0),
        ],
        segments,
    )
}

/// A cylinder of outer height h and radius big_r whose rim is rounded with radius r.
#[must_use]
pub fn rounded_cylinder(h: f64, big_r: f64, r: f64, segments: usize) -> TriMesh {
    let r = r.clamp(0.0, big_r.min(h / 2.0).max(0.0));
    let (zt, rho) = (h / 2.0 - r, big_r - r);
    let k = (segments / 4).max(1);
    let mut profile = vec![(0.0, h / 2.0, 0.0, 1.0)];
    for i in 0..=k {
        let alpha = FRAC_PI_2 * (1.0 - i as f64 / k as f64);
        profile.push((
            rho + r * alpha.cos(),
            zt + r * alpha.sin(),
            alpha.cos(),
            alpha.sin(),
        ));
    }
    for i in 0..=k {
        let alpha = -FRAC_PI_2 * i as f64 / k as f64;
        profile.push((
            rho + r * alpha.cos(),
            -zt + r * alpha.sin(),
            alpha.cos(),
            alpha.sin(),
        ));
    }
    profile.push((0.0, -h / 2.0, 0.0, -1.0));
    revolve(&profile, segments)
}

/// A w × h rectangle in the xy plane, normal +z.
#[must_use]
pub fn quad(w: f64, h: f64) -> TriMesh {
    let mut b = Builder::default();
    let n = Vector3::z();
    let (x, y) = (w / 2.0, h / 2.0);
    let v: Vec<u32> = [(-x, -y), (x, -y), (x, y), (-x, y)]
        .iter()
        .map(|&(px, py)| b.vertex(Point3::new(px, py, 0.0), n))
        .collect();
    b.quad(v[0], v[1], v[2], v[3]);
    b.finish()
}

/// The mesh of a file or of explicit vertices: positions as given, area-weighted vertex
/// normals, the mesh's vertex colors.
#[must_use]
pub fn from_mesh(mesh: &ry_geo::Mesh) -> TriMesh {
    let n = mesh.vertices.len();
    let mut normals = vec![Vector3::<f64>::zeros(); n];
    let mut triangles = Vec::with_capacity(mesh.triangles.len());
    for t in &mesh.triangles {
        let (Some(a), Some(b), Some(c)) = (
            mesh.vertices.get(t[0] as usize),
            mesh.vertices.get(t[1] as usize),
            mesh.vertices.get(t[2] as usize),
        ) else {
            continue;
        };
        // The cross product's length is twice the area: larger faces weigh more.
        let face = (b - a).cross(&(c - a));
        for &i in t {
            normals[i as usize] += face;
        }
        triangles.push(*t);
    }
    TriMesh {
        positions: mesh
            .vertices
            .iter()
            .map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect(),
        normals: normals
            .iter()
            .map(|v| {
                let u = v.try_normalize(1e-300).unwrap_or_else(Vector3::z);
                [u.x as f32, u.y as f32, u.z as f32]
            })
            .collect(),
        triangles,
        colors: mesh.colors.as_ref().filter(|c| c.len() == n).cloned(),
    }
}

/// The axes a `marker` of this size is drawn as: thin boxes along +x (red), +y (green)
/// and +z (blue), each `size` long.
#[must_use]
pub fn marker_axes(size: f64) -> TriMesh {
    let len = if size.is_finite() && size > 0.0 { size } else { 0.1 };
    let w = (len / 25.0).max(1e-4);
    let mut out = TriMesh {
        colors: Some(Vec::new()),
        ..TriMesh::default()
    };
    for axis in 0..3 {
        let mut half = [w / 2.0; 3];
        half[axis] = len / 2.0;
        let mut part = rounded_box(half, 0.0, 4);
        let mut offset = [0f32; 3];
        offset[axis] = (len / 2.0) as f32;
        let mut color = [0f32; 3];
        color[axis] = 1.0;
        let base = out.positions.len() as u32;
        for p in &mut part.positions {
            for k in 0..3 {
                p[k] += offset[k];
            }
        }
        if let Some(colors) = out.colors.as_mut() {
            colors.extend(std::iter::repeat_n(color, part.positions.len()));
        }
        out.positions.extend(part.positions);
        out.normals.extend(part.normals);
        out.triangles
            .extend(part.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    out
}

fn size_at(size: &[f64], i: usize) -> Option<f64> {
    size.get(i).copied().filter(|x| x.is_finite() && *x >= 0.0)
}

fn length_radius(size: &[f64]) -> Option<(f64, f64)> {
    if size.len() >= 4 {
        Some((size_at(size, 2)?, size_at(size, 3)?))
    } else {
        Some((size_at(size, 0)?, size_at(size, 1)?))
    }
}

/// The surface of a shape in its frame (see the module doc for the size conventions).
#[must_use]
pub fn tessellate(shape: &Shape, segments: usize) -> Option<TriMesh> {
    let s = &shape.size;
    let mesh = match shape.kind {
        ShapeKind::Box => rounded_box(
            [size_at(s, 0)? / 2.0, size_at(s, 1)? / 2.0, size_at(s, 2)? / 2.0],
            0.0,
            4,
        ),
        // RAI also accepts the long forms `[.. .. .. r]` and `[.. .. L r]`.
        ShapeKind::Sphere => rounded_box([0.0; 3], size_at(s, s.len().checked_sub(1)?)?, segments),
        ShapeKind::Capsule => {
            let (l, r) = length_radius(s)?;
            rounded_box([0.0, 0.0, l / 2.0], r, segments)
        }
        ShapeKind::Cylinder => {
            let (l, r) = length_radius(s)?;
            cylinder(l, r, segments)
        }
        ShapeKind::SsBox | ShapeKind::SsBoxElip => {
            let r = if shape.kind == ShapeKind::SsBox {
                size_at(s, 3)?
            } else {
                size_at(s, 6).unwrap_or(0.0)
            };
            let half = |i: usize| size_at(s, i).map(|x| (x / 2.0 - r).max(0.0));
            rounded_box([half(0)?, half(1)?, half(2)?], r, segments)
        }
        ShapeKind::SsCylinder => rounded_cylinder(
            size_at(s, 0)?,
            size_at(s, 1)?,
            size_at(s, 2).unwrap_or(0.0),
            segments,
        ),
        ShapeKind::Quad => quad(size_at(s, 0)?, size_at(s, 1)?),
        ShapeKind::Mesh => from_mesh(shape.mesh.as_deref()?),
        ShapeKind::SsCvx => match (&shape.mesh, &shape.core) {
            (Some(m), _) => from_mesh(&m.convex_hull()),
            (None, Some(core)) => {
                let pts = core.iter().map(|p| Point3::new(p[0], p[1], p[2])).collect();
                from_mesh(
                    &ry_geo::Mesh {
                        vertices: pts,
                        triangles: Vec::new(),
                        colors: None,
                    }
                    .convex_hull(),
                )
            }
            (None, None) => return None,
        },
        ShapeKind::Marker
        | ShapeKind::Camera
        | ShapeKind::PointCloud
        | ShapeKind::Sdf
        | ShapeKind::Tensor
        | ShapeKind::Lines => return None,
    };
    (!mesh.triangles.is_empty()).then_some(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The volume enclosed by a closed, outward-oriented mesh (divergence theorem).
    fn volume(m: &TriMesh) -> f64 {
        m.triangles
            .iter()
            .map(|t| {
                let p = t.map(|i| {
                    let v = m.positions[i as usize];
                    Vector3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))
                });
                p[0].dot(&p[1].cross(&p[2])) / 6.0
            })
            .sum()
    }

    #[test]
    fn box_volume_and_faces() {
        let m = rounded_box([0.5, 1.0, 1.5], 0.0, 32);
        assert_eq!(m.triangles.len(), 12);
        assert!((volume(&m) - 6.0).abs() < 1e-5);
    }

    #[test]
    fn sphere_and_capsule_volumes_approach_closed_form() {
        let m = rounded_box([0.0; 3], 1.0, 64);
        let exact = 4.0 / 3.0 * PI;
        assert!(
            volume(&m) < exact && volume(&m) > 0.98 * exact,
            "sphere volume {}",
            volume(&m)
        );
        let c = rounded_box([0.0, 0.0, 1.0], 0.5, 64);
        let exact = PI * 0.25 * 2.0 + 4.0 / 3.0 * PI * 0.125;
        assert!(
            (volume(&c) - exact).abs() < 0.02 * exact,
            "capsule volume {}",
            volume(&c)
        );
    }

    #[test]
    fn ss_box_volume() {
        // Box core ⊕ ball: core volume + faces·r + edges·πr²/4 + ball.
        let (a, b, c, r) = (0.6f64, 0.4f64, 0.2f64, 0.05f64);
        let (x, y, z) = (a - 2.0 * r, b - 2.0 * r, c - 2.0 * r);
        let exact = x * y * z
            + 2.0 * r * (x * y + y * z + x * z)
            + PI * r * r * (x + y + z)
            + 4.0 / 3.0 * PI * r.powi(3);
        let m = rounded_box([x / 2.0, y / 2.0, z / 2.0], r, 64);
        assert!(
            (volume(&m) - exact).abs() < 0.005 * exact,
            "ssBox volume {} vs {exact}",
            volume(&m)
        );
    }

    #[test]
    fn cylinder_volume_and_extent() {
        let m = cylinder(2.0, 0.5, 128);
        let exact = PI * 0.25 * 2.0;
        assert!((volume(&m) - exact).abs() < 0.01 * exact);
        let zmax = m.positions.iter().map(|p| p[2]).fold(f32::MIN, f32::max);
        assert!((zmax - 1.0).abs() < 1e-6);
        let rc = rounded_cylinder(2.0, 0.5, 0.1, 64);
        assert!(volume(&rc) < exact && volume(&rc) > 0.9 * exact);
    }

    #[test]
    fn normals_point_outwards() {
        for m in [
            rounded_box([0.2, 0.1, 0.3], 0.05, 16),
            cylinder(1.0, 0.3, 16),
            rounded_box([0.0; 3], 1.0, 16),
        ] {
            for t in &m.triangles {
                let p = t.map(|i| {
                    let v = m.positions[i as usize];
                    Vector3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))
                });
                let face = (p[1] - p[0]).cross(&(p[2] - p[0]));
                let centroid = (p[0] + p[1] + p[2]) / 3.0;
                assert!(face.dot(&centroid) > -1e-9, "a face points inwards");
            }
        }
    }

    #[test]
    fn marker_has_three_colored_axes() {
        let m = marker_axes(0.3);
        assert_eq!(m.triangles.len(), 36);
        let colors = m.colors.unwrap();
        assert_eq!(colors.len(), m.positions.len());
        let xmax = m.positions.iter().map(|p| p[0]).fold(f32::MIN, f32::max);
        assert!((xmax - 0.3).abs() < 1e-6);
    }

    #[test]
    fn shapes_without_surface_or_size() {
        assert!(tessellate(&Shape::new(ShapeKind::Marker, vec![0.1]), 16).is_none());
        assert!(tessellate(&Shape::new(ShapeKind::Box, vec![0.1]), 16).is_none());
        assert!(tessellate(&Shape::new(ShapeKind::Box, vec![0.1, f64::NAN, 0.1]), 16).is_none());
        assert!(tessellate(&Shape::new(ShapeKind::Capsule, vec![0.1, 0.05]), 16).is_some());
    }
}
