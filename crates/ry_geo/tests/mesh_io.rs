//! Mesh readers: every format on small files with known geometry (volumes, boxes, colors),
//! binary variants written by the test, and error reporting.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a failed unwrap is a failed test"
)]

use nalgebra::{Point3, Vector3};
use ry_geo::{load_mesh, parse_mesh, GeoError, Mesh, MeshFormat, MeshLocation};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn scratch(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("ry_geo_{name}"))
}

/// Signed volume by the divergence theorem: positive for outward-oriented closed meshes.
fn volume(m: &Mesh) -> f64 {
    m.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| m.vertices[i as usize].coords);
            a.dot(&b.cross(&c)) / 6.0
        })
        .sum()
}

fn assert_unit_cube(m: &Mesh) {
    assert_eq!(m.vertices.len(), 8);
    assert_eq!(m.triangles.len(), 12);
    assert!((volume(m) - 1.0).abs() < 1e-12, "volume {}", volume(m));
    assert_eq!(
        m.bounding_box(),
        Some((Point3::new(-0.5, -0.5, -0.5), Point3::new(0.5, 0.5, 0.5)))
    );
}

const TETRA: [[f32; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
const TETRA_FACES: [[usize; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

#[test]
fn stl_ascii_tetrahedron() {
    let m = load_mesh(&data("tetra_ascii.stl")).unwrap();
    assert_eq!(m.vertices.len(), 4, "shared corners are merged");
    assert_eq!(m.triangles.len(), 4);
    assert!((volume(&m) - 1.0 / 6.0).abs() < 1e-12);
    assert!(m.colors.is_none());
}

#[test]
fn stl_binary_tetrahedron() {
    // A binary file whose header starts with "solid", as many exporters write it.
    let mut bytes = b"solid but binary".to_vec();
    bytes.resize(80, b' ');
    bytes.extend_from_slice(&4u32.to_le_bytes());
    for face in TETRA_FACES {
        bytes.extend_from_slice(&[0u8; 12]);
        for i in face {
            for c in TETRA[i] {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
        bytes.extend_from_slice(&[0u8; 2]);
    }
    let path = scratch("tetra_binary.STL");
    std::fs::write(&path, &bytes).unwrap();
    let m = load_mesh(&path).unwrap();
    assert_eq!(m.vertices.len(), 4);
    assert_eq!(m.triangles.len(), 4);
    assert!((volume(&m) - 1.0 / 6.0).abs() < 1e-12);

    // Truncated: one byte short of the announced size, and no "solid" text either.
    let mut broken = bytes.clone();
    broken[0] = b'x';
    broken.pop();
    match parse_mesh(&broken, MeshFormat::Stl) {
        Err(GeoError::MeshParse {
            location: MeshLocation::Byte(80),
            message,
            ..
        }) => {
            assert!(message.contains("announces 4 triangles"), "{message}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn obj_cube_with_every_corner_form() {
    assert_unit_cube(&load_mesh(&data("cube.obj")).unwrap());
}

#[test]
fn obj_vertex_colors() {
    let m = load_mesh(&data("colored_triangle.obj")).unwrap();
    assert_eq!(m.triangles, vec![[0, 1, 2]]);
    assert_eq!(
        m.colors,
        Some(vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    );
}

#[test]
fn obj_errors_name_the_line() {
    let text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n";
    match parse_mesh(text, MeshFormat::Obj) {
        Err(GeoError::MeshParse {
            location: MeshLocation::LineColumn(4, 7),
            message,
            ..
        }) => assert_eq!(message, "face index 4 but the file has 3 vertices"),
        other => panic!("expected an error at line 4, column 7, got {other:?}"),
    }
    let text = b"v 0 0 0\nv 1 zero 0\n";
    match parse_mesh(text, MeshFormat::Obj) {
        Err(GeoError::MeshParse {
            location: MeshLocation::LineColumn(2, 5),
            message,
            ..
        }) => assert_eq!(message, "vertex coordinate 'zero' is not a number"),
        other => panic!("expected an error at line 2, got {other:?}"),
    }
    assert!(parse_mesh(b"v 0 0 0\nf 1 -5 1\n", MeshFormat::Obj).is_err());
}

#[test]
fn ply_ascii_cube_with_colors_and_extra_data() {
    let m = load_mesh(&data("cube_ascii.ply")).unwrap();
    assert_unit_cube(&m);
    let colors = m.colors.as_ref().unwrap();
    assert_eq!(colors[0], [1.0, 0.0, 0.0]);
    assert_eq!(colors[3], [1.0, 1.0, 1.0]);
    assert!(
        (colors[5][0] - 0.2).abs() < 1e-6
            && (colors[5][1] - 0.4).abs() < 1e-6
            && (colors[5][2] - 0.6).abs() < 1e-6
    );
}

fn cube_corners() -> Vec<[f64; 3]> {
    let mut v = Vec::new();
    for (x, y, z) in [
        (-1, -1, -1),
        (1, -1, -1),
        (1, 1, -1),
        (-1, 1, -1),
        (-1, -1, 1),
        (1, -1, 1),
        (1, 1, 1),
        (-1, 1, 1),
    ] {
        v.push([0.5 * f64::from(x), 0.5 * f64::from(y), 0.5 * f64::from(z)]);
    }
    v
}

const CUBE_QUADS: [[i32; 4]; 6] = [
    [0, 3, 2, 1],
    [4, 5, 6, 7],
    [0, 1, 5, 4],
    [2, 3, 7, 6],
    [0, 4, 7, 3],
    [1, 2, 6, 5],
];

fn binary_ply(big_endian: bool) -> Vec<u8> {
    let format = if big_endian {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let header = format!(
        "ply\nformat {format} 1.0\ncomment double coordinates, an int16 property to skip\n\
         element vertex 8\nproperty double x\nproperty double y\nproperty double z\n\
         property short flags\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n\
         element face 6\nproperty list uchar uint vertex_indices\nend_header\n"
    );
    let mut bytes = header.into_bytes();
    let put = |bytes: &mut Vec<u8>, le: &[u8]| {
        let mut b = le.to_vec();
        if big_endian {
            b.reverse();
        }
        bytes.extend_from_slice(&b);
    };
    for (i, p) in cube_corners().iter().enumerate() {
        for c in p {
            put(&mut bytes, &c.to_le_bytes());
        }
        put(&mut bytes, &(-7i16).to_le_bytes());
        bytes.extend_from_slice(&[u8::try_from(i * 30).unwrap(), 0, 255]);
    }
    for q in CUBE_QUADS {
        bytes.push(4);
        for i in q {
            put(&mut bytes, &u32::try_from(i).unwrap().to_le_bytes());
        }
    }
    bytes
}

#[test]
fn ply_binary_little_and_big_endian() {
    for big in [false, true] {
        let path = scratch(if big { "cube_be.ply" } else { "cube_le.ply" });
        std::fs::write(&path, binary_ply(big)).unwrap();
        let m = load_mesh(&path).unwrap();
        assert_unit_cube(&m);
        let colors = m.colors.unwrap();
        assert!((colors[2][0] - 60.0 / 255.0).abs() < 1e-6);
        assert_eq!(colors[7][2], 1.0);
    }
}

#[test]
fn ply_binary_truncated_reports_byte_offset() {
    let mut bytes = binary_ply(false);
    let full = bytes.len();
    bytes.truncate(full - 3);
    match parse_mesh(&bytes, MeshFormat::Ply) {
        Err(GeoError::MeshParse {
            location: MeshLocation::Byte(at),
            ..
        }) => {
            assert!(
                at as usize >= full - 4 && at as usize <= full - 3,
                "offset {at} of {full}"
            );
        }
        other => panic!("expected a byte-located error, got {other:?}"),
    }
}

#[test]
fn ply_header_errors_name_the_line() {
    let text = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n0\n";
    match parse_mesh(text, MeshFormat::Ply) {
        Err(GeoError::MeshParse {
            location: MeshLocation::Line(4),
            message,
            ..
        }) => {
            assert!(message.contains("quad"), "{message}");
        }
        other => panic!("expected an error at line 4, got {other:?}"),
    }
}

#[test]
fn file_errors() {
    match load_mesh(Path::new("/nonexistent/dir/mesh.stl")) {
        Err(GeoError::MeshUnreadable { path, source }) => {
            assert_eq!(path, Path::new("/nonexistent/dir/mesh.stl"));
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("expected MeshUnreadable, got {other:?}"),
    }
    match load_mesh(Path::new("model.3ds")) {
        Err(GeoError::UnsupportedExtension { extension, .. }) => assert_eq!(extension, "3ds"),
        other => panic!("expected UnsupportedExtension, got {other:?}"),
    }
}

#[test]
fn convex_hull_of_a_cube_with_interior_points() {
    let mut m = load_mesh(&data("cube.obj")).unwrap();
    m.vertices.push(Point3::new(0.1, -0.2, 0.3));
    m.vertices.push(Point3::new(0.0, 0.0, 0.0));
    m.vertices.push(Point3::new(0.5, 0.5, 0.5));
    let hull = m.convex_hull();
    assert_eq!(
        hull.vertices.len(),
        8,
        "interior and duplicate points are dropped"
    );
    assert!((volume(&hull) - 1.0).abs() < 1e-12, "outward hull of volume 1");
    assert_eq!(hull.bounding_box(), m.bounding_box());
}

#[test]
fn convex_hull_of_degenerate_sets() {
    let flat = Mesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(2.0, 0.0, 0.0),
        ],
        vec![],
    )
    .unwrap();
    let hull = flat.convex_hull();
    assert_eq!(hull.vertices.len(), 3);
    assert!(Mesh::default().convex_hull().vertices.is_empty());
}

#[test]
fn scale_and_bounding_box() {
    let mut m = load_mesh(&data("cube.obj")).unwrap();
    m.scale(Vector3::new(2.0, 1.0, -0.5));
    assert_eq!(
        m.bounding_box(),
        Some((Point3::new(-1.0, -0.5, -0.25), Point3::new(1.0, 0.5, 0.25)))
    );
    assert!(
        (volume(&m) - 1.0).abs() < 1e-12,
        "mirrored mesh stays outward (volume 2 · 1 · 0.5)"
    );
    assert_eq!(Mesh::default().bounding_box(), None);
}
