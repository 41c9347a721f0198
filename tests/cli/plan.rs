//! `aerie plan` end to end (assert_cmd): formats, exit codes, limits, and errors that name the
//! file, line and column.

use assert_cmd::Command;
use predicates::prelude::*;
use std::path::PathBuf;

const BASIC: &str = "(defdomain basic (
  (:operator (!pickup ?a) () () ((have ?a)))
  (:operator (!drop ?a) ((have ?a)) ((have ?a)) ())
  (:method (swap ?x ?y)
    ((have ?x) (not (have ?y))) ((!drop ?x) (!pickup ?y))
    ((have ?y) (not (have ?x))) ((!drop ?y) (!pickup ?x)))))";

/// Writes files into a fresh temporary folder.
fn files(list: &[(&str, &str)]) -> (tempfile::TempDir, Vec<PathBuf>) {
    let dir = tempfile::tempdir().unwrap();
    let paths = list
        .iter()
        .map(|(name, text)| {
            let p = dir.path().join(name);
            std::fs::write(&p, text).unwrap();
            p
        })
        .collect();
    (dir, paths)
}

fn plan(domain: &str, problem: &str, extra: &[&str]) -> assert_cmd::assert::Assert {
    let (_dir, p) = files(&[("domain.jshop", domain), ("problem.jshop", problem)]);
    Command::cargo_bin("aerie")
        .unwrap()
        .arg("plan")
        .args(&p)
        .args(extra)
        .assert()
}

const SWAP: &str = "(defproblem problem basic ((have banjo)) ((swap banjo kiwi)))";

#[test]
fn jshop2_format_is_plan_to_string() {
    plan(BASIC, SWAP, &["--format", "jshop2"])
        .success()
        .stdout("Plan cost: 2.0\n\n(!drop banjo)\n(!pickup kiwi)\n--------------------\n");
}

#[test]
fn text_format_is_readable() {
    plan(BASIC, SWAP, &[])
        .success()
        .stdout(predicate::str::contains("plan 1 of 1: cost 2.0, 2 steps"))
        .stdout(predicate::str::contains("1. (!drop banjo)"));
}

#[test]
fn json_format_has_plans_steps_and_stats() {
    let out = plan(BASIC, SWAP, &["--format", "json"]).success();
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(v["plans"][0]["cost"], 2.0);
    assert_eq!(v["plans"][0]["steps"][0]["operator"], "!drop");
    assert_eq!(v["plans"][0]["steps"][0]["args"][0], "banjo");
    assert!(v["stats"]["nodes"].as_u64().unwrap() >= 3);
    assert!(v["limit"].is_null());
}

#[test]
fn tree_shows_methods_and_steps() {
    plan(BASIC, SWAP, &["--tree"])
        .success()
        .stdout(predicate::str::contains(
            "(swap banjo kiwi)  by Method0Branch0",
        ))
        .stdout(predicate::str::contains("(!pickup kiwi)  = step 2"));
}

#[test]
fn stats_go_to_stderr() {
    plan(BASIC, SWAP, &["--stats", "--format", "jshop2"])
        .success()
        .stderr(predicate::str::contains("stats: 1 plans"));
}

const NONE: &str = "(defproblem problem basic () ((swap banjo kiwi)))";

#[test]
fn no_plan_exits_3_but_0_in_jshop2_format() {
    plan(BASIC, NONE, &[])
        .code(3)
        .stderr(predicate::str::contains("no plan found"));
    plan(BASIC, NONE, &["--format", "jshop2"])
        .code(0)
        .stdout("");
}

/// A search that never ends: every step adds a new atom and recurses.
const FOREVER: &str = "(defdomain forever (
  (:operator (!tick ?n) () () ((t ?n)) 1)
  (:method (loop ?n) () ((!tick ?n) (loop (call + ?n 1))))))";
const LOOP: &str = "(defproblem p forever () ((loop 0)))";

#[test]
fn limits_stop_cleanly_with_exit_4() {
    plan(FOREVER, LOOP, &["--max-nodes", "1000"])
        .code(4)
        .stderr(predicate::str::contains("the node limit reached"));
    plan(FOREVER, LOOP, &["--max-depth", "500"])
        .code(4)
        .stderr(predicate::str::contains("the depth limit reached"));
    plan(FOREVER, LOOP, &["--time-limit", "0.2"])
        .code(4)
        .stderr(predicate::str::contains("the time limit reached"));
}

#[test]
fn optimal_finds_the_cheapest_plan() {
    let d = "(defdomain costs (
      (:operator (!fly ?x) () () () 10)
      (:operator (!walk ?x) () () () 1)
      (:method (go ?x) () ((!fly ?x)))
      (:method (go ?x) () ((!walk ?x) (!walk ?x)))))";
    let p = "(defproblem p costs () ((go home) (go work)))";
    plan(d, p, &["--format", "jshop2"]).stdout(predicate::str::starts_with("Plan cost: 20.0"));
    plan(d, p, &["--format", "jshop2", "--optimal"]).success().stdout(
        "Plan cost: 4.0\n\n(!walk home)\n(!walk home)\n(!walk work)\n(!walk work)\n--------------------\n",
    );
}

#[test]
fn bad_plan_count_is_a_usage_error() {
    plan(BASIC, SWAP, &["--plans", "0"]).code(2);
    plan(BASIC, SWAP, &["--plans", "x"]).code(2);
}

#[track_caller]
fn rejects(domain: &str, problem: &str, code: &str, needles: &[&str]) {
    let a = plan(domain, problem, &[]).code(1);
    let err = String::from_utf8(a.get_output().stderr.clone()).unwrap();
    assert!(err.contains(code), "missing `{code}` in:\n{err}");
    for n in needles {
        assert!(err.contains(n), "missing `{n}` in:\n{err}");
    }
}

#[test]
fn errors_name_the_file_line_and_column() {
    rejects(
        BASIC,
        "(defproblem problem basic ()\n  ((swap a b) (fly a)))",
        "aerie::htn::unknown_task",
        &["problem.jshop:2:15", "`fly`"],
    );
    rejects(
        BASIC,
        "(defproblem problem other () ((swap a b)))",
        "aerie::htn::wrong_domain",
        &["problem.jshop:1:21", "`other`"],
    );
    rejects(
        BASIC,
        "(defproblem problem basic ((have ?x)) ((swap a b)))",
        "aerie::htn::non_ground_initial_atom",
        &["problem.jshop:1:28", "this `(have ...)` has a variable"],
    );
    rejects(
        "(defdomain basic ((:operator (!a ?x) ((assign ?y (call + ?x 1))) () ())))",
        "(defproblem problem basic () ((!a banjo)))",
        "aerie::htn::not_a_number",
        &["domain.jshop:1:50", "`banjo`"],
    );
    rejects(
        "(defdomain basic ((:operator (!a) ((have ?x) ?p) () ())))",
        "(defproblem problem basic ((have x)) ((!a)))",
        "aerie::htn::unbound_variable_atom",
        &["domain.jshop:1:46"],
    );
    rejects(
        "(defdomain basic ((:operator (!a) ((call Missing 1)) () ())))",
        "(defproblem problem basic () ((!a)))",
        "aerie::htn::unknown_function",
        &["Missing"],
    );
    rejects(
        BASIC,
        "(defproblem problem basic ((have banjo)) ((swap banjo kiwi))",
        "aerie::syntax",
        &["problem.jshop:1:1"],
    );
}

#[test]
fn a_missing_file_is_an_error() {
    Command::cargo_bin("aerie")
        .unwrap()
        .args(["plan", "/nonexistent/d.jshop", "/nonexistent/p.jshop"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("cannot read"));
}

#[test]
fn json_parts_are_1_based_trees_flat_and_times_in_microseconds() {
    let two = "(defproblem problem basic ((have banjo)) ((swap banjo kiwi)) ((have kiwi)) ((swap kiwi banjo)))";
    let out = plan(BASIC, two, &["--format", "json", "--tree"]).success();
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(v["plans"][0]["part"], 1);
    assert_eq!(v["plans"][1]["part"], 2);
    let tree = &v["plans"][0]["tree"];
    assert_eq!(tree["roots"], serde_json::json!([0]));
    let node = |i: &serde_json::Value| &tree["nodes"][i.as_u64().unwrap() as usize];
    let swap = node(&tree["roots"][0]);
    assert_eq!(swap["task"], "swap");
    assert_eq!(swap["args"], serde_json::json!(["banjo", "kiwi"]));
    assert_eq!(swap["branch"], "Method0Branch0");
    assert_eq!(swap["subtasks"], serde_json::json!([1, 2]), "depth first");
    assert_eq!(node(&swap["subtasks"][0])["task"], "!drop");
    assert_eq!(node(&swap["subtasks"][1])["step"], 2);
    let ms = v["stats"]["time_ms"].as_f64().unwrap();
    assert_eq!(
        (ms * 1e3).round() / 1e3,
        ms,
        "time_ms {ms} has more than 3 decimals"
    );
}

#[test]
fn a_deep_tree_is_written_as_json_without_recursion() {
    // 20,000 nested reductions: the tree is written with a stack, not with serde's recursion,
    // and read by serde's (the nodes are a flat array).
    let domain = "(defdomain count (
      (:operator (!done) () () ())
      (:method (down ?n) ((call > ?n 0)) ((down (call - ?n 1))) () ((!done)))))";
    let problem = "(defproblem p count () ((down 20000)))";
    let out = plan(domain, problem, &["--format", "json", "--tree"]).success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let depth = text.matches("\"subtasks\":[").count();
    assert_eq!(depth, 20001, "one object per reduction");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        v["plans"][0]["tree"]["nodes"].as_array().unwrap().len(),
        20002
    );
}

#[test]
fn a_number_json_cannot_carry_is_an_error() {
    let domain = "(defdomain inf ((:operator (!a) () () () 1e308)))";
    let problem = "(defproblem p inf () ((!a) (!a)))";
    // The plan is not written; the object is closed as after any error.
    plan(domain, problem, &["--format", "json"])
        .code(1)
        .stdout("{\"domain\":\"inf\",\"problem\":\"p\",\"plans\":[]}\n")
        .stderr(predicate::str::contains("aerie::output::not_finite"))
        // drawn 80 columns wide: the message's end may wrap
        .stderr(predicate::str::contains(
            "plan 1 holds a number that is not finite at `.cost`",
        ));
    plan(domain, problem, &[])
        .success()
        .stdout(predicate::str::contains("cost Infinity"));
}
