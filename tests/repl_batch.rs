//! Golden tests of `aerie repl --batch`: every script `tests/repl/NAME.repl` is run from the
//! crate root and its transcript compared with `tests/repl/golden/repl_batch__NAME.snap`
//! (insta; times in milliseconds are masked). Also: standard input that is not a terminal is a
//! script too, and nothing typed panics the session (property test).

use assert_cmd::Command;
use proptest::prelude::*;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// `12.3 ms` becomes `T ms`.
fn mask_times(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for line in s.lines() {
        let words: Vec<&str> = line.split(' ').collect();
        let mut masked = Vec::with_capacity(words.len());
        for (i, w) in words.iter().enumerate() {
            let is_ms = words.get(i + 1).is_some_and(|n| n.starts_with("ms"));
            let num = w.chars().all(|c| c.is_ascii_digit() || c == '.') && !w.is_empty();
            masked.push(if is_ms && num { "T" } else { w });
        }
        out.push_str(&masked.join(" "));
        out.push('\n');
    }
    out
}

fn run_script(name: &str, code: i32) {
    let out = Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(ROOT)
        .args(["repl", "--batch", &format!("tests/repl/{name}.repl")])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(code), "exit code of {name}.repl");
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = mask_times(&String::from_utf8(out.stdout).unwrap());
    insta::with_settings!({snapshot_path => "repl/golden", prepend_module_to_snapshot => false}, {
        insta::assert_snapshot!(name, text);
    });
}

#[test]
fn basic_script() {
    if !Path::new(ROOT)
        .join("../shared/conformance/jshop2/basic")
        .exists()
    {
        eprintln!("skipped: ../shared/conformance/jshop2/basic is absent");
        return;
    }
    run_script("basic", 0);
}

#[test]
fn endless_script() {
    // Two `:step K` with no K-th reduction fail.
    run_script("endless", 1);
}

#[test]
fn errors_script() {
    // Every entry fails or answers; the script's exit code says some failed.
    run_script("errors", 1);
}

#[test]
fn standard_input_that_is_not_a_terminal_is_a_script() {
    let script = std::fs::read_to_string(Path::new(ROOT).join("tests/repl/endless.repl")).unwrap();
    let piped = Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(ROOT)
        .arg("repl")
        .write_stdin(script)
        .output()
        .unwrap();
    let batch = Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(ROOT)
        .args(["repl", "--batch", "tests/repl/endless.repl"])
        .output()
        .unwrap();
    assert_eq!(piped.status.code(), batch.status.code());
    let (a, b) = (piped.stdout, batch.stdout);
    assert_eq!(
        mask_times(&String::from_utf8(a).unwrap()),
        mask_times(&String::from_utf8(b).unwrap())
    );
}

#[test]
fn a_missing_script_is_an_error() {
    Command::cargo_bin("aerie")
        .unwrap()
        .args(["repl", "--batch", "/nonexistent/script.repl"])
        .assert()
        .code(1)
        .stderr(predicates::str::contains(
            "cannot read `/nonexistent/script.repl`",
        ));
}

const TINY: &str = "(defdomain tiny (
  (:operator (!get ?x) ((free ?x)) ((free ?x)) ((have ?x)))
  (:operator (!put ?x) ((have ?x)) ((have ?x)) ((free ?x)) 2)
  (:- (owned ?x) ((have ?x)))
  (:method (swap ?x ?y) ((owned ?x)) ((!put ?x) (!get ?y)))))";

const WORDS: &[&str] = &[
    "(",
    ")",
    "(",
    ")",
    ":plan --max-nodes 999",
    ":plan all --max-nodes 999",
    ":step",
    ":step 1",
    ":step 2",
    ":step stop",
    "?-",
    ":apply",
    ":undo",
    ":why",
    ":tree",
    ":state",
    ":domain",
    ":problem",
    ":trace on",
    ":trace off",
    "(!get",
    "(!put",
    "(swap",
    "(owned",
    "(free",
    "(have",
    "?x",
    "?y",
    "a",
    "b",
    "1",
    "-2.5",
    "(:method",
    "(:operator",
    "(:-",
    "(defproblem p tiny",
    "(defdomain",
    "nil",
    "(call +",
    "(not",
    "(and",
    "(or",
    "(forall",
    ";",
    "\n",
    ":first",
    ":sort-by",
    "#",
    "\"",
    ":unordered",
    ":immediate",
    "é",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Random entries never panic the session (each gets an answer or an error).
    #[test]
    fn nothing_typed_panics(words in proptest::collection::vec(proptest::sample::select(WORDS), 0..40)) {
        let mut s = aerie::repl::Session::new();
        s.eval(TINY);
        s.eval("(defproblem p tiny ((free a) (have b)) ((swap b a)))");
        let script = words.join(" ");
        for (_, entry) in aerie::repl::input::entries(&script) {
            s.eval(&entry);
        }
    }
}
