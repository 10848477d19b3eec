//! A value after `:` and the arrays (the `value` and `array` rules of the grammar in the
//! module doc of `parse`); the first character selects the type (behaviour.md §G1.3).

use super::Parser;
use crate::{GraphError, Value};

impl Parser<'_> {
    /// The value after `:`; the first character selects the type (behaviour.md §G1.3).
    pub(super) fn parse_value(&mut self) -> Result<Value, GraphError> {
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

    pub(super) fn unclosed_array(&self, open: usize) -> GraphError {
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
    pub(super) fn parse_array(&mut self) -> Result<Value, GraphError> {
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

    pub(super) fn nested_arrays(&mut self, open: usize) -> Result<Value, GraphError> {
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

    pub(super) fn quoted_strings(&mut self, open: usize) -> Result<Value, GraphError> {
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

    pub(super) fn words(&mut self, open: usize) -> Result<Value, GraphError> {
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
    pub(super) fn numbers(&mut self, open: usize) -> Result<Vec<f64>, GraphError> {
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
