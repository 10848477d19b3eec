//! Penetration depth for feasibility tests (path planners): how deep two colliders
//! overlap, computed only as far as a decision against a cap needs.
//!
//! A planner asks "is the summed penetration below a tolerance?" millions of times and
//! almost never needs a distance: for separated shapes GJK stops as soon as its lower
//! bound on the core distance exceeds the radii (no closest points), and when the cores
//! themselves intersect the depth is at least the sum of the radii, so EPA runs only when
//! that sum is below the cap.

use crate::collider::{Collider, Core};
use crate::distance::{core_distance, support_map_distance};
use nalgebra::{Isometry3, Unit, Vector3};
use parry3d_f64::query::gjk::{self, CSOPoint, GJKResult, VoronoiSimplex};

/// The penetration depth `max(0, −d)` of two colliders at world poses, where a result at
/// or above `cap` may be any value ≥ `cap` (a lower bound of the depth).
///
/// # Behavior
/// Separated or touching shapes give 0; a depth below `cap` is exact (as
/// [`crate::pair_distance`]); deeper overlaps return a value in `[cap, depth]`. A
/// non-finite pose gives `f64::INFINITY` (treated as colliding).
///
/// # Example
/// ```
/// use nalgebra::Isometry3;
/// use ry_geo::{penetration_depth, Collider, ShapeKind};
/// let a = Collider::new(ShapeKind::SsBox, &[0.1, 0.1, 0.1, 0.01], None)?;
/// let far = Isometry3::translation(0.5, 0.0, 0.0);
/// assert_eq!(penetration_depth(&a, &Isometry3::identity(), &a, &far, 1e-4), 0.0);
/// let near = Isometry3::translation(0.09995, 0.0, 0.0);
/// assert!((penetration_depth(&a, &Isometry3::identity(), &a, &near, 1e-4) - 5e-5).abs() < 1e-9);
/// let deep = Isometry3::translation(0.05, 0.0, 0.0);
/// assert!(penetration_depth(&a, &Isometry3::identity(), &a, &deep, 1e-4) >= 1e-4);
/// # Ok::<(), ry_geo::GeoError>(())
/// ```
#[must_use]
pub fn penetration_depth(
    a: &Collider,
    pose_a: &Isometry3<f64>,
    b: &Collider,
    pose_b: &Isometry3<f64>,
    cap: f64,
) -> f64 {
    let finite = |p: &Isometry3<f64>| {
        p.translation
            .vector
            .iter()
            .chain(p.rotation.coords.iter())
            .all(|c| c.is_finite())
    };
    if !finite(pose_a) || !finite(pose_b) {
        return f64::INFINITY;
    }
    let radii = a.radius + b.radius;
    let support_maps = !matches!(
        (&a.core, &b.core),
        (
            Core::Point | Core::Segment { .. },
            Core::Point | Core::Segment { .. }
        ) | (Core::Point, Core::Cuboid { .. } | Core::Cylinder { .. })
            | (Core::Cuboid { .. } | Core::Cylinder { .. }, Core::Point)
    );
    if !support_maps {
        // The closed forms are cheaper than any early exit.
        return (radii - core_distance(&a.core, pose_a, &b.core, pose_b).distance).max(0.0);
    }
    let pos12 = pose_a.inv_mul(pose_b);
    let mut simplex = VoronoiSimplex::new();
    let init = Unit::try_new(pos12.translation.vector, f64::EPSILON).unwrap_or_else(Vector3::x_axis);
    simplex.reset(CSOPoint::from_shapes(&pos12, &a.core, &b.core, &init));
    match gjk::closest_points(&pos12, &a.core, &b.core, radii, true, &mut simplex) {
        GJKResult::NoIntersection(_) | GJKResult::Proximity(_) => 0.0,
        GJKResult::ClosestPoints(p1, p2, _) => (radii - (p1 - p2).norm()).max(0.0),
        GJKResult::Intersection if radii >= cap => radii,
        GJKResult::Intersection => (radii - support_map_distance(&a.core, &b.core, &pos12).distance).max(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::penetration_depth;
    use crate::{pair_distance, Collider, Mesh, ShapeKind};
    use nalgebra::{Isometry3, Point3, UnitQuaternion};

    fn pose(x: f64, y: f64, z: f64, ax: f64, ay: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            nalgebra::Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(ax, ay, 0.3 * ax),
        )
    }

    #[test]
    fn agrees_with_the_signed_distance_below_the_cap_and_bounds_it_above() {
        let hull = Mesh {
            vertices: vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(0.1, 0.0, 0.0),
                Point3::new(0.0, 0.12, 0.0),
                Point3::new(0.0, 0.0, 0.08),
                Point3::new(0.05, 0.05, 0.06),
            ],
            triangles: Vec::new(),
            colors: None,
        };
        let shapes = [
            Collider::new(ShapeKind::Sphere, &[0.04], None).unwrap(),
            Collider::new(ShapeKind::Capsule, &[0.1, 0.02], None).unwrap(),
            Collider::new(ShapeKind::Box, &[0.1, 0.06, 0.04], None).unwrap(),
            Collider::new(ShapeKind::SsBox, &[0.1, 0.06, 0.04, 0.01], None).unwrap(),
            Collider::new(ShapeKind::Cylinder, &[0.1, 0.03], None).unwrap(),
            Collider::new(ShapeKind::SsCvx, &[0.005], Some(&hull)).unwrap(),
        ];
        let mut checked = [0usize; 3];
        for (i, a) in shapes.iter().enumerate() {
            for (j, b) in shapes.iter().enumerate() {
                for k in 0..60 {
                    let t = f64::from(k) / 60.0;
                    let pa = pose(0.0, 0.0, 0.0, 0.7 * t, 0.2);
                    let pb = pose(
                        0.16 - 0.16 * t,
                        0.01 * t,
                        0.02,
                        1.1 * t + 0.1 * i as f64,
                        0.1 * j as f64,
                    );
                    let depth = (-pair_distance(a, &pa, b, &pb).distance).max(0.0);
                    for cap in [1e-4, 1e-2] {
                        let got = penetration_depth(a, &pa, b, &pb, cap);
                        if depth < cap {
                            assert!((got - depth).abs() < 1e-7, "{i} {j} {k}: {got} vs {depth}");
                        } else {
                            assert!(
                                got >= cap - 1e-12 && got <= depth + 1e-7,
                                "{i} {j} {k}: {got} vs {depth}"
                            );
                        }
                        checked[usize::from(depth > 0.0) + usize::from(depth >= cap)] += 1;
                    }
                }
            }
        }
        assert!(checked.iter().all(|&c| c > 100), "{checked:?}");
        let s = &shapes[0];
        let bad = Isometry3::translation(f64::NAN, 0.0, 0.0);
        assert_eq!(
            penetration_depth(s, &bad, s, &Isometry3::identity(), 1e-4),
            f64::INFINITY
        );
    }
}
