//! Mesh files that lie: counts that no file size can hold, instancing that explodes,
//! offsets that overflow, non-finite numbers, empty meshes, and paths that are not regular
//! files. Each gives a `GeoError` naming where (line and column, or byte) and the sizes
//! involved, quickly and without allocating what the file claims.

#![allow(
    clippy::unwrap_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failed unwrap is a failed test"
)]

use ry_geo::{load_mesh, parse_mesh, GeoError, MeshFormat, MeshLocation, MAX_MESH_FILE_BYTES};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("ry_geo_untrusted");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The location and message of a parse error (fails the test for anything else).
fn parse_error(result: Result<ry_geo::Mesh, GeoError>) -> (MeshLocation, String) {
    match result {
        Err(GeoError::MeshParse {
            location, message, ..
        }) => (location, message),
        other => panic!("expected a MeshParse error, got {other:?}"),
    }
}

fn binary_stl(header: &[u8], triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut bytes = header.to_vec();
    bytes.resize(80, b' ');
    bytes.extend_from_slice(&(triangles.len() as u32).to_le_bytes());
    for t in triangles {
        bytes.extend_from_slice(&[0u8; 12]);
        for p in t {
            for c in p {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
        bytes.extend_from_slice(&[0u8; 2]);
    }
    bytes
}

const TRIANGLE: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

// ---------------------------------------------------------------------------------- PLY

#[test]
fn ply_ascii_header_claiming_10e12_vertices_is_rejected_before_allocating() {
    let text = b"ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n";
    let (location, message) = parse_error(parse_mesh(text, MeshFormat::Ply));
    assert_eq!(location, MeshLocation::Line(3), "the element line");
    assert_eq!(
        message,
        "element 'vertex' announces 1000000000000 records of at least 6 bytes each, but only 6 bytes follow the header"
    );
}

#[test]
fn ply_binary_header_claiming_10e12_faces_is_rejected_before_allocating() {
    // The compact layout (float xyz, uchar/int face lists) has its own fast reader.
    let mut bytes = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1000000000000\nproperty list uchar int vertex_indices\nend_header\n".to_vec();
    for p in TRIANGLE {
        for c in p {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    bytes.push(3);
    for i in [0i32, 1, 2] {
        bytes.extend_from_slice(&i.to_le_bytes());
    }
    let (location, message) = parse_error(parse_mesh(&bytes, MeshFormat::Ply));
    assert_eq!(location, MeshLocation::Line(7));
    assert_eq!(
        message,
        "element 'face' announces 1000000000000 records of at least 1 bytes each, but only 49 bytes follow the header (36 of them taken by the elements before)"
    );
    // Big endian goes through the general reader: the same check.
    let swapped = String::from_utf8_lossy(&bytes).replace("binary_little_endian", "binary_big_endian");
    let (location, _) = parse_error(parse_mesh(swapped.as_bytes(), MeshFormat::Ply));
    assert_eq!(location, MeshLocation::Line(7));
}

#[test]
fn ply_element_without_properties_and_a_huge_count_is_not_looped_over() {
    let text = b"ply\nformat ascii 1.0\nelement nothing 18446744073709551615\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let started = Instant::now();
    let mesh = parse_mesh(text, MeshFormat::Ply).unwrap();
    assert!(started.elapsed() < Duration::from_secs(1));
    assert_eq!(mesh.triangles, vec![[0, 1, 2]]);
}

#[test]
fn ply_with_cr_only_line_ends_reads_and_reports_lines() {
    let text = b"ply\rformat ascii 1.0\relement vertex 3\rproperty float x\rproperty float y\rproperty float z\rend_header\r0 0 0\r1 0 0\r0 1 nan\r";
    let (location, message) = parse_error(parse_mesh(text, MeshFormat::Ply));
    assert_eq!(location, MeshLocation::Line(10));
    assert_eq!(message, "'nan' is not a finite number");
}

#[test]
fn ply_point_cloud_without_faces_is_a_mesh_of_vertices() {
    let text = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 2 3\n";
    let mesh = parse_mesh(text, MeshFormat::Ply).unwrap();
    assert_eq!(mesh.vertices.len(), 2);
    assert!(mesh.triangles.is_empty());
}

#[test]
fn ply_without_vertices_is_rejected() {
    let text = b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nend_header\n";
    let (location, message) = parse_error(parse_mesh(text, MeshFormat::Ply));
    assert_eq!(location, MeshLocation::Byte(0));
    assert_eq!(message, "the file holds no vertices");
}

// ---------------------------------------------------------------------------------- STL

#[test]
fn stl_binary_whose_header_starts_with_solid_and_has_a_trailing_newline_loads() {
    let mut bytes = binary_stl(b"solid exported by a CAD tool", &[TRIANGLE, TRIANGLE]);
    bytes.push(b'\n');
    let mesh = parse_mesh(&bytes, MeshFormat::Stl).unwrap();
    assert_eq!(mesh.triangles.len(), 2);
    assert_eq!(mesh.vertices.len(), 3);
}

#[test]
fn stl_binary_whose_header_is_a_solid_line_loads() {
    // "solid name\n" then binary data that does not continue with "facet".
    let bytes = binary_stl(b"solid part\nCOLOR=\x7f\x7f\x7f\xff", &[TRIANGLE]);
    let mesh = parse_mesh(&bytes, MeshFormat::Stl).unwrap();
    assert_eq!(mesh.triangles.len(), 1);
}

#[test]
fn stl_binary_announcing_more_triangles_than_it_holds_names_the_sizes() {
    let mut bytes = binary_stl(b"binary", &[TRIANGLE]);
    bytes[80..84].copy_from_slice(&1_000_000u32.to_le_bytes());
    bytes.extend_from_slice(&[0; 7]);
    let (location, message) = parse_error(parse_mesh(&bytes, MeshFormat::Stl));
    assert_eq!(location, MeshLocation::Byte(80));
    assert_eq!(
        message,
        "neither ASCII STL nor binary STL: as binary STL the header announces 1000000 triangles (50000084 bytes) but the file has 141 bytes"
    );
}

#[test]
fn stl_without_triangles_is_rejected() {
    for bytes in [b"solid empty\nendsolid empty\n".to_vec(), binary_stl(b"", &[])] {
        let (location, message) = parse_error(parse_mesh(&bytes, MeshFormat::Stl));
        assert_eq!(location, MeshLocation::Byte(0));
        assert_eq!(message, "the STL file holds no triangles");
    }
}

#[test]
fn stl_non_finite_coordinates_name_the_triangle_and_where() {
    let bytes = binary_stl(
        b"",
        &[TRIANGLE, [[0.0, 0.0, 0.0], [1.0, f32::NAN, 0.0], [0.0, 1.0, 0.0]]],
    );
    let (location, message) = parse_error(parse_mesh(&bytes, MeshFormat::Stl));
    assert_eq!(location, MeshLocation::Byte(84 + 50 + 12 + 12));
    assert_eq!(message, "triangle 1, corner 1: coordinate NaN is not finite");
    let text = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 inf 0\nendloop\nendfacet\nendsolid t\n";
    let (location, message) = parse_error(parse_mesh(text, MeshFormat::Stl));
    assert_eq!(location, MeshLocation::Line(6));
    assert_eq!(message, "triangle 0, corner 2: coordinate inf is not finite");
}

#[test]
fn stl_ascii_syntax_errors_name_the_line() {
    let text =
        b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\nendloop\nendfacet\nendsolid t\n";
    let (location, message) = parse_error(parse_mesh(text, MeshFormat::Stl));
    assert_eq!(location, MeshLocation::Line(5));
    assert!(message.starts_with("ASCII STL: "), "{message}");
}

// ---------------------------------------------------------------------------------- OBJ

#[test]
fn obj_non_finite_numbers_name_line_and_column() {
    for (text, column, token) in [
        (&b"v 0 0 0\nv 1e999 0 0\n"[..], 3, "1e999"),
        (b"v 0 0 0\nv 1 0  nan\n", 8, "nan"),
        (b"v 0 0 0\nv 1 0 0 inf 0 0\n", 9, "inf"),
    ] {
        let (location, message) = parse_error(parse_mesh(text, MeshFormat::Obj));
        assert_eq!(location, MeshLocation::LineColumn(2, column), "{token}");
        assert_eq!(message, format!("vertex coordinate '{token}' is not finite"));
    }
}

#[test]
fn obj_with_cr_only_line_ends_reports_the_right_line() {
    let text = b"v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 0\r";
    let (location, message) = parse_error(parse_mesh(text, MeshFormat::Obj));
    assert_eq!(location, MeshLocation::LineColumn(4, 7));
    assert_eq!(message, "face index 0 (OBJ indices start at 1)");
}

#[test]
fn obj_keeps_f64_precision() {
    let text = b"v 0.1 0.2 0.30000000000000004\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let mesh = parse_mesh(text, MeshFormat::Obj).unwrap();
    assert_eq!(
        mesh.vertices[0].coords.as_slice(),
        &[0.1, 0.2, 0.300_000_000_000_000_04]
    );
}

#[test]
fn obj_huge_and_relative_indices_are_errors_not_overflows() {
    for (text, message) in [
        (
            &b"v 0 0 0\nf 1 1 9223372036854775807\n"[..],
            "face index 9223372036854775807 is too large",
        ),
        (
            b"v 0 0 0\nf 1 1 -9223372036854775808\n",
            "relative face index -9223372036854775808 points before the first vertex (1 read so far)",
        ),
        (b"v 0 0 0\nf 1 1 2\n", "face index 2 but the file has 1 vertices"),
    ] {
        let (_, got) = parse_error(parse_mesh(text, MeshFormat::Obj));
        assert_eq!(got, message);
    }
    // Texture and normal indices are never used, however large.
    let text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/9223372036854775807/-9223372036854775808 2 3\n";
    assert_eq!(parse_mesh(text, MeshFormat::Obj).unwrap().triangles.len(), 1);
}

#[test]
fn obj_materials_give_per_vertex_colors() {
    let dir = scratch("mtl");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("colors.mtl"),
        "newmtl red\nKd 1 0 0\nnewmtl broken\nKd 1 0\nnewmtl green\nKd 0 1 0\n",
    )
    .unwrap();
    let obj = "mtllib colors.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nusemtl red\nf 1 2 3\nusemtl green\nf 1 2 4\nusemtl broken\nf 2 3 4\n";
    std::fs::write(dir.join("two.obj"), obj).unwrap();
    let mesh = load_mesh(&dir.join("two.obj")).unwrap();
    assert_eq!(mesh.triangles.len(), 3);
    let colors = mesh.colors.unwrap();
    let color_of = |t: usize| colors[mesh.triangles[t][0] as usize];
    assert_eq!(color_of(0), [1.0, 0.0, 0.0]);
    assert_eq!(color_of(1), [0.0, 1.0, 0.0]);
    // `Kd 1 0` (two numbers) is no color: the default gray.
    assert_eq!(color_of(2), [0.8, 0.8, 0.8]);
    // In memory, or with the .mtl missing: no colors.
    assert!(parse_mesh(obj.as_bytes(), MeshFormat::Obj)
        .unwrap()
        .colors
        .is_none());
    std::fs::write(dir.join("lost.obj"), obj.replace("colors.mtl", "missing.mtl")).unwrap();
    assert!(load_mesh(&dir.join("lost.obj")).unwrap().colors.is_none());
}

#[test]
fn obj_without_faces_is_a_point_set_and_without_vertices_an_error() {
    let mesh = parse_mesh(b"v 0 0 0\nv 1 2 3\n", MeshFormat::Obj).unwrap();
    assert_eq!(mesh.vertices.len(), 2);
    let (_, message) = parse_error(parse_mesh(b"# nothing\n", MeshFormat::Obj));
    assert_eq!(message, "the file holds no vertices");
}

// ---------------------------------------------------------------------------------- DAE

fn dae(library_nodes: &str, scene: &str) -> String {
    format!(
        r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_geometries>
    <geometry id="tri"><mesh>
      <source id="pos"><float_array id="arr" count="9">0 0 0 1 0 0 0 1 0</float_array>
        <technique_common><accessor source="#arr" count="3" stride="3"/></technique_common></source>
      <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_nodes>{library_nodes}</library_nodes>
  <library_visual_scenes><visual_scene id="s">{scene}</visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##
    )
}

#[test]
fn dae_instance_fan_out_hits_the_budget_quickly() {
    // 40 nodes, each instancing the next twice: 2^40 instances without a cycle.
    let mut nodes = String::new();
    for i in 0..40 {
        nodes.push_str(&format!(
            "<node id=\"n{i}\"><instance_node url=\"#n{next}\"/><instance_node url=\"#n{next}\"/></node>\n",
            next = i + 1
        ));
    }
    nodes.push_str("<node id=\"n40\"><instance_geometry url=\"#tri\"/></node>");
    let text = dae(&nodes, "<node id=\"top\"><instance_node url=\"#n0\"/></node>");
    let started = Instant::now();
    let (location, message) = parse_error(parse_mesh(text.as_bytes(), MeshFormat::Dae));
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "{:?}",
        started.elapsed()
    );
    assert!(
        message.contains("more than 16777216 vertices") || message.contains("more than 65536 node instances"),
        "{message}"
    );
    assert!(matches!(location, MeshLocation::LineColumn(..)), "{location:?}");
}

#[test]
fn dae_instance_cycle_is_a_depth_error() {
    let text = dae(
        "<node id=\"a\"><instance_node url=\"#b\"/></node><node id=\"b\"><instance_node url=\"#a\"/></node>",
        "<node id=\"top\"><instance_node url=\"#a\"/></node>",
    );
    let (location, message) = parse_error(parse_mesh(text.as_bytes(), MeshFormat::Dae));
    assert_eq!(
        message,
        "nodes nested deeper than 64 levels (an <instance_node> cycle?)"
    );
    assert_eq!(
        location,
        MeshLocation::LineColumn(11, 18),
        "node a, where the cycle closes"
    );
}

#[test]
fn dae_offsets_and_strides_that_overflow_are_errors() {
    let base = dae("", "<node><instance_geometry url=\"#tri\"/></node>");
    for (from, to, message) in [
        (
            "offset=\"0\"/><p>",
            "offset=\"18446744073709551615\"/><p>",
            "<triangles>: input offset 18446744073709551615 is too large (instanced at line 12)",
        ),
        (
            "offset=\"0\"/><p>",
            "offset=\"99999999999999999999\"/><p>",
            "<input offset=\"99999999999999999999\">: not a non-negative integer (instanced at line 12)",
        ),
        (
            "stride=\"3\"",
            "stride=\"18446744073709551615\"",
            "<triangles>: vertex index 1 but the source has 1 points (instanced at line 12)",
        ),
        (
            "<p>0 1 2</p>",
            "<p>0 1 4294967295</p>",
            "<triangles>: vertex index 4294967295 but the source has 3 points (instanced at line 12)",
        ),
    ] {
        let text = base.replace(from, to);
        assert_ne!(text, base);
        let (_, got) = parse_error(parse_mesh(text.as_bytes(), MeshFormat::Dae));
        assert_eq!(got, message);
    }
}

#[test]
fn dae_transforms_that_overflow_to_infinity_are_errors() {
    let text = dae(
        "",
        "<node><scale>1e300 1 1</scale><node><scale>1e300 1 1</scale><instance_geometry url=\"#tri\"/></node></node>",
    );
    let (_, message) = parse_error(parse_mesh(text.as_bytes(), MeshFormat::Dae));
    assert_eq!(
        message,
        "<triangles>: point 0 is not finite after the node transforms (instanced at line 12)"
    );
}

#[test]
fn dae_dtd_and_entities_are_refused() {
    let text = "<?xml version=\"1.0\"?>\n<!DOCTYPE COLLADA [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">]>\n<COLLADA>&b;</COLLADA>";
    let (_, message) = parse_error(parse_mesh(text.as_bytes(), MeshFormat::Dae));
    assert_eq!(message, "XML: XML with DTD detected");
}

#[test]
fn dae_deep_xml_nesting_does_not_overflow_the_stack() {
    let depth = 200_000;
    let text = format!(
        "<COLLADA>{}{}</COLLADA>",
        "<a>".repeat(depth),
        "</a>".repeat(depth)
    );
    let (_, message) = parse_error(parse_mesh(text.as_bytes(), MeshFormat::Dae));
    assert_eq!(message, "the file holds no vertices");
    let text = dae(
        "",
        &format!(
            "{}<instance_geometry url=\"#tri\"/>{}",
            "<node>".repeat(100),
            "</node>".repeat(100)
        ),
    );
    let (_, message) = parse_error(parse_mesh(text.as_bytes(), MeshFormat::Dae));
    assert_eq!(
        message,
        "nodes nested deeper than 64 levels (an <instance_node> cycle?)"
    );
}

// ----------------------------------------------------------------------- files on disk

#[cfg(unix)]
#[test]
fn a_named_pipe_is_refused_without_blocking() {
    let path = scratch("pipe.stl");
    let _ = std::fs::remove_file(&path);
    let made = std::process::Command::new("mkfifo").arg(&path).status().unwrap();
    assert!(made.success());
    let started = Instant::now();
    match load_mesh(&path) {
        Err(GeoError::NotARegularFile { kind, path: p }) => {
            assert_eq!(kind, "named pipe");
            assert_eq!(p, path);
        }
        other => panic!("expected NotARegularFile, got {other:?}"),
    }
    assert!(started.elapsed() < Duration::from_secs(2));
    let message = load_mesh(&path).unwrap_err().to_string();
    assert!(
        message.ends_with("pipe.stl': it is a named pipe, not a regular file"),
        "{message}"
    );
}

#[cfg(unix)]
#[test]
fn a_symlink_to_dev_zero_or_a_directory_is_refused() {
    let link = scratch("zero.ply");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    match load_mesh(&link) {
        Err(GeoError::NotARegularFile { kind, .. }) => assert_eq!(kind, "character device"),
        other => panic!("expected NotARegularFile, got {other:?}"),
    }
    let dir = scratch("directory.obj");
    std::fs::create_dir_all(&dir).unwrap();
    match load_mesh(&dir) {
        Err(GeoError::NotARegularFile { kind, .. }) => assert_eq!(kind, "directory"),
        other => panic!("expected NotARegularFile, got {other:?}"),
    }
}

#[test]
fn a_file_over_the_size_limit_is_refused_unread() {
    let path = scratch("huge.stl");
    let file = std::fs::File::create(&path).unwrap();
    // Sparse: no disk space is used.
    file.set_len(MAX_MESH_FILE_BYTES + 1).unwrap();
    drop(file);
    let started = Instant::now();
    match load_mesh(&path) {
        Err(GeoError::FileTooLarge { size, limit, .. }) => {
            assert_eq!(size, MAX_MESH_FILE_BYTES + 1);
            assert_eq!(limit, MAX_MESH_FILE_BYTES);
        }
        other => panic!("expected FileTooLarge, got {other:?}"),
    }
    assert!(started.elapsed() < Duration::from_secs(1));
    std::fs::remove_file(&path).unwrap();
}
