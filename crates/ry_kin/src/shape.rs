//! Shapes attached to frames (RAI's `ST`) and inertias.

use std::path::PathBuf;

/// RAI's shape types (`ry.ST`); defined in `ry_geo`, which owns the size conventions.
pub use ry_geo::ShapeKind;

/// A triangle mesh in frame coordinates (from `ry_geo`).
pub use ry_geo::Mesh as MeshData;

/// A shape on a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// The type.
    pub kind: ShapeKind,
    /// Type-dependent sizes (see [`ShapeKind`]).
    pub size: Vec<f64>,
    /// 1 to 4 color values as given (gray, gray+alpha, RGB, RGBA).
    pub color: Option<Vec<f64>>,
    /// Collision flag: 0 off, > 0 on, −k on but not with the k nearest ancestor links.
    pub contact: i32,
    /// The mesh, for mesh-backed types.
    pub mesh: Option<std::sync::Arc<MeshData>>,
    /// The file the mesh came from, and the scale applied to it.
    pub mesh_file: Option<(PathBuf, [f64; 3])>,
    /// Convex core points for `ssCvx`.
    pub core: Option<Vec<[f64; 3]>>,
    /// The value grid of a `tensor` shape.
    pub tensor: Option<std::sync::Arc<ry_geo::Grid>>,
}

impl Shape {
    /// A shape of this type and size, no color, no contact.
    #[must_use]
    pub fn new(kind: ShapeKind, size: Vec<f64>) -> Shape {
        Shape {
            kind,
            size,
            color: None,
            contact: 0,
            mesh: None,
            mesh_file: None,
            core: None,
            tensor: None,
        }
    }

    /// The color as RGBA (RAI's expansion of 1–4 values; default gray 0.8).
    #[must_use]
    pub fn rgba(&self) -> [f64; 4] {
        match self.color.as_deref() {
            Some([g]) => [*g, *g, *g, 1.0],
            Some([g, a]) => [*g, *g, *g, *a],
            Some([r, g, b]) => [*r, *g, *b, 1.0],
            Some([r, g, b, a, ..]) => [*r, *g, *b, *a],
            _ => [0.8, 0.8, 0.8, 1.0],
        }
    }
}

/// Mass properties of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertia {
    /// Mass in kg.
    pub mass: f64,
    /// Center of mass in frame coordinates.
    pub com: [f64; 3],
    /// Rotational inertia tensor (row-major 3×3) about the com.
    pub tensor: [[f64; 3]; 3],
}

impl Inertia {
    /// The default inertia RAI derives when only a mass is given: the thin-shell inertia of
    /// the shape's surface (mass spread evenly over it; see [`shell_inertia`]), or 1e-4·m·I
    /// without a shape (or for a shape without surface: marker, camera, quad, point cloud).
    #[must_use]
    pub fn default_for(mass: f64, shape: Option<&Shape>) -> Inertia {
        match shape.and_then(shell_inertia) {
            Some(shell) => Inertia {
                mass,
                com: shell.com,
                tensor: shell.tensor.map(|row| row.map(|v| v * mass)),
            },
            None => {
                let i = 1e-4 * mass;
                Inertia {
                    mass,
                    com: [0.0; 3],
                    tensor: [[i, 0.0, 0.0], [0.0, i, 0.0], [0.0, 0.0, i]],
                }
            }
        }
    }
}

/// The mass distribution of a shape's surface: area, centre and inertia tensor per unit
/// mass about that centre (shape frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shell {
    /// Surface area (m²).
    pub area: f64,
    /// Centre of the surface (shape frame).
    pub com: [f64; 3],
    /// Inertia tensor per unit mass about `com` (row-major).
    pub tensor: [[f64; 3]; 3],
}

fn diag(a: f64, b: f64, c: f64) -> [[f64; 3]; 3] {
    [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]]
}

/// The thin-shell mass distribution of a shape's surface (RAI's default inertia): exact
/// for spheres, boxes (also ssBox, rounding ignored), cylinders (ssCylinder likewise) and
/// capsules, triangle by triangle for meshes (and ssCvx, whose core is a mesh). `None` for
/// shapes without surface, wrong sizes, or meshes without area.
#[must_use]
pub fn shell_inertia(shape: &Shape) -> Option<Shell> {
    let s = &shape.size;
    let at = |i: usize| s.get(i).copied().unwrap_or(0.0);
    let centred = |area: f64, tensor: [[f64; 3]; 3]| {
        (area > 0.0).then_some(Shell {
            area,
            com: [0.0; 3],
            tensor,
        })
    };
    let pi = std::f64::consts::PI;
    match shape.kind {
        ShapeKind::Sphere if !s.is_empty() => {
            let r = at(0);
            let i = 2.0 / 3.0 * r * r;
            centred(4.0 * pi * r * r, diag(i, i, i))
        }
        ShapeKind::Box | ShapeKind::SsBox if s.len() >= 3 => {
            // each face's share of the mass is its share of the area
            let (a, b, c) = (at(0), at(1), at(2));
            let area = 2.0 * (a * b + b * c + a * c);
            if area <= 0.0 {
                return None;
            }
            let about = |x: f64, y: f64, z: f64| {
                let (m_yz, m_xz, m_xy) = (y * z / area, x * z / area, x * y / area);
                2.0 * m_yz * (y * y + z * z) / 12.0
                    + 2.0 * m_xz * (z * z / 12.0 + y * y / 4.0)
                    + 2.0 * m_xy * (y * y / 12.0 + z * z / 4.0)
            };
            centred(area, diag(about(a, b, c), about(b, c, a), about(c, a, b)))
        }
        ShapeKind::Cylinder | ShapeKind::SsCylinder if s.len() >= 2 => {
            let (h, r) = (at(0), at(1));
            let (side, cap) = (2.0 * pi * r * h, pi * r * r);
            let area = side + 2.0 * cap;
            if area <= 0.0 {
                return None;
            }
            let (ms, mc) = (side / area, cap / area);
            let izz = ms * r * r + 2.0 * mc * r * r / 2.0;
            let ixx = ms * (r * r / 2.0 + h * h / 12.0) + 2.0 * mc * (r * r / 4.0 + h * h / 4.0);
            centred(area, diag(ixx, ixx, izz))
        }
        ShapeKind::Capsule if s.len() >= 2 => {
            let (l, r) = (at(0), at(1));
            let (side, cap) = (2.0 * pi * r * l, 2.0 * pi * r * r);
            let area = side + 2.0 * cap;
            if area <= 0.0 {
                return None;
            }
            let (ms, mh) = (side / area, cap / area);
            // a hemispherical shell has the full sphere's 2/3·m·r² about its base centre
            // and its centre r/2 above it
            let d = l / 2.0 + r / 2.0;
            let ixx =
                ms * (r * r / 2.0 + l * l / 12.0) + 2.0 * mh * (2.0 / 3.0 * r * r - r * r / 4.0 + d * d);
            let izz = ms * r * r + 2.0 * mh * 2.0 / 3.0 * r * r;
            centred(area, diag(ixx, ixx, izz))
        }
        ShapeKind::Mesh | ShapeKind::SsCvx => shape.mesh.as_deref().and_then(mesh_shell),
        _ => None,
    }
}

/// The thin shell of a triangle mesh: each triangle's mass proportional to its area, its
/// second moment `A/12·(Σ vᵢvᵢᵀ + s sᵀ)` with `s = Σ vᵢ`.
fn mesh_shell(mesh: &MeshData) -> Option<Shell> {
    let mut area = 0.0;
    let mut first = nalgebra::Vector3::zeros();
    let mut second = nalgebra::Matrix3::zeros();
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|k| mesh.vertices.get(k as usize).map(|p| p.coords));
        let (Some(a), Some(b), Some(c)) = (a, b, c) else {
            continue;
        };
        let w = 0.5 * (b - a).cross(&(c - a)).norm();
        if !w.is_finite() || w <= 0.0 {
            continue;
        }
        let sum = a + b + c;
        area += w;
        first += w * sum / 3.0;
        second +=
            w / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
    }
    if area <= 0.0 {
        return None;
    }
    let com = first / area;
    let s = second / area - com * com.transpose();
    let i = nalgebra::Matrix3::identity() * s.trace() - s;
    Some(Shell {
        area,
        com: [com.x, com.y, com.z],
        tensor: std::array::from_fn(|r| std::array::from_fn(|c| i[(r, c)])),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * (1.0 + b.abs())
    }

    /// A closed unit-radius triangulated cylinder approximates the analytic shell.
    #[test]
    fn mesh_shell_of_a_fine_cylinder_matches_the_formula() {
        let (h, r, n) = (0.3, 0.1, 400usize);
        let mut v = vec![
            nalgebra::Point3::new(0.0, 0.0, -h / 2.0),
            nalgebra::Point3::new(0.0, 0.0, h / 2.0),
        ];
        for k in 0..n {
            let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            v.push(nalgebra::Point3::new(r * a.cos(), r * a.sin(), -h / 2.0));
            v.push(nalgebra::Point3::new(r * a.cos(), r * a.sin(), h / 2.0));
        }
        let mut t = Vec::new();
        for k in 0..n as u32 {
            let (b0, t0, b1, t1) = (
                2 + 2 * k,
                3 + 2 * k,
                2 + 2 * ((k + 1) % n as u32),
                3 + 2 * ((k + 1) % n as u32),
            );
            t.extend([[0, b1, b0], [1, t0, t1], [b0, b1, t1], [b0, t1, t0]]);
        }
        let mut mesh_shape = Shape::new(ShapeKind::Mesh, vec![]);
        mesh_shape.mesh = Some(std::sync::Arc::new(MeshData::new(v, t).unwrap()));
        let m = shell_inertia(&mesh_shape).unwrap();
        let c = shell_inertia(&Shape::new(ShapeKind::Cylinder, vec![h, r])).unwrap();
        // the polygon's perimeter and radius of gyration are within (π/n)² of the circle's
        assert!((m.area - c.area).abs() / c.area < 1e-4, "{} {}", m.area, c.area);
        for k in 0..3 {
            assert!((m.tensor[k][k] - c.tensor[k][k]).abs() / c.tensor[k][k] < 1e-3);
            assert!(m.com[k].abs() < 1e-12);
        }
    }

    #[test]
    fn closed_forms() {
        // sphere: 2/3 m r²; box a=0.1, m=0.2 (RAI: 0.00056); capsule of length 0 is a sphere
        let s = Inertia::default_for(1.0, Some(&Shape::new(ShapeKind::Sphere, vec![0.05])));
        assert!(close(s.tensor[0][0], 2.0 / 3.0 * 0.0025));
        let b = Inertia::default_for(0.2, Some(&Shape::new(ShapeKind::Box, vec![0.1, 0.1, 0.1])));
        assert!(close(b.tensor[1][1], 0.2 * 5.0 * 0.01 / 18.0));
        let c = shell_inertia(&Shape::new(ShapeKind::Capsule, vec![0.0, 0.05])).unwrap();
        assert!(close(c.tensor[0][0], 2.0 / 3.0 * 0.0025) && close(c.tensor[2][2], 2.0 / 3.0 * 0.0025));
        assert!(close(c.area, 4.0 * std::f64::consts::PI * 0.0025));
        // a long capsule tends to a thin-walled tube: I_zz = r², I_xx = r²/2 + L²/12
        let t = shell_inertia(&Shape::new(ShapeKind::Capsule, vec![100.0, 0.01])).unwrap();
        assert!((t.tensor[2][2] - 1e-4).abs() / 1e-4 < 1e-3);
        assert!((t.tensor[0][0] - 1e4 / 12.0).abs() / (1e4 / 12.0) < 1e-3);
        let none = Inertia::default_for(2.0, Some(&Shape::new(ShapeKind::Marker, vec![0.1])));
        assert!(close(none.tensor[0][0], 2e-4));
    }
}
