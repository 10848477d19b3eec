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
//! - keys or tags of sub-graph nodes containing whitespace, tags on non-graph nodes;
//! - parent or reference names that are not single words, file tokens containing `>`.

use crate::parse::{ends_key, ends_word, starts_word};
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
    out
}

fn write_node(out: &mut String, node: &Node) {
    let is_graph = matches!(node.value, Value::Graph(_));
    let key_text = if is_graph && !node.tags.is_empty() {
        let mut text = node.tags.join(" ");
        text.push(' ');
        text.push_str(&node.key);
        text
    } else {
        node.key.clone()
    };
    // An empty key directly before the parent list is how the grammar spells an unnamed node.
    if !key_text.is_empty() || node.parents.is_empty() {
        if is_raw_key(&key_text) {
            out.push_str(&key_text);
        } else {
            push_quoted(out, &key_text);
        }
    }
    if !node.parents.is_empty() {
        if !key_text.is_empty() {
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

/// Whether the parser reads `text` back unchanged as an unquoted key.
fn is_raw_key(text: &str) -> bool {
    !text.is_empty()
        && !text.bytes().any(ends_key)
        && !text.starts_with(' ')
        && !text.ends_with(' ')
        // A byte-order mark at the start of a file is skipped.
        && !text.starts_with('\u{feff}')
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
        out.push_str(name);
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
            "Edit x (p): { a: [a, b], b: [\"1\", \"c\"] }\n(q): {}\n"
        );
        round_trip("\"my:tag name\": { r: (a b), f: <x/y.g>, n: [[1, 2], []] }");
    }
}
