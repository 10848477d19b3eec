//! The data model: an ordered list of nodes whose values may be nested graphs.

use std::path::PathBuf;

/// Where a node or token was written: file, 1-based line and 1-based column.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Location {
    /// The file the text came from; `None` for text given directly (e.g. `addFrame` args).
    pub file: Option<PathBuf>,
    /// 1-based line number.
    pub line: u32,
    /// 1-based column number (in characters).
    pub column: u32,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.file {
            Some(file) => write!(f, "{}:{}:{}", file.display(), self.line, self.column),
            None => write!(f, "<string>:{}:{}", self.line, self.column),
        }
    }
}

/// A `<path>` file token. `written` is the text between the brackets; `resolved` is that path
/// joined onto the directory of the file in which the token was written (or left as is when
/// absolute or when the text did not come from a file).
#[derive(Debug, Clone, PartialEq)]
pub struct FileToken {
    /// The path as written between `<` and `>`.
    pub written: String,
    /// The path to open.
    pub resolved: PathBuf,
}

/// The value of a node.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `true`/`false`, a bare key (`true`), `key!` (`false`), `!`/`~`.
    Bool(bool),
    /// Every number is a double, as in RAI.
    Number(f64),
    /// A quoted or unquoted string.
    String(String),
    /// A `<file>` token.
    File(FileToken),
    /// A numeric array `[1 2 3]` (rows separated by `;` are flattened).
    Numbers(Vec<f64>),
    /// An array of strings `[a, b]` or `["a b", "c"]`.
    Strings(Vec<String>),
    /// A nested array `[[1 2] [3]]`.
    Arrays(Vec<Vec<f64>>),
    /// A node-reference list `(a b)`.
    Refs(Vec<String>),
    /// A nested graph `{ ... }`.
    Graph(Graph),
}

/// One node: `key (parents): value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// The node's name, quotes stripped, tags split off.
    pub key: String,
    /// Leading words of a sub-graph key (`Edit` in `Edit name: {...}`).
    pub tags: Vec<String>,
    /// Parent names written in `( )` after the key.
    pub parents: Vec<String>,
    /// The value.
    pub value: Value,
    /// Where the key was written.
    pub location: Location,
}

/// An ordered list of nodes; duplicate keys are allowed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Graph {
    /// The nodes in file order.
    pub nodes: Vec<Node>,
    /// Non-fatal diagnostics collected while reading (unknown parents, edits that matched
    /// nothing, unparsable numbers), each with its location. Only the top-level graph of a
    /// read carries them.
    pub warnings: Vec<String>,
}

impl Graph {
    /// The first node with this key.
    #[must_use]
    pub fn node(&self, key: &str) -> Option<&Node> {
        self.nodes.iter().find(|n| n.key == key)
    }

    /// The value of the first node with this key.
    #[must_use]
    pub fn get(&self, key: &str) -> Option<&Value> {
        self.node(key).map(|n| &n.value)
    }

    /// Appends a node without parents at a default location.
    pub fn push(&mut self, key: impl Into<String>, value: Value) {
        self.nodes.push(Node {
            key: key.into(),
            tags: Vec::new(),
            parents: Vec::new(),
            value,
            location: Location::default(),
        });
    }

    /// Sets the value of the first node with this key, or appends a new node.
    pub fn set(&mut self, key: &str, value: Value) {
        if let Some(n) = self.nodes.iter_mut().find(|n| n.key == key) {
            n.value = value;
        } else {
            self.push(key, value);
        }
    }

    /// Removes every node with this key; returns how many were removed.
    pub fn remove(&mut self, key: &str) -> usize {
        let before = self.nodes.len();
        self.nodes.retain(|n| n.key != key);
        before - self.nodes.len()
    }
}

impl Graph {
    /// Whether both graphs hold the same nodes (keys, tags, parents and values, recursively),
    /// ignoring where the nodes were written and the warnings. This is the equality that
    /// [`write_graph`](crate::write_graph) followed by [`parse_str`](crate::parse_str)
    /// preserves.
    #[must_use]
    pub fn eq_ignoring_locations(&self, other: &Graph) -> bool {
        self.nodes.len() == other.nodes.len()
            && self
                .nodes
                .iter()
                .zip(&other.nodes)
                .all(|(a, b)| a.eq_ignoring_locations(b))
    }
}

impl Node {
    /// Whether both nodes have the same key, tags, parents and value, ignoring locations
    /// (also those of nested nodes).
    #[must_use]
    pub fn eq_ignoring_locations(&self, other: &Node) -> bool {
        self.key == other.key
            && self.tags == other.tags
            && self.parents == other.parents
            && self.value.eq_ignoring_locations(&other.value)
    }
}

impl Value {
    /// Equality that ignores the locations of nodes inside nested graphs.
    #[must_use]
    pub fn eq_ignoring_locations(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::Graph(a), Value::Graph(b)) => a.eq_ignoring_locations(b),
            (a, b) => a == b,
        }
    }

    /// The nested graph, if this is a [`Value::Graph`].
    #[must_use]
    pub fn as_graph(&self) -> Option<&Graph> {
        match self {
            Value::Graph(graph) => Some(graph),
            _ => None,
        }
    }

    /// The name of the value's type as used in messages (`"number"`, `"string"`, ...).
    #[must_use]
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Bool(_) => "bool",
            Value::Number(_) => "number",
            Value::String(_) => "string",
            Value::File(_) => "file token",
            Value::Numbers(_) => "numeric array",
            Value::Strings(_) => "string array",
            Value::Arrays(_) => "nested array",
            Value::Refs(_) => "reference list",
            Value::Graph(_) => "sub-graph",
        }
    }
}
