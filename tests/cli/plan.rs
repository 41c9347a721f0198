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
        &["problem.jshop:1:28"],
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
