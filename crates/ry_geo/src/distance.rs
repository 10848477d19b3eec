//! Signed distance, witness points and normal between two colliders.
//!
//! Every collider is a convex core ⊕ a ball of radius r, so
//! `d(A, B) = d_core(A, B) − r_A − r_B`, where `d_core` is the signed distance of the cores
//! (negative: minus the penetration depth). The core distance is computed
//!
//! - in closed form for point–point, point–segment, segment–segment, point–cuboid and
//!   point–cylinder (spheres, capsules, markers against boxes and cylinders: the common
//!   robot-model pairs, and the degenerate ones GJK/EPA handle badly);
//! - otherwise with parry's GJK (separated) and EPA (penetrating) on the cores' support
//!   maps. An EPA answer is certified by the support gap along its normal; when EPA fails
//!   or is inconsistent (flat or degenerate cores), the signed distance is found directly as
//!   `max_n gap(n)`, the separating-axis form of the signed distance of convex sets.

use crate::collider::{Collider, Core};
use nalgebra::{Isometry3, Point3, Unit, Vector3};
use parry3d_f64::query::epa::EPA;
use parry3d_f64::query::gjk::{self, CSOPoint, GJKResult, VoronoiSimplex};
use parry3d_f64::shape::SupportMap;
use std::cell::RefCell;

/// Core distances at or below this (metres) have no meaningful direction; a fixed,
/// documented normal is used instead.
const DIRECTIONLESS: f64 = 1e-12;

/// Distance, witness points and normal of a pair of colliders (world frame).
///
/// Invariants: `normal` is a unit vector from B towards A; `p1 − p2 = distance · normal`
/// (up to solver tolerance); `p1` lies on A's inflated surface, `p2` on B's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairDistance {
    /// Signed distance: > 0 separated, 0 touching, < 0 penetrating (minus the depth).
    pub distance: f64,
    /// Witness point on A's inflated surface.
    pub p1: Point3<f64>,
    /// Witness point on B's inflated surface.
    pub p2: Point3<f64>,
    /// Unit normal pointing from B towards A: for separated pairs `(p1 − p2)/|p1 − p2|` of
    /// the cores, for penetrating pairs the direction in which A must move to separate.
    pub normal: Vector3<f64>,
}

impl PairDistance {
    /// The same result seen from the other side: witness points swapped, normal negated.
    #[must_use]
    pub fn flipped(&self) -> Self {
        Self {
            distance: self.distance,
            p1: self.p2,
            p2: self.p1,
            normal: -self.normal,
        }
    }

    /// `p1 − p2` (RAI's `pairCollision_vector`), equal to `distance · normal`.
    #[must_use]
    pub fn vector(&self) -> Vector3<f64> {
        self.p1 - self.p2
    }

    fn nan() -> Self {
        let p = Point3::new(f64::NAN, f64::NAN, f64::NAN);
        Self {
            distance: f64::NAN,
            p1: p,
            p2: p,
            normal: Vector3::new(f64::NAN, f64::NAN, f64::NAN),
        }
    }

    fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        Self {
            distance: self.distance,
            p1: pose * self.p1,
            p2: pose * self.p2,
            normal: pose.rotation * self.normal,
        }
    }

    fn is_finite(&self) -> bool {
        self.distance.is_finite()
            && self
                .p1
                .coords
                .iter()
                .chain(self.p2.coords.iter())
                .all(|c| c.is_finite())
            && (self.normal.norm() - 1.0).abs() < 1e-6
    }
}

/// Signed distance between two colliders at the given world poses.
///
/// # Behavior
/// Returns `d = d_core − r_A − r_B` with witness points on the inflated surfaces
/// (`p1 = c1 − r_A n`, `p2 = c2 + r_B n` from the core witnesses `c1`, `c2`) and the unit
/// normal `n` from B towards A. Coincident point cores (two spheres at the same centre) give
/// `d = −(r_A + r_B)` and `n = +z` of the world; a point on a segment core takes the
/// segment's local x axis, crossing segments their common perpendicular. Swapping A and B
/// swaps `p1`/`p2` and negates `n`. Non-finite poses give an all-NaN result.
///
/// # Performance
/// No heap allocation except inside parry's EPA on penetrating non-closed-form pairs (its
/// buffers are kept per thread and reused).
///
/// # Example
/// ```
/// use nalgebra::Isometry3;
/// use ry_geo::{pair_distance, Collider, ShapeKind};
/// let sphere = Collider::new(ShapeKind::Sphere, &[0.05], None)?;
/// let table = Collider::new(ShapeKind::SsBox, &[0.4, 0.2, 0.1, 0.02], None)?;
/// let d = pair_distance(&sphere, &Isometry3::translation(0.3, 0.0, 0.0), &table, &Isometry3::identity());
/// assert!((d.distance - 0.05).abs() < 1e-12);
/// assert!((d.p1.x - 0.25).abs() < 1e-12 && (d.p2.x - 0.2).abs() < 1e-12);
/// assert!((d.normal.x - 1.0).abs() < 1e-12);
/// # Ok::<(), ry_geo::GeoError>(())
/// ```
#[must_use]
pub fn pair_distance(
    a: &Collider,
    pose_a: &Isometry3<f64>,
    b: &Collider,
    pose_b: &Isometry3<f64>,
) -> PairDistance {
    if !pose_is_finite(pose_a) || !pose_is_finite(pose_b) {
        return PairDistance::nan();
    }
    let core = core_distance(&a.core, pose_a, &b.core, pose_b);
    PairDistance {
        distance: core.distance - a.radius - b.radius,
        p1: core.p1 - core.normal * a.radius,
        p2: core.p2 + core.normal * b.radius,
        normal: core.normal,
    }
}

fn pose_is_finite(pose: &Isometry3<f64>) -> bool {
    pose.translation
        .vector
        .iter()
        .chain(pose.rotation.coords.iter())
        .all(|c| c.is_finite())
}

pub(crate) fn core_distance(a: &Core, pa: &Isometry3<f64>, b: &Core, pb: &Isometry3<f64>) -> PairDistance {
    let center = |pose: &Isometry3<f64>| Point3::from(pose.translation.vector);
    match (a, b) {
        (Core::Point, Core::Point) => point_point(center(pa), center(pb)),
        (Core::Point, Core::Segment { half_length }) => point_segment(center(pa), pb, *half_length),
        (Core::Segment { half_length }, Core::Point) => point_segment(center(pb), pa, *half_length).flipped(),
        (Core::Segment { half_length: la }, Core::Segment { half_length: lb }) => {
            segment_segment(pa, *la, pb, *lb)
        }
        (Core::Point, Core::Cuboid { half }) => point_cuboid(center(pa), pb, half),
        (Core::Cuboid { half }, Core::Point) => point_cuboid(center(pb), pa, half).flipped(),
        (Core::Point, Core::Cylinder { half_height, radius }) => {
            point_cylinder(center(pa), pb, *half_height, *radius)
        }
        (Core::Cylinder { half_height, radius }, Core::Point) => {
            point_cylinder(center(pb), pa, *half_height, *radius).flipped()
        }
        _ => support_map_distance(a, b, &pa.inv_mul(pb)).transformed(pa),
    }
}

fn point_point(pa: Point3<f64>, pb: Point3<f64>) -> PairDistance {
    let v = pa - pb;
    let d = v.norm();
    let normal = if d > DIRECTIONLESS { v / d } else { Vector3::z() };
    PairDistance {
        distance: d,
        p1: pa,
        p2: pb,
        normal,
    }
}

/// Point `p` (world) against the segment of half length `hl` along the local z of `pose`.
fn point_segment(p: Point3<f64>, pose: &Isometry3<f64>, hl: f64) -> PairDistance {
    let q = pose.inverse_transform_point(&p);
    let c = Point3::new(0.0, 0.0, q.z.clamp(-hl, hl));
    let v = q - c;
    let d = v.norm();
    let normal = if d > DIRECTIONLESS { v / d } else { Vector3::x() };
    PairDistance {
        distance: d,
        p1: p,
        p2: pose * c,
        normal: pose.rotation * normal,
    }
}

/// Two segments along the local z axes of their poses (half lengths `la`, `lb` > 0).
fn segment_segment(pa: &Isometry3<f64>, la: f64, pb: &Isometry3<f64>, lb: f64) -> PairDistance {
    let (ca, cb) = (
        Point3::from(pa.translation.vector),
        Point3::from(pb.translation.vector),
    );
    let (ua, ub) = (pa.rotation * Vector3::z(), pb.rotation * Vector3::z());
    let r = ca - cb;
    let (b, c, f) = (ua.dot(&ub), ua.dot(&r), ub.dot(&r));
    let denom = 1.0 - b * b;
    // Closest parameters with s along A, t along B (Ericson's clamped solution, centre form).
    let s0 = if denom > 1e-12 {
        ((b * f - c) / denom).clamp(-la, la)
    } else {
        // Parallel: take the middle of the overlap of B's projection onto A's axis, if any.
        let (lo, hi) = ((-c - lb).max(-la), (-c + lb).min(la));
        if lo <= hi {
            0.5 * (lo + hi)
        } else {
            (-c).clamp(-la, la)
        }
    };
    let t = (b * s0 + f).clamp(-lb, lb);
    let s = (b * t - c).clamp(-la, la);
    let (qa, qb) = (ca + ua * s, cb + ub * t);
    let v = qa - qb;
    let d = v.norm();
    let normal = if d > DIRECTIONLESS {
        v / d
    } else {
        // Touching or crossing cores: the penetration depth of two segments is 0, along
        // their common perpendicular (or, for parallel ones, any perpendicular of A).
        let mut n = ua.cross(&ub).try_normalize(1e-9).unwrap_or_else(|| {
            let off_axis = r - ua * ua.dot(&r);
            off_axis
                .try_normalize(DIRECTIONLESS)
                .unwrap_or_else(|| pa.rotation * Vector3::x())
        });
        if n.dot(&r) < 0.0 {
            n = -n;
        }
        n
    };
    PairDistance {
        distance: d,
        p1: qa,
        p2: qb,
        normal,
    }
}

/// Point `p` (world) against the cuboid `[-half, half]` of `pose`.
fn point_cuboid(p: Point3<f64>, pose: &Isometry3<f64>, half: &Vector3<f64>) -> PairDistance {
    let q = pose.inverse_transform_point(&p);
    let c = Point3::new(
        q.x.clamp(-half.x, half.x),
        q.y.clamp(-half.y, half.y),
        q.z.clamp(-half.z, half.z),
    );
    let v = q - c;
    let d = v.norm();
    if d > 0.0 {
        if let Some(normal) = v.try_normalize(0.0) {
            return PairDistance {
                distance: d,
                p1: p,
                p2: pose * c,
                normal: pose.rotation * normal,
            };
        }
    }
    // Inside (or on the surface): leave through the nearest face; ties go to the lower axis.
    let mut axis = 0;
    let mut depth = f64::INFINITY;
    for k in 0..3 {
        let dk = half[k] - q[k].abs();
        if dk < depth {
            depth = dk;
            axis = k;
        }
    }
    let sign = if q[axis] < 0.0 { -1.0 } else { 1.0 };
    let mut face = q;
    face[axis] = sign * half[axis];
    let mut normal = Vector3::zeros();
    normal[axis] = sign;
    PairDistance {
        distance: -depth,
        p1: p,
        p2: pose * face,
        normal: pose.rotation * normal,
    }
}

/// Point `p` (world) against the cylinder along local z (`|z| <= hh`, radius `radius`).
fn point_cylinder(p: Point3<f64>, pose: &Isometry3<f64>, hh: f64, radius: f64) -> PairDistance {
    let q = pose.inverse_transform_point(&p);
    let rho = q.coords.xy().norm();
    let radial = if rho > 0.0 {
        q.coords.xy() / rho
    } else {
        nalgebra::Vector2::x()
    };
    // Decide inside/outside on the inputs: the rebuilt rim point `radial * rho` is not
    // bit-equal to q, so `q - c` cannot serve as the test.
    if rho > radius || q.z.abs() > hh {
        let rim = if rho > radius {
            radial * radius
        } else {
            q.coords.xy()
        };
        let c = Point3::new(rim.x, rim.y, q.z.clamp(-hh, hh));
        let v = q - c;
        if let Some(normal) = v.try_normalize(0.0) {
            return PairDistance {
                distance: v.norm(),
                p1: p,
                p2: pose * c,
                normal: pose.rotation * normal,
            };
        }
    }
    let (side, cap) = (radius - rho, hh - q.z.abs());
    let (depth, face, normal) = if side < cap {
        let on_side = radial * radius;
        (
            side,
            Point3::new(on_side.x, on_side.y, q.z),
            Vector3::new(radial.x, radial.y, 0.0),
        )
    } else {
        let sign = if q.z < 0.0 { -1.0 } else { 1.0 };
        (
            cap,
            Point3::new(q.x, q.y, sign * hh),
            Vector3::new(0.0, 0.0, sign),
        )
    };
    PairDistance {
        distance: -depth,
        p1: p,
        p2: pose * face,
        normal: pose.rotation * normal,
    }
}

thread_local! {
    static EPA_SCRATCH: RefCell<EPA> = RefCell::new(EPA::new());
}

/// Signed core distance in A's frame (`pos12` = pose of B in A's frame) by GJK / EPA.
pub(crate) fn support_map_distance(a: &Core, b: &Core, pos12: &Isometry3<f64>) -> PairDistance {
    let mut simplex = VoronoiSimplex::new();
    let init = Unit::try_new(pos12.translation.vector, f64::EPSILON).unwrap_or_else(Vector3::x_axis);
    simplex.reset(CSOPoint::from_shapes(pos12, a, b, &init));
    match gjk::closest_points(pos12, a, b, f64::MAX, true, &mut simplex) {
        GJKResult::ClosestPoints(p1, p2, a_to_b) => {
            let v = p1 - p2;
            let d = v.norm();
            let normal = if d > DIRECTIONLESS {
                v / d
            } else {
                -a_to_b.into_inner()
            };
            let result = PairDistance {
                distance: d,
                p1,
                p2,
                normal,
            };
            if result.is_finite() {
                result
            } else {
                max_gap(a, b, pos12, Some(normal))
            }
        }
        GJKResult::Intersection => penetration(a, b, pos12, &simplex),
        GJKResult::NoIntersection(_) | GJKResult::Proximity(_) => max_gap(a, b, pos12, None),
    }
}

fn penetration(a: &Core, b: &Core, pos12: &Isometry3<f64>, simplex: &VoronoiSimplex) -> PairDistance {
    // From a one-point simplex parry's EPA answers the origin as both witnesses and a fixed
    // normal without looking at the shapes.
    if simplex.dimension() == 0 {
        return max_gap(a, b, pos12, None);
    }
    let run = || {
        EPA_SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut epa) => epa.closest_points(pos12, a, b, simplex),
            Err(_) => EPA::new().closest_points(pos12, a, b, simplex),
        })
    };
    // EPA is numerically delicate on flat or degenerate polytopes; a failure of any kind
    // (including a panic inside the third-party code) falls back to the direct search.
    let epa = std::panic::catch_unwind(std::panic::AssertUnwindSafe(run))
        .ok()
        .flatten();
    let Some((p1, p2, a_to_b)) = epa else {
        return max_gap(a, b, pos12, None);
    };
    let normal = -a_to_b.into_inner();
    let result = PairDistance {
        distance: (p1 - p2).dot(&normal),
        p1,
        p2,
        normal,
    };
    if !result.is_finite() {
        return max_gap(a, b, pos12, None);
    }
    // gap(n) <= d for every n, with equality at the optimum: EPA's answer must attain it,
    // and its witnesses must lie on the two support planes along its normal.
    let (gap_at_normal, low_a, high_b) = gap(a, b, pos12, &normal);
    let tolerance = 1e-9 + 1e-7 * result.distance.abs();
    let on_planes =
        (p1 - low_a).dot(&normal).abs() <= tolerance && (p2 - high_b).dot(&normal).abs() <= tolerance;
    if on_planes && (gap_at_normal - result.distance).abs() <= tolerance {
        result
    } else {
        max_gap(a, b, pos12, Some(normal))
    }
}

/// The gap between A and B along the unit direction `n` (pointing from B to A): how far
/// A's lowest point along `n` lies above B's highest one. Returns the two support points.
fn gap(a: &Core, b: &Core, pos12: &Isometry3<f64>, n: &Vector3<f64>) -> (f64, Point3<f64>, Point3<f64>) {
    let on_a = a.local_support_point(&-n);
    let on_b = pos12 * b.local_support_point(&pos12.inverse_transform_vector(n));
    ((on_a - on_b).dot(n), on_a, on_b)
}

/// The signed distance as `max_n gap(n)` over unit directions: exact for convex sets in
/// both the separated and the penetrating case. Used only when GJK/EPA fail, so it favours
/// robustness (many starts, then a shrinking-step local search) over speed.
fn max_gap(a: &Core, b: &Core, pos12: &Isometry3<f64>, seed: Option<Vector3<f64>>) -> PairDistance {
    let rot = pos12.rotation;
    let mut best: Option<(f64, Vector3<f64>)> = None;
    let mut consider = |n: Vector3<f64>| {
        if let Some(n) = n.try_normalize(1e-12) {
            let (g, _, _) = gap(a, b, pos12, &n);
            if g.is_finite() && best.is_none_or(|(bg, _)| g > bg) {
                best = Some((g, n));
            }
        }
    };
    if let Some(s) = seed {
        consider(s);
    }
    let axes_a = [Vector3::x(), Vector3::y(), Vector3::z()];
    let axes_b = axes_a.map(|e| rot * e);
    for e in axes_a.iter().chain(axes_b.iter()) {
        consider(*e);
        consider(-*e);
    }
    for ea in &axes_a {
        for eb in &axes_b {
            let c = ea.cross(eb);
            consider(c);
            consider(-c);
        }
    }
    consider(-pos12.translation.vector);
    consider(pos12.translation.vector);
    const SAMPLES: usize = 64;
    let golden = std::f64::consts::PI * (3.0 - 5.0f64.sqrt());
    for i in 0..SAMPLES {
        let z = 1.0 - (2.0 * i as f64 + 1.0) / SAMPLES as f64;
        let rho = (1.0 - z * z).max(0.0).sqrt();
        let phi = golden * i as f64;
        consider(Vector3::new(rho * phi.cos(), rho * phi.sin(), z));
    }
    let Some((mut best_gap, mut n)) = best else {
        return PairDistance::nan();
    };
    let mut step = 0.1;
    let mut iterations = 0;
    while step > 1e-10 && iterations < 400 {
        iterations += 1;
        let t1 = n
            .cross(&if n.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            })
            .normalize();
        let t2 = n.cross(&t1);
        let mut improved = false;
        for t in [t1, -t1, t2, -t2] {
            let candidate = (n + t * step).normalize();
            let (g, _, _) = gap(a, b, pos12, &candidate);
            if g > best_gap {
                best_gap = g;
                n = candidate;
                improved = true;
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    let (g, on_a, on_b) = gap(a, b, pos12, &n);
    witnesses_along(a, b, pos12, g, &n).unwrap_or(PairDistance {
        distance: g,
        p1: on_a,
        p2: on_b,
        normal: n,
    })
}

/// Witness points consistent with a known signed distance `d` and normal `n`.
///
/// Support points along `n` are not unique when faces or edges meet face-on, and arbitrary
/// ones break `p1 − p2 = d·n`. Moving A along `n` by `−d + SEPARATION` leaves the pair
/// exactly `SEPARATION` apart along `n` (translation changes the distance by at most its
/// length, and the gap along `n` bounds it from below), so GJK on that separated pair
/// returns closest points joined by `n`; undoing the motion gives the witnesses.
fn witnesses_along(
    a: &Core,
    b: &Core,
    pos12: &Isometry3<f64>,
    d: f64,
    n: &Vector3<f64>,
) -> Option<PairDistance> {
    const SEPARATION: f64 = 1e-4;
    let shift = SEPARATION - d;
    // Moving A by `shift·n` is moving B by `−shift·n` in A's frame.
    let moved = nalgebra::Translation3::from(-n * shift) * pos12;
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CSOPoint::from_shapes(&moved, a, b, &Unit::new_unchecked(*n)));
    match gjk::closest_points(&moved, a, b, f64::MAX, true, &mut simplex) {
        GJKResult::ClosestPoints(on_a, on_b, _) => {
            let result = PairDistance {
                distance: d,
                p1: on_a,
                p2: on_b + n * shift,
                normal: *n,
            };
            let residual = (result.vector() - n * d).norm();
            (result.is_finite() && residual <= 1e-6 * (1.0 + d.abs())).then_some(result)
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_cube() -> Core {
        Core::Cuboid {
            half: Vector3::new(0.5, 0.5, 0.5),
        }
    }

    #[test]
    fn max_gap_matches_closed_form_for_boxes() {
        // Separated along x by 1 (centres 2 apart).
        let pos = Isometry3::translation(2.0, 0.3, 0.0);
        let r = max_gap(&unit_cube(), &unit_cube(), &pos, None);
        assert!((r.distance - 1.0).abs() < 1e-9, "{r:?}");
        // Overlapping by 0.2 along x.
        let pos = Isometry3::translation(0.8, 0.1, 0.05);
        let r = max_gap(&unit_cube(), &unit_cube(), &pos, None);
        assert!((r.distance + 0.2).abs() < 1e-9, "{r:?}");
        assert!((r.normal.x + 1.0).abs() < 1e-6, "{r:?}");
    }

    #[test]
    fn penetration_matches_max_gap() {
        let pos = Isometry3::new(Vector3::new(0.7, 0.2, -0.1), Vector3::new(0.3, -0.2, 0.5));
        let a = unit_cube();
        let b = Core::Cylinder {
            half_height: 0.4,
            radius: 0.3,
        };
        let via_gjk = support_map_distance(&a, &b, &pos);
        let via_search = max_gap(&a, &b, &pos, None);
        assert!(via_gjk.distance < 0.0);
        assert!(
            (via_gjk.distance - via_search.distance).abs() < 1e-7,
            "{via_gjk:?} {via_search:?}"
        );
    }
}
