//! Flat, one-dimensional and single-point cores, coincident and touching configurations:
//! the cases where GJK/EPA are fragile. Every result must be exact, finite and consistent.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a failed unwrap is a failed test"
)]

mod common;

use common::{assert_close, assert_consistent, assert_point};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use ry_geo::{pair_distance, Collider, Mesh, ShapeKind};

fn prim(kind: ShapeKind, size: &[f64]) -> Collider {
    Collider::new(kind, size, None).unwrap()
}

fn hull(points: Vec<Point3<f64>>) -> Collider {
    Collider::new(
        ShapeKind::Mesh,
        &[],
        Some(&Mesh {
            vertices: points,
            triangles: vec![],
            colors: None,
        }),
    )
    .unwrap()
}

fn rotated(axis: Vector3<f64>, angle: f64, at: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(at[0], at[1], at[2]),
        UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle),
    )
}

/// Name, A, pose of A, B, pose of B, expected signed distance.
type Case<'a> = (
    &'a str,
    &'a Collider,
    Isometry3<f64>,
    &'a Collider,
    Isometry3<f64>,
    f64,
);

#[test]
fn degenerate_configurations() {
    let quad = prim(ShapeKind::Quad, &[1.0, 1.0]);
    let cube = prim(ShapeKind::Box, &[1.0, 1.0, 1.0]);
    let capsule = prim(ShapeKind::Capsule, &[0.5, 0.1]);
    let stick = hull(vec![Point3::new(0.0, 0.0, -0.2), Point3::new(0.0, 0.0, 0.2)]);
    let disc = hull(
        (0..20)
            .map(|i| {
                let a = f64::from(i) * std::f64::consts::TAU / 20.0;
                Point3::new(0.3 * a.cos(), 0.3 * a.sin(), 0.0)
            })
            .collect(),
    );
    let single = Collider::new(
        ShapeKind::PointCloud,
        &[],
        Some(&Mesh {
            vertices: vec![Point3::new(0.1, 0.0, 0.0)],
            triangles: vec![],
            colors: None,
        }),
    )
    .unwrap();
    let o = Isometry3::identity();
    let t = Isometry3::translation;
    let tilt = 0.7f64;
    let cases: Vec<Case<'_>> = vec![
        ("coplanar quads", &quad, o, &quad, t(0.3, 0.2, 0.0), 0.0),
        ("identical quads", &quad, o, &quad, o, 0.0),
        // Plates crossing along x: lift one by the other's height 0.5·sin(tilt).
        (
            "crossing quads",
            &quad,
            o,
            &quad,
            rotated(Vector3::x(), tilt, [0.0; 3]),
            -0.5 * tilt.sin(),
        ),
        ("stacked quads", &quad, o, &quad, t(0.3, 0.2, 0.5), 0.5),
        ("identical boxes", &cube, o, &cube, o, -1.0),
        ("quad through box", &cube, o, &quad, o, -0.5),
        (
            "boxes touching at a corner",
            &cube,
            o,
            &cube,
            t(1.0, 1.0, 1.0),
            0.0,
        ),
        (
            "boxes touching along an edge",
            &cube,
            o,
            &cube,
            t(1.0, 1.0, 0.3),
            0.0,
        ),
        (
            "capsule lying in a quad",
            &capsule,
            rotated(Vector3::y(), std::f64::consts::FRAC_PI_2, [0.1, 0.0, 0.0]),
            &quad,
            o,
            -0.1,
        ),
        ("stick through quad", &stick, o, &quad, o, -0.2),
        (
            "crossing sticks",
            &stick,
            o,
            &stick,
            rotated(Vector3::x(), tilt, [0.0; 3]),
            0.0,
        ),
        ("stick inside capsule", &stick, o, &capsule, o, -0.1),
        ("overlapping discs", &disc, o, &disc, t(0.1, 0.0, 0.0), 0.0),
        ("disc on quad", &disc, o, &quad, o, 0.0),
        ("single points", &single, o, &single, o, 0.0),
        ("single point in box", &single, o, &cube, o, -0.4),
        ("single point on disc", &single, o, &disc, o, 0.0),
        ("disc touching box", &disc, t(0.0, 0.0, 0.5), &cube, o, 0.0),
    ];
    for (name, a, pa, b, pb, expected) in cases {
        let r = pair_distance(a, &pa, b, &pb);
        assert_consistent(&r, 1e-7, name);
        assert_close(r.distance, expected, 1e-9, name);
        let s = pair_distance(b, &pb, a, &pa);
        assert_consistent(&s, 1e-7, name);
        assert_close(s.distance, expected, 1e-9, &format!("{name} (swapped)"));
    }
}

#[test]
fn single_point_hull_witnesses_are_the_point() {
    let single = Collider::new(
        ShapeKind::PointCloud,
        &[],
        Some(&Mesh {
            vertices: vec![Point3::new(0.1, 0.0, 0.0)],
            triangles: vec![],
            colors: None,
        }),
    )
    .unwrap();
    let r = pair_distance(&single, &Isometry3::identity(), &single, &Isometry3::identity());
    assert_point(&r.p1, [0.1, 0.0, 0.0], 1e-12, "p1");
    assert_point(&r.p2, [0.1, 0.0, 0.0], 1e-12, "p2");
}

#[test]
fn stick_through_quad_witnesses() {
    // The stick (z ∈ ±0.2) pierces the plate: A leaves upward by 0.2; its witness is its
    // lower end, B's the plate point below it.
    let quad = prim(ShapeKind::Quad, &[1.0, 1.0]);
    let stick = hull(vec![Point3::new(0.0, 0.0, -0.2), Point3::new(0.0, 0.0, 0.2)]);
    let r = pair_distance(&stick, &Isometry3::identity(), &quad, &Isometry3::identity());
    assert_close(r.normal.z.abs(), 1.0, 1e-9, "normal along z");
    assert_point(
        &r.p1,
        [0.0, 0.0, -0.2 * r.normal.z],
        1e-9,
        "p1 at the stick's end",
    );
    assert_point(&r.p2, [0.0, 0.0, 0.0], 1e-9, "p2 on the plate");
}
