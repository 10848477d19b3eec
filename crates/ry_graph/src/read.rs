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
//!
//! Work is bounded by the input: includes nest at most [`MAX_INCLUDE_DEPTH`] deep, and one
//! read opens at most [`MAX_FILE_READS`] files and parses at most [`MAX_TOTAL_BYTES`] of
//! text in all (a file may be included many times without any cycle: 30 files each
//! including the next twice would read 2^30 files). Nodes are indexed by key and by parent
//! name, so `Delete`, `DeleteBranch` and `Edit` cost what they touch, not the size of the
//! graph.

use crate::file::read_scene_text;
use crate::parse::{is_name_byte, parse_str, resolve_token};
use crate::{Graph, GraphError, Location, Node, Value};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

/// Includes may nest this deep; deeper means a file (indirectly) includes itself.
pub const MAX_INCLUDE_DEPTH: usize = 64;
/// The most files one read opens: the top-level file and every `Include`, counted each
/// time it is read (the Panda scenes open a dozen).
pub const MAX_FILE_READS: usize = 4096;
/// The most bytes of text one read parses, all files and repeated includes together.
pub const MAX_TOTAL_BYTES: u64 = 256 << 20;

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
    let mut reader = Reader::default();
    let text = reader.read_file_text(path, None)?;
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

/// The nodes read so far, indexed. Deleted nodes leave a `None`; the indexes may hold
/// stale entries (a node renamed by a prefix, reparented by an edit, deleted), which every
/// lookup filters by checking the node itself.
#[derive(Default)]
struct Reader {
    nodes: Vec<Option<Node>>,
    by_key: HashMap<String, Vec<usize>>,
    by_parent: HashMap<String, Vec<usize>>,
    warnings: Vec<String>,
    files_read: usize,
    bytes_read: u64,
}

impl Reader {
    fn warn(&mut self, location: &Location, message: &str) {
        self.warnings.push(format!("{location}: {message}"));
    }

    /// Reads a file within the budget of the whole read.
    fn read_file_text(
        &mut self,
        path: &Path,
        included_from: Option<&Location>,
    ) -> Result<String, GraphError> {
        let budget_error = |message: String| match included_from {
            Some(location) => GraphError::Directive {
                location: location.clone(),
                message,
            },
            None => GraphError::Io {
                path: path.to_path_buf(),
                included_from: None,
                source: std::io::Error::new(std::io::ErrorKind::InvalidData, message),
            },
        };
        if self.files_read >= MAX_FILE_READS {
            return Err(budget_error(format!(
                "Include of '{}': this read already opened {MAX_FILE_READS} files, the limit (files including each other many times over?)",
                path.display()
            )));
        }
        let text = read_scene_text(path).map_err(|source| GraphError::Io {
            path: path.to_path_buf(),
            included_from: included_from.cloned(),
            source,
        })?;
        self.files_read += 1;
        self.bytes_read += text.len() as u64;
        if self.bytes_read > MAX_TOTAL_BYTES {
            return Err(budget_error(format!(
                "Include of '{}': this read parsed {} bytes in {} files, more than the limit of {MAX_TOTAL_BYTES} bytes",
                path.display(),
                self.bytes_read,
                self.files_read
            )));
        }
        Ok(text)
    }

    fn push(&mut self, node: Node) {
        let index = self.nodes.len();
        self.by_key.entry(node.key.clone()).or_default().push(index);
        for parent in &node.parents {
            self.by_parent.entry(parent.clone()).or_default().push(index);
        }
        self.nodes.push(Some(node));
    }

    /// Indices of the live nodes with this key.
    fn with_key(&self, key: &str) -> Vec<usize> {
        let mut found: Vec<usize> = self
            .by_key
            .get(key)
            .map(|list| {
                list.iter()
                    .copied()
                    .filter(|&i| {
                        self.nodes
                            .get(i)
                            .is_some_and(|n| n.as_ref().is_some_and(|n| n.key == key))
                    })
                    .collect()
            })
            .unwrap_or_default();
        found.sort_unstable();
        found.dedup();
        found
    }

    /// Removes every node with this key; returns how many.
    fn delete(&mut self, key: &str) -> usize {
        let doomed = self.with_key(key);
        for &i in &doomed {
            if let Some(slot) = self.nodes.get_mut(i) {
                *slot = None;
            }
        }
        self.by_key.remove(key);
        doomed.len()
    }

    /// Removes `name` and every node whose parent chain reaches it; returns how many.
    fn delete_branch(&mut self, name: &str) -> usize {
        let mut removed = 0;
        let mut queue: Vec<String> = vec![name.to_owned()];
        let mut seen: HashSet<String> = HashSet::new();
        let mut first = true;
        while let Some(key) = queue.pop() {
            if !seen.insert(key.clone()) {
                continue;
            }
            let mut doomed = if first { self.with_key(&key) } else { Vec::new() };
            first = false;
            if let Some(children) = self.by_parent.get(&key) {
                doomed.extend(children.iter().copied().filter(|&i| {
                    self.nodes
                        .get(i)
                        .is_some_and(|n| n.as_ref().is_some_and(|n| n.parents.contains(&key)))
                }));
            }
            for i in doomed {
                if let Some(node) = self.nodes.get_mut(i).and_then(Option::take) {
                    removed += 1;
                    queue.push(node.key);
                }
            }
        }
        removed
    }

    /// Parses one file's text (at include depth `depth`), processes its directives and
    /// appends its nodes.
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
                        self.prefix_included(first, &prefix);
                    }
                }
                Directive::Prefix => prefix = prefix_value(&node)?,
                Directive::Delete(name) => {
                    if self.delete(&name) == 0 {
                        self.warn(
                            &node.location,
                            &format!("Delete '{name}' matched no node read so far"),
                        );
                    }
                }
                Directive::DeleteBranch(name) => {
                    if self.delete_branch(&name) == 0 {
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
                    self.push(node);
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
        let text = self.read_file_text(path, Some(&node.location))?;
        self.read_text(&text, Some(path), depth + 1)
    }

    fn apply_edit(&mut self, edit: &Edit) {
        let targets = self.with_key(&edit.target);
        let mut warnings = Vec::new();
        for &i in &targets {
            let Some(node) = self.nodes.get_mut(i).and_then(Option::as_mut) else {
                continue;
            };
            if !edit.parents.is_empty() {
                node.parents.clone_from(&edit.parents);
                for parent in &edit.parents {
                    self.by_parent.entry(parent.clone()).or_default().push(i);
                }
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
        if targets.is_empty() {
            self.warn(&edit.location, &format!("Edit '{}' matched no node", edit.target));
        }
    }

    /// Prefixes the nodes an `Include` produced (see the module documentation).
    fn prefix_included(&mut self, first: usize, prefix: &str) {
        let included: Vec<usize> = (first..self.nodes.len()).collect();
        let keys: HashSet<String> = included
            .iter()
            .filter_map(|&i| self.nodes.get(i).and_then(Option::as_ref))
            .map(|n| n.key.clone())
            .collect();
        for i in included {
            let Some(node) = self.nodes.get_mut(i).and_then(Option::as_mut) else {
                continue;
            };
            node.key.insert_str(0, prefix);
            self.by_key.entry(node.key.clone()).or_default().push(i);
            for parent in &mut node.parents {
                if keys.contains(parent.as_str()) {
                    parent.insert_str(0, prefix);
                    self.by_parent.entry(parent.clone()).or_default().push(i);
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

    /// The top-level graph of a read: reports parents that name no node.
    fn finish(mut self) -> Graph {
        let nodes: Vec<Node> = self.nodes.into_iter().flatten().collect();
        let keys: HashSet<&str> = nodes.iter().map(|n| n.key.as_str()).collect();
        let mut unknown = Vec::new();
        for node in &nodes {
            for parent in node.parents.iter().filter(|p| !keys.contains(p.as_str())) {
                unknown.push(format!(
                    "{}: parent '{parent}' of '{}' is not a node of the file",
                    node.location, node.key
                ));
            }
        }
        self.warnings.extend(unknown);
        Graph {
            nodes,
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
