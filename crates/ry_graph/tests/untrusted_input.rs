//! Scene files that lie or explode: include fan-out without a cycle, paths that are pipes,
//! devices or huge files, old-Mac line ends, and names that the writer must quote. Each
//! gives a `GraphError` naming where and why, or reads back exactly what was written.

#![expect(clippy::unwrap_used, reason = "tests fail loudly")]

use ry_graph::{
    check_frame_name, check_name, check_value, parse_str, read_file, read_str, write_graph, FileToken, Graph,
    GraphError, Location, Node, Value, MAX_FILE_READS, MAX_SCENE_FILE_BYTES,
};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("ry_graph_untrusted")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn include_fan_out_without_a_cycle_stops_at_the_file_budget() {
    // 30 files, each including the next twice: 2^30 reads, no cycle, depth 30.
    let dir = scratch("fan_out");
    for i in 0..30 {
        std::fs::write(
            dir.join(format!("f{i}.g")),
            format!(
                "n{i}: {{}}\nInclude: <f{next}.g>\nInclude: <f{next}.g>\n",
                next = i + 1
            ),
        )
        .unwrap();
    }
    std::fs::write(dir.join("f30.g"), "leaf: {}\n").unwrap();
    let started = Instant::now();
    let err = read_file(&dir.join("f0.g")).unwrap_err();
    assert!(
        started.elapsed() < Duration::from_secs(20),
        "{:?}",
        started.elapsed()
    );
    match err {
        GraphError::Directive { location, message } => {
            assert!(
                location.file.as_ref().is_some_and(|f| f.starts_with(&dir)),
                "{location}"
            );
            assert!(matches!(location.line, 2 | 3), "{location}");
            assert!(
                message.ends_with(&format!(
                    "this read already opened {MAX_FILE_READS} files, the limit (files including each other many times over?)"
                )),
                "{message}"
            );
        }
        other => panic!("expected the include budget, got {other:?}"),
    }
}

#[cfg(unix)]
#[test]
fn an_include_of_a_named_pipe_fails_at_once_naming_the_include() {
    let dir = scratch("pipe");
    let pipe = dir.join("pipe.g");
    assert!(std::process::Command::new("mkfifo")
        .arg(&pipe)
        .status()
        .unwrap()
        .success());
    let started = Instant::now();
    let err = read_str("a: {}\nInclude: <pipe.g>\n", Some(&dir.join("top.g"))).unwrap_err();
    assert!(started.elapsed() < Duration::from_secs(2));
    match &err {
        GraphError::Io {
            path,
            included_from: Some(location),
            source,
        } => {
            assert_eq!(path, &pipe);
            assert_eq!((location.line, location.column), (2, 1));
            assert_eq!(source.kind(), std::io::ErrorKind::InvalidInput);
            assert_eq!(source.to_string(), "it is a named pipe, not a regular file");
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("top.g:2:1"), "{err}");
    // The top-level file too.
    match read_file(&pipe) {
        Err(GraphError::Io { source, .. }) => assert_eq!(source.kind(), std::io::ErrorKind::InvalidInput),
        other => panic!("{other:?}"),
    }
}

#[cfg(unix)]
#[test]
fn a_symlink_to_dev_zero_is_refused() {
    let dir = scratch("zero");
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.g")).unwrap();
    match read_file(&dir.join("zero.g")) {
        Err(GraphError::Io { source, .. }) => {
            assert_eq!(source.to_string(), "it is a character device, not a regular file");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_file_over_the_size_limit_is_refused_unread() {
    let dir = scratch("huge");
    let path = dir.join("huge.g");
    std::fs::File::create(&path)
        .unwrap()
        .set_len(MAX_SCENE_FILE_BYTES + 1)
        .unwrap();
    match read_file(&path) {
        Err(GraphError::Io { source, .. }) => {
            assert_eq!(source.kind(), std::io::ErrorKind::InvalidData);
            assert_eq!(
                source.to_string(),
                format!(
                    "it has {} bytes, more than the limit of {MAX_SCENE_FILE_BYTES} bytes",
                    MAX_SCENE_FILE_BYTES + 1
                )
            );
        }
        other => panic!("{other:?}"),
    }
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn cr_only_line_ends_give_the_right_error_lines() {
    match parse_str("a: {}\rb: [1 2\rc: {}\r", None) {
        Err(GraphError::Syntax { location, message }) => {
            assert_eq!((location.line, location.column), (3, 1), "{message}");
            assert!(message.contains("the array opened at 2:4"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // A comment ends at a lone CR: the nodes after it are read.
    let graph = parse_str("# comment\ra: {}\rb (a): { x: 1 } # more\rc: {}\r", None).unwrap();
    let keys: Vec<(&str, u32)> = graph
        .nodes
        .iter()
        .map(|n| (n.key.as_str(), n.location.line))
        .collect();
    assert_eq!(keys, [("a", 2), ("b", 3), ("c", 4)]);
    // CR LF counts once.
    let graph = parse_str("a: {}\r\n\r\nb: {}", None).unwrap();
    assert_eq!(graph.nodes[1].location.line, 3);
}

fn frame(key: &str, parents: &[&str], attributes: Vec<(&str, Value)>) -> Node {
    Node {
        key: key.to_owned(),
        tags: Vec::new(),
        parents: parents.iter().map(|p| (*p).to_owned()).collect(),
        value: Value::Graph(Graph {
            nodes: attributes
                .into_iter()
                .map(|(k, v)| Node {
                    key: k.to_owned(),
                    tags: Vec::new(),
                    parents: Vec::new(),
                    value: v,
                    location: Location::default(),
                })
                .collect(),
            warnings: Vec::new(),
        }),
        location: Location::default(),
    }
}

#[test]
fn names_with_spaces_tabs_newlines_braces_and_quotes_round_trip() {
    let names = [
        "a b",
        "tab\there",
        "line\nbreak",
        "{brace}",
        "(paren)",
        "x: y",
        "say \"hi\"",
        "it's",
        " padded ",
        "",
        "#hash",
        "Editor",
        "\u{feff}bom",
    ];
    let mut graph = Graph::default();
    let mut previous = "world";
    graph.nodes.push(frame("world", &[], vec![]));
    for name in names {
        assert!(check_frame_name(name).is_ok(), "{name:?}");
        graph.nodes.push(frame(
            name,
            &[previous],
            vec![
                (name, Value::String(name.to_owned())),
                ("refs", Value::Refs(vec![name.to_owned()])),
            ],
        ));
        previous = name;
    }
    let text = write_graph(&graph);
    let again = read_str(&text, None).unwrap();
    assert!(again.eq_ignoring_locations(&graph), "{text}");
    assert!(again.warnings.is_empty(), "{:?}", again.warnings);
}

#[test]
fn what_cannot_be_written_is_named() {
    assert_eq!(
        check_name("both \" and '"),
        Err(
            "the name \"both \\\" and '\" holds both ' and \" (a .g file can quote one kind, not both)"
                .to_owned()
        )
    );
    for directive in [
        "Include",
        "Quit",
        "Edit",
        "Delete x",
        "DeleteBranch y",
        "Edit z",
        "Prefix",
        "ChDir",
    ] {
        let err = check_frame_name(directive).unwrap_err();
        assert!(err.contains("is a directive of the .g format"), "{err}");
    }
    assert!(check_frame_name("Include_me").is_ok());
    assert_eq!(
        check_value(&Value::Number(f64::INFINITY)),
        Err("the number inf is not finite".to_owned())
    );
    let nested = Value::Graph(Graph {
        nodes: vec![Node {
            key: "size".into(),
            tags: Vec::new(),
            parents: Vec::new(),
            value: Value::Arrays(vec![vec![1.0, f64::NAN]]),
            location: Location::default(),
        }],
        warnings: Vec::new(),
    });
    assert_eq!(
        check_value(&nested),
        Err("'size': the number NaN is not finite".to_owned())
    );
    let token = Value::File(FileToken {
        written: "a>b".into(),
        resolved: "a>b".into(),
    });
    assert_eq!(
        check_value(&token),
        Err("the file name \"a>b\" holds '>' or a line break".to_owned())
    );
}

#[test]
fn delete_edit_and_delete_branch_cost_what_they_touch() {
    // 20,000 nodes in one chain, then as many Deletes and Edits of other keys: linear work.
    let n = 20_000;
    let mut text = String::from("n0: {}\n");
    for i in 1..n {
        text.push_str(&format!("n{i} (n{}): {{}}\nx{i}: {{}}\n", i - 1));
    }
    for i in 1..n {
        text.push_str(&format!("Delete x{i}\nEdit n{i}: {{ k: {i} }}\n"));
    }
    text.push_str("DeleteBranch n10\n");
    let started = Instant::now();
    let graph = read_str(&text, None).unwrap();
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "{:?}",
        started.elapsed()
    );
    let keys: Vec<&str> = graph.nodes.iter().map(|n| n.key.as_str()).collect();
    assert_eq!(keys, (0..10).map(|i| format!("n{i}")).collect::<Vec<_>>());
    assert_eq!(
        graph.nodes[5].value.as_graph().unwrap().get("k"),
        Some(&Value::Number(5.0))
    );
}
