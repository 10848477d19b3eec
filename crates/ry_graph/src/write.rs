//! A graph back to `.g` text.
//!
//! [`write_graph`] writes one top-level node per line, `key (parents): value`, and nested
//! graphs on one line, `{ a: 1, b: [1, 2] }`. Keys, words and strings are written unquoted
//! only when the parser reads them back unchanged; otherwise they are quoted.
//!
//! Round trip: for every graph that [`parse_str`](crate::parse_str) (or
//! [`read_str`](crate::read_str)) produces, parsing the written text gives a graph equal up
//! to locations ([`Graph::eq_ignoring_locations`]), file-token resolution aside (a token is
//! written as it was written and re-resolved against the file that is parsed). Graphs built
//! by hand can hold what the grammar cannot express; these are written as closely as
//! possible and do not round-trip:
//! - a string holding both `"` and `'` that is not a plain word;
//! - NaN and infinite numbers (written `NaN`, `inf`, read back as strings);
//! - empty string arrays and empty nested arrays (read back as empty numeric arrays);
//! - tags that are not single words, tags on non-graph nodes, tags together with a key
//!   that needs quotes;
//! - file tokens containing `>` or a line break.
//!
//! [`check_writable`] tells whether a key, name or value is within what round-trips.

use crate::parse::{ends_key, ends_word, is_name_byte, starts_word};
use crate::{Graph, Node, Value};

/// Writes a graph as `.g` text: one top-level node per line, sub-graphs on one line.
///
/// Numbers are written with the shortest digits that read back to the same `f64`.
///
/// # Example
///
/// ```
/// use ry_graph::{parse_str, write_graph};
///
/// let graph = parse_str("a: {}\nb (a): { size: [.1 2], shape: ssBox, s: \"t(0 0 1)\" }", None)?;
/// let text = write_graph(&graph);
/// assert_eq!(text, "a: {}\nb (a): { size: [0.1, 2], shape: ssBox, s: \"t(0 0 1)\" }\n");
/// assert!(parse_str(&text, None)?.eq_ignoring_locations(&graph));
/// # Ok::<(), ry_graph::GraphError>(())
/// ```
#[must_use]
pub fn write_graph(graph: &Graph) -> String {
    let mut out = String::new();
    for node in &graph.nodes {
        write_node(&mut out, node);
        out.push('\n');
    }
    // A byte-order mark opening a file is skipped by the parser; one that belongs to the
    // first key must not open the file.
    if out.starts_with('\u{feff}') {
        out.insert(0, '\n');
    }
    out
}

fn write_node(out: &mut String, node: &Node) {
    let is_graph = matches!(node.value, Value::Graph(_));
    let tags = if is_graph { node.tags.as_slice() } else { &[] };
    for tag in tags {
        out.push_str(tag);
        out.push(' ');
    }
    // A sub-graph key with whitespace (any Unicode space) would split into tags unless
    // quoted; other keys may hold inner spaces unquoted.
    // After tags the key is a word of a raw key (that is how tags arise), so it stays raw.
    let raw = if !tags.is_empty() {
        true
    } else if is_graph {
        is_raw_key(&node.key) && !node.key.chars().any(char::is_whitespace)
    } else {
        is_raw_key(&node.key)
    };
    // An empty key directly before the parent list is how the grammar spells an unnamed node.
    if !node.key.is_empty() || node.parents.is_empty() || !tags.is_empty() {
        if raw {
            out.push_str(&node.key);
        } else {
            push_quoted(out, &node.key);
        }
    }
    if !node.parents.is_empty() {
        if !node.key.is_empty() || !tags.is_empty() {
            out.push(' ');
        }
        push_names(out, &node.parents);
    }
    out.push_str(": ");
    write_value(out, &node.value);
}

fn write_value(out: &mut String, value: &Value) {
    match value {
        Value::Bool(true) => out.push_str("true"),
        Value::Bool(false) => out.push_str("false"),
        Value::Number(x) => push_number(out, *x),
        Value::String(s) => {
            if is_word(s) && !matches!(s.as_str(), "true" | "True" | "false" | "False") {
                out.push_str(s);
            } else {
                push_quoted(out, s);
            }
        }
        Value::File(token) => {
            out.push('<');
            out.push_str(&token.written);
            out.push('>');
        }
        Value::Numbers(numbers) => push_numbers(out, numbers),
        Value::Strings(strings) => {
            let unquoted = strings.iter().all(|s| is_word(s));
            out.push('[');
            for (i, s) in strings.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                if unquoted {
                    out.push_str(s);
                } else {
                    push_quoted(out, s);
                }
            }
            out.push(']');
        }
        Value::Arrays(rows) => {
            out.push('[');
            for (i, row) in rows.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                push_numbers(out, row);
            }
            out.push(']');
        }
        Value::Refs(names) => push_names(out, names),
        Value::Graph(graph) if graph.nodes.is_empty() => out.push_str("{}"),
        Value::Graph(graph) => {
            out.push_str("{ ");
            for (i, node) in graph.nodes.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_node(out, node);
            }
            out.push_str(" }");
        }
    }
}

/// The top-level keys that [`read_str`](crate::read_str) takes as directives.
const DIRECTIVE_KEYS: &[&str] = &[
    "Include",
    "Prefix",
    "ChDir",
    "Quit",
    "Edit",
    "Delete",
    "DeleteBranch",
];

/// Checks that a node key or a name in a parent or reference list can be written and read
/// back unchanged: anything but text holding both `"` and `'` (quoted text has no escapes).
///
/// # Errors
/// What is wrong, for a message.
pub fn check_name(name: &str) -> Result<(), String> {
    if name.contains('"') && name.contains('\'') {
        return Err(format!(
            "the name {name:?} holds both ' and \" (a .g file can quote one kind, not both)"
        ));
    }
    Ok(())
}

/// Like [`check_name`] for the name of a top-level node that a reader turns into a frame:
/// also not a directive of the format (`Include`, `Prefix`, `ChDir`, `Quit`, `Edit`,
/// `Delete`, `DeleteBranch`, nor one of the last three followed by a space), which the
/// reader would execute instead of reading a node.
///
/// # Errors
/// What is wrong, for a message.
pub fn check_frame_name(name: &str) -> Result<(), String> {
    check_name(name)?;
    let first_word = name.split(' ').next().unwrap_or_default();
    let directive = DIRECTIVE_KEYS.contains(&name)
        || (name.contains(' ') && ["Edit", "Delete", "DeleteBranch"].contains(&first_word));
    if directive {
        return Err(format!(
            "the name {name:?} is a directive of the .g format ({first_word}); a file could not hold a frame of that name"
        ));
    }
    Ok(())
}

/// Checks that a value can be written and read back unchanged: finite numbers, strings
/// and names that [`check_name`] accepts, file tokens without `>` or line breaks, and
/// sub-graphs whose keys and values pass these checks.
///
/// # Errors
/// What is wrong, for a message (naming the key inside a sub-graph).
///
/// # Example
/// ```
/// use ry_graph::{check_value, Value};
/// assert!(check_value(&Value::Numbers(vec![1.0, 2.5])).is_ok());
/// assert_eq!(
///     check_value(&Value::Numbers(vec![1.0, f64::NAN])),
///     Err("the number NaN is not finite".to_owned())
/// );
/// ```
pub fn check_value(value: &Value) -> Result<(), String> {
    let finite = |x: &f64| {
        if x.is_finite() {
            Ok(())
        } else {
            Err(format!("the number {x} is not finite"))
        }
    };
    match value {
        Value::Bool(_) => Ok(()),
        Value::Number(x) => finite(x),
        Value::Numbers(xs) => xs.iter().try_for_each(finite),
        Value::Arrays(rows) => rows.iter().flatten().try_for_each(finite),
        Value::String(s) => check_name(s).map_err(|_| format!("the string {s:?} holds both ' and \"")),
        Value::Strings(strings) => strings
            .iter()
            .try_for_each(|s| check_name(s).map_err(|_| format!("the string {s:?} holds both ' and \""))),
        Value::Refs(names) => names.iter().try_for_each(|n| check_name(n)),
        Value::File(token) => {
            if token.written.contains(['>', '\n', '\r']) {
                Err(format!(
                    "the file name {:?} holds '>' or a line break",
                    token.written
                ))
            } else {
                Ok(())
            }
        }
        Value::Graph(graph) => graph.nodes.iter().try_for_each(|node| {
            check_name(&node.key)?;
            node.parents.iter().try_for_each(|p| check_name(p))?;
            check_value(&node.value).map_err(|e| format!("'{}': {e}", node.key))
        }),
    }
}

/// Whether the parser reads `text` back unchanged as an unquoted key.
fn is_raw_key(text: &str) -> bool {
    !text.is_empty() && !text.bytes().any(ends_key) && !text.starts_with(' ') && !text.ends_with(' ')
}

/// Whether the parser reads `text` back unchanged as an unquoted word.
fn is_word(text: &str) -> bool {
    text.chars().next().is_some_and(starts_word) && !text.bytes().any(ends_word)
}

fn push_quoted(out: &mut String, text: &str) {
    let quote = if text.contains('"') && !text.contains('\'') {
        '\''
    } else {
        '"'
    };
    out.push(quote);
    out.push_str(text);
    out.push(quote);
}

fn push_names(out: &mut String, names: &[String]) {
    out.push('(');
    for (i, name) in names.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        if !name.is_empty() && name.bytes().all(is_name_byte) {
            out.push_str(name);
        } else {
            push_quoted(out, name);
        }
    }
    out.push(')');
}

fn push_numbers(out: &mut String, numbers: &[f64]) {
    out.push('[');
    for (i, x) in numbers.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        push_number(out, *x);
    }
    out.push(']');
}

/// Shortest round-trip digits; exponent notation outside [1e-5, 1e16) keeps tiny and huge
/// numbers short (`Display` for `f64` never uses an exponent).
fn push_number(out: &mut String, x: f64) {
    let magnitude = x.abs();
    let text = if x == 0.0 || (1e-5..1e16).contains(&magnitude) {
        format!("{x}")
    } else {
        format!("{x:e}")
    };
    out.push_str(&text);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse_str;

    fn round_trip(text: &str) -> String {
        let graph = parse_str(text, None).unwrap();
        let written = write_graph(&graph);
        let again = parse_str(&written, None).unwrap();
        assert!(
            again.eq_ignoring_locations(&graph),
            "{text:?}\nwritten as {written:?}\n{graph:?}\n{again:?}"
        );
        written
    }

    #[test]
    fn numbers_keep_every_bit() {
        for x in [
            0.1,
            -0.0,
            1.0 / 3.0,
            std::f64::consts::PI,
            1e-300,
            5e-324,
            1.7976931348623157e308,
            123_456_789_012_345_680.0,
            -2.5e-7,
        ] {
            let mut text = String::from("x: ");
            push_number(&mut text, x);
            let parsed = parse_str(&text, None).unwrap();
            assert_eq!(parsed.get("x"), Some(&Value::Number(x)), "{text}");
            assert_eq!(
                parsed
                    .get("x")
                    .map(|v| matches!(v, Value::Number(y) if y.to_bits() == x.to_bits())),
                Some(true)
            );
        }
    }

    #[test]
    fn keys_and_strings_are_quoted_when_needed() {
        assert_eq!(
            round_trip("\"a:b\": 1, 'say \"hi\"': x, b1 b2: true"),
            "\"a:b\": 1\n'say \"hi\"': x\nb1 b2: true\n"
        );
        assert_eq!(
            round_trip("s: \"true\", t: \"two words\", u: 'a\"b c', w: a\"b'c"),
            "s: \"true\"\nt: \"two words\"\nu: 'a\"b c'\nw: a\"b'c\n"
        );
        assert_eq!(
            round_trip("\"Edit x\" (p): { a: [a, b], b: [\"1\", \"c\"] }\n(q): {}"),
            "\"Edit x\" (p): { a: [a, b], b: [\"1\", \"c\"] }\n(q): {}\n"
        );
        assert_eq!(
            round_trip("Edit x (p): {}\n\"a b\" (\"c d\" 'e\"f' g): { \"h i\": {} }, r: (\"s t\" u)"),
            "Edit x (p): {}\n\"a b\" (\"c d\" 'e\"f' g): { \"h i\": {} }\nr: (\"s t\" u)\n"
        );
        round_trip("\"my:tag name\": { r: (a b), f: <x/y.g>, n: [[1, 2], []] }");
    }
}
