//! Closed-form signed distances, witness points and normals for every primitive pair.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a failed unwrap is a failed test"
)]

mod common;

use common::{assert_close, assert_consistent, assert_point, assert_vector};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use ry_geo::{pair_distance, Collider, Mesh, PairDistance, ShapeKind};
use std::f64::consts::FRAC_PI_4;

const TOL: f64 = 1e-12;

fn shape(kind: ShapeKind, size: &[f64]) -> Collider {
    Collider::new(kind, size, None).unwrap()
}

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

/// The distance of A and B, checked for consistency and, with the roles swapped, for the
/// same distance and the negated normal.
fn dist(a: &Collider, pa: &Isometry3<f64>, b: &Collider, pb: &Isometry3<f64>) -> PairDistance {
    let r = pair_distance(a, pa, b, pb);
    assert_consistent(&r, 1e-9, "A,B");
    let s = pair_distance(b, pb, a, pa);
    assert_close(s.distance, r.distance, 1e-9, "swapped distance");
    assert_vector(&s.normal, (-r.normal).into(), 1e-7, "swapped normal");
    r
}

/// As [`dist`], for pairs with unique witness points: swapping also swaps `p1` and `p2`.
fn dist_unique(a: &Collider, pa: &Isometry3<f64>, b: &Collider, pb: &Isometry3<f64>) -> PairDistance {
    let r = dist(a, pa, b, pb);
    let s = pair_distance(b, pb, a, pa);
    assert_point(&s.p1, r.p2.into(), 1e-9, "swapped p1");
    assert_point(&s.p2, r.p1.into(), 1e-9, "swapped p2");
    r
}

fn check(r: &PairDistance, d: f64, p1: [f64; 3], p2: [f64; 3], n: [f64; 3], tol: f64) {
    assert_close(r.distance, d, tol, "distance");
    assert_point(&r.p1, p1, tol, "p1");
    assert_point(&r.p2, p2, tol, "p2");
    assert_vector(&r.normal, n, tol, "normal");
}

fn cube_mesh(half: f64) -> Mesh {
    let mut vertices = Vec::new();
    for &x in &[-half, half] {
        for &y in &[-half, half] {
            for &z in &[-half, half] {
                vertices.push(Point3::new(x, y, z));
            }
        }
    }
    Mesh {
        vertices,
        triangles: Vec::new(),
        colors: None,
    }
}

#[test]
fn sphere_sphere_from_features_md() {
    // r = 0.1 at the origin vs r = 0.1 at x = 0.15: 0.05 deep, normal from B to A is -x.
    let a = shape(ShapeKind::Sphere, &[0.1]);
    let r = dist_unique(&a, &at(0.0, 0.0, 0.0), &a, &at(0.15, 0.0, 0.0));
    check(
        &r,
        -0.05,
        [0.1, 0.0, 0.0],
        [0.05, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        TOL,
    );
}

#[test]
fn sphere_sphere_touching_separated_and_coincident() {
    let a = shape(ShapeKind::Sphere, &[0.1]);
    let b = shape(ShapeKind::Sphere, &[0.05]);
    let r = dist_unique(&a, &at(0.0, 0.0, 0.0), &b, &at(0.15, 0.0, 0.0));
    check(&r, 0.0, [0.1, 0.0, 0.0], [0.1, 0.0, 0.0], [-1.0, 0.0, 0.0], TOL);

    // Centres 0.5 apart along (0.6, 0.8, 0).
    let r = dist_unique(&a, &at(0.0, 0.0, 0.0), &b, &at(0.3, 0.4, 0.0));
    check(
        &r,
        0.35,
        [0.06, 0.08, 0.0],
        [0.27, 0.36, 0.0],
        [-0.6, -0.8, 0.0],
        TOL,
    );

    // Same centre: full penetration r_A + r_B along the fixed +z.
    let r = pair_distance(&a, &at(1.0, 2.0, 3.0), &b, &at(1.0, 2.0, 3.0));
    check(&r, -0.15, [1.0, 2.0, 2.9], [1.0, 2.0, 3.05], [0.0, 0.0, 1.0], TOL);
}

#[test]
fn markers_are_points() {
    let m = Collider::point();
    let r = dist_unique(&m, &at(0.0, 0.0, 0.0), &m, &at(0.0, 3.0, 4.0));
    check(&r, 5.0, [0.0, 0.0, 0.0], [0.0, 3.0, 4.0], [0.0, -0.6, -0.8], TOL);
    let cam = shape(ShapeKind::Camera, &[0.1, 0.2]);
    let r = pair_distance(&cam, &at(0.0, 0.0, 0.0), &m, &at(0.0, 0.0, 0.0));
    check(&r, 0.0, [0.0; 3], [0.0; 3], [0.0, 0.0, 1.0], TOL);
}

#[test]
fn sphere_box_face_edge_corner() {
    let s = shape(ShapeKind::Sphere, &[0.05]);
    let b = shape(ShapeKind::Box, &[0.4, 0.2, 0.1]);
    let o = at(0.0, 0.0, 0.0);
    // Face.
    let r = dist_unique(&s, &at(0.3, 0.0, 0.0), &b, &o);
    check(&r, 0.05, [0.25, 0.0, 0.0], [0.2, 0.0, 0.0], [1.0, 0.0, 0.0], TOL);
    // Edge (x = 0.2, y = 0.1).
    let r = dist(&s, &at(0.3, 0.2, 0.0), &b, &o);
    let h = 0.5f64.sqrt();
    check(
        &r,
        0.02f64.sqrt() - 0.05,
        [0.3 - 0.05 * h, 0.2 - 0.05 * h, 0.0],
        [0.2, 0.1, 0.0],
        [h, h, 0.0],
        TOL,
    );
    // Corner (0.2, 0.1, 0.05).
    let r = dist(&s, &at(0.3, 0.2, 0.15), &b, &o);
    let k = 1.0 / 3.0f64.sqrt();
    check(
        &r,
        0.03f64.sqrt() - 0.05,
        [0.3 - 0.05 * k, 0.2 - 0.05 * k, 0.15 - 0.05 * k],
        [0.2, 0.1, 0.05],
        [k, k, k],
        TOL,
    );
    // Touching, shallow and deep penetration through the +x face.
    let r = dist_unique(&s, &at(0.25, 0.0, 0.0), &b, &o);
    check(&r, 0.0, [0.2, 0.0, 0.0], [0.2, 0.0, 0.0], [1.0, 0.0, 0.0], TOL);
    let r = dist_unique(&s, &at(0.22, 0.01, 0.0), &b, &o);
    check(
        &r,
        -0.03,
        [0.17, 0.01, 0.0],
        [0.2, 0.01, 0.0],
        [1.0, 0.0, 0.0],
        TOL,
    );
    // Centre inside: depths x 0.03, y 0.08, z 0.05 -> leaves through +x.
    let r = dist_unique(&s, &at(0.17, 0.02, 0.0), &b, &o);
    check(
        &r,
        -0.08,
        [0.12, 0.02, 0.0],
        [0.2, 0.02, 0.0],
        [1.0, 0.0, 0.0],
        TOL,
    );
}

#[test]
fn sphere_rotated_box() {
    // A box turned 45° about z presents its edge at x = 0.1·√2 to a sphere on the x axis.
    let s = shape(ShapeKind::Sphere, &[0.05]);
    let b = shape(ShapeKind::Box, &[0.2, 0.2, 0.2]);
    let pose = Isometry3::from_parts(
        nalgebra::Translation3::new(0.0, 0.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_4),
    );
    let e = 0.1 * 2.0f64.sqrt();
    let r = dist_unique(&s, &at(0.5, 0.0, 0.02), &b, &pose);
    check(
        &r,
        0.5 - e - 0.05,
        [0.45, 0.0, 0.02],
        [e, 0.0, 0.02],
        [1.0, 0.0, 0.0],
        TOL,
    );
}

#[test]
fn point_box_inside_and_outside() {
    let p = Collider::point();
    let b = shape(ShapeKind::Box, &[0.4, 0.2, 0.1]);
    let o = at(0.0, 0.0, 0.0);
    let r = dist_unique(&p, &at(0.5, 0.0, 0.0), &b, &o);
    check(&r, 0.3, [0.5, 0.0, 0.0], [0.2, 0.0, 0.0], [1.0, 0.0, 0.0], TOL);
    // Depths to the faces: x 0.1, y 0.05, z 0.04 -> -0.04 through +z.
    let r = dist_unique(&p, &at(0.1, 0.05, 0.01), &b, &o);
    check(
        &r,
        -0.04,
        [0.1, 0.05, 0.01],
        [0.1, 0.05, 0.05],
        [0.0, 0.0, 1.0],
        TOL,
    );
    // Through -y.
    let r = dist_unique(&p, &at(0.0, -0.08, 0.0), &b, &o);
    check(
        &r,
        -0.02,
        [0.0, -0.08, 0.0],
        [0.0, -0.1, 0.0],
        [0.0, -1.0, 0.0],
        TOL,
    );
}

#[test]
fn sphere_ss_box_from_features_md() {
    let s = shape(ShapeKind::Sphere, &[0.05]);
    let b = shape(ShapeKind::SsBox, &[0.4, 0.2, 0.1, 0.02]);
    let o = at(0.0, 0.0, 0.0);
    let r = dist_unique(&s, &at(0.3, 0.0, 0.0), &b, &o);
    check(&r, 0.05, [0.25, 0.0, 0.0], [0.2, 0.0, 0.0], [1.0, 0.0, 0.0], TOL);
    assert_vector(&r.vector(), [0.05, 0.0, 0.0], TOL, "pairCollision_vector");
    let r = dist(&s, &at(0.0, 0.0, 0.3), &b, &o);
    assert_close(r.distance, 0.2, TOL, "above the box");
    // Rounded edge: core corner (0.18, 0.08) at distance 0.12·√2, minus both radii.
    let r = dist(&s, &at(0.3, 0.2, 0.0), &b, &o);
    let h = 0.5f64.sqrt();
    check(
        &r,
        0.12 * 2.0f64.sqrt() - 0.07,
        [0.3 - 0.05 * h, 0.2 - 0.05 * h, 0.0],
        [0.18 + 0.02 * h, 0.08 + 0.02 * h, 0.0],
        [h, h, 0.0],
        TOL,
    );
}

#[test]
fn ss_box_with_zero_radius_is_a_box() {
    let s = shape(ShapeKind::Sphere, &[0.05]);
    let plain = shape(ShapeKind::Box, &[0.4, 0.2, 0.1]);
    let rounded = shape(ShapeKind::SsBox, &[0.4, 0.2, 0.1, 0.0]);
    for pos in [at(0.3, 0.2, 0.15), at(0.1, 0.0, 0.0), at(-0.25, 0.03, 0.01)] {
        let r1 = pair_distance(&s, &pos, &plain, &at(0.0, 0.0, 0.0));
        let r2 = pair_distance(&s, &pos, &rounded, &at(0.0, 0.0, 0.0));
        assert_eq!(r1, r2);
    }
}

#[test]
fn sphere_capsule() {
    let s = shape(ShapeKind::Sphere, &[0.05]);
    let c = shape(ShapeKind::Capsule, &[0.4, 0.05]);
    let o = at(0.0, 0.0, 0.0);
    // behaviour.md §F: centre 0.5 m from the capsule axis -> 0.4.
    let r = dist_unique(&s, &at(0.5, 0.0, 0.1), &c, &o);
    check(&r, 0.4, [0.45, 0.0, 0.1], [0.05, 0.0, 0.1], [1.0, 0.0, 0.0], TOL);
    // Beyond the cap: the segment ends at z = 0.2.
    let r = dist_unique(&s, &at(0.0, 0.0, 0.5), &c, &o);
    check(&r, 0.2, [0.0, 0.0, 0.45], [0.0, 0.0, 0.25], [0.0, 0.0, 1.0], TOL);
    // Centre on the axis: the core distance is 0, normal the capsule's local x.
    let r = dist_unique(&s, &at(0.0, 0.0, 0.1), &c, &o);
    check(
        &r,
        -0.1,
        [-0.05, 0.0, 0.1],
        [0.05, 0.0, 0.1],
        [1.0, 0.0, 0.0],
        TOL,
    );
}

#[test]
fn degenerate_capsule_is_a_sphere() {
    let s = shape(ShapeKind::Sphere, &[0.05]);
    let c = shape(ShapeKind::Capsule, &[0.0, 0.1]);
    let ball = shape(ShapeKind::Sphere, &[0.1]);
    let pose = at(0.2, 0.1, -0.3);
    let r1 = pair_distance(&s, &pose, &c, &at(0.0, 0.0, 0.0));
    let r2 = pair_distance(&s, &pose, &ball, &at(0.0, 0.0, 0.0));
    assert_eq!(r1, r2);
}

#[test]
fn capsule_capsule_parallel_crossing_and_self() {
    let c = shape(ShapeKind::Capsule, &[0.4, 0.05]);
    let o = at(0.0, 0.0, 0.0);
    // Parallel, axes 0.3 apart, overlapping in z over [-0.1, 0.2]: witness at the middle.
    let r = dist_unique(&c, &o, &c, &at(0.3, 0.0, 0.1));
    check(
        &r,
        0.2,
        [0.05, 0.0, 0.05],
        [0.25, 0.0, 0.05],
        [-1.0, 0.0, 0.0],
        TOL,
    );
    // Crossing at right angles, 0.3 apart along y.
    let along_x = Isometry3::from_parts(
        nalgebra::Translation3::new(0.0, 0.3, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2),
    );
    let r = dist_unique(&c, &o, &c, &along_x);
    check(&r, 0.2, [0.0, 0.05, 0.0], [0.0, 0.25, 0.0], [0.0, -1.0, 0.0], TOL);
    // Axes intersecting: core depth 0, normal the common perpendicular.
    let mut crossing = along_x;
    crossing.translation.vector = Vector3::zeros();
    let r = dist(&c, &o, &c, &crossing);
    assert_close(r.distance, -0.1, TOL, "crossing capsules");
    assert_close(r.normal.z, 0.0, TOL, "normal ⊥ A");
    assert_close(r.normal.x, 0.0, TOL, "normal ⊥ B");
    // A capsule against itself: the full penetration 2r (behaviour.md §F: coll7 with itself).
    let r = pair_distance(&c, &o, &c, &o);
    assert_close(r.distance, -0.1, TOL, "capsule with itself");
    assert_consistent(&r, TOL, "capsule with itself");
}

#[test]
fn capsule_capsule_skew() {
    // A along z at the origin; B along x, shifted to y = 0.5 and z = 0.1: closest points
    // (0, 0, 0.1) and (0, 0.5, 0.1).
    let a = shape(ShapeKind::Capsule, &[1.0, 0.1]);
    let b = shape(ShapeKind::Capsule, &[2.0, 0.05]);
    let pose_b = Isometry3::from_parts(
        nalgebra::Translation3::new(0.4, 0.5, 0.1),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2),
    );
    let r = dist_unique(&a, &at(0.0, 0.0, 0.0), &b, &pose_b);
    check(&r, 0.35, [0.0, 0.1, 0.1], [0.0, 0.45, 0.1], [0.0, -1.0, 0.0], TOL);
}

#[test]
fn box_box_face_edge_touching_and_penetrating() {
    let b = shape(ShapeKind::Box, &[1.0, 1.0, 1.0]);
    let o = at(0.0, 0.0, 0.0);
    let r = dist(&b, &o, &b, &at(1.5, 0.2, 0.1));
    assert_close(r.distance, 0.5, 1e-9, "face-face separated");
    assert_vector(&r.normal, [-1.0, 0.0, 0.0], 1e-9, "face-face normal");
    assert_close(r.p1.x, 0.5, 1e-9, "p1 on A's +x face");
    assert_close(r.p2.x, 1.0, 1e-9, "p2 on B's -x face");
    // B turned 45° about z: its edge (half diagonal √2/2) faces A's +x face.
    let e = 0.5 * 2.0f64.sqrt();
    let turned = Isometry3::from_parts(
        nalgebra::Translation3::new(0.5 + e + 0.1, 0.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_4),
    );
    let r = dist(&b, &o, &b, &turned);
    assert_close(r.distance, 0.1, 1e-9, "face-edge");
    assert_vector(&r.normal, [-1.0, 0.0, 0.0], 1e-9, "face-edge normal");
    assert_point(&r.p2, [0.6, 0.0, r.p2.z], 1e-9, "edge witness");
    // Edge-edge: both turned 45°, about z and about x respectively, on the diagonal.
    let turned_x = Isometry3::from_parts(
        nalgebra::Translation3::new(e + 0.5 + 0.2, 0.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), FRAC_PI_4),
    );
    let turned_z = Isometry3::from_parts(
        nalgebra::Translation3::new(0.0, 0.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_4),
    );
    let r = dist(&b, &turned_z, &b, &turned_x);
    assert_close(r.distance, 0.2, 1e-9, "edge-face");
    // Touching faces.
    let r = dist(&b, &o, &b, &at(1.0, 0.3, 0.2));
    assert_close(r.distance, 0.0, 1e-9, "touching");
    // Shallow and deep penetration along x.
    let r = dist(&b, &o, &b, &at(0.9, 0.1, 0.05));
    assert_close(r.distance, -0.1, 1e-9, "shallow");
    assert_vector(&r.normal, [-1.0, 0.0, 0.0], 1e-9, "shallow normal");
    let r = dist(&b, &o, &b, &at(0.3, 0.0, 0.0));
    assert_close(r.distance, -0.7, 1e-9, "deep");
    assert_vector(&r.normal, [-1.0, 0.0, 0.0], 1e-9, "deep normal");
}

#[test]
fn concentric_boxes() {
    // Smaller box centred in a larger one: the depth is 0.5 + 0.25 along any axis.
    let big = shape(ShapeKind::Box, &[1.0, 1.0, 1.0]);
    let small = shape(ShapeKind::Box, &[0.5, 0.5, 0.5]);
    let r = pair_distance(&big, &at(0.0, 0.0, 0.0), &small, &at(0.0, 0.0, 0.0));
    assert_consistent(&r, 1e-9, "concentric");
    assert_close(r.distance, -0.75, 1e-9, "concentric depth");
    let max_component = r.normal.abs().max();
    assert_close(max_component, 1.0, 1e-9, "axis-aligned normal");
}

#[test]
fn sphere_cylinder_side_cap_rim_inside() {
    let s = shape(ShapeKind::Sphere, &[0.05]);
    let c = shape(ShapeKind::Cylinder, &[0.4, 0.05]);
    let o = at(0.0, 0.0, 0.0);
    // behaviour.md §F: 0.5 m from the side (axis) of a cylinder [.4, .05] -> 0.4.
    let r = dist_unique(&s, &at(0.5, 0.0, 0.0), &c, &o);
    check(&r, 0.4, [0.45, 0.0, 0.0], [0.05, 0.0, 0.0], [1.0, 0.0, 0.0], TOL);
    // Cap.
    let r = dist_unique(&s, &at(0.01, 0.02, 0.5), &c, &o);
    check(
        &r,
        0.25,
        [0.01, 0.02, 0.45],
        [0.01, 0.02, 0.2],
        [0.0, 0.0, 1.0],
        TOL,
    );
    // Rim (0.05, 0, 0.2).
    let r = dist(&s, &at(0.3, 0.0, 0.4), &c, &o);
    let v = Vector3::new(0.25, 0.0, 0.2);
    let n = v.normalize();
    check(
        &r,
        v.norm() - 0.05,
        (Point3::new(0.3, 0.0, 0.4) - n * 0.05).into(),
        [0.05, 0.0, 0.2],
        n.into(),
        TOL,
    );
    // Centre inside: side depth 0.04 < cap depth 0.1.
    let r = dist_unique(&s, &at(0.01, 0.0, 0.1), &c, &o);
    check(
        &r,
        -0.09,
        [-0.04, 0.0, 0.1],
        [0.05, 0.0, 0.1],
        [1.0, 0.0, 0.0],
        TOL,
    );
}

#[test]
fn ss_cylinder_and_box_cylinder() {
    let s = shape(ShapeKind::Sphere, &[0.05]);
    let c = shape(ShapeKind::SsCylinder, &[0.4, 0.1, 0.02]);
    let r = dist_unique(&s, &at(0.5, 0.0, 0.0), &c, &at(0.0, 0.0, 0.0));
    check(&r, 0.35, [0.45, 0.0, 0.0], [0.1, 0.0, 0.0], [1.0, 0.0, 0.0], TOL);
    let r = dist(&s, &at(0.0, 0.0, 0.5), &c, &at(0.0, 0.0, 0.0));
    assert_close(r.distance, 0.25, TOL, "ssCylinder cap");

    // A box facing the cylinder's side (GJK on a curved core).
    let b = shape(ShapeKind::Box, &[0.2, 0.2, 0.2]);
    let cyl = shape(ShapeKind::Cylinder, &[0.4, 0.1]);
    let r = dist(&b, &at(0.5, 0.0, 0.05), &cyl, &at(0.0, 0.0, 0.0));
    assert_close(r.distance, 0.3, 1e-7, "box-cylinder side");
    assert_vector(&r.normal, [1.0, 0.0, 0.0], 1e-6, "box-cylinder normal");
    assert_close(r.p2.x, 0.1, 1e-7, "witness on the cylinder side");
    // Penetrating the side by 0.03.
    let r = dist(&b, &at(0.17, 0.0, 0.05), &cyl, &at(0.0, 0.0, 0.0));
    assert_close(r.distance, -0.03, 1e-7, "box-cylinder penetration");
    assert_vector(
        &r.normal,
        [1.0, 0.0, 0.0],
        1e-5,
        "box-cylinder penetration normal",
    );
}

#[test]
fn cylinder_cylinder_parallel() {
    let c = shape(ShapeKind::Cylinder, &[0.4, 0.1]);
    let r = dist(&c, &at(0.0, 0.0, 0.0), &c, &at(0.0, 0.5, 0.1));
    assert_close(r.distance, 0.3, 1e-7, "parallel cylinders");
    assert_vector(&r.normal, [0.0, -1.0, 0.0], 1e-6, "parallel cylinders normal");
}

#[test]
fn quad_is_flat() {
    let q = shape(ShapeKind::Quad, &[1.0, 0.6]);
    let s = shape(ShapeKind::Sphere, &[0.1]);
    let o = at(0.0, 0.0, 0.0);
    let r = dist_unique(&s, &at(0.2, 0.1, 0.5), &q, &o);
    check(&r, 0.4, [0.2, 0.1, 0.4], [0.2, 0.1, 0.0], [0.0, 0.0, 1.0], TOL);
    // Centre in the plane, inside the rectangle: the flat core has depth 0 along z.
    let r = dist_unique(&s, &at(0.2, 0.1, 0.0), &q, &o);
    check(&r, -0.1, [0.2, 0.1, -0.1], [0.2, 0.1, 0.0], [0.0, 0.0, 1.0], TOL);
    // Beside the rectangle, in its plane.
    let r = dist_unique(&s, &at(0.8, 0.0, 0.0), &q, &o);
    check(&r, 0.2, [0.7, 0.0, 0.0], [0.5, 0.0, 0.0], [1.0, 0.0, 0.0], TOL);
    // A box resting across the quad (flat core through GJK/EPA).
    let b = shape(ShapeKind::Box, &[0.2, 0.2, 0.2]);
    let r = dist(&b, &at(0.0, 0.0, 0.08), &q, &o);
    assert_close(r.distance, -0.02, 1e-9, "box through quad");
    assert_vector(&r.normal, [0.0, 0.0, 1.0], 1e-9, "box through quad normal");
}

#[test]
fn mesh_hull_matches_box() {
    // The hull of a cube mesh behaves as the box primitive (GJK/EPA vs closed form).
    let mesh = cube_mesh(0.5);
    let hull = Collider::new(ShapeKind::Mesh, &[], Some(&mesh)).unwrap();
    let b = shape(ShapeKind::Box, &[1.0, 1.0, 1.0]);
    let s = shape(ShapeKind::Sphere, &[0.1]);
    let mut rng = common::Rng::new(7);
    for i in 0..300 {
        let pose_s = rng.pose(1.0);
        let pose_b = rng.pose(0.3);
        let exact = pair_distance(&s, &pose_s, &b, &pose_b);
        let via_hull = dist(&s, &pose_s, &hull, &pose_b);
        assert_close(via_hull.distance, exact.distance, 1e-9, &format!("case {i}"));
        assert_vector(
            &via_hull.normal,
            exact.normal.into(),
            1e-6,
            &format!("case {i} normal"),
        );
        assert_point(&via_hull.p2, exact.p2.into(), 1e-6, &format!("case {i} p2"));
    }
}

#[test]
fn ss_cvx_inflates_the_hull() {
    let tetra = Mesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
        ],
        vec![],
    )
    .unwrap();
    let cvx = Collider::new(ShapeKind::SsCvx, &[0.1], Some(&tetra)).unwrap();
    let p = Collider::point();
    // Beyond the slanted face x + y + z = 1: distance (3·0.6 − 1)/√3 − 0.1.
    let r = dist(&p, &at(0.6, 0.6, 0.6), &cvx, &at(0.0, 0.0, 0.0));
    let k = 1.0 / 3.0f64.sqrt();
    assert_close(r.distance, 0.8 * k - 0.1, 1e-9, "ssCvx face");
    assert_vector(&r.normal, [k, k, k], 1e-9, "ssCvx normal");
    // Below the base z = 0, inside the footprint.
    let r = dist(&p, &at(0.2, 0.2, -0.3), &cvx, &at(0.0, 0.0, 0.0));
    assert_close(r.distance, 0.2, 1e-9, "ssCvx base");
    // Inside, nearest to the face x = 0 (depth 0.05) -> -(0.05 + 0.1).
    let r = dist(&p, &at(0.05, 0.2, 0.2), &cvx, &at(0.0, 0.0, 0.0));
    assert_close(r.distance, -0.15, 1e-9, "ssCvx inside");
    assert_vector(&r.normal, [-1.0, 0.0, 0.0], 1e-9, "ssCvx inside normal");
}

#[test]
fn box_capsule() {
    let b = shape(ShapeKind::Box, &[0.4, 0.4, 0.4]);
    let c = shape(ShapeKind::Capsule, &[0.6, 0.05]);
    let o = at(0.0, 0.0, 0.0);
    // Upright capsule beside the +x face.
    let r = dist(&c, &at(0.5, 0.1, 0.2), &b, &o);
    assert_close(r.distance, 0.25, 1e-9, "capsule beside box");
    assert_vector(&r.normal, [1.0, 0.0, 0.0], 1e-9, "capsule beside box normal");
    // Lying capsule (along x) above the box, penetrating 0.02.
    let lying = Isometry3::from_parts(
        nalgebra::Translation3::new(0.1, 0.0, 0.23),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2),
    );
    let r = dist(&c, &lying, &b, &o);
    assert_close(r.distance, -0.02, 1e-9, "capsule on box");
    assert_vector(&r.normal, [0.0, 0.0, 1.0], 1e-9, "capsule on box normal");
}

#[test]
fn non_finite_pose_gives_nan_not_panic() {
    let b = shape(ShapeKind::Box, &[1.0, 1.0, 1.0]);
    let r = pair_distance(&b, &at(f64::NAN, 0.0, 0.0), &b, &at(0.0, 0.0, 0.0));
    assert!(r.distance.is_nan());
}
