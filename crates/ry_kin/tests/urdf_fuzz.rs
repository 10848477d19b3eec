//! Bounded fuzzing of the URDF import inside `cargo test`: the fixture robot (every joint
//! type, mimics, every geometry and mesh format) is mutated character- and token-wise,
//! with the values that break importers (NaN, huge numbers, empty and duplicate names,
//! cycles through renamed links, both quote kinds in a name). Every input must load into
//! a configuration or give an error: never a panic or a hang. What loads must also write
//! as `.g` and read back.
//!
//! Seeded and bounded: `PROPTEST_CASES` (default 150) and `PROPTEST_RNG_SEED`.

#![allow(clippy::unwrap_used, clippy::panic, reason = "property helpers fail loudly")]

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use ry_kin::urdf::{read_urdf_str, UrdfOptions};
use ry_kin::Config;
use std::path::PathBuf;

fn fixture() -> PathBuf {
    ry_testutil::fixture("urdf/all_joints.urdf")
}

fn check(text: &str) {
    let path = fixture();
    let Ok(graph) = read_urdf_str(text, Some(&path), &UrdfOptions::default()) else {
        return;
    };
    let mut config = Config::new();
    if ry_kin::add_graph(&mut config, &graph, "").is_err() {
        return;
    }
    let written = config.write();
    let mut again = Config::new();
    again
        .add_str(&written, None, "")
        .unwrap_or_else(|e| panic!("written .g does not load: {e}\n{written}"));
    assert_eq!(again.frame_names(), config.frame_names());
}

const INTERESTING: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e999",
    "-1",
    "0",
    "1e308",
    "4294967296",
    "\"",
    "'",
    "&quot;",
    "&apos;",
    "a b",
    "",
    " ",
    "<",
    ">",
    "/>",
    "</link>",
    "<link name=\"x\"/>",
    "<joint>",
    "base",
    "link1",
    "revolute",
    "continuous",
    "prismatic",
    "floating",
    "planar",
    "fixed",
    "package://",
    "file://",
    "../",
];

#[derive(Debug, Clone)]
enum Edit {
    Insert(usize, String),
    Delete(usize, usize),
    /// Replace the `n`-th quoted attribute value.
    Value(usize, &'static str),
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let piece = prop_oneof![
        prop::sample::select(INTERESTING).prop_map(String::from),
        "[ -~]{1,4}",
    ];
    prop::collection::vec(
        prop_oneof![
            (any::<usize>(), piece).prop_map(|(i, s)| Edit::Insert(i, s)),
            (any::<usize>(), 1..12usize).prop_map(|(i, n)| Edit::Delete(i, n)),
            (any::<usize>(), prop::sample::select(INTERESTING)).prop_map(|(i, s)| Edit::Value(i, s)),
        ],
        1..5,
    )
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for edit in edits {
        let len = chars.len();
        match edit {
            Edit::Insert(i, s) => {
                let at = i % (len + 1);
                chars.splice(at..at, s.chars());
            }
            Edit::Delete(i, n) if len > 0 => {
                let at = i % len;
                chars.drain(at..(at + n).min(len));
            }
            Edit::Value(i, s) => {
                let quotes: Vec<usize> = (0..len).filter(|&k| chars[k] == '"').collect();
                let pairs = quotes.len() / 2;
                if pairs > 0 {
                    let k = i % pairs;
                    let (open, close) = (quotes[2 * k], quotes[2 * k + 1]);
                    chars.splice(open + 1..close, s.chars());
                }
            }
            _ => {}
        }
    }
    chars.into_iter().collect()
}

fn config() -> ProptestConfig {
    let env = |key: &str| std::env::var(key).ok().and_then(|v| v.parse::<u64>().ok());
    ProptestConfig {
        cases: env("PROPTEST_CASES").map_or(150, |c| c as u32),
        rng_seed: RngSeed::Fixed(env("PROPTEST_RNG_SEED").unwrap_or(0x75_72_64_66)),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_urdf_never_panics(edits in edits()) {
        let text = std::fs::read_to_string(fixture()).unwrap();
        check(&apply(&text, &edits));
    }

    #[test]
    fn arbitrary_text_never_panics(text in "[ -~\\n]{0,200}") {
        check(&text);
    }
}

#[test]
fn the_fixture_itself_round_trips() {
    check(&std::fs::read_to_string(fixture()).unwrap());
}

#[test]
fn a_link_name_holding_both_quote_kinds_is_an_error_at_its_line() {
    let text = r#"<robot name="r">
  <link name="base"/>
  <link name="a&quot;b'c"/>
  <joint name="j" type="fixed"><parent link="base"/><child link="a&quot;b'c"/></joint>
</robot>"#;
    let err = read_urdf_str(text, None, &UrdfOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("<link name=\"a\"b'c\">"), "{err}");
    assert!(err.contains("holds both ' and \""), "{err}");
}

#[test]
fn nan_numbers_in_a_urdf_are_an_error_at_the_element() {
    let text = r#"<robot name="r">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="nan" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
</robot>"#;
    let err = read_urdf_str(text, None, &UrdfOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("<string>:2"), "{err}");
    assert!(
        err.contains("frame 'base': 'inertia': the number NaN is not finite"),
        "{err}"
    );
}
