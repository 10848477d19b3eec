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

//!
//! Map: `lexer` (byte classes, line index and locations, the cursor's skipping, and the
//! tokens: words, quoted text, file tokens, numbers, name lists), `nodes` (files, node
//! lists, nodes, sub-graphs), `values` (a value after `:` and the arrays).

mod lexer;
mod nodes;
#[cfg(test)]
mod tests;
mod values;

use crate::{Graph, GraphError};
use std::path::Path;

pub(crate) use lexer::{
    describe_at, ends_key, ends_word, is_name_byte, resolve_token, starts_word, LineIndex,
};

/// Sub-graphs may nest this deep; deeper input is rejected instead of exhausting the stack.
const MAX_NESTING: usize = 128;

/// Parses `.g` text into a raw graph: every node as written, directives (`Include`, `Edit`,
/// ...) left in place as ordinary nodes.
///
/// `file` is the file the text came from. It is recorded in every [`Location`](crate::Location) and file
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

/// The parser's state: the text, one byte index into it (`pos`), the line index for
/// locations, the warnings so far and the sub-graph nesting depth.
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
}
