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
    /// the shape's surface, or 1e-4·m·I without a shape.
    #[must_use]
    pub fn default_for(mass: f64, shape: Option<&Shape>) -> Inertia {
        let diag = |a: f64, b: f64, c: f64| [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
        let tensor = match shape {
            Some(s) if s.kind == ShapeKind::Sphere && !s.size.is_empty() => {
                let i = 2.0 / 3.0 * mass * s.size[0] * s.size[0];
                diag(i, i, i)
            }
            Some(s) if matches!(s.kind, ShapeKind::Box | ShapeKind::SsBox) && s.size.len() >= 3 => {
                // Thin shell of a box: each face's mass proportional to its area.
                let (a, b, c) = (s.size[0], s.size[1], s.size[2]);
                let area = 2.0 * (a * b + b * c + a * c);
                let shell = |x: f64, y: f64, z: f64| {
                    // Inertia about the axis along x of the faces.
                    let m_yz = mass * (y * z) / area; // two faces normal to x
                    let m_xz = mass * (x * z) / area; // two faces normal to y
                    let m_xy = mass * (x * y) / area; // two faces normal to z
                    2.0 * m_yz * (y * y + z * z) / 12.0
                        + 2.0 * m_xz * (z * z / 12.0 + y * y / 4.0)
                        + 2.0 * m_xy * (y * y / 12.0 + z * z / 4.0)
                };
                diag(shell(a, b, c), shell(b, c, a), shell(c, a, b))
            }
            _ => {
                let i = 1e-4 * mass;
                diag(i, i, i)
            }
        };
        Inertia {
            mass,
            com: [0.0; 3],
            tensor,
        }
    }
}
