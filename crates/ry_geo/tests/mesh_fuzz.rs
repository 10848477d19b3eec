//! Bounded fuzzing of every mesh reader inside `cargo test`: valid seed files of each
//! format (STL ASCII and binary, OBJ, PLY ASCII and binary little/big endian, COLLADA)
//! are mutated byte-wise and token-wise (with the numbers that break readers: huge counts,
//! 2^32 and 2^64 boundaries, NaN, negative indices), random bytes are thrown at each, and
//! PLY headers and COLLADA index attributes are generated. Every input must give a valid
//! mesh or a `MeshParse` error: never a panic, a hang or a huge allocation.
//!
//! Seeded and bounded: `PROPTEST_CASES` (default 300 per property) and
//! `PROPTEST_RNG_SEED` choose the run; the default takes a few seconds.

#![allow(clippy::unwrap_used, clippy::panic, reason = "property helpers fail loudly")]

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use ry_geo::{parse_mesh, GeoError, MeshFormat};

fn check(bytes: &[u8], format: MeshFormat) {
    match parse_mesh(bytes, format) {
        Ok(mesh) => {
            mesh.validate().unwrap();
            assert!(!mesh.vertices.is_empty());
        }
        Err(GeoError::MeshParse { .. }) => {}
        Err(other) => panic!("{format:?}: unexpected error {other:?}"),
    }
}

fn binary_stl() -> Vec<u8> {
    let mut b = b"solid header of a binary file".to_vec();
    b.resize(80, b' ');
    b.extend_from_slice(&2u32.to_le_bytes());
    for tri in [
        [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]],
        [[0., 0., 0.], [0., 1., 0.], [0., 0., 1.]],
    ] {
        b.extend_from_slice(&[0; 12]);
        for p in tri {
            for c in p {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0; 2]);
    }
    b
}

fn binary_ply(big_endian: bool, compact: bool) -> Vec<u8> {
    let format = if big_endian {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let (index_type, extra) = if compact {
        ("int", "")
    } else {
        ("uint", "property short flags\n")
    };
    let mut b = format!(
        "ply\nformat {format} 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
         property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 2\n\
         property list uchar {index_type} vertex_indices\n{extra}end_header\n"
    )
    .into_bytes();
    let f32b = |v: f32| {
        if big_endian {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        }
    };
    let u32b = |v: u32| {
        if big_endian {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        }
    };
    for p in [[0f32, 0., 0.], [1., 0., 0.], [1., 1., 0.], [0., 1., 1.]] {
        for c in p {
            b.extend_from_slice(&f32b(c));
        }
        b.extend_from_slice(&[200, 100, 0]);
    }
    for face in [[0u32, 1, 2], [0, 2, 3]] {
        b.push(3);
        for i in face {
            b.extend_from_slice(&u32b(i));
        }
        if !compact {
            b.extend_from_slice(&[0, 7]);
        }
    }
    b
}

const ASCII_STL: &str = "solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 0 1 0\n  vertex 0 0 1\n endloop\nendfacet\nendsolid t\n";

const OBJ: &str = "mtllib m.mtl\no a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 1 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\ng side\nusemtl red\nf 1 2 3\nf 1/1 3/1 4/1\nf -4//1 -2//1 -1//1\nf 1/1/1 2/1/1 3/1/1 4/1/1\n";

const ASCII_PLY: &str = "ply\nformat ascii 1.0\ncomment x\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 2\nproperty list uchar int vertex_indices\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 1 9 9 9\n3 0 1 2\n4 0 1 2 3\n0 1\n";

const DAE: &str = r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="0.01"/><up_axis>Y_UP</up_axis></asset>
  <library_effects><effect id="fx"><profile_COMMON><technique sid="c"><phong>
    <diffuse><color>1 0 0 1</color></diffuse></phong></technique></profile_COMMON></effect></library_effects>
  <library_materials><material id="red"><instance_effect url="#fx"/></material></library_materials>
  <library_geometries>
    <geometry id="g"><mesh>
      <source id="p"><float_array id="a" count="12">0 0 0 1 0 0 0 1 0 0 0 1</float_array>
        <technique_common><accessor source="#a" count="4" stride="3" offset="0"/></technique_common></source>
      <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
      <triangles material="m" count="1"><input semantic="VERTEX" source="#v" offset="0"/>
        <input semantic="NORMAL" source="#n" offset="1"/><p>0 0 1 0 2 0</p></triangles>
      <polylist count="1"><input semantic="VERTEX" source="#v" offset="0"/><vcount>4</vcount><p>0 1 3 2</p></polylist>
      <polygons count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 2 3</p><ph><p>0 1 2</p><h>1</h></ph></polygons>
    </mesh></geometry>
  </library_geometries>
  <library_nodes><node id="shared"><rotate>0 0 1 90</rotate><instance_geometry url="#g"/></node></library_nodes>
  <library_visual_scenes><visual_scene id="s">
    <node id="a"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix><translate>1 2 3</translate><scale>1 -1 1</scale>
      <instance_geometry url="#g"><bind_material><technique_common>
        <instance_material symbol="m" target="#red"/></technique_common></bind_material></instance_geometry>
      <node><instance_node url="#shared"/><instance_node url="#shared"/></node>
    </node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##;

fn seeds() -> Vec<(MeshFormat, Vec<u8>)> {
    vec![
        (MeshFormat::Stl, ASCII_STL.as_bytes().to_vec()),
        (MeshFormat::Stl, binary_stl()),
        (MeshFormat::Obj, OBJ.as_bytes().to_vec()),
        (MeshFormat::Ply, ASCII_PLY.as_bytes().to_vec()),
        (MeshFormat::Ply, binary_ply(false, true)),
        (MeshFormat::Ply, binary_ply(false, false)),
        (MeshFormat::Ply, binary_ply(true, false)),
        (MeshFormat::Dae, DAE.as_bytes().to_vec()),
    ]
}

/// Tokens that break readers when they land in the wrong place.
const INTERESTING: &[&str] = &[
    "0",
    "-1",
    "1",
    "3",
    "255",
    "256",
    "65535",
    "4294967295",
    "4294967296",
    "2147483648",
    "18446744073709551615",
    "18446744073709551616",
    "1000000000000",
    "-9223372036854775808",
    "nan",
    "inf",
    "-inf",
    "1e999",
    "1e-400",
    "0x10",
    " ",
    "\n",
    "\r",
    "\r\n",
    "\t",
    "\0",
    "/",
    "//",
    "#",
    "<",
    ">",
    "\"",
    "'",
    "&",
    "&amp;",
    "<!--",
    "-->",
    "]]>",
    "<![CDATA[",
    "<!DOCTYPE x>",
    "solid",
    "endsolid",
    "facet",
    "vertex",
    "v",
    "f",
    "o",
    "usemtl",
    "mtllib",
    "ply",
    "element",
    "property",
    "list",
    "end_header",
    "uchar",
    "double",
    "int",
];

#[derive(Debug, Clone)]
enum Edit {
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
    Replace(usize, Vec<u8>),
    /// Replace the whitespace-separated token at this index.
    Token(usize, &'static str),
}

fn piece() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        prop::sample::select(INTERESTING).prop_map(|s| s.as_bytes().to_vec()),
        prop::collection::vec(any::<u8>(), 1..5),
    ]
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    prop::collection::vec(
        prop_oneof![
            (any::<usize>(), piece()).prop_map(|(i, s)| Edit::Insert(i, s)),
            (any::<usize>(), 1..16usize).prop_map(|(i, n)| Edit::Delete(i, n)),
            (any::<usize>(), piece()).prop_map(|(i, s)| Edit::Replace(i, s)),
            (any::<usize>(), prop::sample::select(INTERESTING)).prop_map(|(i, s)| Edit::Token(i, s)),
        ],
        1..6,
    )
}

fn apply(bytes: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut b = bytes.to_vec();
    for edit in edits {
        let len = b.len();
        match edit {
            Edit::Insert(i, s) => {
                let at = i % (len + 1);
                b.splice(at..at, s.iter().copied());
            }
            Edit::Delete(i, n) if len > 0 => {
                let at = i % len;
                b.drain(at..(at + n).min(len));
            }
            Edit::Replace(i, s) if len > 0 => {
                let at = i % len;
                let end = (at + s.len()).min(len);
                b.splice(at..end, s.iter().copied());
            }
            Edit::Token(i, s) => {
                let starts: Vec<usize> = (0..len)
                    .filter(|&k| !b[k].is_ascii_whitespace() && (k == 0 || b[k - 1].is_ascii_whitespace()))
                    .collect();
                if let Some(&at) = starts.get(i % starts.len().max(1)) {
                    let end = (at..len).find(|&k| b[k].is_ascii_whitespace()).unwrap_or(len);
                    b.splice(at..end, s.bytes());
                }
            }
            _ => {}
        }
    }
    b
}

const FORMATS: [MeshFormat; 4] = [MeshFormat::Stl, MeshFormat::Obj, MeshFormat::Ply, MeshFormat::Dae];

fn config() -> ProptestConfig {
    let env = |key: &str| std::env::var(key).ok().and_then(|v| v.parse::<u64>().ok());
    ProptestConfig {
        cases: env("PROPTEST_CASES").map_or(300, |c| c as u32),
        rng_seed: RngSeed::Fixed(env("PROPTEST_RNG_SEED").unwrap_or(0x6d65_7368)),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn ply_scalar() -> impl Strategy<Value = &'static str> {
    prop::sample::select(
        &[
            "char", "uchar", "short", "ushort", "int", "uint", "float", "double", "int8", "float64",
        ][..],
    )
}

/// A PLY file with a generated header (counts, types, list properties) over random bytes.
fn generated_ply() -> impl Strategy<Value = Vec<u8>> {
    (
        prop::sample::select(&["ascii", "binary_little_endian", "binary_big_endian"][..]),
        prop::collection::vec(
            (
                prop::sample::select(&["vertex", "face", "edge", "material"][..]),
                prop_oneof![0..8u64, Just(u64::MAX), Just(1 << 40), any::<u64>()],
                prop::collection::vec(
                    (
                        any::<bool>(),
                        ply_scalar(),
                        ply_scalar(),
                        prop::sample::select(
                            &["x", "y", "z", "red", "green", "blue", "vertex_indices", "other"][..],
                        ),
                    ),
                    0..5,
                ),
            ),
            0..4,
        ),
        prop::collection::vec(any::<u8>(), 0..200),
    )
        .prop_map(|(format, elements, body)| {
            let mut text = format!("ply\nformat {format} 1.0\n");
            for (name, count, properties) in elements {
                text.push_str(&format!("element {name} {count}\n"));
                for (is_list, a, b, prop_name) in properties {
                    if is_list {
                        text.push_str(&format!("property list {a} {b} {prop_name}\n"));
                    } else {
                        text.push_str(&format!("property {a} {prop_name}\n"));
                    }
                }
            }
            text.push_str("end_header\n");
            let mut bytes = text.into_bytes();
            if format == "ascii" {
                bytes.extend(body.iter().map(|b| b"0123456789 -.\n"[*b as usize % 14]));
            } else {
                bytes.extend(body);
            }
            bytes
        })
}

/// The seed COLLADA file with generated index attributes and arrays.
fn generated_dae() -> impl Strategy<Value = String> {
    let number = prop_oneof![
        (0..6u64).prop_map(|v| v.to_string()),
        Just(u64::MAX.to_string()),
        Just((u64::from(u32::MAX)).to_string()),
        any::<u64>().prop_map(|v| v.to_string()),
    ];
    (
        number.clone(),
        number.clone(),
        number.clone(),
        prop::collection::vec(number, 0..9),
    )
        .prop_map(|(offset, stride, accessor_offset, p)| {
            DAE.replace(
                "source=\"#n\" offset=\"1\"",
                &format!("source=\"#n\" offset=\"{offset}\""),
            )
            .replace("stride=\"3\"", &format!("stride=\"{stride}\""))
            .replace(
                "offset=\"0\"/></technique_common>",
                &format!("offset=\"{accessor_offset}\"/></technique_common>"),
            )
            .replace("<p>0 0 1 0 2 0</p>", &format!("<p>{}</p>", p.join(" ")))
        })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_seed_files_never_panic(index in any::<usize>(), edits in edits()) {
        let seeds = seeds();
        let (format, bytes) = &seeds[index % seeds.len()];
        check(&apply(bytes, &edits), *format);
    }

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400), format in prop::sample::select(&FORMATS[..])) {
        check(&bytes, format);
    }

    #[test]
    fn seeds_read_as_other_formats_never_panic(index in any::<usize>(), format in prop::sample::select(&FORMATS[..])) {
        let seeds = seeds();
        check(&seeds[index % seeds.len()].1, format);
    }

    #[test]
    fn generated_ply_headers_never_panic(bytes in generated_ply()) {
        check(&bytes, MeshFormat::Ply);
    }

    #[test]
    fn generated_dae_indices_never_panic(text in generated_dae()) {
        check(text.as_bytes(), MeshFormat::Dae);
    }
}

#[test]
fn every_seed_is_a_valid_mesh() {
    for (format, bytes) in seeds() {
        let mesh = parse_mesh(&bytes, format).unwrap_or_else(|e| panic!("{format:?}: {e}"));
        assert!(!mesh.triangles.is_empty(), "{format:?}");
    }
}
