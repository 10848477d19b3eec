//! Reads a `.g` scene and lists its nodes with their parents and attribute counts.
//!
//! `cargo run -p ry_graph --example read_scene [path/to/scene.g]`

use ry_graph::{read_file, Value};
use std::path::PathBuf;

fn main() -> Result<(), ry_graph::GraphError> {
    let path = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/scenarios/pandaSingle.g"),
        PathBuf::from,
    );
    // Includes, prefixes and edits are resolved: the graph holds one node per frame.
    let graph = read_file(&path)?;
    for node in &graph.nodes {
        let attributes = match &node.value {
            Value::Graph(g) => g.nodes.len(),
            _ => 0,
        };
        println!(
            "{:<24} parents {:?}, {attributes} attributes",
            node.key, node.parents
        );
    }
    println!("{} nodes, {} warnings", graph.nodes.len(), graph.warnings.len());
    Ok(())
}
