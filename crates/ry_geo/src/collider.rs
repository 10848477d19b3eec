//! Collision geometry of one shape: a convex core plus a radius ("swept sphere").

use crate::error::GeoError;
use crate::mesh::{distinct_points, hull_of, Mesh};
use crate::shape::{check_size, ShapeKind};
use nalgebra::{Point3, Vector3};
use parry3d_f64::shape::SupportMap;

/// Hulls with more vertices than this answer support queries by hill climbing on the hull's
/// vertex graph instead of scanning every vertex.
const HILL_CLIMB_MIN_VERTICES: usize = 48;

/// The convex core of a collider, in the shape's local frame.
#[derive(Debug, Clone)]
pub(crate) enum Core {
    /// The origin.
    Point,
    /// The segment from `(0, 0, -half_length)` to `(0, 0, half_length)`, `half_length > 0`.
    Segment { half_length: f64 },
    /// The box `[-half, half]`; a zero component makes it flat (quads).
    Cuboid { half: Vector3<f64> },
    /// The cylinder along z with `|z| <= half_height`, radius `radius`.
    Cylinder { half_height: f64, radius: f64 },
    /// The Minkowski sum of the box `[-half, half]` and the ellipsoid with semi-axes `radii`.
    BoxEllipsoid { half: Vector3<f64>, radii: Vector3<f64> },
    /// The convex hull of a point set.
    Hull(Hull),
}

/// Vertices of a convex hull, with the vertex graph used for fast support queries.
#[derive(Debug, Clone)]
pub(crate) struct Hull {
    pub(crate) points: Vec<Point3<f64>>,
    /// CSR adjacency (`neighbours[offsets[i]..offsets[i + 1]]`); empty when hill climbing is off.
    offsets: Vec<u32>,
    neighbours: Vec<u32>,
    /// Vertices extreme along -x, +x, -y, +y, -z, +z: hill climbing starts from the best of them.
    extremes: [u32; 6],
}

impl Hull {
    fn new(points: &[Point3<f64>]) -> Self {
        let distinct = distinct_points(points);
        let (points, triangles) = match hull_of(&distinct) {
            Some(hull) => (hull.vertices, hull.triangles),
            None => (distinct, Vec::new()),
        };
        let mut extremes = [0u32; 6];
        for (axis, pair) in extremes.chunks_exact_mut(2).enumerate() {
            let key = |p: &Point3<f64>| p.coords.get(axis).copied().unwrap_or_default();
            if let [lo, hi] = pair {
                *lo = arg_best(&points, |p| -key(p));
                *hi = arg_best(&points, key);
            }
        }
        let (offsets, neighbours) = if points.len() >= HILL_CLIMB_MIN_VERTICES && !triangles.is_empty() {
            adjacency(points.len(), &triangles)
        } else {
            (Vec::new(), Vec::new())
        };
        Self {
            points,
            offsets,
            neighbours,
            extremes,
        }
    }

    fn support(&self, dir: &Vector3<f64>) -> Point3<f64> {
        let score = |i: u32| {
            self.points
                .get(i as usize)
                .map_or(f64::NEG_INFINITY, |p| p.coords.dot(dir))
        };
        let best = if self.offsets.is_empty() {
            arg_best(&self.points, |p| p.coords.dot(dir))
        } else {
            let mut current =
                self.extremes
                    .iter()
                    .copied()
                    .fold(0u32, |a, b| if score(b) > score(a) { b } else { a });
            let mut current_score = score(current);
            // A vertex of a convex polytope no neighbour of which is strictly better maximizes
            // every linear function; the strict test also guarantees termination.
            loop {
                let start = self.offsets.get(current as usize).copied().unwrap_or(0) as usize;
                let end = self.offsets.get(current as usize + 1).copied().unwrap_or(0) as usize;
                let mut improved = false;
                for &n in self.neighbours.get(start..end).unwrap_or_default() {
                    let s = score(n);
                    if s > current_score {
                        current = n;
                        current_score = s;
                        improved = true;
                    }
                }
                if !improved {
                    break;
                }
            }
            current
        };
        self.points
            .get(best as usize)
            .copied()
            .unwrap_or_else(Point3::origin)
    }
}

/// Index of the point with the largest `key` (the first one on ties; 0 for an empty slice).
fn arg_best(points: &[Point3<f64>], key: impl Fn(&Point3<f64>) -> f64) -> u32 {
    let mut best = 0usize;
    let mut best_key = f64::NEG_INFINITY;
    for (i, p) in points.iter().enumerate() {
        let k = key(p);
        if k > best_key {
            best = i;
            best_key = k;
        }
    }
    u32::try_from(best).unwrap_or(0)
}

fn adjacency(n: usize, triangles: &[[u32; 3]]) -> (Vec<u32>, Vec<u32>) {
    let mut lists: Vec<Vec<u32>> = vec![Vec::new(); n];
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if let Some(list) = lists.get_mut(a as usize) {
                list.push(b);
            }
            if let Some(list) = lists.get_mut(b as usize) {
                list.push(a);
            }
        }
    }
    let mut offsets = Vec::with_capacity(n + 1);
    let mut neighbours = Vec::new();
    offsets.push(0);
    for mut list in lists {
        list.sort_unstable();
        list.dedup();
        neighbours.extend_from_slice(&list);
        offsets.push(u32::try_from(neighbours.len()).unwrap_or(u32::MAX));
    }
    (offsets, neighbours)
}

impl SupportMap for Core {
    fn local_support_point(&self, dir: &Vector3<f64>) -> Point3<f64> {
        match self {
            Self::Point => Point3::origin(),
            Self::Segment { half_length } => Point3::new(0.0, 0.0, half_length.copysign(dir.z)),
            Self::Cuboid { half } => Point3::from(cuboid_support(half, dir)),
            Self::Cylinder { half_height, radius } => {
                let xy = dir.xy();
                let norm = xy.norm();
                let rim = if norm > 0.0 {
                    xy * (*radius / norm)
                } else {
                    xy * 0.0
                };
                Point3::new(rim.x, rim.y, half_height.copysign(dir.z))
            }
            Self::BoxEllipsoid { half, radii } => {
                let scaled = radii.component_mul(dir);
                let norm = scaled.norm();
                let ellipsoid = if norm > 0.0 {
                    radii.component_mul(&scaled) / norm
                } else {
                    Vector3::zeros()
                };
                Point3::from(cuboid_support(half, dir) + ellipsoid)
            }
            Self::Hull(hull) => hull.support(dir),
        }
    }
}

fn cuboid_support(half: &Vector3<f64>, dir: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        half.x.copysign(dir.x),
        half.y.copysign(dir.y),
        half.z.copysign(dir.z),
    )
}

/// The collision geometry of one shape: a convex core (in the shape's frame) inflated by a
/// radius. Build it once per shape; queries ([`crate::pair_distance`]) only read it.
///
/// | kind | core | radius |
/// |---|---|---|
/// | sphere `[r]` | point | r |
/// | capsule `[L, r]` | segment z ∈ [−L/2, L/2] (a point if L = 0) | r |
/// | box `[sx, sy, sz]` | cuboid ±s/2 | 0 |
/// | ssBox `[sx, sy, sz, r]` | cuboid ±(s − 2r)/2 | r |
/// | cylinder `[h, r]` | exact cylinder, z ∈ ±h/2 | 0 |
/// | ssCylinder `[h, R, r]` | cylinder (h − 2r, R − r) | r |
/// | ssBoxElip `[sx, sy, sz, ex, ey, ez, r]` | cuboid ±(s − 2r)/2 ⊕ ellipsoid with semi-axes e | r |
/// | quad `[w, h]` | flat rectangle ±w/2 × ±h/2 | 0 |
/// | mesh, pointCloud | convex hull of the mesh vertices | 0 |
/// | ssCvx `[r]` | convex hull of the mesh (core) vertices | r |
/// | marker, camera | point | 0 |
#[derive(Debug, Clone)]
pub struct Collider {
    kind: ShapeKind,
    pub(crate) core: Core,
    pub(crate) radius: f64,
    /// Bounding box of the core alone, in the shape's frame.
    core_min: Point3<f64>,
    core_max: Point3<f64>,
}

impl Collider {
    /// Builds the collision geometry of a shape.
    ///
    /// `mesh` is needed by mesh, pointCloud and ssCvx (for ssCvx, the `core` points) and
    /// ignored by the other kinds.
    ///
    /// # Errors
    /// [`GeoError::WrongSize`] / [`GeoError::InvalidSize`] as [`check_size`];
    /// [`GeoError::MissingMesh`] / [`GeoError::EmptyMesh`] for a hull kind without vertices;
    /// [`GeoError::InvalidMesh`] for a non-finite vertex; [`GeoError::UnsupportedShape`] for sdf.
    ///
    /// # Example
    /// ```
    /// use ry_geo::{Collider, ShapeKind};
    /// let c = Collider::new(ShapeKind::SsBox, &[0.4, 0.2, 0.1, 0.02], None)?;
    /// assert_eq!(c.radius(), 0.02);
    /// let (lo, hi) = c.local_aabb();
    /// assert!((hi.x - 0.2).abs() < 1e-15 && (lo.z + 0.05).abs() < 1e-15);
    /// # Ok::<(), ry_geo::GeoError>(())
    /// ```
    pub fn new(kind: ShapeKind, size: &[f64], mesh: Option<&Mesh>) -> Result<Self, GeoError> {
        check_size(kind, size)?;
        let at = |i: usize| size.get(i).copied().unwrap_or_default();
        let (core, radius) = match kind {
            ShapeKind::Sphere => (Core::Point, at(0)),
            ShapeKind::Capsule => (segment_or_point(at(0) / 2.0), at(1)),
            ShapeKind::Box => (
                Core::Cuboid {
                    half: Vector3::new(at(0), at(1), at(2)) / 2.0,
                },
                0.0,
            ),
            ShapeKind::SsBox => {
                let r = at(3);
                (
                    Core::Cuboid {
                        half: Vector3::new(at(0), at(1), at(2)).add_scalar(-2.0 * r) / 2.0,
                    },
                    r,
                )
            }
            ShapeKind::Cylinder => (cylinder(at(0) / 2.0, at(1)), 0.0),
            ShapeKind::SsCylinder => {
                let r = at(2);
                (cylinder(at(0) / 2.0 - r, at(1) - r), r)
            }
            ShapeKind::SsBoxElip => {
                let r = at(6);
                let half = Vector3::new(at(0), at(1), at(2)).add_scalar(-2.0 * r) / 2.0;
                (
                    Core::BoxEllipsoid {
                        half,
                        radii: Vector3::new(at(3), at(4), at(5)),
                    },
                    r,
                )
            }
            ShapeKind::Quad => (
                Core::Cuboid {
                    half: Vector3::new(at(0) / 2.0, at(1) / 2.0, 0.0),
                },
                0.0,
            ),
            ShapeKind::Marker | ShapeKind::Camera => (Core::Point, 0.0),
            ShapeKind::Mesh | ShapeKind::PointCloud => (hull_core(kind, mesh)?, 0.0),
            ShapeKind::SsCvx => (hull_core(kind, mesh)?, at(0)),
            ShapeKind::Sdf | ShapeKind::Tensor | ShapeKind::Lines => {
                return Err(GeoError::UnsupportedShape { kind })
            }
        };
        Ok(Self::from_core(kind, core, radius))
    }

    /// The collision geometry of a frame without a shape (or a marker): its origin.
    #[must_use]
    pub fn point() -> Self {
        Self::from_core(ShapeKind::Marker, Core::Point, 0.0)
    }

    fn from_core(kind: ShapeKind, core: Core, radius: f64) -> Self {
        let (core_min, core_max) = core_aabb(&core);
        Self {
            kind,
            core,
            radius,
            core_min,
            core_max,
        }
    }

    /// The shape type this collider was built for ([`Collider::point`] reports `Marker`).
    #[must_use]
    pub fn kind(&self) -> ShapeKind {
        self.kind
    }

    /// The radius by which the core is inflated.
    #[must_use]
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The bounding box `(min, max)` of the core alone, in the shape's frame.
    #[must_use]
    pub fn core_aabb(&self) -> (Point3<f64>, Point3<f64>) {
        (self.core_min, self.core_max)
    }

    /// The bounding box `(min, max)` of the inflated shape (core ± radius), in the shape's frame.
    #[must_use]
    pub fn local_aabb(&self) -> (Point3<f64>, Point3<f64>) {
        (
            self.core_min.map(|c| c - self.radius),
            self.core_max.map(|c| c + self.radius),
        )
    }

    /// The point of the inflated shape farthest along `dir` (local frame; `dir` need not be
    /// unit). For a zero `dir` it returns a point of the core.
    #[must_use]
    pub fn local_support_point(&self, dir: &Vector3<f64>) -> Point3<f64> {
        let core = self.core.local_support_point(dir);
        match dir.try_normalize(0.0) {
            Some(n) => core + n * self.radius,
            None => core,
        }
    }

    /// The vertices of the convex core, for cores that are point sets (mesh, pointCloud,
    /// ssCvx), else `None`.
    #[must_use]
    pub fn core_vertices(&self) -> Option<&[Point3<f64>]> {
        match &self.core {
            Core::Hull(h) => Some(&h.points),
            _ => None,
        }
    }
}

fn segment_or_point(half_length: f64) -> Core {
    if half_length > 0.0 {
        Core::Segment { half_length }
    } else {
        Core::Point
    }
}

fn cylinder(half_height: f64, radius: f64) -> Core {
    match (half_height > 0.0, radius > 0.0) {
        (_, true) => Core::Cylinder {
            half_height: half_height.max(0.0),
            radius,
        },
        (true, false) => Core::Segment {
            half_length: half_height,
        },
        (false, false) => Core::Point,
    }
}

fn hull_core(kind: ShapeKind, mesh: Option<&Mesh>) -> Result<Core, GeoError> {
    let mesh = mesh.ok_or(GeoError::MissingMesh { kind })?;
    if mesh.vertices.is_empty() {
        return Err(GeoError::EmptyMesh { kind });
    }
    if let Some(i) = mesh
        .vertices
        .iter()
        .position(|v| !v.coords.iter().all(|c| c.is_finite()))
    {
        return Err(GeoError::InvalidMesh {
            reason: format!("vertex {i} has a non-finite coordinate"),
        });
    }
    Ok(Core::Hull(Hull::new(&mesh.vertices)))
}

fn core_aabb(core: &Core) -> (Point3<f64>, Point3<f64>) {
    let half = match core {
        Core::Point => Vector3::zeros(),
        Core::Segment { half_length } => Vector3::new(0.0, 0.0, *half_length),
        Core::Cuboid { half } => *half,
        Core::Cylinder { half_height, radius } => Vector3::new(*radius, *radius, *half_height),
        Core::BoxEllipsoid { half, radii } => half + radii,
        Core::Hull(h) => {
            let first = h.points.first().copied().unwrap_or_else(Point3::origin);
            return h
                .points
                .iter()
                .fold((first, first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        }
    };
    (Point3::from(-half), Point3::from(half))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere_mesh(n_lat: usize, n_lon: usize) -> Mesh {
        let mut vertices = Vec::new();
        for i in 0..=n_lat {
            let theta = std::f64::consts::PI * i as f64 / n_lat as f64;
            for j in 0..n_lon {
                let phi = 2.0 * std::f64::consts::PI * j as f64 / n_lon as f64;
                vertices.push(Point3::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                ));
            }
        }
        Mesh {
            vertices,
            triangles: Vec::new(),
            colors: None,
        }
    }

    #[test]
    fn hill_climbing_matches_brute_force() {
        let c = Collider::new(ShapeKind::Mesh, &[], Some(&sphere_mesh(12, 16))).unwrap();
        let Core::Hull(hull) = &c.core else {
            panic!("expected a hull core")
        };
        assert!(
            !hull.offsets.is_empty(),
            "the test mesh must be large enough to hill-climb"
        );
        let mut rng = ry_rand::SplitMix64::new(12345);
        let mut next = || rng.uniform(-0.5, 0.5);
        for _ in 0..500 {
            let d = Vector3::new(next(), next(), next());
            let fast = hull.support(&d).coords.dot(&d);
            let brute = hull
                .points
                .iter()
                .map(|p| p.coords.dot(&d))
                .fold(f64::NEG_INFINITY, f64::max);
            assert!((fast - brute).abs() < 1e-12, "{fast} vs {brute}");
        }
    }

    #[test]
    fn degenerate_kinds_collapse() {
        assert!(matches!(
            Collider::new(ShapeKind::Capsule, &[0.0, 0.1], None).unwrap().core,
            Core::Point
        ));
        assert!(matches!(
            Collider::new(ShapeKind::SsCylinder, &[0.2, 0.05, 0.05], None)
                .unwrap()
                .core,
            Core::Segment { .. }
        ));
    }
}
