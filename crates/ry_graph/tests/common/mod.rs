//! Helpers shared by the integration tests: fixture discovery, a stable dump of a graph and
//! snapshot comparison (`UPDATE_SNAPSHOTS=1` rewrites the snapshots).

#![allow(dead_code, reason = "each test binary uses a different subset")]
#![expect(clippy::unwrap_used, clippy::panic, reason = "test helpers fail loudly")]

use ry_graph::{Graph, Node, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The repository's `.g` fixtures, `tests/fixtures` (shared with the Python tests).
pub(crate) fn resources() -> PathBuf {
    ry_testutil::repository_root().join("tests/fixtures")
}

/// The `.g` files directly in `tests/fixtures/<kind>` (files in sub-directories are
/// included by them), sorted by name.
pub(crate) fn fixtures(kind: &str) -> Vec<PathBuf> {
    let dir = resources().join(kind);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "g"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no fixtures in {}", dir.display());
    files
}

/// The snapshot next to a fixture (`x.g` → `x.snap`).
pub(crate) fn snapshot_of(fixture: &Path) -> PathBuf {
    fixture.with_extension("snap")
}

/// Replaces the absolute fixtures directory by nothing, so snapshots do not depend on where
/// the repository lives.
pub(crate) fn relativize(text: &str, root: &Path) -> String {
    let mut prefix = root.display().to_string();
    prefix.push('/');
    text.replace(&prefix, "")
}

/// A human-readable, stable dump: one line per node with its location, tags, key, parents
/// and value; sub-graphs indented; warnings at the end.
pub(crate) fn dump(graph: &Graph, root: &Path) -> String {
    let mut out = String::new();
    for node in &graph.nodes {
        dump_node(&mut out, node, 0, None, root);
    }
    if !graph.warnings.is_empty() {
        out.push_str("warnings:\n");
        for warning in &graph.warnings {
            writeln!(out, "  {}", relativize(warning, root)).unwrap();
        }
    }
    out
}

/// Nested nodes show only line:column unless written in another file than their parent
/// (attributes added by an `Edit`).
fn dump_node(out: &mut String, node: &Node, indent: usize, parent_file: Option<&Path>, root: &Path) {
    let pad = "  ".repeat(indent);
    let location = &node.location;
    let place = if indent == 0 || location.file.as_deref() != parent_file {
        let file = location.file.as_ref().map_or_else(
            || "<string>".to_owned(),
            |f| relativize(&f.display().to_string(), root),
        );
        format!("{file}:{}:{}", location.line, location.column)
    } else {
        format!("{}:{}", location.line, location.column)
    };
    let tags: String = node.tags.iter().map(|t| format!("[{t}] ")).collect();
    let parents = if node.parents.is_empty() {
        String::new()
    } else {
        format!(" ({})", node.parents.join(" "))
    };
    write!(out, "{pad}{place} {tags}{:?}{parents}: ", node.key).unwrap();
    match &node.value {
        Value::Graph(graph) if graph.nodes.is_empty() => out.push_str("graph {}\n"),
        Value::Graph(graph) => {
            out.push_str("graph {\n");
            for child in &graph.nodes {
                dump_node(out, child, indent + 1, location.file.as_deref(), root);
            }
            writeln!(out, "{pad}}}").unwrap();
        }
        other => {
            out.push_str(&dump_value(other, root));
            out.push('\n');
        }
    }
}

fn dump_value(value: &Value, root: &Path) -> String {
    match value {
        Value::Bool(b) => format!("bool {b}"),
        Value::Number(x) => format!("number {x:?}"),
        Value::String(s) => format!("string {s:?}"),
        Value::File(token) => format!(
            "file <{}> -> {}",
            token.written,
            relativize(&token.resolved.display().to_string(), root)
        ),
        Value::Numbers(v) => format!("numbers {v:?}"),
        Value::Strings(v) => format!("strings {v:?}"),
        Value::Arrays(v) => format!("arrays {v:?}"),
        Value::Refs(v) => format!("refs ({})", v.join(" ")),
        Value::Graph(_) => unreachable!("dumped by dump_node"),
    }
}

/// Compares `actual` with the snapshot next to `fixture` (`x.g` -> `x.snap`), or writes it
/// when `UPDATE_SNAPSHOTS=1`. Returns a description of the mismatch.
pub(crate) fn check_snapshot(fixture: &Path, actual: &str) -> Result<(), String> {
    let snap = fixture.with_extension("snap");
    if std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1") {
        std::fs::write(&snap, actual).unwrap();
        return Ok(());
    }
    let Ok(expected) = std::fs::read_to_string(&snap) else {
        return Err(format!(
            "{}: no snapshot; review the output and run with UPDATE_SNAPSHOTS=1:\n{actual}",
            snap.display()
        ));
    };
    if expected == actual {
        return Ok(());
    }
    let mut message = format!("{}: snapshot differs\n", snap.display());
    for (i, (e, a)) in expected.lines().zip(actual.lines()).enumerate() {
        if e != a {
            writeln!(message, "  first difference at line {}:\n  - {e}\n  + {a}", i + 1).unwrap();
            break;
        }
    }
    writeln!(
        message,
        "  ({} expected lines, {} actual); run with UPDATE_SNAPSHOTS=1 to accept",
        expected.lines().count(),
        actual.lines().count()
    )
    .unwrap();
    Err(message)
}
