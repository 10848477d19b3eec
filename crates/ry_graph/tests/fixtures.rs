//! Data-driven tests on the repository's one `.g` fixture tree, `tests/fixtures` (the
//! Python tests read the same files; see its README): every `valid/*.g` is read with
//! [`ry_graph::read_file`] and its dump compared with `*.snap`, and so is every `graph/*.g`
//! (cases of the format that no configuration loads: every directive, every construct,
//! old-style attributes, a YAML include); every `invalid/*.g` with a
//! `*.snap` must fail and its error message is compared with the snapshot. An invalid file
//! that reads as a graph and has no snapshot is an error of what a configuration makes of
//! the graph (a box without a size, reversed limits), which the `.g` layer cannot see.
//! `UPDATE_SNAPSHOTS=1 cargo test -p ry_graph` writes the snapshots of the files that fail
//! (then review the diff).

mod common;

use common::{check_snapshot, dump, fixtures, relativize, resources, snapshot_of};

#[test]
fn valid_fixtures_match_their_snapshots() {
    let root = resources();
    let mut failures = Vec::new();
    for fixture in fixtures("valid").into_iter().chain(fixtures("graph")) {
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
            // What only a configuration rejects has no snapshot (the Python tests check it).
            Ok(_) if !snapshot_of(&fixture).exists() => {}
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
