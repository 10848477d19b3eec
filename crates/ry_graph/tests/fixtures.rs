//! Data-driven tests: every `resources/valid/*.g` is read with [`ry_graph::read_file`] and its
//! dump compared with `*.snap`; every `resources/invalid/*.g` must fail and its error message
//! is compared with `*.snap`. `UPDATE_SNAPSHOTS=1 cargo test -p ry_graph` rewrites them (then
//! review the diff).

mod common;

use common::{check_snapshot, dump, fixtures, relativize, resources};

#[test]
fn valid_fixtures_match_their_snapshots() {
    let root = resources();
    let mut failures = Vec::new();
    for fixture in fixtures("valid") {
        match ry_graph::read_file(&fixture) {
            Ok(graph) => {
                if let Err(e) = check_snapshot(&fixture, &dump(&graph, &root)) {
                    failures.push(e);
                }
            }
            Err(e) => failures.push(format!("{}: unexpected error: {e}", fixture.display())),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn invalid_fixtures_fail_with_their_snapshot_message() {
    let root = resources();
    let mut failures = Vec::new();
    for fixture in fixtures("invalid") {
        match ry_graph::read_file(&fixture) {
            Ok(graph) => failures.push(format!(
                "{}: expected an error, got {} nodes",
                fixture.display(),
                graph.nodes.len()
            )),
            Err(e) => {
                let message = format!("{}\n", relativize(&e.to_string(), &root));
                if let Err(e) = check_snapshot(&fixture, &message) {
                    failures.push(e);
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
