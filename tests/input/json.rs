//! `aerie::input::json`: JSON documents nested up to `MAX_JSON_DEPTH` (serde_json alone stops at
//! 128), decomposition trees (a `"tree"` member) of any depth skipped, and every error at the
//! place it is in the file.

use aerie::input::{BadJson, MAX_JSON_DEPTH, json};
use serde_json::json as value;

/// The (line, column) that `json`'s error on `text` is shown at.
fn place(text: &str) -> (usize, usize) {
    let at = json(text)
        .unwrap_err()
        .input_error("aerie::temporal::not_json", "f.json", text);
    (at.line, at.column)
}

#[test]
fn json_skips_decomposition_trees_of_any_depth() {
    let deep = "[{\"subtasks\":".repeat(5000) + &"[]}]".repeat(5000);
    let text = format!("{{\"plans\":[{{\"steps\":[1,2],\"tree\":{deep}}}],\n\"x\":[3]}}");
    let v = json(&text).unwrap();
    assert_eq!(v["plans"][0]["steps"], value!([1, 2]));
    assert!(v["plans"][0]["tree"].is_null());
    assert_eq!(v["x"], value!([3]));
    // Every other place keeps its line and column; a string "tree" is not a member.
    let text = "{\"tree\": [[1]],\n \"a\": \"tree\", x}";
    let e = json(text).unwrap_err();
    assert_eq!(&text[e.offset()..], "x}", "{e}");
    let at = e.input_error("aerie::temporal::not_json", "f.json", text);
    assert_eq!((at.line, at.column), (2, 15), "{at}");
    assert_eq!(
        at.to_string(),
        "f.json:2:15: not JSON: key must be a string"
    );
    // A string "tree" in an array is read as it is, and places after it are the file's.
    assert_eq!(json("[\"tree\", 1]").unwrap(), value!(["tree", 1]));
    assert_eq!(place("[\"tree\", 1,\n  x]"), (2, 3));
    // A tree's line breaks are kept: the lines after it are the file's, column for column.
    assert_eq!(json("{\"tree\":[\n1,2]}").unwrap(), value!({"tree": null}));
    assert_eq!(place("{\"tree\":[\n1,2],\n x}"), (3, 2));
    assert_eq!(place("{\"tree\":[\n[\n1],\n2],\n \"b\": [1,, 2]}"), (5, 10));
}

#[test]
fn json_reads_deep_documents_up_to_its_limit() {
    let nested = |n: usize| format!("{}1{}", "[".repeat(n), "]".repeat(n));
    assert!(json(&nested(MAX_JSON_DEPTH)).is_ok());
    let e = json(&nested(MAX_JSON_DEPTH + 1)).unwrap_err();
    assert_eq!(
        e,
        BadJson::TooDeep {
            offset: MAX_JSON_DEPTH
        }
    );
    assert!(e.to_string().contains("nested more than 4096 deep"), "{e}");
    // Unclosed, and brackets inside strings do not count.
    assert!(json(&"[".repeat(1_000_000)).is_err());
    // Two levels deep, with four brackets (and an escaped quote) inside a string; `{` at 22 is
    // the third level.
    let strings = r#"{"a": "[[[\"[", "b": [{}]}"#;
    let inside =
        |wrappers: usize| format!("{}{strings}{}", "[".repeat(wrappers), "]".repeat(wrappers));
    let limit = MAX_JSON_DEPTH;
    assert!(json(&inside(limit - 3)).is_ok());
    assert_eq!(
        json(&inside(limit - 2)).unwrap_err(),
        BadJson::TooDeep {
            offset: limit - 2 + 22
        }
    );
    assert!(json("[1] 2").is_err());
}

/// An error after a skipped decomposition tree spread over several lines is shown where it is
/// in the file, by every reader of `json`: on the tree's last line (after `]`) and on the line
/// after, whatever the tree holds (arrays, objects, strings with escapes and brackets, numbers,
/// more line breaks than its first four bytes hold).
#[test]
fn errors_after_a_multi_line_tree_are_at_their_place_in_every_reader() {
    use aerie::temporal::validate::{PlanFileError, read_any};
    use aerie::temporal::{Schedule, ScheduleError};
    let trees = [
        "[\n1,2]",
        "{\"task\": \"m\",\n \"subtasks\": [{\"a\": 1}]}",
        "[\"a\\\"]}\\\\\",\n \"\\u005b{\"]",
        "[1.5e3,\n-2, 0.25,\n\n 7E-2]",
        "[\n\n\n]",
        "[{\"nodes\": [\n[1, [2,\n3]], {}]}]",
    ];
    for tree in trees {
        for after in [", x}", ",\n  x}"] {
            let text = format!("{{\"plans\": [{{\"steps\": [], \"tree\":{tree}{after}]}}");
            let at = text.rfind('x').unwrap();
            // the line and column of `x`, counted here from their definition
            let line = text[..at].matches('\n').count() + 1;
            let column = at - text[..at].rfind('\n').map_or(0, |n| n + 1) + 1;
            assert_eq!(place(&text), (line, column), "{text}");
            match Schedule::from_json("s.json", &text, 1) {
                Err(ScheduleError::NotJson(e)) => {
                    assert_eq!((e.line, e.column), (line, column), "{text}")
                }
                other => panic!("{text}: {other:?}"),
            }
            match read_any(&text) {
                Err(PlanFileError::NotJson(e)) => assert_eq!(e.offset(), at, "{text}"),
                other => panic!("{text}: {other:?}"),
            }
        }
    }
}
