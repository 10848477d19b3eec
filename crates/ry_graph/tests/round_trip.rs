//! `parse_str(write_graph(g))` gives back `g` (up to locations) for every valid fixture,
//! both for the raw parse and for the fully read graph.

mod common;

use ry_graph::{parse_str, read_file, write_graph, Graph, Value};

/// File tokens are written as written; once includes from other directories are merged,
/// re-resolving them against one file changes `resolved`, so compare the written text only.
fn forget_resolution(graph: &mut Graph) {
    for node in &mut graph.nodes {
        match &mut node.value {
            Value::File(token) => token.resolved = token.written.clone().into(),
            Value::Graph(inner) => forget_resolution(inner),
            _ => {}
        }
    }
}

#[test]
fn raw_parse_round_trips() {
    for fixture in common::fixtures("valid")
        .into_iter()
        .chain(common::fixtures("graph"))
    {
        let text = std::fs::read_to_string(&fixture).unwrap();
        let graph = parse_str(&text, Some(&fixture)).unwrap();
        let written = write_graph(&graph);
        let again = parse_str(&written, Some(&fixture))
            .unwrap_or_else(|e| panic!("{}: {e}\n{written}", fixture.display()));
        assert!(
            again.eq_ignoring_locations(&graph),
            "{} does not round-trip:\n{written}",
            fixture.display()
        );
        // Writing is a fixed point after one round.
        assert_eq!(write_graph(&again), written, "{}", fixture.display());
    }
}

#[test]
fn read_graph_round_trips() {
    for fixture in common::fixtures("valid")
        .into_iter()
        .chain(common::fixtures("graph"))
    {
        let mut graph = read_file(&fixture).unwrap();
        let written = write_graph(&graph);
        let mut again = parse_str(&written, Some(&fixture))
            .unwrap_or_else(|e| panic!("{}: {e}\n{written}", fixture.display()));
        forget_resolution(&mut graph);
        forget_resolution(&mut again);
        assert!(
            again.eq_ignoring_locations(&graph),
            "{} does not round-trip:\n{written}",
            fixture.display()
        );
    }
}
