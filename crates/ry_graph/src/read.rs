//! The full reader: parse a file, then process its directives (behaviour.md §G2-§G3).
//!
//! Directives are top-level nodes of a file, recognized by key:
//!
//! | node | effect |
//! |---|---|
//! | `Include: <file>` | the file's nodes are read here (`.yml`/`.yaml` files with [`crate::yaml`]); its own directives, edits included, are processed when it ends |
//! | `Prefix: "p_"` / `Prefix: false` | prefix the keys of the nodes read afterwards in this file; see below |
//! | `Delete: name` (also `Delete name`, `Delete name: {}`) | remove every node read so far with that key |
//! | `DeleteBranch name` | remove the node `name` and every node whose parent chain reaches it |
//! | `Edit name (parents): {...}`, `Edit (name parents): {...}` | merged into every node `name` after the whole file is read |
//! | `ChDir: <dir>` | file tokens of the rest of the file resolve against `dir` |
//! | `Quit` | dropped; reading continues (as in RAI 0.4.2) |
//!
//! An included file reads into the same node list as its includer: its `Delete`s and its
//! `Edit`s (applied when the included file ends) act on every node read so far, also those
//! of the including files (`pr2.g` includes files that edit its nodes).
//!
//! `Prefix` applies to the keys of nodes written in the current file (tag-style `Edit` keys
//! included), never to names written in parent lists. An `Include` under a prefix prefixes
//! every node the include produced (after the included file's own parents and edits are
//! final), the parent names among them that name nodes of the included set, and the string
//! value of their `mimic` attributes; the prefix is cleared right after that `Include`.
//! `Delete` names are matched as written (a prefix is not added to them).

use crate::parse::{is_name_byte, parse_str, resolve_token};
use crate::{Graph, GraphError, Location, Node, Value};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// Includes may nest this deep; deeper means a file (indirectly) includes itself.
const MAX_INCLUDE_DEPTH: usize = 64;

/// Reads a `.g` file (or a flow-style `.yml` file, by extension) and processes its
/// directives: the graph that `Config.addFile` turns into frames.
///
/// Node locations name the file each node was written in (includes keep their own file).
/// [`Graph::warnings`] collects the non-fatal findings: unknown parents, `Edit`s and
/// `Delete`s that matched nothing, a sub-graph not closed at the end of a file, a stray `}`.
///
/// # Errors
///
/// - [`GraphError::Io`] if `path` or an included file cannot be read (with the `Include`
///   that asked for it);
/// - [`GraphError::Syntax`] for text that does not follow the grammar;
/// - [`GraphError::Directive`] for a malformed directive (`Include: "x.g"`, `Prefix: 3`, ...);
/// - [`GraphError::IncludeDepth`] if includes nest deeper than 64 levels.
pub fn read_file(path: &Path) -> Result<Graph, GraphError> {
    let text = read_text(path, None)?;
    let mut reader = Reader::default();
    reader.read_text(&text, Some(path), 0)?;
    Ok(reader.finish())
}

/// Like [`read_file`] for text in memory. `file` names where the text came from: it is
/// recorded in locations, decides the syntax (`.yml`/`.yaml` is read as YAML) and is the
/// base of relative `Include`s and file tokens (the working directory when `None`).
///
/// # Errors
///
/// As [`read_file`].
///
/// # Example
///
/// ```
/// use ry_graph::read_str;
///
/// let graph = read_str("a: {}\nb (a): { size: [1] }\nEdit b: { size: [2] }\nDelete: a", None)?;
/// assert_eq!(graph.nodes.len(), 1);
/// assert_eq!(graph.nodes[0].key, "b");
/// # Ok::<(), ry_graph::GraphError>(())
/// ```
pub fn read_str(text: &str, file: Option<&Path>) -> Result<Graph, GraphError> {
    let mut reader = Reader::default();
    reader.read_text(text, file, 0)?;
    Ok(reader.finish())
}

fn read_text(path: &Path, included_from: Option<&Location>) -> Result<String, GraphError> {
    let io_error = |source| GraphError::Io {
        path: path.to_path_buf(),
        included_from: included_from.cloned(),
        source,
    };
    // Devices and pipes could block forever or never end; only regular files are read.
    let metadata = std::fs::metadata(path).map_err(io_error)?;
    if !metadata.is_file() {
        return Err(io_error(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        )));
    }
    std::fs::read_to_string(path).map_err(io_error)
}

fn is_yaml(file: Option<&Path>) -> bool {
    file.and_then(Path::extension)
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("yml") || e.eq_ignore_ascii_case("yaml"))
}

/// What a top-level node of a file means.
enum Directive {
    Include,
    Prefix,
    Delete(String),
    DeleteBranch(String),
    ChDir,
    Quit,
    /// `Edit name (parents): {...}`.
    EditTagged,
    /// `Edit (name parents): {...}`.
    EditParented,
    Node,
}

fn classify(node: &Node) -> Result<Directive, GraphError> {
    if let Some(tag) = node.tags.first() {
        return Ok(match tag.as_str() {
            "Edit" => Directive::EditTagged,
            "Delete" if node.tags.len() == 1 => Directive::Delete(node.key.clone()),
            "DeleteBranch" if node.tags.len() == 1 => Directive::DeleteBranch(node.key.clone()),
            _ => Directive::Node,
        });
    }
    let key = node.key.as_str();
    Ok(match key {
        "Include" => Directive::Include,
        "Prefix" => Directive::Prefix,
        "ChDir" => Directive::ChDir,
        "Quit" => Directive::Quit,
        "Edit" => Directive::EditParented,
        "Delete" => match &node.value {
            Value::String(name) => Directive::Delete(name.clone()),
            other => {
                return Err(directive_error(
                    node,
                    format!(
                        "Delete expects the name of a node (`Delete: name`), found a {}",
                        other.type_name()
                    ),
                ))
            }
        },
        _ => {
            if let Some(name) = key.strip_prefix("DeleteBranch ") {
                Directive::DeleteBranch(name.trim().to_owned())
            } else if let Some(name) = key.strip_prefix("Delete ") {
                Directive::Delete(name.trim().to_owned())
            } else if key.starts_with("Edit ") {
                return Err(directive_error(
                    node,
                    format!(
                        "'{key}' expects a sub-graph value `{{ ... }}`, found a {}",
                        node.value.type_name()
                    ),
                ));
            } else {
                Directive::Node
            }
        }
    })
}

fn directive_error(node: &Node, message: String) -> GraphError {
    GraphError::Directive {
        location: node.location.clone(),
        message,
    }
}

/// One `Edit`, in either spelling.
struct Edit {
    target: String,
    /// Replace the target's parents (only when the edit names some).
    parents: Vec<String>,
    attributes: Graph,
    location: Location,
}

#[derive(Default)]
struct Reader {
    /// Every node read so far, by all files of the read.
    nodes: Vec<Node>,
    warnings: Vec<String>,
}

impl Reader {
    fn warn(&mut self, location: &Location, message: &str) {
        self.warnings.push(format!("{location}: {message}"));
    }

    /// Parses one file's text (at include depth `depth`), processes its directives and
    /// appends its nodes to `self.nodes`.
    fn read_text(&mut self, text: &str, file: Option<&Path>, depth: usize) -> Result<(), GraphError> {
        let raw = if is_yaml(file) {
            crate::yaml::parse_yaml(text, file)?
        } else {
            parse_str(text, file)?
        };
        self.warnings.extend(raw.warnings);
        self.process(raw.nodes, depth)
    }

    fn process(&mut self, nodes: Vec<Node>, depth: usize) -> Result<(), GraphError> {
        self.nodes.reserve(nodes.len());
        let mut prefix: Option<String> = None;
        let mut chdir: Option<PathBuf> = None;
        let mut tagged_edits = Vec::new();
        let mut parented_edits = Vec::new();
        for mut node in nodes {
            if let Some(dir) = &chdir {
                reresolve(&mut node.value, dir);
            }
            match classify(&node)? {
                Directive::Include => {
                    let first = self.nodes.len();
                    self.include(&node, depth)?;
                    if let Some(prefix) = prefix.take() {
                        prefix_included(self.nodes.get_mut(first..).unwrap_or_default(), &prefix);
                    }
                }
                Directive::Prefix => prefix = prefix_value(&node)?,
                Directive::Delete(name) => {
                    let before = self.nodes.len();
                    self.nodes.retain(|n| n.key != name);
                    if self.nodes.len() == before {
                        self.warn(
                            &node.location,
                            &format!("Delete '{name}' matched no node read so far"),
                        );
                    }
                }
                Directive::DeleteBranch(name) => {
                    if delete_branch(&mut self.nodes, &name) == 0 {
                        self.warn(
                            &node.location,
                            &format!("DeleteBranch '{name}' matched no node read so far"),
                        );
                    }
                }
                Directive::ChDir => match &node.value {
                    Value::File(token) => chdir = Some(token.resolved.clone()),
                    other => {
                        return Err(directive_error(
                            &node,
                            format!("ChDir expects a file token <dir>, found a {}", describe(other)),
                        ))
                    }
                },
                Directive::Quit => {}
                Directive::EditTagged => {
                    let Value::Graph(attributes) = node.value else {
                        continue;
                    };
                    check_no_nested_edit(&attributes)?;
                    let target = match &prefix {
                        Some(p) => format!("{p}{}", node.key),
                        None => node.key,
                    };
                    tagged_edits.push(Edit {
                        target,
                        parents: node.parents,
                        attributes,
                        location: node.location,
                    });
                }
                Directive::EditParented => parented_edits.push(parented_edit(node)?),
                Directive::Node => {
                    if let Value::Graph(graph) = &node.value {
                        check_no_nested_edit(graph)?;
                    }
                    if let Some(p) = &prefix {
                        node.key.insert_str(0, p);
                    }
                    self.nodes.push(node);
                }
            }
        }
        for edit in tagged_edits.iter().chain(&parented_edits) {
            self.apply_edit(edit);
        }
        Ok(())
    }

    fn include(&mut self, node: &Node, depth: usize) -> Result<(), GraphError> {
        let path = match &node.value {
            Value::File(token) => &token.resolved,
            Value::String(s) => {
                return Err(directive_error(
                    node,
                    format!("Include expects a file token <{s}>, found the string \"{s}\""),
                ))
            }
            other => {
                return Err(directive_error(
                    node,
                    format!("Include expects a file token <file>, found a {}", describe(other)),
                ))
            }
        };
        if depth >= MAX_INCLUDE_DEPTH {
            return Err(GraphError::IncludeDepth {
                location: node.location.clone(),
                max: MAX_INCLUDE_DEPTH,
            });
        }
        let text = read_text(path, Some(&node.location))?;
        self.read_text(&text, Some(path), depth + 1)
    }

    fn apply_edit(&mut self, edit: &Edit) {
        let mut matched = false;
        let mut warnings = Vec::new();
        for node in self.nodes.iter_mut().filter(|n| n.key == edit.target) {
            matched = true;
            if !edit.parents.is_empty() {
                node.parents.clone_from(&edit.parents);
            }
            if let Value::Graph(graph) = &mut node.value {
                merge(graph, &edit.attributes);
            } else if !edit.attributes.nodes.is_empty() {
                let message = format!(
                    "Edit '{}': the node written at {} is a {}, not a sub-graph; its attributes were not changed",
                    edit.target,
                    node.location,
                    node.value.type_name()
                );
                warnings.push(message);
            }
        }
        for message in warnings {
            self.warn(&edit.location, &message);
        }
        if !matched {
            self.warn(&edit.location, &format!("Edit '{}' matched no node", edit.target));
        }
    }

    /// The top-level graph of a read: reports parents that name no node.
    fn finish(mut self) -> Graph {
        let keys: HashSet<&str> = self.nodes.iter().map(|n| n.key.as_str()).collect();
        let mut unknown = Vec::new();
        for node in &self.nodes {
            for parent in node.parents.iter().filter(|p| !keys.contains(p.as_str())) {
                unknown.push(format!(
                    "{}: parent '{parent}' of '{}' is not a node of the file",
                    node.location, node.key
                ));
            }
        }
        self.warnings.extend(unknown);
        Graph {
            nodes: self.nodes,
            warnings: self.warnings,
        }
    }
}

/// An `Edit (name parents): {...}` node as an edit.
fn parented_edit(node: Node) -> Result<Edit, GraphError> {
    let Value::Graph(attributes) = node.value else {
        return Err(directive_error(
            &node,
            format!(
                "Edit expects a sub-graph value `{{ ... }}`, found a {}",
                node.value.type_name()
            ),
        ));
    };
    let mut names = node.parents.into_iter();
    let Some(target) = names.next() else {
        return Err(GraphError::Directive {
            location: node.location,
            message: "Edit needs the node to edit: `Edit name: {...}` or `Edit (name): {...}`".to_owned(),
        });
    };
    check_no_nested_edit(&attributes)?;
    Ok(Edit {
        target,
        parents: names.collect(),
        attributes,
        location: node.location,
    })
}

/// The new prefix set by a `Prefix` node (`None` clears it).
fn prefix_value(node: &Node) -> Result<Option<String>, GraphError> {
    match &node.value {
        // Prefixed parent names must stay names, so a prefix is a name too.
        Value::String(p) if !p.bytes().all(is_name_byte) => Err(directive_error(
            node,
            format!("Prefix \"{p}\" is not a name prefix (spaces, quotes and the characters of the grammar are not allowed)"),
        )),
        Value::String(p) if !p.is_empty() => Ok(Some(p.clone())),
        Value::String(_) | Value::Bool(false) => Ok(None),
        other => Err(directive_error(
            node,
            format!("Prefix expects a string or false, found a {}", describe(other)),
        )),
    }
}

fn describe(value: &Value) -> String {
    match value {
        Value::Bool(b) => format!("bool ({b})"),
        other => other.type_name().to_owned(),
    }
}

/// Merges edit attributes into a target: an attribute with the same key is replaced,
/// others are appended.
///
/// RAI 0.4.2 replaces only when the value *type* is the same too; otherwise it appends a
/// duplicate and the frame keeps using the old value (`X: [..]` edited by `X: "t(..)"`
/// keeps the array). That is a bug, so here the edit always wins.
fn merge(target: &mut Graph, attributes: &Graph) {
    for attribute in &attributes.nodes {
        match target.nodes.iter_mut().find(|n| n.key == attribute.key) {
            Some(existing) => existing.clone_from(attribute),
            None => target.nodes.push(attribute.clone()),
        }
    }
}

/// Removes `name` and every node whose parent chain reaches it; returns how many.
fn delete_branch(nodes: &mut Vec<Node>, name: &str) -> usize {
    let mut doomed = vec![false; nodes.len()];
    let mut branch: HashSet<String> = HashSet::new();
    // Parents may be forward references, so repeat until no node joins the branch.
    loop {
        let mut grew = false;
        for (node, doomed) in nodes.iter().zip(doomed.iter_mut()) {
            if !*doomed && (node.key == name || node.parents.iter().any(|p| branch.contains(p))) {
                *doomed = true;
                branch.insert(node.key.clone());
                grew = true;
            }
        }
        if !grew {
            break;
        }
    }
    let before = nodes.len();
    let mut flags = doomed.into_iter();
    nodes.retain(|_| !flags.next().unwrap_or(false));
    before - nodes.len()
}

/// Prefixes the nodes an `Include` produced (see the module documentation).
fn prefix_included(nodes: &mut [Node], prefix: &str) {
    let keys: HashSet<String> = nodes.iter().map(|n| n.key.clone()).collect();
    for node in nodes {
        node.key.insert_str(0, prefix);
        for parent in &mut node.parents {
            if keys.contains(parent.as_str()) {
                parent.insert_str(0, prefix);
            }
        }
        if let Value::Graph(attributes) = &mut node.value {
            for attribute in &mut attributes.nodes {
                if let ("mimic", Value::String(target)) = (attribute.key.as_str(), &mut attribute.value) {
                    target.insert_str(0, prefix);
                }
            }
        }
    }
}

/// Re-resolves every file token in `value` against `dir` (after a `ChDir`).
fn reresolve(value: &mut Value, dir: &Path) {
    match value {
        Value::File(token) => token.resolved = resolve_token(&token.written, Some(dir)),
        Value::Graph(graph) => {
            for node in &mut graph.nodes {
                reresolve(&mut node.value, dir);
            }
        }
        _ => {}
    }
}

/// `Edit` is a file-level directive; inside a sub-graph it would silently do nothing.
fn check_no_nested_edit(graph: &Graph) -> Result<(), GraphError> {
    for node in &graph.nodes {
        if node.key == "Edit" || node.tags.first().is_some_and(|t| t == "Edit") {
            return Err(directive_error(
                node,
                "Edit is only allowed at the top level of a file, not inside a sub-graph".to_owned(),
            ));
        }
        if let Value::Graph(inner) = &node.value {
            check_no_nested_edit(inner)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(graph: &Graph) -> Vec<&str> {
        graph.nodes.iter().map(|n| n.key.as_str()).collect()
    }

    #[test]
    fn prefix_applies_to_later_keys_not_to_parents() {
        let graph = read_str(
            "Prefix: \"P_\"\nx (y): {}\ny: {}\nPrefix: false\nz (P_y): {}",
            None,
        )
        .unwrap();
        assert_eq!(keys(&graph), ["P_x", "P_y", "z"]);
        assert_eq!(graph.nodes[0].parents, ["y"]);
        assert_eq!(graph.nodes[2].parents, ["P_y"]);
        // `y` names no node: warned, not fatal.
        assert_eq!(graph.warnings.len(), 1, "{:?}", graph.warnings);
    }

    #[test]
    fn delete_removes_earlier_nodes_only() {
        let graph = read_str("a: {}\nb (a): {}\nDelete: a\na: { late }", None).unwrap();
        assert_eq!(keys(&graph), ["b", "a"]);
        let graph = read_str("a: {}\nDelete a\nDelete zz", None).unwrap();
        assert!(graph.nodes.is_empty());
        assert_eq!(graph.warnings.len(), 1);
    }

    #[test]
    fn delete_branch_follows_parent_chains_in_any_order() {
        let graph = read_str(
            "c (b): {}\nroot: {}\na (root): {}\nb (a): {}\nother: {}\nd (c): {}\nDeleteBranch a",
            None,
        )
        .unwrap();
        assert_eq!(keys(&graph), ["root", "other"]);
    }

    #[test]
    fn edits_merge_overwrite_and_reparent() {
        let graph = read_str(
            "a: { X: [1 1 .7], shape: box }\nb: {}\na: { dup }\nEdit (a b): { shape: sphere, size: [.1] }\nEdit a: { X: \"t(1 1 .75)\" }",
            None,
        )
        .unwrap();
        let first = graph.nodes[0].value.as_graph().unwrap();
        // Tag style first, then parent style; a different type still replaces.
        assert_eq!(first.get("X"), Some(&Value::String("t(1 1 .75)".into())));
        assert_eq!(first.get("shape"), Some(&Value::String("sphere".into())));
        assert_eq!(first.get("size"), Some(&Value::Numbers(vec![0.1])));
        assert_eq!(first.nodes.len(), 3);
        assert_eq!(graph.nodes[0].parents, ["b"]);
        // Both nodes called `a` are edited.
        assert_eq!(graph.nodes[2].parents, ["b"]);
        assert_eq!(graph.nodes[2].value.as_graph().unwrap().nodes.len(), 4);
        assert!(graph.warnings.is_empty(), "{:?}", graph.warnings);
    }

    #[test]
    fn unmatched_edit_warns_with_location() {
        let graph = read_str("a: {}\nEdit nobody: { x: 1 }", None).unwrap();
        assert_eq!(graph.warnings, ["<string>:2:1: Edit 'nobody' matched no node"]);
    }

    #[test]
    fn malformed_directives() {
        for (text, line, column) in [
            ("Include: \"x.g\"", 1, 1),
            ("a: {}\nPrefix: 3", 2, 1),
            ("Prefix: \"a b\"", 1, 1),
            ("Delete: [1]", 1, 1),
            ("Edit: {}", 1, 1),
            ("Edit x: 5", 1, 1),
            ("a: { b: { Edit c: {} } }", 1, 11),
        ] {
            match read_str(text, None) {
                Err(GraphError::Directive { location, .. }) => {
                    assert_eq!((location.line, location.column), (line, column), "{text}");
                }
                other => panic!("{text}: {other:?}"),
            }
        }
    }

    #[test]
    fn quit_is_dropped_and_reading_continues() {
        let graph = read_str("a: {}\nQuit\nb: {}", None).unwrap();
        assert_eq!(keys(&graph), ["a", "b"]);
    }

    #[test]
    fn chdir_changes_the_base_of_later_tokens() {
        let graph = read_str(
            "a: { mesh: <m.obj> }\nChDir: <sub>\nb: { mesh: <m.obj> }",
            Some(Path::new("dir/s.g")),
        )
        .unwrap();
        let mesh = |i: usize| match graph.nodes[i].value.as_graph().unwrap().get("mesh") {
            Some(Value::File(token)) => token.resolved.clone(),
            other => panic!("{other:?}"),
        };
        assert_eq!(mesh(0), PathBuf::from("dir/m.obj"));
        assert_eq!(mesh(1), PathBuf::from("dir/sub/m.obj"));
    }
}
