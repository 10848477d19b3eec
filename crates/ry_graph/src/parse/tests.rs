//! The parser's unit tests: every value spelling, every syntax error's position and
//! message, nesting and warnings.

use super::*;
use crate::{FileToken, Value};
use std::path::PathBuf;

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
