//! The parser never panics: arbitrary text and random mutations of the valid fixtures go
//! through `parse_str` and `read_str`; whatever parses must survive a write/parse round trip.
//! Generated graphs (within what the grammar can express) must round-trip too.

#![expect(clippy::unwrap_used, clippy::panic, reason = "property helpers fail loudly")]

mod common;

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use ry_graph::{
    check_frame_name, check_value, parse_str, read_str, write_graph, FileToken, Graph, Location, Node, Value,
};

/// The graph with every file token resolved as written: a token is re-resolved against
/// the file that is parsed (after a `ChDir` it differs), which the round trip leaves aside.
fn unresolved(graph: &Graph) -> Graph {
    fn value(v: &Value) -> Value {
        match v {
            Value::File(token) => Value::File(FileToken {
                written: token.written.clone(),
                resolved: token.written.clone().into(),
            }),
            Value::Graph(g) => Value::Graph(unresolved(g)),
            other => other.clone(),
        }
    }
    Graph {
        nodes: graph
            .nodes
            .iter()
            .map(|n| Node {
                value: value(&n.value),
                ..n.clone()
            })
            .collect(),
        warnings: Vec::new(),
    }
}

fn assert_round_trip(graph: &Graph, input: &str) {
    let written = write_graph(graph);
    match parse_str(&written, None) {
        Ok(again) => assert!(
            unresolved(&again).eq_ignoring_locations(&unresolved(graph)),
            "input {input:?}\nwritten {written:?}\n{graph:?}\n{again:?}"
        ),
        Err(e) => panic!("input {input:?}\nwritten {written:?} does not parse: {e}"),
    }
}

fn check(text: &str) {
    if let Ok(graph) = parse_str(text, None) {
        assert_round_trip(&graph, text);
    }
    // `read_str` may open include files relative to the working directory (the crate);
    // only regular files are read, so this cannot block.
    if let Ok(graph) = read_str(text, None) {
        assert_round_trip(&graph, text);
    }
}

fn fixture_texts() -> Vec<String> {
    common::fixtures("valid")
        .into_iter()
        .chain(common::fixtures("graph"))
        .chain(common::fixtures("invalid"))
        .map(|path| std::fs::read_to_string(path).unwrap())
        .collect()
}

/// Characters the grammar cares about, so random text reaches deep into the parser.
const ALPHABET: &str = " \t\n\r:=,;[]{}()<>!~'\"#-+.eE0123456789abcxyz_/%\u{e9}\u{feff}\u{a0}";

fn grammar_text() -> impl Strategy<Value = String> {
    let chars: Vec<char> = ALPHABET.chars().collect();
    prop::collection::vec(prop::sample::select(chars), 0..80).prop_map(|v| v.into_iter().collect())
}

#[derive(Debug, Clone)]
enum Edit {
    Insert(usize, String),
    Delete(usize, usize),
    Replace(usize, String),
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let piece = prop_oneof![
        grammar_text().prop_map(|s| s.chars().take(4).collect()),
        any::<char>().prop_map(String::from)
    ];
    prop::collection::vec(
        prop_oneof![
            (any::<usize>(), piece.clone()).prop_map(|(i, s)| Edit::Insert(i, s)),
            (any::<usize>(), 1..8usize).prop_map(|(i, n)| Edit::Delete(i, n)),
            (any::<usize>(), piece).prop_map(|(i, s)| Edit::Replace(i, s)),
        ],
        1..6,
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
                let end = (at + n).min(len);
                chars.drain(at..end);
            }
            Edit::Replace(i, s) if len > 0 => {
                let at = i % len;
                chars.splice(at..=at, s.chars());
            }
            _ => {}
        }
    }
    chars.into_iter().collect()
}

fn name() -> impl Strategy<Value = String> {
    "[a-zA-Z_][a-zA-Z0-9_./-]{0,8}"
}

/// Any text the grammar can quote: without `"` or without `'`.
fn text() -> impl Strategy<Value = String> {
    prop_oneof!["[^\"]{0,10}", "[^']{0,10}"]
}

fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        -10.0..10.0f64
    ]
}

fn leaf() -> impl Strategy<Value = Value> {
    prop_oneof![
        any::<bool>().prop_map(Value::Bool),
        finite().prop_map(Value::Number),
        text().prop_map(Value::String),
        "[a-z/._]{1,10}".prop_map(|w| Value::File(FileToken {
            resolved: w.clone().into(),
            written: w
        })),
        prop::collection::vec(finite(), 0..4).prop_map(Value::Numbers),
        prop::collection::vec(text(), 1..4).prop_map(Value::Strings),
        prop::collection::vec(prop::collection::vec(finite(), 0..3), 1..3).prop_map(Value::Arrays),
        prop::collection::vec(name(), 0..3).prop_map(Value::Refs),
    ]
}

fn node(value: impl Strategy<Value = Value>) -> impl Strategy<Value = Node> {
    (
        value,
        text(),
        name(),
        prop::collection::vec(name(), 0..2),
        prop::collection::vec(name(), 0..3),
    )
        .prop_map(|(value, text_key, name_key, tags, parents)| {
            let is_graph = matches!(value, Value::Graph(_));
            Node {
                // Sub-graph keys are single words; other keys may be any quotable text.
                key: if is_graph { name_key } else { text_key },
                tags: if is_graph { tags } else { Vec::new() },
                parents,
                value,
                location: Location::default(),
            }
        })
}

fn graph() -> impl Strategy<Value = Graph> {
    let value = leaf().prop_recursive(3, 24, 4, |inner| {
        prop::collection::vec(node(inner), 0..4).prop_map(|nodes| {
            Value::Graph(Graph {
                nodes,
                warnings: Vec::new(),
            })
        })
    });
    prop::collection::vec(node(value), 0..5).prop_map(|nodes| Graph {
        nodes,
        warnings: Vec::new(),
    })
}

/// Any text a caller might pick as a frame name, attribute key or string value, biased
/// towards the characters of the grammar; only what [`check_frame_name`] accepts.
fn any_name() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<String>(),
        "[ a-z\t\n\r{}()\"':=,;#<>!~\\[\\]\u{feff}]{0,8}",
        prop::sample::select(&["Include", "Edit x", "Delete", "Quit", "true", "1.5", "", " "][..])
            .prop_map(String::from),
    ]
    .prop_filter("writable frame name", |n| check_frame_name(n).is_ok())
}

fn any_writable_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        any_name().prop_map(Value::String),
        "[^>\r\n]{0,10}".prop_map(|w| Value::File(FileToken {
            resolved: w.clone().into(),
            written: w
        })),
        prop::collection::vec(any_name(), 1..3).prop_map(Value::Strings),
        prop::collection::vec(any_name(), 0..3).prop_map(Value::Refs),
        finite().prop_map(Value::Number),
        any::<bool>().prop_map(Value::Bool),
    ]
    .prop_filter("writable value", |v| check_value(v).is_ok())
}

fn attribute(key: String, value: Value) -> Node {
    Node {
        key,
        tags: Vec::new(),
        parents: Vec::new(),
        value,
        location: Location::default(),
    }
}

/// 2000 cases each run in about a second; `PROPTEST_CASES=200000` for a longer hunt, a
/// different `PROPTEST_RNG_SEED` for other cases.
fn config() -> ProptestConfig {
    let env = |key: &str| std::env::var(key).ok().and_then(|v| v.parse::<u64>().ok());
    ProptestConfig {
        cases: env("PROPTEST_CASES").map_or(2000, |c| c as u32),
        rng_seed: RngSeed::Fixed(env("PROPTEST_RNG_SEED").unwrap_or(0x2e67)),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Every frame name, attribute key and value that the checks accept comes back from
    /// `write_graph` and the full reader (directives included) unchanged.
    #[test]
    fn checked_names_and_attributes_round_trip(
        frames in prop::collection::vec((any_name(), any_name(), any_writable_value()), 1..5)
    ) {
        let mut graph = Graph::default();
        let mut parent: Option<String> = None;
        for (name, key, value) in frames {
            graph.nodes.push(Node {
                key: name.clone(),
                tags: Vec::new(),
                parents: parent.iter().cloned().collect(),
                value: Value::Graph(Graph { nodes: vec![attribute(key, value)], warnings: Vec::new() }),
                location: Location::default(),
            });
            parent = Some(name);
        }
        let text = write_graph(&graph);
        let again = read_str(&text, None).unwrap_or_else(|e| panic!("{text:?}: {e}"));
        prop_assert!(again.eq_ignoring_locations(&graph), "{:?}\n{:?}\n{:?}", text, graph, again);
    }

        #[test]
    fn arbitrary_text_never_panics(text in any::<String>()) {
        check(&text);
    }

    #[test]
    fn grammar_characters_never_panic(text in grammar_text()) {
        check(&text);
    }

    #[test]
    fn mutated_fixtures_never_panic(index in any::<usize>(), edits in edits()) {
        let texts = fixture_texts();
        let text = &texts[index % texts.len()];
        check(&apply(text, &edits));
    }

    #[test]
    fn generated_graphs_round_trip(graph in graph()) {
        assert_round_trip(&graph, "<generated>");
    }
}

proptest! {
    // Each case may read up to MAX_FILE_READS files: fewer cases.
    #![proptest_config(ProptestConfig { cases: config().cases / 40 + 1, ..config() })]

    /// Files that include each other in any pattern (self-includes, cycles, fan-out) and
    /// hold nodes, deletes and edits of each other's nodes: the read ends, quickly, with a
    /// graph or an error, never a hang.
    #[test]
    fn generated_include_graphs_terminate(
        files in prop::collection::vec(
            (prop::collection::vec(0..5usize, 0..4), prop::collection::vec(0..3usize, 0..4)),
            1..5,
        )
    ) {
        let dir = std::env::temp_dir().join(format!("ry_graph_include_fuzz_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (i, (includes, directives)) in files.iter().enumerate() {
            let mut text = format!("n{i}: {{ x: {i} }}\n");
            for &d in directives {
                text.push_str(match d {
                    0 => "Delete n0\n",
                    1 => "Edit n1: { y: 1 }\n",
                    _ => "DeleteBranch n2\n",
                });
            }
            for &j in includes {
                text.push_str(&format!("Include: <f{}.g>\n", j % files.len()));
            }
            std::fs::write(dir.join(format!("f{i}.g")), text).unwrap();
        }
        let started = std::time::Instant::now();
        let _ = ry_graph::read_file(&dir.join("f0.g"));
        prop_assert!(started.elapsed() < std::time::Duration::from_secs(30));
    }
}
