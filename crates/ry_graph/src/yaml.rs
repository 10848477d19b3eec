//! A reader for the flow-style YAML subset of RAI's URDF conversion files (`*_conv.yml`),
//! which `Include: <file.yml>` pulls in.
//!
//! Such a file is a block mapping with one entry per line, each written at the start of the
//! line with a flow-style value:
//!
//! ```text
//! link0: {shape: mesh, mesh: <meshes/link0.h5>}
//! joint1 (link0): {joint: hingeZ, limits: [-2.9, 2.9], pose: [0.0, 0.0, 0.333]}
//! ```
//!
//! Accepted: `#` comments (at a line start or after a space), `---`/`...` markers, entry keys
//! plain or quoted, with an optional parent list `name (p1 p2)` and leading tag words as in
//! `.g` (`Edit name: {...}`); values `{k: v, ...}` (a key without value is `true`),
//! `[a, b]` (may span lines), double-quoted strings with `\"`, `\\`, `\n`, `\t` escapes,
//! single-quoted strings with `''`, and plain scalars. Plain scalars convert as YAML's core
//! schema does: `true`/`false` (any capitalization YAML allows) are booleans, `null`, `~` and
//! empty values are `true` (the `.g` meaning of a key without value), numbers are numbers;
//! additionally `<path>` is a file token, resolved against the file's directory. A sequence
//! must hold only numbers, only strings or only numeric sequences; `[0 0 1]` is one string,
//! as in YAML (which `ry_kin` then rejects).
//!
//! Not accepted (a [`GraphError::Syntax`]): block collections (indentation, `- item`),
//! anchors, tags, multi-line plain scalars, text after an entry's value (RAI rejects
//! `robotiq_arg2f_85_model_conv.yml` for such a stray `},`).

use crate::parse::{describe_at, resolve_token, LineIndex};
use crate::{FileToken, Graph, GraphError, Node, Value};
use std::path::Path;

/// Flow collections may nest this deep.
const MAX_NESTING: usize = 128;

/// Parses the YAML subset into a raw graph (directives are processed by the reader).
pub(crate) fn parse_yaml(text: &str, file: Option<&Path>) -> Result<Graph, GraphError> {
    let mut yaml = Yaml {
        text,
        bytes: text.as_bytes(),
        pos: 0,
        lines: LineIndex::new(text),
        file,
        base_dir: file.and_then(Path::parent),
        depth: 0,
    };
    yaml.document()
}

#[derive(Clone, Copy, PartialEq)]
enum Context {
    /// The value of a top-level entry: a plain scalar runs to the end of the line.
    Block,
    /// Inside `{}` or `[]`: a plain scalar also ends at `,`, `]`, `}`.
    Flow,
}

struct Yaml<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    lines: LineIndex,
    file: Option<&'a Path>,
    base_dir: Option<&'a Path>,
    depth: usize,
}

impl<'a> Yaml<'a> {
    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    fn slice(&self, from: usize, to: usize) -> &'a str {
        self.text.get(from..to).unwrap_or_default()
    }

    fn error(&self, pos: usize, message: String) -> GraphError {
        GraphError::Syntax {
            location: self.lines.location(self.text, self.file, pos),
            message,
        }
    }

    fn position(&self, pos: usize) -> String {
        let location = self.lines.location(self.text, self.file, pos);
        format!("{}:{}", location.line, location.column)
    }

    fn found(&self) -> String {
        describe_at(self.text, self.pos)
    }

    fn skip_inline_space(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t')) {
            self.pos += 1;
        }
    }

    fn skip_to_line_end(&mut self) {
        while self.peek().is_some_and(|b| !matches!(b, b'\n' | b'\r')) {
            self.pos += 1;
        }
    }

    /// A `#` starts a comment at a line start or after whitespace.
    fn at_comment(&self) -> bool {
        self.peek() == Some(b'#')
            && (self.pos == 0
                || self
                    .bytes
                    .get(self.pos - 1)
                    .is_some_and(|&b| matches!(b, b' ' | b'\t' | b'\n' | b'\r')))
    }

    /// Whitespace, line breaks and comments (inside flow collections).
    fn skip_flow_space(&mut self) {
        loop {
            match self.peek() {
                Some(b' ' | b'\t' | b'\r' | b'\n') => self.pos += 1,
                Some(b'#') if self.at_comment() => self.skip_to_line_end(),
                _ => return,
            }
        }
    }

    fn document(&mut self) -> Result<Graph, GraphError> {
        if self.text.starts_with('\u{feff}') {
            self.pos = '\u{feff}'.len_utf8();
        }
        let mut nodes = Vec::new();
        loop {
            let line_start = self.pos;
            self.skip_inline_space();
            match self.peek() {
                None => break,
                Some(b'\n' | b'\r') => {
                    self.pos += 1;
                    continue;
                }
                Some(b'#') => {
                    self.skip_to_line_end();
                    continue;
                }
                Some(_) if self.pos != line_start => {
                    return Err(self.error(
                        self.pos,
                        "expected an entry at the start of the line, found indentation (block-style YAML is not supported; write `key: {...}` on one line)".to_owned(),
                    ))
                }
                Some(_) => {}
            }
            let rest = self.text.get(self.pos..).unwrap_or_default();
            let marker = rest.lines().next().unwrap_or_default().trim_end();
            if marker == "---" || marker == "..." {
                self.skip_to_line_end();
                continue;
            }
            nodes.push(self.entry()?);
            self.skip_inline_space();
            if self.at_comment() {
                self.skip_to_line_end();
            }
            match self.peek() {
                None | Some(b'\n' | b'\r') => {}
                Some(_) => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected the end of the line after the value, found {}",
                            self.found()
                        ),
                    ))
                }
            }
        }
        Ok(Graph {
            nodes,
            warnings: Vec::new(),
        })
    }

    /// `key: value` of the top-level mapping.
    fn entry(&mut self) -> Result<Node, GraphError> {
        let start = self.pos;
        let raw_key = self.key(Context::Block)?;
        if self.peek() != Some(b':') {
            return Err(self.error(
                self.pos,
                format!("expected ':' after the key, found {}", self.found()),
            ));
        }
        self.pos += 1;
        self.skip_inline_space();
        let value = self.value(Context::Block)?;
        self.node(start, &raw_key, value)
    }

    /// Builds a node from a YAML key: `[tags] name [(parents)]`.
    fn node(&self, start: usize, raw_key: &str, value: Value) -> Result<Node, GraphError> {
        let (name, parents) = match raw_key.find('(') {
            Some(open) => {
                let inside = raw_key
                    .get(open + 1..)
                    .and_then(|s| s.trim_end().strip_suffix(')'))
                    .ok_or_else(|| {
                        self.error(
                            start,
                            format!("expected the parent list in the key '{raw_key}' to end with ')'"),
                        )
                    })?;
                let parents = inside.split_whitespace().map(str::to_owned).collect();
                (raw_key.get(..open).unwrap_or_default().trim(), parents)
            }
            None => (raw_key.trim(), Vec::new()),
        };
        let (key, tags) = if matches!(value, Value::Graph(_)) {
            let mut words: Vec<String> = name.split_whitespace().map(str::to_owned).collect();
            let key = words.pop().unwrap_or_default();
            (key, words)
        } else {
            (name.to_owned(), Vec::new())
        };
        Ok(Node {
            key,
            tags,
            parents,
            value,
            location: self.lines.location(self.text, self.file, start),
        })
    }

    /// A mapping key, up to the `:` that ends it (not consumed).
    fn key(&mut self, context: Context) -> Result<String, GraphError> {
        match self.peek() {
            Some(b'"') => return self.double_quoted(),
            Some(b'\'') => return self.single_quoted(),
            Some(b'{' | b'[' | b'?' | b'&' | b'*' | b'!' | b'|' | b'>' | b'%' | b'@' | b'`') => {
                return Err(self.error(
                    self.pos,
                    format!("expected a plain or quoted key, found {}", self.found()),
                ))
            }
            _ => {}
        }
        let start = self.pos;
        while let Some(b) = self.peek() {
            let next = self.bytes.get(self.pos + 1).copied();
            let colon_ends = b == b':'
                && (next.is_none()
                    || matches!(next, Some(b' ' | b'\t' | b'\r' | b'\n'))
                    || (context == Context::Flow && matches!(next, Some(b',' | b'}'))));
            if colon_ends
                || matches!(b, b'\n' | b'\r')
                || (context == Context::Flow && matches!(b, b',' | b'}' | b']' | b'{' | b'['))
            {
                break;
            }
            self.pos += 1;
        }
        Ok(self.slice(start, self.pos).trim_end().to_owned())
    }

    fn value(&mut self, context: Context) -> Result<Value, GraphError> {
        match self.peek() {
            Some(b'{') => self.mapping(),
            Some(b'[') => self.sequence(),
            Some(b'"') => Ok(Value::String(self.double_quoted()?)),
            Some(b'\'') => Ok(Value::String(self.single_quoted()?)),
            _ => {
                let start = self.pos;
                while let Some(b) = self.peek() {
                    if matches!(b, b'\n' | b'\r')
                        || self.at_comment()
                        || (context == Context::Flow && matches!(b, b',' | b']' | b'}'))
                    {
                        break;
                    }
                    self.pos += 1;
                }
                self.plain(start, self.slice(start, self.pos).trim_end())
            }
        }
    }

    /// A plain scalar converted by the core schema (plus `<path>` file tokens).
    fn plain(&self, start: usize, text: &str) -> Result<Value, GraphError> {
        Ok(match text {
            "" | "~" | "null" | "Null" | "NULL" | "true" | "True" | "TRUE" => Value::Bool(true),
            "false" | "False" | "FALSE" => Value::Bool(false),
            _ if is_yaml_number(text) => match text.parse::<f64>() {
                Ok(x) if x.is_finite() => Value::Number(x),
                _ => {
                    return Err(self.error(
                        start,
                        format!("the number '{text}' is out of the range of a double"),
                    ))
                }
            },
            _ => match text.strip_prefix('<').and_then(|t| t.strip_suffix('>')) {
                Some(written) => Value::File(FileToken {
                    written: written.to_owned(),
                    resolved: resolve_token(written, self.base_dir),
                }),
                None => Value::String(text.to_owned()),
            },
        })
    }

    fn enter(&mut self) -> Result<usize, GraphError> {
        let open = self.pos;
        if self.depth >= MAX_NESTING {
            return Err(self.error(open, format!("collections nest deeper than {MAX_NESTING} levels")));
        }
        self.depth += 1;
        self.pos += 1;
        Ok(open)
    }

    fn mapping(&mut self) -> Result<Value, GraphError> {
        let open = self.enter()?;
        let mut nodes = Vec::new();
        loop {
            self.skip_flow_space();
            if self.peek() == Some(b'}') {
                self.pos += 1;
                break;
            }
            if self.peek().is_none() {
                return Err(self.error(
                    self.pos,
                    format!(
                        "expected '}}' to close the mapping opened at {}, found end of file",
                        self.position(open)
                    ),
                ));
            }
            let start = self.pos;
            let key = self.key(Context::Flow)?;
            self.skip_inline_space();
            let value = if self.peek() == Some(b':') {
                self.pos += 1;
                self.skip_flow_space();
                self.value(Context::Flow)?
            } else {
                Value::Bool(true)
            };
            nodes.push(self.node(start, &key, value)?);
            self.skip_flow_space();
            match self.peek() {
                Some(b',') => self.pos += 1,
                Some(b'}') => {}
                _ => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected ',' or '}}' in the mapping opened at {}, found {}",
                            self.position(open),
                            self.found()
                        ),
                    ))
                }
            }
        }
        self.depth -= 1;
        Ok(Value::Graph(Graph {
            nodes,
            warnings: Vec::new(),
        }))
    }

    fn sequence(&mut self) -> Result<Value, GraphError> {
        let open = self.enter()?;
        let mut items = Vec::new();
        loop {
            self.skip_flow_space();
            match self.peek() {
                Some(b']') => {
                    self.pos += 1;
                    break;
                }
                None => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected ']' to close the sequence opened at {}, found end of file",
                            self.position(open)
                        ),
                    ))
                }
                Some(_) => {}
            }
            items.push(self.value(Context::Flow)?);
            self.skip_flow_space();
            match self.peek() {
                Some(b',') => self.pos += 1,
                Some(b']') => {}
                _ => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected ',' or ']' in the sequence opened at {}, found {}",
                            self.position(open),
                            self.found()
                        ),
                    ))
                }
            }
        }
        self.depth -= 1;
        let mixed = || {
            self.error(
                open,
                "expected a sequence of only numbers, only strings or only numeric sequences".to_owned(),
            )
        };
        match items.first() {
            None => Ok(Value::Numbers(Vec::new())),
            Some(Value::Number(_)) => items
                .into_iter()
                .map(|v| if let Value::Number(x) = v { Some(x) } else { None })
                .collect::<Option<Vec<_>>>()
                .map(Value::Numbers)
                .ok_or_else(mixed),
            Some(Value::String(_)) => items
                .into_iter()
                .map(|v| if let Value::String(s) = v { Some(s) } else { None })
                .collect::<Option<Vec<_>>>()
                .map(Value::Strings)
                .ok_or_else(mixed),
            Some(Value::Numbers(_)) => items
                .into_iter()
                .map(|v| {
                    if let Value::Numbers(row) = v {
                        Some(row)
                    } else {
                        None
                    }
                })
                .collect::<Option<Vec<_>>>()
                .map(Value::Arrays)
                .ok_or_else(mixed),
            Some(_) => Err(mixed()),
        }
    }

    fn unclosed(&self, open: usize) -> GraphError {
        self.error(
            open,
            "expected the quote opened here to be closed, found end of file".to_owned(),
        )
    }

    fn double_quoted(&mut self) -> Result<String, GraphError> {
        let open = self.pos;
        self.pos += 1;
        let mut out = String::new();
        loop {
            let start = self.pos;
            while self.peek().is_some_and(|b| b != b'"' && b != b'\\') {
                self.pos += 1;
            }
            out.push_str(self.slice(start, self.pos));
            match self.peek() {
                None => return Err(self.unclosed(open)),
                Some(b'"') => {
                    self.pos += 1;
                    return Ok(out);
                }
                Some(_) => {
                    let escape = self.bytes.get(self.pos + 1).copied();
                    out.push(match escape {
                        Some(b'"') => '"',
                        Some(b'\\') => '\\',
                        Some(b'/') => '/',
                        Some(b'n') => '\n',
                        Some(b't') => '\t',
                        _ => {
                            return Err(self.error(
                                self.pos,
                                "expected one of the escapes \\\" \\\\ \\/ \\n \\t".to_owned(),
                            ))
                        }
                    });
                    self.pos += 2;
                }
            }
        }
    }

    fn single_quoted(&mut self) -> Result<String, GraphError> {
        let open = self.pos;
        self.pos += 1;
        let mut out = String::new();
        loop {
            let start = self.pos;
            while self.peek().is_some_and(|b| b != b'\'') {
                self.pos += 1;
            }
            out.push_str(self.slice(start, self.pos));
            if self.peek().is_none() {
                return Err(self.unclosed(open));
            }
            if self.bytes.get(self.pos + 1) == Some(&b'\'') {
                out.push('\'');
                self.pos += 2;
            } else {
                self.pos += 1;
                return Ok(out);
            }
        }
    }
}

/// YAML 1.2 core-schema float/int: `[-+]? ( \.[0-9]+ | [0-9]+ ( \.[0-9]* )? ) ( [eE][-+]?[0-9]+ )?`.
fn is_yaml_number(text: &str) -> bool {
    let bytes = text.as_bytes();
    let mut i = usize::from(matches!(bytes.first(), Some(b'-' | b'+')));
    let digits = |i: &mut usize| {
        let from = *i;
        while bytes.get(*i).is_some_and(u8::is_ascii_digit) {
            *i += 1;
        }
        *i - from
    };
    let mut mantissa = digits(&mut i);
    if bytes.get(i) == Some(&b'.') {
        i += 1;
        mantissa += digits(&mut i);
    }
    if mantissa == 0 {
        return false;
    }
    if matches!(bytes.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(bytes.get(i), Some(b'-' | b'+')) {
            i += 1;
        }
        if digits(&mut i) == 0 {
            return false;
        }
    }
    i == bytes.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    #[test]
    fn conversion_file_entries() {
        let text = "# converted\nlink0: {shape: mesh, mesh: <meshes/link0.h5>}\n\njoint1 (link0): {joint: hingeZ, limits: [-2.8973, 2.8973], pose: [0.0, 0.0, 0.333], q: .5, mimic: \"a b\", flag, off: False}\n";
        let graph = parse_yaml(text, Some(Path::new("robot/conv.yml"))).unwrap();
        assert_eq!(graph.nodes.len(), 2);
        let link0 = graph.nodes[0].value.as_graph().unwrap();
        assert_eq!(
            link0.get("mesh"),
            Some(&Value::File(FileToken {
                written: "meshes/link0.h5".into(),
                resolved: PathBuf::from("robot/meshes/link0.h5"),
            }))
        );
        let joint1 = &graph.nodes[1];
        assert_eq!(
            (joint1.key.as_str(), joint1.parents.as_slice()),
            ("joint1", &["link0".to_owned()][..])
        );
        assert_eq!((joint1.location.line, joint1.location.column), (4, 1));
        let attributes = joint1.value.as_graph().unwrap();
        assert_eq!(
            attributes.get("limits"),
            Some(&Value::Numbers(vec![-2.8973, 2.8973]))
        );
        assert_eq!(attributes.get("q"), Some(&Value::Number(0.5)));
        assert_eq!(attributes.get("mimic"), Some(&Value::String("a b".into())));
        assert_eq!(attributes.get("flag"), Some(&Value::Bool(true)));
        assert_eq!(attributes.get("off"), Some(&Value::Bool(false)));
    }

    #[test]
    fn space_separated_lists_are_strings_as_in_yaml() {
        let graph = parse_yaml("a: {pose: [1 -1 0 0]}", None).unwrap();
        assert_eq!(
            graph.nodes[0].value.as_graph().unwrap().get("pose"),
            Some(&Value::Strings(vec!["1 -1 0 0".into()]))
        );
    }

    #[test]
    fn unsupported_yaml_is_an_error_with_position() {
        for (text, line, column) in [
            ("a: {x: 1} },\n", 1, 11),
            ("a:\n  b: 1\n", 2, 3),
            ("a: {x: [1, b]}", 1, 8),
            ("a: {x: 1", 1, 9),
            ("a: \"open", 1, 4),
        ] {
            match parse_yaml(text, None) {
                Err(GraphError::Syntax { location, .. }) => {
                    assert_eq!((location.line, location.column), (line, column), "{text:?}");
                }
                other => panic!("{text:?}: {other:?}"),
            }
        }
    }
}
