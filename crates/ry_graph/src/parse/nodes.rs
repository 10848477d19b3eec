//! Files, node lists, nodes and sub-graphs (the `file`, `nodes` and `node` rules of the
//! grammar in the module doc of `parse`).

use super::lexer::{ends_key, ends_node};
use super::{Parser, MAX_NESTING};
use crate::{Graph, GraphError, Node, Value};

impl Parser<'_> {
    pub(super) fn parse_file(mut self) -> Result<Graph, GraphError> {
        if self.text.starts_with('\u{feff}') {
            self.pos = '\u{feff}'.len_utf8();
        }
        self.skip_filler();
        let nodes = if self.peek() == Some(b'{') {
            let open = self.pos;
            self.pos += 1;
            let nodes = self.parse_nodes(Some(open))?;
            self.skip_filler();
            match self.peek() {
                None => {}
                Some(b'}') => self.stray_brace(),
                Some(_) => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected the end of the file after the outer braces opened at {}, found {}",
                            self.position(open),
                            self.found(self.pos)
                        ),
                    ))
                }
            }
            nodes
        } else {
            self.parse_nodes(None)?
        };
        Ok(Graph {
            nodes,
            warnings: self.warnings,
        })
    }

    pub(super) fn stray_brace(&mut self) {
        self.warn(
            self.pos,
            "a '}' without matching '{' ends reading; the rest of the file is ignored",
        );
        self.pos = self.bytes.len();
    }

    /// Nodes up to the `}` closing the brace at `open` (consumed), or up to the end of the
    /// file or a stray `}` when `open` is `None`.
    pub(super) fn parse_nodes(&mut self, open: Option<usize>) -> Result<Vec<Node>, GraphError> {
        let mut nodes = Vec::new();
        loop {
            self.skip_filler();
            match (self.peek(), open) {
                (None, None) => return Ok(nodes),
                (None, Some(open)) => {
                    self.warn(
                        open,
                        "this '{' is not closed before the end of the file (accepted)",
                    );
                    return Ok(nodes);
                }
                (Some(b'}'), None) => {
                    self.stray_brace();
                    return Ok(nodes);
                }
                (Some(b'}'), Some(_)) => {
                    self.pos += 1;
                    return Ok(nodes);
                }
                (Some(_), _) => nodes.push(self.parse_node()?),
            }
        }
    }

    pub(super) fn parse_node(&mut self) -> Result<Node, GraphError> {
        let start = self.pos;
        let quoted_key = matches!(self.peek(), Some(b'"' | b'\''));
        let raw_key = if let Some(quote @ (b'"' | b'\'')) = self.peek() {
            self.quoted(quote, "key")?
        } else {
            while self.peek().is_some_and(|b| !ends_key(b)) {
                self.pos += 1;
            }
            let raw = self.slice(start, self.pos).trim_end_matches(' ');
            // An empty key is fine before a parent list (`(a b): {...}`, an unnamed node).
            if raw.is_empty() && self.peek() != Some(b'(') {
                return Err(self.error(
                    self.pos,
                    format!("expected a node key, found {}", self.found(self.pos)),
                ));
            }
            raw
        };
        self.skip_inline_space();
        let parents = if self.peek() == Some(b'(') {
            let parents = self.names("parent list")?;
            self.skip_inline_space();
            parents
        } else {
            Vec::new()
        };
        let value = match self.peek() {
            Some(b':' | b'=') => {
                self.pos += 1;
                self.skip_inline_space();
                self.parse_value()?
            }
            Some(b'{') => self.parse_graph()?,
            Some(b'[') => self.parse_array()?,
            Some(b'!') => {
                self.pos += 1;
                Value::Bool(false)
            }
            _ => Value::Bool(true),
        };
        if !ends_node(self.peek()) {
            return Err(self.error(
                self.pos,
                format!(
                    "expected ',', ';', '}}' or a line break after the node '{}', found {}",
                    raw_key.trim(),
                    self.found(self.pos)
                ),
            ));
        }
        // Leading words of an unquoted sub-graph key are tags (`Edit name: {...}`); a quoted
        // key is one name, whatever it holds.
        let (key, tags) = if matches!(value, Value::Graph(_)) && !quoted_key {
            let mut words: Vec<String> = raw_key.split_whitespace().map(str::to_owned).collect();
            let key = words.pop().unwrap_or_default();
            (key, words)
        } else {
            (raw_key.to_owned(), Vec::new())
        };
        Ok(Node {
            key,
            tags,
            parents,
            value,
            location: self.location(start),
        })
    }

    pub(super) fn parse_graph(&mut self) -> Result<Value, GraphError> {
        let open = self.pos;
        if self.depth >= MAX_NESTING {
            return Err(self.error(open, format!("sub-graphs nest deeper than {MAX_NESTING} levels")));
        }
        self.pos += 1;
        self.depth += 1;
        let nodes = self.parse_nodes(Some(open));
        self.depth -= 1;
        Ok(Value::Graph(Graph {
            nodes: nodes?,
            warnings: Vec::new(),
        }))
    }
}
