//! The raw `.g` grammar (behaviour.md §G1): text to a [`Graph`], without directives.
//!
//! [`parse_str`] is a recursive-descent parser over the bytes of the text with one index;
//! tokens are sliced out of the input, so the only allocations are the strings and vectors
//! the graph keeps. Every delimiter is ASCII, so a scan that stops at a delimiter always
//! stops on a UTF-8 character boundary.
//!
//! The grammar, as accepted here:
//!
//! ```text
//! file    := [BOM] ( '{' nodes ['}'] | nodes ) [ '}' anything ]
//! nodes   := { filler | node }             filler = whitespace, ',', ';', '#' comment
//! node    := key [ '(' names ')' ] ( (':' | '=') value | '{' nodes '}' | array | '!' | ε )
//! key     := quoted | raw-key              raw-key stops at  : = , ; [ { } ( ) < ! ~ ' " # TAB CR LF
//!                                          (leading words of a raw sub-graph key are tags)
//! names   := { name | quoted }             name stops at space and where raw-key stops
//! value   := '{' nodes '}' | array | quoted | '<' path '>' | number | word | '!' | '~'
//!          | '(' names ')' | ε             ε: line break, ',', ';', '}', '#' or end of file
//! array   := '[' ( numbers | words | quoteds | '[' numbers ']' ... ) ']'
//! ```
//!
//! A quoted key is one name, also for a sub-graph (`"a b": {}` is the frame `a b`; RAI
//! splits off `"a` as a tag and names the frame `b"`), and a name in a parent or reference
//! list may be quoted (`c ("a b")`): so that every frame name can be written and read back.
//!
//! Deviations from RAI, all in the direction of reporting instead of guessing (behaviour.md
//! §G1.3, §G5): a malformed number, a value starting with `+`, an unterminated quote, `<` or
//! `[`, a comma inside a parent list and text glued to the end of a value are
//! [`GraphError::Syntax`] errors. A sub-graph still open at the end of the file and a stray
//! `}` (which ends reading) are accepted, as RAI does, with an entry in [`Graph::warnings`].

use crate::{FileToken, Graph, GraphError, Location, Node, Value};
use std::path::{Path, PathBuf};

/// Sub-graphs may nest this deep; deeper input is rejected instead of exhausting the stack.
const MAX_NESTING: usize = 128;

/// Parses `.g` text into a raw graph: every node as written, directives (`Include`, `Edit`,
/// ...) left in place as ordinary nodes.
///
/// `file` is the file the text came from. It is recorded in every [`Location`] and file
/// tokens `<path>` are resolved against its directory.
///
/// # Errors
///
/// [`GraphError::Syntax`] with the 1-based line and column of the offending character and a
/// message naming what was expected and what was found.
///
/// # Example
///
/// ```
/// use ry_graph::{parse_str, Value};
///
/// let graph = parse_str("base: {}\narm (base): { joint: hingeZ, size: [.1 .2] }", None)?;
/// let arm = &graph.nodes[1];
/// assert_eq!(arm.key, "arm");
/// assert_eq!(arm.parents, ["base"]);
/// let Value::Graph(attributes) = &arm.value else { unreachable!() };
/// assert_eq!(attributes.get("joint"), Some(&Value::String("hingeZ".into())));
/// assert_eq!(attributes.get("size"), Some(&Value::Numbers(vec![0.1, 0.2])));
/// # Ok::<(), ry_graph::GraphError>(())
/// ```
pub fn parse_str(text: &str, file: Option<&Path>) -> Result<Graph, GraphError> {
    Parser::new(text, file).parse_file()
}

/// Resolves the text of a file token against the directory of the file it was written in
/// (after expanding a leading `$RAI_PATH`).
pub(crate) fn resolve_token(written: &str, base_dir: Option<&Path>) -> PathBuf {
    let path = crate::rai_path::expand_rai_path(written);
    match base_dir {
        Some(dir) if !path.is_absolute() => dir.join(path),
        _ => path,
    }
}

/// Whether an unquoted value may start with this character (then it is a word: a string or
/// a boolean).
pub(crate) fn starts_word(c: char) -> bool {
    c.is_alphabetic() || c == '_' || c == '/'
}

/// Bytes that end an unquoted word, in a value and in an array alike.
pub(crate) fn ends_word(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n' | b',' | b';' | b'}' | b']')
}

/// Bytes that end an unquoted key (behaviour.md §G1.2, plus `(` for the parent list and `"`).
pub(crate) fn ends_key(b: u8) -> bool {
    matches!(
        b,
        b':' | b'='
            | b','
            | b';'
            | b'['
            | b'{'
            | b'}'
            | b'('
            | b')'
            | b'<'
            | b'!'
            | b'~'
            | b'\''
            | b'"'
            | b'#'
            | b'\t'
            | b'\r'
            | b'\n'
    )
}

/// Bytes allowed in a name of a parent or reference list.
pub(crate) fn is_name_byte(b: u8) -> bool {
    !ends_key(b) && b != b' '
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n')
}

/// What may directly follow a complete node.
fn ends_node(b: Option<u8>) -> bool {
    match b {
        None => true,
        Some(b) => is_space(b) || matches!(b, b',' | b';' | b'}' | b'#'),
    }
}

/// What may directly follow a number.
fn ends_number(b: Option<u8>) -> bool {
    match b {
        None => true,
        Some(b) => ends_word(b) || b == b'#',
    }
}

/// Byte offsets of the first character of every line: locations computed on demand.
/// Lines end at `\n`, `\r\n` or a lone `\r` (old Mac files).
#[derive(Debug)]
pub(crate) struct LineIndex {
    starts: Vec<usize>,
    /// The last (byte offset, column) computed: locations are mostly asked for in text
    /// order, so counting from there keeps long lines linear instead of quadratic.
    last: std::cell::Cell<(usize, usize)>,
}

impl LineIndex {
    pub(crate) fn new(text: &str) -> Self {
        let bytes = text.as_bytes();
        let ends_line = |i: usize, b: u8| b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n'));
        let starts = std::iter::once(0)
            .chain(
                bytes
                    .iter()
                    .enumerate()
                    .filter(|&(i, &b)| ends_line(i, b))
                    .map(|(i, _)| i + 1),
            )
            .collect();
        LineIndex {
            starts,
            last: std::cell::Cell::new((0, 1)),
        }
    }

    /// The 1-based line and column (in characters) of byte offset `pos` of `text`.
    pub(crate) fn location(&self, text: &str, file: Option<&Path>, pos: usize) -> Location {
        let index = self
            .starts
            .partition_point(|&start| start <= pos)
            .saturating_sub(1);
        let line_start = self.starts.get(index).copied().unwrap_or(0);
        let (last_pos, last_column) = self.last.get();
        let (from, base) = if (line_start..=pos).contains(&last_pos) {
            (last_pos, last_column)
        } else {
            (line_start, 1)
        };
        let column = text.get(from..pos).map_or(0, |s| s.chars().count()) + base;
        self.last.set((pos, column));
        Location {
            file: file.map(Path::to_path_buf),
            line: u32::try_from(index + 1).unwrap_or(u32::MAX),
            column: u32::try_from(column).unwrap_or(u32::MAX),
        }
    }
}

/// The character at byte offset `pos`, described for a message.
pub(crate) fn describe_at(text: &str, pos: usize) -> String {
    match text.get(pos..).and_then(|s| s.chars().next()) {
        None => "end of file".to_owned(),
        Some('\n' | '\r') => "a line break".to_owned(),
        Some('\'') => "\"'\"".to_owned(),
        Some(c) if c.is_control() => format!("'{}'", c.escape_debug()),
        Some(c) => format!("'{c}'"),
    }
}

struct Parser<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    lines: LineIndex,
    file: Option<&'a Path>,
    base_dir: Option<&'a Path>,
    warnings: Vec<String>,
    depth: usize,
}

impl<'a> Parser<'a> {
    fn new(text: &'a str, file: Option<&'a Path>) -> Self {
        Parser {
            text,
            bytes: text.as_bytes(),
            pos: 0,
            lines: LineIndex::new(text),
            file,
            base_dir: file.and_then(Path::parent),
            warnings: Vec::new(),
            depth: 0,
        }
    }

    // ----- positions and messages -----

    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    fn slice(&self, from: usize, to: usize) -> &'a str {
        self.text.get(from..to).unwrap_or_default()
    }

    fn location(&self, pos: usize) -> Location {
        self.lines.location(self.text, self.file, pos)
    }

    fn position(&self, pos: usize) -> String {
        let location = self.location(pos);
        format!("{}:{}", location.line, location.column)
    }

    fn found(&self, pos: usize) -> String {
        describe_at(self.text, pos)
    }

    fn error(&self, pos: usize, message: String) -> GraphError {
        GraphError::Syntax {
            location: self.location(pos),
            message,
        }
    }

    fn warn(&mut self, pos: usize, message: &str) {
        let location = self.location(pos);
        self.warnings.push(format!("{location}: {message}"));
    }

    // ----- skipping -----

    fn skip_inline_space(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t')) {
            self.pos += 1;
        }
    }

    fn skip_comment(&mut self) {
        let rest = self.bytes.get(self.pos..).unwrap_or_default();
        self.pos += rest
            .iter()
            .position(|&b| matches!(b, b'\n' | b'\r'))
            .unwrap_or(rest.len());
    }

    /// Whitespace, comments and the optional separators `,` and `;`.
    fn skip_filler(&mut self) {
        while let Some(b) = self.peek() {
            match b {
                b'#' => self.skip_comment(),
                b',' | b';' => self.pos += 1,
                b if is_space(b) => self.pos += 1,
                _ => break,
            }
        }
    }

    fn skip_space(&mut self) {
        while self.peek().is_some_and(is_space) {
            self.pos += 1;
        }
    }

    // ----- graphs and nodes -----

    fn parse_file(mut self) -> Result<Graph, GraphError> {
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

    fn stray_brace(&mut self) {
        self.warn(
            self.pos,
            "a '}' without matching '{' ends reading; the rest of the file is ignored",
        );
        self.pos = self.bytes.len();
    }

    /// Nodes up to the `}` closing the brace at `open` (consumed), or up to the end of the
    /// file or a stray `}` when `open` is `None`.
    fn parse_nodes(&mut self, open: Option<usize>) -> Result<Vec<Node>, GraphError> {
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

    fn parse_node(&mut self) -> Result<Node, GraphError> {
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

    fn parse_graph(&mut self) -> Result<Value, GraphError> {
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

    // ----- values -----

    /// The value after `:`; the first character selects the type (behaviour.md §G1.3).
    fn parse_value(&mut self) -> Result<Value, GraphError> {
        let Some(b) = self.peek() else {
            return Ok(Value::Bool(true));
        };
        match b {
            b'\n' | b'\r' | b',' | b';' | b'}' | b'#' => Ok(Value::Bool(true)),
            b'{' => self.parse_graph(),
            b'[' => self.parse_array(),
            b'"' | b'\'' => Ok(Value::String(self.quoted(b, "string")?.to_owned())),
            b'<' => self.file_token(),
            b'!' => {
                self.pos += 1;
                Ok(Value::Bool(false))
            }
            b'~' => {
                self.pos += 1;
                Ok(Value::Bool(true))
            }
            b'(' => Ok(Value::Refs(self.names("reference list")?)),
            b'-' | b'.' | b'0'..=b'9' => Ok(Value::Number(self.number(false)?)),
            b'+' => Err(self.error(
                self.pos,
                "expected a value, found '+' (a number value cannot start with '+')".to_owned(),
            )),
            _ if self.starts_word_here() => {
                let word = self.word();
                Ok(match word {
                    "true" | "True" => Value::Bool(true),
                    "false" | "False" => Value::Bool(false),
                    _ => Value::String(word.to_owned()),
                })
            }
            _ => Err(self.error(
                self.pos,
                format!("expected a value after ':', found {}", self.found(self.pos)),
            )),
        }
    }

    fn starts_word_here(&self) -> bool {
        self.text
            .get(self.pos..)
            .and_then(|s| s.chars().next())
            .is_some_and(starts_word)
    }

    fn word(&mut self) -> &'a str {
        let start = self.pos;
        while self.peek().is_some_and(|b| !ends_word(b)) {
            self.pos += 1;
        }
        self.slice(start, self.pos)
    }

    /// The text between a quote at the current position and the next equal quote (no
    /// escapes, line breaks allowed). `what` names the token for the error message.
    fn quoted(&mut self, quote: u8, what: &str) -> Result<&'a str, GraphError> {
        let open = self.pos;
        let rest = self.bytes.get(open + 1..).unwrap_or_default();
        match rest.iter().position(|&b| b == quote) {
            Some(length) => {
                self.pos = open + 1 + length + 1;
                Ok(self.slice(open + 1, open + 1 + length))
            }
            None => Err(self.error(
                open,
                format!(
                    "expected '{}' to close the quoted {what} opened here, found end of file",
                    quote as char
                ),
            )),
        }
    }

    fn file_token(&mut self) -> Result<Value, GraphError> {
        let open = self.pos;
        let rest = self.bytes.get(open + 1..).unwrap_or_default();
        match rest.iter().position(|&b| matches!(b, b'>' | b'\n' | b'\r')) {
            Some(length) if rest.get(length) == Some(&b'>') => {
                self.pos = open + 1 + length + 1;
                let written = self.slice(open + 1, open + 1 + length).to_owned();
                let resolved = resolve_token(&written, self.base_dir);
                Ok(Value::File(FileToken { written, resolved }))
            }
            other => {
                let end = open + 1 + other.unwrap_or(rest.len());
                Err(self.error(
                    end,
                    format!(
                        "expected '>' to close the file token opened at {}, found {}",
                        self.position(open),
                        self.found(end)
                    ),
                ))
            }
        }
    }

    /// A C-style floating point number; `plus` allows a leading `+` (arrays accept it).
    fn number(&mut self, plus: bool) -> Result<f64, GraphError> {
        let start = self.pos;
        let digits = |parser: &mut Self| {
            let from = parser.pos;
            while parser.peek().is_some_and(|b| b.is_ascii_digit()) {
                parser.pos += 1;
            }
            parser.pos - from
        };
        if self.peek() == Some(b'-') || (plus && self.peek() == Some(b'+')) {
            self.pos += 1;
        }
        let mut mantissa = digits(self);
        if self.peek() == Some(b'.') {
            self.pos += 1;
            mantissa += digits(self);
        }
        if mantissa > 0 && matches!(self.peek(), Some(b'e' | b'E')) {
            let before = self.pos;
            self.pos += 1;
            if matches!(self.peek(), Some(b'+' | b'-')) {
                self.pos += 1;
            }
            if digits(self) == 0 {
                self.pos = before;
            }
        }
        if mantissa == 0 || !ends_number(self.peek()) {
            let mut end = self.pos;
            while !ends_number(self.bytes.get(end).copied()) {
                end += 1;
            }
            return Err(self.error(
                start,
                format!("expected a number, found '{}'", self.slice(start, end)),
            ));
        }
        let lexeme = self.slice(start, self.pos);
        match lexeme.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(self.error(
                start,
                format!("the number '{lexeme}' is out of the range of a double"),
            )),
        }
    }

    /// `( name name ... )` at the current position; a name may be quoted (`("a b" c)`).
    fn names(&mut self, what: &str) -> Result<Vec<String>, GraphError> {
        let open = self.pos;
        self.pos += 1;
        let mut names = Vec::new();
        loop {
            self.skip_space();
            match self.peek() {
                Some(b')') => {
                    self.pos += 1;
                    return Ok(names);
                }
                Some(quote @ (b'"' | b'\'')) => {
                    names.push(self.quoted(quote, "name")?.to_owned());
                    if !matches!(self.peek(), Some(b')') | None) && !self.peek().is_some_and(is_space) {
                        return Err(self.error(
                            self.pos,
                            format!(
                                "expected a space or ')' after the quoted name in the {what} opened at {}, found {}",
                                self.position(open),
                                self.found(self.pos)
                            ),
                        ));
                    }
                }
                Some(b) if is_name_byte(b) => {
                    let start = self.pos;
                    while self.peek().is_some_and(is_name_byte) {
                        self.pos += 1;
                    }
                    names.push(self.slice(start, self.pos).to_owned());
                }
                Some(b',') => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected a name or ')' in the {what} opened at {}, found ',' (names are separated by spaces)",
                            self.position(open)
                        ),
                    ))
                }
                _ => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected a name or ')' to close the {what} opened at {}, found {}",
                            self.position(open),
                            self.found(self.pos)
                        ),
                    ))
                }
            }
        }
    }

    // ----- arrays -----

    fn unclosed_array(&self, open: usize) -> GraphError {
        self.error(
            self.pos,
            format!(
                "expected ']' to close the array opened at {}, found {}",
                self.position(open),
                self.found(self.pos)
            ),
        )
    }

    /// `[ ... ]`; the first element selects numbers, words, quoted strings or nested arrays.
    fn parse_array(&mut self) -> Result<Value, GraphError> {
        let open = self.pos;
        self.pos += 1;
        self.skip_filler();
        match self.peek() {
            Some(b']') => {
                self.pos += 1;
                Ok(Value::Numbers(Vec::new()))
            }
            Some(b'[') => self.nested_arrays(open),
            Some(b'"' | b'\'') => self.quoted_strings(open),
            Some(b'-' | b'+' | b'.' | b'0'..=b'9') => Ok(Value::Numbers(self.numbers(open)?)),
            Some(_) if self.starts_word_here() => self.words(open),
            None | Some(b'}') => Err(self.unclosed_array(open)),
            Some(_) => Err(self.error(
                self.pos,
                format!(
                    "expected a number, a string, '[' or ']' in the array opened at {}, found {}",
                    self.position(open),
                    self.found(self.pos)
                ),
            )),
        }
    }

    fn nested_arrays(&mut self, open: usize) -> Result<Value, GraphError> {
        let mut rows = Vec::new();
        loop {
            self.skip_filler();
            match self.peek() {
                Some(b']') => {
                    self.pos += 1;
                    return Ok(Value::Arrays(rows));
                }
                Some(b'[') => {
                    let inner = self.pos;
                    self.pos += 1;
                    rows.push(self.numbers(inner)?);
                }
                None | Some(b'}') => return Err(self.unclosed_array(open)),
                Some(_) => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected '[' or ']' in the nested array opened at {}, found {}",
                            self.position(open),
                            self.found(self.pos)
                        ),
                    ))
                }
            }
        }
    }

    fn quoted_strings(&mut self, open: usize) -> Result<Value, GraphError> {
        let mut strings = Vec::new();
        loop {
            self.skip_filler();
            match self.peek() {
                Some(b']') => {
                    self.pos += 1;
                    return Ok(Value::Strings(strings));
                }
                Some(quote @ (b'"' | b'\'')) => {
                    strings.push(self.quoted(quote, "string")?.to_owned());
                }
                None | Some(b'}') => return Err(self.unclosed_array(open)),
                Some(_) => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected a quoted string or ']' in the array opened at {} (its first element is quoted, so all must be), found {}",
                            self.position(open),
                            self.found(self.pos)
                        ),
                    ))
                }
            }
        }
    }

    fn words(&mut self, open: usize) -> Result<Value, GraphError> {
        let mut strings = Vec::new();
        loop {
            self.skip_filler();
            match self.peek() {
                Some(b']') => {
                    self.pos += 1;
                    return Ok(Value::Strings(strings));
                }
                None | Some(b'}') => return Err(self.unclosed_array(open)),
                Some(_) if self.starts_word_here() => {
                    strings.push(self.word().to_owned());
                }
                Some(_) => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected an unquoted string (starting with a letter, '_' or '/') or ']' in the array opened at {}, found {}",
                            self.position(open),
                            self.found(self.pos)
                        ),
                    ))
                }
            }
        }
    }

    /// Numbers up to the `]` closing the bracket at `open`; `;` (row separator) counts as a
    /// separator and rows are flattened.
    fn numbers(&mut self, open: usize) -> Result<Vec<f64>, GraphError> {
        let mut numbers = Vec::new();
        loop {
            self.skip_filler();
            match self.peek() {
                Some(b']') => {
                    self.pos += 1;
                    return Ok(numbers);
                }
                Some(b'-' | b'+' | b'.' | b'0'..=b'9') => numbers.push(self.number(true)?),
                None | Some(b'}') => return Err(self.unclosed_array(open)),
                Some(_) => {
                    return Err(self.error(
                        self.pos,
                        format!(
                            "expected a number or ']' in the array opened at {}, found {}",
                            self.position(open),
                            self.found(self.pos)
                        ),
                    ))
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn syntax_error(text: &str) -> (u32, u32, String) {
        match parse_str(text, None) {
            Err(GraphError::Syntax { location, message }) => (location.line, location.column, message),
            other => panic!("expected a syntax error for {text:?}, got {other:?}"),
        }
    }

    fn value(text: &str) -> Value {
        let graph = parse_str(text, None).unwrap();
        assert_eq!(graph.nodes.len(), 1, "{text:?} -> {graph:?}");
        graph.nodes.into_iter().next().unwrap().value
    }

    #[test]
    fn numbers_of_every_spelling() {
        assert_eq!(value("a: 3"), Value::Number(3.0));
        assert_eq!(value("a: -1.5e-1"), Value::Number(-0.15));
        assert_eq!(value("a: .5"), Value::Number(0.5));
        assert_eq!(value("a: 1."), Value::Number(1.0));
        assert_eq!(value("a: -.25E+2"), Value::Number(-25.0));
        assert_eq!(value("a=7"), Value::Number(7.0));
        assert_eq!(
            value("a: [1, 2 ,3; 4\n5 # five\n]"),
            Value::Numbers(vec![1.0, 2.0, 3.0, 4.0, 5.0])
        );
        assert_eq!(value("a: [+1.5 0. .5]"), Value::Numbers(vec![1.5, 0.0, 0.5]));
    }

    #[test]
    fn words_and_booleans() {
        assert_eq!(value("a: hingeX"), Value::String("hingeX".into()));
        assert_eq!(value("a: /usr/x"), Value::String("/usr/x".into()));
        assert_eq!(value("a: True"), Value::Bool(true));
        assert_eq!(value("a: false"), Value::Bool(false));
        assert_eq!(value("a!"), Value::Bool(false));
        assert_eq!(value("a: !"), Value::Bool(false));
        assert_eq!(value("a: ~"), Value::Bool(true));
        assert_eq!(value("a"), Value::Bool(true));
        assert_eq!(value("a:"), Value::Bool(true));
        assert_eq!(value("a: # comment"), Value::Bool(true));
    }

    #[test]
    fn quoted_strings_are_literal() {
        assert_eq!(value("s: \"#abc\""), Value::String("#abc".into()));
        assert_eq!(value("s: 'a \"b\"\nc'"), Value::String("a \"b\"\nc".into()));
        assert_eq!(
            value("s: [\"x y\", 'z']"),
            Value::Strings(vec!["x y".into(), "z".into()])
        );
        assert_eq!(
            value("s: [c, d e]"),
            Value::Strings(vec!["c".into(), "d".into(), "e".into()])
        );
    }

    #[test]
    fn nested_arrays_and_refs() {
        assert_eq!(
            value("a: [[1 2] [3], []]"),
            Value::Arrays(vec![vec![1.0, 2.0], vec![3.0], vec![]])
        );
        assert_eq!(value("a: (x y)"), Value::Refs(vec!["x".into(), "y".into()]));
    }

    #[test]
    fn keys_parents_and_tags() {
        let graph = parse_str(
            "Edit panda_link0(panda_base): {}\n\"my name\": {}\nb1 b2, k.dot/x-y: 1\n(p \"q r\"): {}",
            None,
        )
        .unwrap();
        let summary: Vec<_> = graph
            .nodes
            .iter()
            .map(|n| (n.key.as_str(), n.tags.clone(), n.parents.clone()))
            .collect();
        assert_eq!(
            summary,
            [
                (
                    "panda_link0",
                    vec!["Edit".to_owned()],
                    vec!["panda_base".to_owned()]
                ),
                ("my name", vec![], vec![]),
                ("b1 b2", vec![], vec![]),
                ("k.dot/x-y", vec![], vec![]),
                ("", vec![], vec!["p".to_owned(), "q r".to_owned()]),
            ]
        );
    }

    #[test]
    fn file_tokens_resolve_against_the_file_directory() {
        let graph = parse_str("m: <meshes/a.obj>, n: </abs/b.obj>", Some(Path::new("dir/s.g"))).unwrap();
        assert_eq!(
            graph.get("m"),
            Some(&Value::File(FileToken {
                written: "meshes/a.obj".into(),
                resolved: PathBuf::from("dir/meshes/a.obj"),
            }))
        );
        assert_eq!(
            graph.get("n"),
            Some(&Value::File(FileToken {
                written: "/abs/b.obj".into(),
                resolved: PathBuf::from("/abs/b.obj"),
            }))
        );
    }

    #[test]
    fn outer_braces_missing_close_and_stray_brace() {
        assert_eq!(parse_str("{ a: {} b: {} }", None).unwrap().nodes.len(), 2);
        let open = parse_str("a: { x: 1", None).unwrap();
        assert_eq!(open.nodes.len(), 1);
        assert_eq!(open.warnings.len(), 1);
        let stray = parse_str("a: {} } b: {}", None).unwrap();
        assert_eq!(stray.nodes.len(), 1);
        assert_eq!(stray.warnings.len(), 1);
    }

    #[test]
    fn error_positions() {
        assert_eq!(
            syntax_error("a: {}\nb: {\n  size: [1 2 3 }\n}"),
            (
                3,
                16,
                "expected ']' to close the array opened at 3:9, found '}'".to_owned()
            )
        );
        assert_eq!(
            syntax_error("x: [1 2 x]"),
            (
                1,
                9,
                "expected a number or ']' in the array opened at 1:4, found 'x'".to_owned()
            )
        );
        assert_eq!(
            syntax_error("a: {\n y: -x }"),
            (2, 5, "expected a number, found '-x'".to_owned())
        );
        assert_eq!(
            syntax_error("a: 1\nb: \"never closed\n"),
            (
                2,
                4,
                "expected '\"' to close the quoted string opened here, found end of file".to_owned()
            )
        );
        assert_eq!(
            syntax_error("a (b, c): {}"),
            (
                1,
                5,
                "expected a name or ')' in the parent list opened at 1:3, found ',' (names are separated by spaces)".to_owned()
            )
        );
        assert_eq!(
            syntax_error("é: [1 2"),
            (
                1,
                8,
                "expected ']' to close the array opened at 1:4, found end of file".to_owned()
            )
        );
        assert_eq!(
            syntax_error("m: <a.obj\n"),
            (
                1,
                10,
                "expected '>' to close the file token opened at 1:4, found a line break".to_owned()
            )
        );
        assert_eq!(
            syntax_error("a: [1 2]b: 3"),
            (
                1,
                9,
                "expected ',', ';', '}' or a line break after the node 'a', found 'b'".to_owned()
            )
        );
        assert_eq!(
            syntax_error("\n\n  : 1"),
            (3, 3, "expected a node key, found ':'".to_owned())
        );
        assert_eq!(
            syntax_error("a: 1e999").2,
            "the number '1e999' is out of the range of a double"
        );
        assert_eq!(syntax_error("a: +1").0, 1);
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let text = "a: {".repeat(10_000);
        assert!(matches!(parse_str(&text, None), Err(GraphError::Syntax { .. })));
    }
}
