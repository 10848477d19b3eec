//! Shapes attached to frames (RAI's `ST`), their `size` conventions, and inertias.

use std::path::PathBuf;

/// RAI's shape types with the integer values of `ry.ST`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShapeType {
    /// Axis-aligned box, `size = [sx, sy, sz]` (full edge lengths).
    Box,
    /// `size = [r]`.
    Sphere,
    /// Along local z, `size = [length, radius]`.
    Capsule,
    /// A triangle mesh from a file or `setMesh`.
    Mesh,
    /// Along local z, `size = [height, radius]`.
    Cylinder,
    /// Axes for display, `size = [length]`.
    Marker,
    /// Points.
    PointCloud,
    /// Convex hull of a mesh or `core` inflated by `size = [r]`.
    SsCvx,
    /// Rounded box `size = [sx, sy, sz, r]`.
    SsBox,
    /// Rounded cylinder `size = [h, R, r]`.
    SsCylinder,
    /// Box ⊕ ellipsoid, `size = [sx, sy, sz, ex, ey, ez, r]`.
    SsBoxElip,
    /// Rectangle in the local xy plane, `size = [w, h]`.
    Quad,
    /// A camera (display only).
    Camera,
    /// Signed distance field.
    Sdf,
}

impl ShapeType {
    /// Every type, in `ry.ST` order.
    pub const ALL: [ShapeType; 14] = [
        ShapeType::Box,
        ShapeType::Sphere,
        ShapeType::Capsule,
        ShapeType::Mesh,
        ShapeType::Cylinder,
        ShapeType::Marker,
        ShapeType::PointCloud,
        ShapeType::SsCvx,
        ShapeType::SsBox,
        ShapeType::SsCylinder,
        ShapeType::SsBoxElip,
        ShapeType::Quad,
        ShapeType::Camera,
        ShapeType::Sdf,
    ];

    /// The name written in `.g` files and shown by `ry.ST`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ShapeType::Box => "box",
            ShapeType::Sphere => "sphere",
            ShapeType::Capsule => "capsule",
            ShapeType::Mesh => "mesh",
            ShapeType::Cylinder => "cylinder",
            ShapeType::Marker => "marker",
            ShapeType::PointCloud => "pointCloud",
            ShapeType::SsCvx => "ssCvx",
            ShapeType::SsBox => "ssBox",
            ShapeType::SsCylinder => "ssCylinder",
            ShapeType::SsBoxElip => "ssBoxElip",
            ShapeType::Quad => "quad",
            ShapeType::Camera => "camera",
            ShapeType::Sdf => "sdf",
        }
    }

    /// The `ry.ST` integer.
    #[must_use]
    pub fn rai_value(self) -> i32 {
        match self {
            ShapeType::Box => 0,
            ShapeType::Sphere => 1,
            ShapeType::Capsule => 2,
            ShapeType::Mesh => 3,
            ShapeType::Cylinder => 4,
            ShapeType::Marker => 5,
            ShapeType::PointCloud => 6,
            ShapeType::SsCvx => 7,
            ShapeType::SsBox => 8,
            ShapeType::SsCylinder => 9,
            ShapeType::SsBoxElip => 10,
            ShapeType::Quad => 11,
            ShapeType::Camera => 12,
            ShapeType::Sdf => 13,
        }
    }

    /// The type of a `ry.ST` integer.
    #[must_use]
    pub fn from_rai_value(v: i32) -> Option<ShapeType> {
        ShapeType::ALL.into_iter().find(|t| t.rai_value() == v)
    }

    /// The type of a `.g` name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<ShapeType> {
        ShapeType::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The number of `size` entries this type requires, if fixed.
    #[must_use]
    pub fn required_size_len(self) -> Option<usize> {
        match self {
            ShapeType::Sphere | ShapeType::SsCvx => Some(1),
            ShapeType::Capsule | ShapeType::Cylinder | ShapeType::Quad => Some(2),
            ShapeType::Box | ShapeType::SsCylinder => Some(3),
            ShapeType::SsBox => Some(4),
            ShapeType::SsBoxElip => Some(7),
            _ => None,
        }
    }

    /// Checks `size` against the type: its length, and for rounded shapes that the radius
    /// fits (RAI's convention: every extent larger than twice the corner radius).
    ///
    /// # Errors
    /// A message saying what was expected and what was given.
    pub fn check_size(self, size: &[f64]) -> Result<(), String> {
        if let Some(n) = self.required_size_len() {
            if size.len() != n {
                return Err(format!(
                    "wrong size attribute for shape {}: expected {n} numbers, given {}",
                    self.name(),
                    size.len()
                ));
            }
        }
        if let Some((i, v)) = size.iter().enumerate().find(|(_, v)| !v.is_finite() || **v < 0.0) {
            return Err(format!("size[{i}] = {v} of shape {} must be a finite non-negative number", self.name()));
        }
        match self {
            ShapeType::SsBox => {
                let r = size[3];
                if let Some(i) = (0..3).find(|&i| size[i] < 2.0 * r) {
                    return Err(format!(
                        "ssBox size[{i}] = {} must be at least twice the corner radius {r}",
                        size[i]
                    ));
                }
            }
            ShapeType::SsCylinder => {
                let r = size[2];
                if size[0] < 2.0 * r || size[1] < r {
                    return Err(format!("ssCylinder [h, R, r] = {size:?} needs h ≥ 2r and R ≥ r"));
                }
            }
            _ => {}
        }
        Ok(())
    }
}

/// A triangle mesh in frame coordinates.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshData {
    /// Vertex positions.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// Per-vertex colors, if the file had them.
    pub colors: Option<Vec<[f32; 3]>>,
}

/// A shape on a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// The type.
    pub kind: ShapeType,
    /// Type-dependent sizes (see [`ShapeType`]).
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
    pub fn new(kind: ShapeType, size: Vec<f64>) -> Shape {
        Shape { kind, size, color: None, contact: 0, mesh: None, mesh_file: None, core: None }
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
            Some(s) if s.kind == ShapeType::Sphere && !s.size.is_empty() => {
                let i = 2.0 / 3.0 * mass * s.size[0] * s.size[0];
                diag(i, i, i)
            }
            Some(s) if matches!(s.kind, ShapeType::Box | ShapeType::SsBox) && s.size.len() >= 3 => {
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
        Inertia { mass, com: [0.0; 3], tensor }
    }
}
