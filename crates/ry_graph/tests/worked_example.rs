//! The directive semantics checked against the statements of behaviour.md: the §G7 worked
//! example (`scene.g` + `parts/gripper.g`), §G3 prefixes, deletes and edits.

mod common;

use ry_graph::{read_file, read_str, GraphError, Value};
use std::path::PathBuf;

fn valid(name: &str) -> PathBuf {
    common::resources().join("valid").join(name)
}

fn keys_and_parents(graph: &ry_graph::Graph) -> Vec<(String, Vec<String>)> {
    graph
        .nodes
        .iter()
        .map(|n| (n.key.clone(), n.parents.clone()))
        .collect()
}

fn pairs(expected: &[(&str, &[&str])]) -> Vec<(String, Vec<String>)> {
    expected
        .iter()
        .map(|(k, ps)| ((*k).to_owned(), ps.iter().map(|p| (*p).to_owned()).collect()))
        .collect()
}

#[test]
fn worked_example_frames_parents_and_order() {
    let graph = read_file(&valid("scene.g")).unwrap();
    // behaviour.md §G7: getFrameNames() without the auto-created `arm1_origin`; the prefix
    // applied to the include and the later Edit re-parented `g_hand`.
    assert_eq!(
        keys_and_parents(&graph),
        pairs(&[
            ("world", &[]),
            ("table", &["world"]),
            ("base", &["table"]),
            ("arm1", &["base"]),
            ("link1", &["arm1"]),
            ("arm2", &["link1"]),
            ("ee", &["arm2"]),
            ("obj", &[]),
            ("g_hand", &["ee"]),
            ("g_finger", &["g_hand"]),
        ])
    );
    assert!(graph.warnings.is_empty(), "{:?}", graph.warnings);

    let hand = graph.node("g_hand").unwrap();
    let attributes = hand.value.as_graph().unwrap();
    assert_eq!(attributes.get("Q"), Some(&Value::String("t(0 0 .05)".into())));
    assert_eq!(attributes.get("contact"), Some(&Value::Number(-1.0)));
    // Included nodes keep the location of their own file.
    let file = hand.location.file.as_ref().unwrap();
    assert!(file.ends_with("parts/gripper.g"), "{}", file.display());
    assert_eq!((hand.location.line, hand.location.column), (2, 1));

    let finger = graph.node("g_finger").unwrap().value.as_graph().unwrap();
    assert_eq!(finger.get("q"), Some(&Value::Number(0.02)));
    assert_eq!(finger.get("limits"), Some(&Value::Numbers(vec![0.0, 0.04])));
}

#[test]
fn prefix_rules_of_section_3_2() {
    let dir = std::env::temp_dir().join(format!("ry_graph_prefix_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("part.g"),
        "a: {}\nb (a): { mimic: a }\nc (outside): {}\n",
    )
    .unwrap();
    let main = "outside: {}\nPrefix: \"P_\"\nx (y): {}\nInclude: <part.g>\nafter: {}\n";
    let graph = read_str(main, Some(&dir.join("main.g"))).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(
        keys_and_parents(&graph),
        pairs(&[
            ("outside", &[]),
            // Parent names written in the current file are not prefixed.
            ("P_x", &["y"]),
            // Parents naming included nodes are prefixed, others not.
            ("P_a", &[]),
            ("P_b", &["P_a"]),
            ("P_c", &["outside"]),
            // The prefix is cleared right after the Include.
            ("after", &[]),
        ])
    );
    let b = graph.node("P_b").unwrap().value.as_graph().unwrap();
    assert_eq!(b.get("mimic"), Some(&Value::String("P_a".into())));
}

#[test]
fn delete_and_edit_of_sections_3_3_and_3_4() {
    let graph = read_str(
        "a: {}\nchild (a): {}\nDelete: a\nkeep: { X: [1, 1, .7, 1, 0, 0, 0], color: [1] }\n\
         Edit keep: { X: \"t(1 1 .75)\", mass: 2 }\nEdit (keep child): {}\n",
        None,
    )
    .unwrap();
    // The child keeps its parent name, which now names no node: a warning, not an error.
    assert_eq!(
        keys_and_parents(&graph),
        pairs(&[("child", &["a"]), ("keep", &["child"])])
    );
    assert_eq!(graph.warnings.len(), 1, "{:?}", graph.warnings);
    assert!(graph.warnings[0].contains("parent 'a' of 'child'"));
    let keep = graph.node("keep").unwrap().value.as_graph().unwrap();
    let summary: Vec<_> = keep
        .nodes
        .iter()
        .map(|n| (n.key.as_str(), n.value.clone()))
        .collect();
    assert_eq!(
        summary,
        [
            ("X", Value::String("t(1 1 .75)".into())),
            ("color", Value::Numbers(vec![1.0])),
            ("mass", Value::Number(2.0)),
        ]
    );
}

#[test]
fn missing_include_names_the_resolved_path_and_the_include() {
    let err = read_str("a: {}\n\nInclude: <sub/none.g>", Some(&valid("x.g"))).unwrap_err();
    match err {
        GraphError::Io {
            path,
            included_from: Some(location),
            source,
        } => {
            assert_eq!(path, valid("sub/none.g"));
            assert_eq!((location.line, location.column), (3, 1));
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("{other:?}"),
    }
    let err = read_file(&valid("no_such_file.g")).unwrap_err();
    assert!(
        matches!(
            err,
            GraphError::Io {
                included_from: None,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn self_include_stops_at_the_depth_limit() {
    let err = read_file(&common::resources().join("invalid/include_self.g")).unwrap_err();
    assert!(matches!(err, GraphError::IncludeDepth { max: 64, .. }), "{err:?}");
}
