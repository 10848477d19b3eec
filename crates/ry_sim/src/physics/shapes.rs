//! RAI shapes as rapier colliders.
//!
//! | shape | collider |
//! |---|---|
//! | box `[sx sy sz]` | cuboid |
//! | ssBox `[sx sy sz r]` | cuboid of the core, rounded by r (its exact surface) |
//! | sphere `[r]` | ball |
//! | capsule `[L r]` | capsule along z |
//! | cylinder `[h r]`, ssCylinder `[h R r]` | cylinder (rounded) turned from rapier's y axis to z |
//! | mesh | convex hull of the vertices (as robotic's physx engine does) |
//! | ssCvx `[r]` | convex hull of the core, rounded by r |
//! | ssBoxElip | its box, rounded by r (the ellipsoid part is ignored) |
//!
//! Materials: a shape frame's `friction` and `restitution` attributes, else the
//! parameters' defaults; both combine by averaging (PhysX's default rule).

use super::params::PhysicsParams;
use super::scene::attr_f64;
use nalgebra::{Point3, UnitQuaternion, Vector3};
use rapier3d_f64::parry::transformation::try_convex_hull;
use rapier3d_f64::prelude::{CoefficientCombineRule, ColliderBuilder};
use ry_kin::{Config, FrameId, Pose, ShapeKind};

/// The contact skin (m) every collider keeps: contacts act at this distance. With the
/// solver's allowed penetration ([`ALLOWED_PENETRATION`]) as small, a resting box sits
/// within 0.05 mm of the surface below it (robotic's physx engine: exactly on it).
pub(crate) const CONTACT_SKIN: f64 = 1e-4;
/// Penetration (m) the solver leaves uncorrected (rapier's default is 1 mm, which lets
/// resting objects sink by that much).
pub(crate) const ALLOWED_PENETRATION: f64 = 1e-4;

/// The most vertices a mesh's convex hull keeps (PhysX's cooking limit, which robotic's
/// engine runs with). rapier's convex colliders look at every vertex for their bounding
/// box and support points each step, so the Panda's link hulls of several hundred
/// vertices would cost more than the rest of a step.
pub(crate) const MAX_HULL_VERTICES: usize = 255;

/// The finite points of a shape, reduced to at most [`MAX_HULL_VERTICES`] vertices of
/// their convex hull: the hull's extreme vertices along that many directions spread
/// evenly over the sphere (a Fibonacci lattice), an inner approximation that keeps
/// every vertex the directions find and so the hull's extent along all of them.
fn hull_points(points: impl Iterator<Item = Point3<f64>>) -> Vec<Point3<f64>> {
    let points: Vec<Point3<f64>> = points
        .filter(|p| p.coords.iter().all(|v| v.is_finite()))
        .collect();
    if points.len() <= MAX_HULL_VERTICES {
        return points;
    }
    let Ok((hull, _)) = try_convex_hull(&points) else {
        return points;
    };
    if hull.len() <= MAX_HULL_VERTICES {
        return hull;
    }
    let centre = hull.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / hull.len() as f64;
    let n = MAX_HULL_VERTICES;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut keep = vec![false; hull.len()];
    for k in 0..n {
        let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let a = golden * k as f64;
        let dir = Vector3::new(r * a.cos(), r * a.sin(), z);
        let mut best = (f64::NEG_INFINITY, 0);
        for (i, p) in hull.iter().enumerate() {
            let d = (p.coords - centre).dot(&dir);
            if d > best.0 {
                best = (d, i);
            }
        }
        if let Some(slot) = keep.get_mut(best.1) {
            *slot = true;
        }
    }
    hull.into_iter()
        .zip(keep)
        .filter_map(|(p, k)| k.then_some(p))
        .collect()
}

/// The collider of frame `frame`'s shape at `rel` in its body, or `None` for a shape
/// rapier cannot represent (empty meshes, degenerate sizes).
pub(crate) fn collider(
    config: &Config,
    frame: FrameId,
    rel: &Pose,
    params: &PhysicsParams,
) -> Option<ColliderBuilder> {
    let shape = config.frames().get(frame.0)?.shape.as_ref()?;
    let s = &shape.size;
    let at = |i: usize| s.get(i).copied().unwrap_or(0.0);
    let tiny = 1e-6;
    let mut pose = *rel;
    let builder = match shape.kind {
        ShapeKind::Box => ColliderBuilder::cuboid(at(0) / 2.0, at(1) / 2.0, at(2) / 2.0),
        ShapeKind::SsBox | ShapeKind::SsBoxElip => {
            let r = if shape.kind == ShapeKind::SsBox {
                at(3)
            } else {
                at(6)
            };
            let h = |v: f64| (v / 2.0 - r).max(tiny);
            ColliderBuilder::round_cuboid(h(at(0)), h(at(1)), h(at(2)), r)
        }
        ShapeKind::Sphere => ColliderBuilder::ball(at(0)),
        ShapeKind::Capsule => ColliderBuilder::capsule_z((at(0) / 2.0).max(0.0), at(1)),
        ShapeKind::Cylinder | ShapeKind::SsCylinder => {
            // rapier's cylinders stand along y; RAI's along z
            pose *= UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
            if shape.kind == ShapeKind::Cylinder {
                ColliderBuilder::cylinder(at(0) / 2.0, at(1))
            } else {
                let r = at(2);
                ColliderBuilder::round_cylinder((at(0) / 2.0 - r).max(tiny), (at(1) - r).max(tiny), r)
            }
        }
        ShapeKind::Mesh => {
            let mesh = shape.mesh.as_ref()?;
            ColliderBuilder::convex_hull(&hull_points(mesh.vertices.iter().copied()))?
        }
        ShapeKind::SsCvx => {
            let points: Vec<Point3<f64>> = match (&shape.core, &shape.mesh) {
                (Some(core), _) => hull_points(core.iter().map(|p| Point3::from(*p))),
                (None, Some(mesh)) => hull_points(mesh.vertices.iter().copied()),
                (None, None) => return None,
            };
            ColliderBuilder::round_convex_hull(&points, at(0))?
        }
        _ => return None,
    };
    let friction = attr_f64(config, frame, "friction").unwrap_or(params.default_friction);
    let restitution = attr_f64(config, frame, "restitution").unwrap_or(params.default_restitution);
    Some(
        builder
            .position(pose)
            .friction(friction.max(0.0))
            .restitution(restitution.clamp(0.0, 1.0))
            .friction_combine_rule(CoefficientCombineRule::Average)
            .restitution_combine_rule(CoefficientCombineRule::Average)
            .contact_skin(CONTACT_SKIN)
            .density(0.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points on a sphere of radius 0.1 (a Fibonacci spiral of 3000, all on its hull).
    fn sphere_points(n: usize) -> Vec<Point3<f64>> {
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..n)
            .map(|k| {
                let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let a = golden * k as f64 + 0.3;
                Point3::new(0.1 * r * a.cos(), 0.1 * r * a.sin(), 0.1 * z)
            })
            .collect()
    }

    #[test]
    fn a_big_hull_keeps_at_most_255_of_its_own_vertices_and_its_extent() {
        let points = sphere_points(3000);
        let kept = hull_points(points.iter().copied());
        assert!(
            kept.len() <= MAX_HULL_VERTICES && kept.len() > 200,
            "{}",
            kept.len()
        );
        assert!(kept.iter().all(|p| points.contains(p)));
        // inside the sphere, and no direction loses more than the spacing of the kept
        // vertices allows (a cap of angular radius ~ sqrt(4/255) rad: ~1.2 % of r)
        for d in sphere_points(500) {
            let dir = d.coords / 0.1;
            let full = points.iter().map(|p| p.coords.dot(&dir)).fold(f64::MIN, f64::max);
            let cut = kept.iter().map(|p| p.coords.dot(&dir)).fold(f64::MIN, f64::max);
            assert!(cut <= full + 1e-12 && full - cut < 0.1 * 0.02, "{full} {cut}");
        }
    }

    #[test]
    fn small_point_sets_and_non_finite_points() {
        let mut points = sphere_points(100);
        points.push(Point3::new(f64::NAN, 0.0, 0.0));
        let kept = hull_points(points.iter().copied());
        assert_eq!(kept.len(), 100);
        assert!(kept.iter().all(|p| p.coords.iter().all(|v| v.is_finite())));
    }
}
