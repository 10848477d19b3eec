//! Shape types (RAI's `ST` enum) and the rules for their `size` attribute.

use crate::error::GeoError;
use std::fmt;

/// A shape type, mirroring RAI's `ST` enum (Python `ry.ST`) with the same integer values.
///
/// RAI's `ST.none` (−1) is not a variant: a frame without a shape holds `Option::<ShapeKind>::None`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShapeKind {
    /// `box` (0): `size = [sx, sy, sz]`, full edge lengths.
    Box,
    /// `sphere` (1): `size = [r]`.
    Sphere,
    /// `capsule` (2): `size = [L, r]`, the segment along local z plus radius.
    Capsule,
    /// `mesh` (3): the given mesh; `size` is ignored.
    Mesh,
    /// `cylinder` (4): `size = [h, r]`, along local z.
    Cylinder,
    /// `marker` (5): a display-only frame marker; a point for collisions.
    Marker,
    /// `pointCloud` (6): a set of points; their convex hull for collisions.
    PointCloud,
    /// `ssCvx` (7): `size = [r]`, the convex hull of the mesh (or core) points inflated by r.
    SsCvx,
    /// `ssBox` (8): `size = [sx, sy, sz, r]`, outer extents, edges rounded with radius r.
    SsBox,
    /// `ssCylinder` (9): `size = [h, R, r]`, outer height and radius, rounded with radius r.
    SsCylinder,
    /// `ssBoxElip` (10): `size = [sx, sy, sz, ex, ey, ez, r]`.
    SsBoxElip,
    /// `quad` (11): `size = [w, h]`, a rectangle in the local xy plane.
    Quad,
    /// `camera` (12): display only; a point for collisions.
    Camera,
    /// `sdf` (13): a signed distance field read from a file; no collision core here.
    Sdf,
    /// `tensor` (14): a 3-D grid of values shown as a density volume in the box
    /// `size = [sx, sy, sz]`; display only (no collision core).
    Tensor,
    /// `lines` (15): line segments, vertex pairs (2i, 2i+1) of the mesh; display only.
    Lines,
}

impl ShapeKind {
    /// Every variant in the order of their integer values.
    pub const ALL: [ShapeKind; 16] = [
        Self::Box,
        Self::Sphere,
        Self::Capsule,
        Self::Mesh,
        Self::Cylinder,
        Self::Marker,
        Self::PointCloud,
        Self::SsCvx,
        Self::SsBox,
        Self::SsCylinder,
        Self::SsBoxElip,
        Self::Quad,
        Self::Camera,
        Self::Sdf,
        Self::Tensor,
        Self::Lines,
    ];

    /// RAI's integer value of the type (`ry.ST.box` = 0, …, `ry.ST.sdf` = 13; tensor 14 and
    /// lines 15, which `ry.ST` does not name).
    #[must_use]
    pub fn value(self) -> i32 {
        match self {
            Self::Box => 0,
            Self::Sphere => 1,
            Self::Capsule => 2,
            Self::Mesh => 3,
            Self::Cylinder => 4,
            Self::Marker => 5,
            Self::PointCloud => 6,
            Self::SsCvx => 7,
            Self::SsBox => 8,
            Self::SsCylinder => 9,
            Self::SsBoxElip => 10,
            Self::Quad => 11,
            Self::Camera => 12,
            Self::Sdf => 13,
            Self::Tensor => 14,
            Self::Lines => 15,
        }
    }

    /// RAI's name of the type, as written in `.g` files and in `ry.ST` (`"ssBox"`, `"pointCloud"`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Box => "box",
            Self::Sphere => "sphere",
            Self::Capsule => "capsule",
            Self::Mesh => "mesh",
            Self::Cylinder => "cylinder",
            Self::Marker => "marker",
            Self::PointCloud => "pointCloud",
            Self::SsCvx => "ssCvx",
            Self::SsBox => "ssBox",
            Self::SsCylinder => "ssCylinder",
            Self::SsBoxElip => "ssBoxElip",
            Self::Quad => "quad",
            Self::Camera => "camera",
            Self::Sdf => "sdf",
            Self::Tensor => "tensor",
            Self::Lines => "lines",
        }
    }

    /// The type of a name as returned by [`ShapeKind::name`] (exact spelling).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// How many numbers `size` must hold, or `None` when any length is accepted.
    #[must_use]
    pub fn size_len(self) -> Option<usize> {
        match self {
            Self::Sphere | Self::SsCvx => Some(1),
            Self::Capsule | Self::Cylinder | Self::Quad => Some(2),
            Self::Box | Self::SsCylinder => Some(3),
            Self::SsBox => Some(4),
            Self::SsBoxElip => Some(7),
            Self::Mesh
            | Self::Marker
            | Self::PointCloud
            | Self::Camera
            | Self::Sdf
            | Self::Tensor
            | Self::Lines => None,
        }
    }
}

/// The type of RAI's integer value; the value itself for −1 (`ST.none`) and values that
/// name no type.
///
/// ```
/// use ry_geo::ShapeKind;
/// assert_eq!(ShapeKind::try_from(8), Ok(ShapeKind::SsBox));
/// assert_eq!(ShapeKind::try_from(-1), Err(-1));
/// ```
impl TryFrom<i32> for ShapeKind {
    type Error = i32;

    fn try_from(value: i32) -> Result<ShapeKind, i32> {
        ShapeKind::ALL
            .into_iter()
            .find(|k| k.value() == value)
            .ok_or(value)
    }
}

impl fmt::Display for ShapeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Checks a `size` attribute against the rules of its shape type.
///
/// # Behavior
/// Types with a fixed size length (sphere 1, capsule/cylinder/quad 2, box/ssCylinder 3,
/// ssBox 4, ssBoxElip 7, ssCvx 1) must get exactly that many numbers, all finite and ≥ 0.
/// The rounded types need a non-negative core: ssBox needs `s_i > 2r` (RAI's rule),
/// ssCylinder `h ≥ 2r` and `R ≥ r`, ssBoxElip `s_i ≥ 2r`. Marker, mesh, pointCloud,
/// camera and sdf accept any size.
///
/// # Errors
/// [`GeoError::WrongSize`] for a wrong length, [`GeoError::InvalidSize`] for impossible values.
///
/// # Example
/// ```
/// use ry_geo::{check_size, ShapeKind};
/// assert!(check_size(ShapeKind::SsBox, &[0.4, 0.2, 0.1, 0.02]).is_ok());
/// assert!(check_size(ShapeKind::SsBox, &[0.4, 0.2, 0.04, 0.02]).is_err());
/// assert!(check_size(ShapeKind::Box, &[0.4, 0.2]).is_err());
/// ```
pub fn check_size(kind: ShapeKind, size: &[f64]) -> Result<(), GeoError> {
    let Some(expected) = kind.size_len() else {
        return Ok(());
    };
    if size.len() != expected {
        return Err(GeoError::WrongSize {
            kind,
            expected,
            given: size.len(),
        });
    }
    let invalid = |reason: &str| GeoError::InvalidSize {
        kind,
        size: size.to_vec(),
        reason: reason.to_owned(),
    };
    if size.iter().any(|s| !s.is_finite()) {
        return Err(invalid("all sizes must be finite"));
    }
    if size.iter().any(|&s| s < 0.0) {
        return Err(invalid("sizes must not be negative"));
    }
    match (kind, size) {
        (ShapeKind::SsBox, &[sx, sy, sz, r]) if [sx, sy, sz].iter().any(|&s| s <= 2.0 * r) => {
            Err(invalid("ssBox needs every side s_i > 2r"))
        }
        (ShapeKind::SsCylinder, &[h, big_r, r]) if h < 2.0 * r || big_r < r => {
            Err(invalid("ssCylinder [h, R, r] needs h >= 2r and R >= r"))
        }
        (ShapeKind::SsBoxElip, &[sx, sy, sz, _, _, _, r]) if [sx, sy, sz].iter().any(|&s| s < 2.0 * r) => {
            Err(invalid("ssBoxElip needs every side s_i >= 2r"))
        }
        _ => Ok(()),
    }
}
