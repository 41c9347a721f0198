//! Each way a schedule (`aerie gantt`) or a plan file (`aerie validate`) does not read, through
//! the binary: exit 1, its code, the message naming the offending step, field or argument, and
//! the file:line:column where the file has one (tests/files/codes.rs checks that every code of
//! `src/` has such a test).

use super::run::{aerie, fails, says, write};
use std::process::Output;

/// `out` failed with exit 1, its stderr holding the code (the first needle) and, read as one
/// line (the rendering wraps messages at 80 columns), the other needles.
#[track_caller]
fn refused(out: &Output, needles: &[&str]) -> String {
    let (code, message) = needles.split_first().unwrap();
    let said = fails(out, 1, &[code]);
    says(&said, message);
    said
}

/// `aerie gantt s.json -o chart.svg` on `text` is refused ([`refused`]) and writes no chart.
#[track_caller]
fn gantt_refuses(text: &str, needles: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "s.json", text);
    let out = aerie(&[&"gantt", &file, &"-o", &dir.path().join("chart.svg")]);
    let said = refused(&out, needles);
    assert!(!dir.path().join("chart.svg").exists());
    said
}

/// `aerie validate` on the delivery domain and problem and a plan file `text`.
#[track_caller]
fn validate_refuses(name: &str, text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), name, text);
    let d = "domains/delivery.jshop";
    let p = "problems/delivery.jshop";
    refused(&aerie(&[&"validate", &d, &p, &file]), needles);
}

#[test]
fn a_schedule_that_is_not_json_is_shown_at_its_place() {
    gantt_refuses(
        "{\"steps\": [\n  {\"operator\": \"!a\",, }]}",
        &[
            "aerie::temporal::not_json",
            "s.json:2:21: not JSON: key must be a string",
            "2 │   {\"operator\": \"!a\",, }]}",
        ],
    );
    let deep = format!("{{\"steps\": {}", "[".repeat(5000));
    gantt_refuses(
        &deep,
        &[
            "aerie::temporal::not_json",
            "s.json:1:4106: not read: arrays and objects nested more than 4096 deep",
        ],
    );
}

#[test]
fn a_minified_schedule_with_an_error_far_along_its_line_is_not_drawn() {
    // One line of 160,000 characters: miette would draw it whole (and panics past column
    // 65,535); the message alone gives the place.
    let steps = vec![r#"{"operator": "!a"}"#; 8000].join(", ");
    let said = gantt_refuses(
        &format!("{{\"steps\": [{steps}, x]}}"),
        &[
            "aerie::temporal::not_json",
            "s.json:1:160012: not JSON: expected value",
        ],
    );
    assert!(said.len() < 1000, "{said}");
}

#[test]
fn rows_that_are_not_names_are_refused() {
    gantt_refuses(
        r#"{"rows": 3, "steps": []}"#,
        &[
            "aerie::temporal::bad_rows",
            "s.json: not a schedule: `rows` is not a list of names",
        ],
    );
}

#[test]
fn each_way_a_step_is_not_a_timed_step_is_named() {
    let cases = [
        (
            r#"{"start": 0, "duration": 1}"#,
            "step 0: no `operator` name",
        ),
        (
            r#"{"operator": "!a", "start": "soon", "duration": 1}"#,
            "step 0: `!a`'s `start` is not a number",
        ),
        (
            r#"{"operator": "!a", "start": 0, "duration": 1, "end": "x"}"#,
            "step 0: `!a`'s `end` is not a number",
        ),
        (
            r#"{"operator": "!a", "start": 0}"#,
            "step 0: `!a` needs both `start` and `duration`",
        ),
        (
            r#"{"operator": "!a", "start": 1e308, "duration": 1e308}"#,
            "step 0: `!a` has a time that is not a finite number",
        ),
        (
            r#"{"operator": "!a", "start": 0, "duration": -1}"#,
            "step 0: `!a` has a negative duration (-1)",
        ),
        (
            r#"{"operator": "!a", "start": 1e16, "duration": 1}"#,
            "step 0: `!a` has a time beyond ±1e15 s (start 1e16, end 1e16)",
        ),
        (
            r#"{"operator": "!a", "start": 0, "duration": 1, "end": 5}"#,
            "step 0: `!a` has an end that is not start + duration (0 + 1 is",
        ),
        (
            r#"{"operator": "!a", "start": 0, "duration": 1, "args": "x"}"#,
            "step 0: `!a` has `args` that are not a list",
        ),
        (
            r#"{"operator": "!a", "start": 0, "duration": 1, "rows": [1]}"#,
            "step 0: `!a` has `rows` that are not names",
        ),
    ];
    for (step, message) in cases {
        let text = format!("{{\"steps\": [{step}]}}");
        gantt_refuses(&text, &["aerie::temporal::bad_step", message]);
    }
}

#[test]
fn each_way_a_json_plan_file_does_not_read_is_named() {
    validate_refuses(
        "p.json",
        "{\"plans\": [\n {\"steps\": [}]}",
        &[
            "aerie::validate::not_json",
            "p.json: not JSON: expected value",
            "p.json:2:13",
        ],
    );
    let cases = [
        (
            r#"{"plans": [{}]}"#,
            "aerie::validate::no_steps",
            "plan 1: no `steps` list",
        ),
        (
            r#"{"part": 0, "steps": []}"#,
            "aerie::validate::bad_part",
            "plan 1: `part` is not a part number (1-based)",
        ),
        (
            r#"{"plans": [{"steps": []}, {"steps": [{"args": []}]}]}"#,
            "aerie::validate::no_operator",
            "plan 2: step 1: no `operator`",
        ),
        (
            r#"{"steps": [{"operator": "!a"}, {"operator": "!a", "args": 3}]}"#,
            "aerie::validate::bad_args",
            "plan 1: step 2: `args` is not a list",
        ),
        (
            r#"{"steps": [{"operator": "!a", "args": ["x", null]}]}"#,
            "aerie::validate::bad_argument",
            "plan 1: step 1: argument 2: `null` is not a JSHOP2 term",
        ),
        (
            r#"{"steps": [{"operator": "!a", "args": [["x", true]]}]}"#,
            "aerie::validate::bad_argument",
            "plan 1: step 1: argument 1: `true` is not a JSHOP2 term",
        ),
        (
            r#"{"steps": [{"operator": "!a", "args": [{"list": 1}]}]}"#,
            "aerie::validate::bad_argument",
            "argument 1: an object argument must be",
        ),
    ];
    for (text, code, message) in cases {
        validate_refuses("p.json", text, &[code, message]);
    }
}

#[test]
fn a_timed_plan_line_that_is_not_timed_is_shown_at_its_line() {
    validate_refuses(
        "p.txt",
        "; plan 1\n0.000: (a) [1.0]\r\n\r\n1.0 (b)\n",
        &[
            "aerie::validate::not_timed",
            "p.txt: line 4: expected `START: (action args) [DURATION]`",
            "p.txt:4:1",
            "4 │ 1.0 (b)",
        ],
    );
}

#[test]
fn an_error_on_the_last_line_of_a_skipped_tree_is_at_its_column_in_validate_and_gantt() {
    // `x` is at line 2, column 7; the tree before it is skipped unread
    let text = "{\"tree\":[\n1,2], x}";
    let needles = ["2 │ 1,2], x}", ":2:7"];
    validate_refuses(
        "p.json",
        text,
        &["aerie::validate::not_json", needles[0], needles[1]],
    );
    gantt_refuses(
        text,
        &[
            "aerie::temporal::not_json",
            "s.json:2:7: not JSON",
            needles[0],
        ],
    );
}
