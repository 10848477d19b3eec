//! The lexical layer of the `.g` parser: byte classes, the line index behind every
//! [`Location`], and the [`Parser`]'s cursor: positions and messages, skipping filler, and
//! the tokens (words, quoted text, file tokens, numbers, name lists).

use super::Parser;
use crate::{FileToken, GraphError, Location, Value};
use std::path::{Path, PathBuf};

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

pub(super) fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n')
}

/// What may directly follow a complete node.
pub(super) fn ends_node(b: Option<u8>) -> bool {
    match b {
        None => true,
        Some(b) => is_space(b) || matches!(b, b',' | b';' | b'}' | b'#'),
    }
}

/// What may directly follow a number.
pub(super) fn ends_number(b: Option<u8>) -> bool {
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

impl<'a> Parser<'a> {
    pub(super) fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    pub(super) fn slice(&self, from: usize, to: usize) -> &'a str {
        self.text.get(from..to).unwrap_or_default()
    }

    pub(super) fn location(&self, pos: usize) -> Location {
        self.lines.location(self.text, self.file, pos)
    }

    pub(super) fn position(&self, pos: usize) -> String {
        let location = self.location(pos);
        format!("{}:{}", location.line, location.column)
    }

    pub(super) fn found(&self, pos: usize) -> String {
        describe_at(self.text, pos)
    }

    pub(super) fn error(&self, pos: usize, message: String) -> GraphError {
        GraphError::Syntax {
            location: self.location(pos),
            message,
        }
    }

    pub(super) fn warn(&mut self, pos: usize, message: &str) {
        let location = self.location(pos);
        self.warnings.push(format!("{location}: {message}"));
    }

    // ----- skipping -----

    pub(super) fn skip_inline_space(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t')) {
            self.pos += 1;
        }
    }

    pub(super) fn skip_comment(&mut self) {
        let rest = self.bytes.get(self.pos..).unwrap_or_default();
        self.pos += rest
            .iter()
            .position(|&b| matches!(b, b'\n' | b'\r'))
            .unwrap_or(rest.len());
    }

    /// Whitespace, comments and the optional separators `,` and `;`.
    pub(super) fn skip_filler(&mut self) {
        while let Some(b) = self.peek() {
            match b {
                b'#' => self.skip_comment(),
                b',' | b';' => self.pos += 1,
                b if is_space(b) => self.pos += 1,
                _ => break,
            }
        }
    }

    pub(super) fn skip_space(&mut self) {
        while self.peek().is_some_and(is_space) {
            self.pos += 1;
        }
    }

    // ----- tokens -----

    pub(super) fn starts_word_here(&self) -> bool {
        self.text
            .get(self.pos..)
            .and_then(|s| s.chars().next())
            .is_some_and(starts_word)
    }

    pub(super) fn word(&mut self) -> &'a str {
        let start = self.pos;
        while self.peek().is_some_and(|b| !ends_word(b)) {
            self.pos += 1;
        }
        self.slice(start, self.pos)
    }

    /// The text between a quote at the current position and the next equal quote (no
    /// escapes, line breaks allowed). `what` names the token for the error message.
    pub(super) fn quoted(&mut self, quote: u8, what: &str) -> Result<&'a str, GraphError> {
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

    pub(super) fn file_token(&mut self) -> Result<Value, GraphError> {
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
    pub(super) fn number(&mut self, plus: bool) -> Result<f64, GraphError> {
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
    pub(super) fn names(&mut self, what: &str) -> Result<Vec<String>, GraphError> {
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
}
