//! Shape kinds, size rules and collider construction.

use nalgebra::Point3;
use ry_geo::{check_size, Collider, GeoError, Mesh, ShapeKind};

#[test]
fn values_and_names_follow_ry_st() {
    let expected = [
        ("box", 0),
        ("sphere", 1),
        ("capsule", 2),
        ("mesh", 3),
        ("cylinder", 4),
        ("marker", 5),
        ("pointCloud", 6),
        ("ssCvx", 7),
        ("ssBox", 8),
        ("ssCylinder", 9),
        ("ssBoxElip", 10),
        ("quad", 11),
        ("camera", 12),
        ("sdf", 13),
        ("tensor", 14),
        ("lines", 15),
    ];
    for (name, value) in expected {
        let kind = ShapeKind::from_name(name).unwrap();
        assert_eq!(kind.value(), value);
        assert_eq!(ShapeKind::try_from(value), Ok(kind));
        assert_eq!(kind.to_string(), name);
    }
    assert_eq!(ShapeKind::try_from(-1), Err(-1));
    assert_eq!(ShapeKind::try_from(16), Err(16));
}

#[test]
fn size_lengths() {
    let fixed = [
        (ShapeKind::Sphere, 1),
        (ShapeKind::SsCvx, 1),
        (ShapeKind::Capsule, 2),
        (ShapeKind::Cylinder, 2),
        (ShapeKind::Quad, 2),
        (ShapeKind::Box, 3),
        (ShapeKind::SsCylinder, 3),
        (ShapeKind::SsBox, 4),
        (ShapeKind::SsBoxElip, 7),
    ];
    for (kind, n) in fixed {
        // The rounded kinds end with their corner radius, which must leave a core.
        let mut ok = vec![0.5; n];
        if let Some(r) = ok.last_mut() {
            *r = 0.1;
        }
        check_size(kind, &ok).unwrap_or_else(|e| panic!("{kind}: {e}"));
        match check_size(kind, &vec![0.5; n + 1]) {
            Err(GeoError::WrongSize {
                kind: k,
                expected,
                given,
            }) => {
                assert_eq!((k, expected, given), (kind, n, n + 1));
            }
            other => panic!("{kind}: expected WrongSize, got {other:?}"),
        }
    }
    for kind in [
        ShapeKind::Marker,
        ShapeKind::Mesh,
        ShapeKind::PointCloud,
        ShapeKind::Camera,
    ] {
        check_size(kind, &[]).unwrap();
        check_size(kind, &[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
    }
    let message = check_size(ShapeKind::Box, &[0.1, 0.2, 0.3, 0.4])
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("wrong size attribute") && message.contains("box"),
        "{message}"
    );
}

#[test]
fn size_values() {
    assert!(matches!(
        check_size(ShapeKind::SsBox, &[0.4, 0.2, 0.04, 0.02]),
        Err(GeoError::InvalidSize { .. })
    ));
    assert!(check_size(ShapeKind::SsBox, &[0.4, 0.2, 0.041, 0.02]).is_ok());
    assert!(check_size(ShapeKind::SsBox, &[0.4, 0.2, 0.1, 0.0]).is_ok());
    assert!(check_size(ShapeKind::Box, &[0.4, -0.2, 0.1]).is_err());
    assert!(check_size(ShapeKind::Sphere, &[f64::NAN]).is_err());
    assert!(check_size(ShapeKind::SsCylinder, &[0.4, 0.1, 0.2]).is_err());
    assert!(check_size(ShapeKind::SsCylinder, &[0.4, 0.1, 0.1]).is_ok());
}

#[test]
fn local_aabbs() {
    let cases: [(ShapeKind, &[f64], [f64; 3]); 8] = [
        (ShapeKind::Sphere, &[0.1], [0.1, 0.1, 0.1]),
        (ShapeKind::Capsule, &[0.4, 0.05], [0.05, 0.05, 0.25]),
        (ShapeKind::Box, &[0.4, 0.2, 0.1], [0.2, 0.1, 0.05]),
        (ShapeKind::SsBox, &[0.4, 0.2, 0.1, 0.02], [0.2, 0.1, 0.05]),
        (ShapeKind::Cylinder, &[0.4, 0.05], [0.05, 0.05, 0.2]),
        (ShapeKind::SsCylinder, &[0.4, 0.1, 0.02], [0.1, 0.1, 0.2]),
        (ShapeKind::Quad, &[0.4, 0.2], [0.2, 0.1, 0.0]),
        (ShapeKind::Marker, &[0.3], [0.0, 0.0, 0.0]),
    ];
    for (kind, size, half) in cases {
        let (lo, hi) = Collider::new(kind, size, None).unwrap().local_aabb();
        for k in 0..3 {
            assert!(
                (hi[k] - half[k]).abs() < 1e-15 && (lo[k] + half[k]).abs() < 1e-15,
                "{kind}: {lo:?} {hi:?}"
            );
        }
    }
}

#[test]
fn hull_kinds_need_vertices() {
    for kind in [ShapeKind::Mesh, ShapeKind::PointCloud] {
        assert!(matches!(
            Collider::new(kind, &[], None),
            Err(GeoError::MissingMesh { .. })
        ));
        assert!(matches!(
            Collider::new(kind, &[], Some(&Mesh::default())),
            Err(GeoError::EmptyMesh { .. })
        ));
    }
    assert!(matches!(
        Collider::new(ShapeKind::SsCvx, &[0.1], None),
        Err(GeoError::MissingMesh { .. })
    ));
    let bad = Mesh {
        vertices: vec![Point3::new(f64::INFINITY, 0.0, 0.0)],
        triangles: vec![],
        colors: None,
    };
    assert!(matches!(
        Collider::new(ShapeKind::Mesh, &[], Some(&bad)),
        Err(GeoError::InvalidMesh { .. })
    ));
    assert!(matches!(
        Collider::new(ShapeKind::Sdf, &[], None),
        Err(GeoError::UnsupportedShape { .. })
    ));
    // ssCvx: hull of the core points, inflated.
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
    let c = Collider::new(ShapeKind::SsCvx, &[0.1], Some(&tetra)).unwrap();
    assert_eq!(c.radius(), 0.1);
    assert_eq!(
        c.local_aabb(),
        (Point3::new(-0.1, -0.1, -0.1), Point3::new(1.1, 1.1, 1.1))
    );
    assert_eq!(c.core_vertices().map(<[_]>::len), Some(4));
}
