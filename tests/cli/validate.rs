//! `aerie validate`: its verdicts as text and as JSON (`--format json`), and each way a plan is
//! refuted that the other tests do not reach through the binary (a plan too short for its
//! tasks, a timed step waiting on a chain of dependencies).

use super::run::{aerie, write};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;

/// `m` is done by `(!a) (!b)`; `!z` exists but no method gives it.
const DOMAIN: &str = "(defdomain d (
  (:operator (!a) () () ((did a)))
  (:operator (!b) ((did a)) () ((did b)))
  (:operator (!z) () () ())
  (:method (m) () ((!a) (!b)))))";

const PROBLEM: &str = "(defproblem p d () ((m)))";

/// The files of [`DOMAIN`], `problem` and the plan `plan` in `dir`.
fn files(dir: &Path, problem: &str, plan: &str) -> [PathBuf; 3] {
    [
        write(dir, "d.jshop", DOMAIN),
        write(dir, "p.jshop", problem),
        write(dir, "plan.txt", plan),
    ]
}

/// `aerie validate` of the plan `plan` of [`PROBLEM`] with `extra` arguments: exit code, stdout.
fn validate(plan: &str, extra: &[&str]) -> (Option<i32>, String) {
    validate_of(PROBLEM, plan, extra)
}

/// [`validate`] of a plan of `problem`.
fn validate_of(problem: &str, plan: &str, extra: &[&str]) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    let [d, p, plan] = files(dir.path(), problem, plan);
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![&"validate", &d, &p, &plan];
    for a in extra {
        args.push(a);
    }
    let out = aerie(&args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    (out.status.code(), String::from_utf8(out.stdout).unwrap())
}

/// The JSON of `aerie validate --format json` of `plan`, and the exit code.
fn json(plan: &str, extra: &[&str]) -> (Option<i32>, Value) {
    let mut args = vec!["--format", "json"];
    args.extend_from_slice(extra);
    let (code, out) = validate(plan, &args);
    let v: Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"));
    (code, v)
}

#[test]
fn json_gives_a_valid_plans_figures_and_its_decomposition() {
    let (code, v) = json("(!a)\n(!b)\n", &[]);
    assert_eq!(code, Some(0));
    assert_eq!(v["recognised_mtp"], false);
    assert_eq!(v["mode"], "verify");
    assert!(
        v["plan_file"].as_str().unwrap().ends_with("plan.txt"),
        "{v}"
    );
    let plan = &v["plans"][0];
    assert_eq!(plan["plan"], 1);
    assert_eq!(plan["verdict"], "valid");
    assert_eq!(plan["steps"], 2);
    assert_eq!(plan["cost"], 2.0);
    assert_eq!(plan["makespan"], Value::Null);
    assert_eq!(plan["times"], "untimed");
    let tree: Vec<&str> = plan["tree"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_str().unwrap())
        .collect();
    assert!(tree[0].starts_with("(m)"), "{tree:?}");
    // --no-tree leaves the decomposition out of the JSON too
    let (_, v) = json("(!a)\n(!b)\n", &["--no-tree"]);
    assert_eq!(v["plans"][0]["tree"], Value::Null);
}

#[test]
fn a_plan_shorter_than_its_tasks_is_too_long_for_what_is_left() {
    // `m` needs two steps, the plan has one, and it is not `(!a)`: no decomposition gives step
    // 1, the tasks need at least 2 more steps than the plan's 1
    let (code, text) = validate("(!z)\n", &[]);
    assert_eq!(code, Some(3), "{text}");
    assert!(
        text.contains(
            "no decomposition gives step 1: after step 0 the tasks left need at least 2 more steps, the plan has 1"
        ),
        "{text}"
    );
    let (code, v) = json("(!z)\n", &[]);
    assert_eq!(code, Some(3));
    let plan = &v["plans"][0];
    assert_eq!(plan["verdict"], "invalid");
    assert_eq!(plan["step"], 1);
    assert_eq!(plan["line"], 1);
    assert_eq!(plan["text"], "(!z)");
    assert_eq!(plan["flaw"]["kind"], "refuted");
    assert_eq!(
        plan["flaw"]["disproof"],
        serde_json::json!({"kind": "too_long", "steps": 0, "needs": 2, "left": 1})
    );
    assert!(
        plan["message"]
            .as_str()
            .unwrap()
            .starts_with("no decomposition gives step 1: after step 0"),
        "{plan}"
    );
}

/// When not even the problem's own first tasks lead to step 1, the furthest point is the
/// root, at step 0: those tasks and why each fails there.
#[test]
fn a_plan_no_task_of_the_problem_starts_is_refuted_at_its_first_tasks() {
    // `(!b)` is the problem's only task, and its precondition `(did a)` is false at the start
    let (code, text) = validate_of("(defproblem p d () ((!b)))", "(!b)\n", &[]);
    assert_eq!(code, Some(3), "{text}");
    assert!(
        text.ends_with(
            "): (!b)
  no decomposition gives step 1
    the first tasks of the problem, and why none leads there:
      (!b)
        operator (!b): fails at (did a)
    (the first of them: (!b))
"
        ),
        "{text}"
    );
    // the problem's first task is `(!a)`, and the plan starts with `(!b)`
    let problem = "(defproblem p d () ((!a) (!b)))";
    let (code, out) = validate_of(problem, "(!b)\n(!a)\n", &["--format", "json"]);
    assert_eq!(code, Some(3), "{out}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let plan = &v["plans"][0];
    assert_eq!(plan["step"], 1);
    assert_eq!(
        plan["flaw"]["disproof"],
        serde_json::json!({"kind": "dead_end", "steps": 0, "tasks": [{"task": "(!a)",
            "primitive": true, "attempts": [{"by": "operator", "head": "(!a)", "branch": null,
            "bound": {}, "fails_at": null, "also_false": []}],
            "deviations": [{"kind": "not_next"}]}],
            "first": {"task": "(!a)", "within": []}}),
        "{plan}"
    );
    assert_eq!(
        plan["message"],
        "no decomposition gives step 1\n  the first tasks of the problem, and why none leads there:\n    (!a)\n      it is not the plan's next step\n  (the first of them: (!a))"
    );
}

#[test]
fn json_names_the_task_and_the_precondition_of_a_dead_end() {
    // `(!b)` needs `(did a)`: a replayed `(!b)` first is not executable
    let (code, v) = json("(!b)\n(!a)\n", &["--replay"]);
    assert_eq!(code, Some(3), "{v}");
    assert_eq!(v["mode"], "replay");
    let flaw = &v["plans"][0]["flaw"];
    assert_eq!(flaw["kind"], "not_executable", "{flaw}");
    assert_eq!(flaw["step"], 1);
    let task = &flaw["tasks"][0];
    assert_eq!(task["task"], "(!b)");
    assert_eq!(task["primitive"], true);
    assert_eq!(task["attempts"][0]["by"], "operator");
    assert_eq!(task["attempts"][0]["fails_at"], "(did a)");
    // verified, the same plan is refuted at a dead end: `(m)` gives `(!a)`, not `(!b)`
    let (code, v) = json("(!b)\n(!a)\n", &[]);
    assert_eq!(code, Some(3));
    let disproof = &v["plans"][0]["flaw"]["disproof"];
    assert_eq!(disproof["kind"], "dead_end", "{disproof}");
    assert_eq!(disproof["steps"], 0);
    // `(!a)` cannot be the plan's first step: a deviation of that kind, and no other field
    assert_eq!(
        disproof["tasks"][0]["deviations"],
        serde_json::json!([{"kind": "not_next"}]),
        "{disproof}"
    );
}

/// A plan refused on its cost is shown with the claim as the file writes it.
#[test]
fn a_wrong_cost_is_quoted_as_the_plan_file_writes_it() {
    let text = "plan 1: cost 43.0, 2 steps\n   1. (!a)\n   2. (!b)\n";
    let (code, out) = validate(text, &[]);
    assert_eq!(code, Some(3), "{out}");
    assert!(
        out.ends_with(
            "plan.txt:1): plan 1: cost 43.0, 2 steps\n  the plan claims cost 43.0, its steps cost 2.0\n"
        ),
        "{out}"
    );
    let (code, out) = validate("Plan cost: 43\n\n(!a)\n(!b)\n--------------------\n", &[]);
    assert_eq!(code, Some(3), "{out}");
    assert!(
        out.ends_with(
            "plan.txt:1): Plan cost: 43\n  the plan claims cost 43, its steps cost 2.0\n"
        ),
        "{out}"
    );
    let (_, v) = json(text, &[]);
    let plan = &v["plans"][0];
    assert_eq!(plan["text"], "plan 1: cost 43.0, 2 steps", "{plan}");
    assert_eq!(
        plan["flaw"],
        serde_json::json!({"kind": "wrong_cost", "claimed": 43.0, "found": 2.0})
    );
}

#[test]
fn json_of_a_plan_the_domain_cannot_have_says_which_operator() {
    let (code, v) = json("(!a)\n(!b extra)\n", &[]);
    assert_eq!(code, Some(3));
    let plan = &v["plans"][0];
    assert_eq!(plan["step"], 2);
    assert_eq!(
        plan["flaw"],
        serde_json::json!({"kind": "wrong_arity", "operator": "!b", "takes": [0], "given": 1, "timed": false})
    );
}

#[test]
fn json_says_which_limit_left_a_plan_undecided() {
    let (code, v) = json("(!a)\n(!b)\n", &["--max-nodes", "0"]);
    assert_eq!(code, Some(4), "{v}");
    let plan = &v["plans"][0];
    assert_eq!(plan["verdict"], "undecided");
    assert_eq!(plan["limit"], "nodes");
    assert_eq!(plan["message"], "the node limit");
}

const UAV_DOMAIN: &str = "domains/uav_assembly.jshop";
const ARCAS11: &str = "tests/fixtures/uav_assembly/arcas11_paper.jshop";

/// The start of the step that starts with `head` in a timed plan of `aerie plan --mtp`
/// (its last two arguments are its start and duration).
fn start_of<'a>(plan: &'a str, head: &str) -> (&'a str, &'a str) {
    let line = plan
        .lines()
        .find(|l| l.starts_with(head))
        .unwrap_or_else(|| panic!("no {head} in {plan}"));
    let words: Vec<&str> = line.trim_end_matches(')').split(' ').collect();
    (line, words[words.len() - 2])
}

#[test]
fn a_timed_step_moved_early_names_the_chain_of_steps_it_must_wait_for() {
    let out: Output = aerie(&[
        &"plan",
        &"--mtp",
        &UAV_DOMAIN,
        &ARCAS11,
        &"--format",
        &"jshop2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let planned = String::from_utf8(out.stdout).unwrap();
    // Box004 rests on Box010 and Box011: place it when Box010's placing starts
    let (slab, _) = start_of(&planned, "(!assemble uav1 box004 8.0 ");
    let (_, pillar) = start_of(&planned, "(!assemble uav4 box010 20.0 ");
    let moved = slab.replacen(
        start_of(&planned, "(!assemble uav1 box004 8.0 ").1,
        pillar,
        1,
    );
    let dir = tempfile::tempdir().unwrap();
    let plan = write(dir.path(), "moved.txt", planned.replace(slab, &moved));
    let out = aerie(&[
        &"validate",
        &"--mtp",
        &UAV_DOMAIN,
        &ARCAS11,
        &plan,
        &"--format",
        &"json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let disproof = &v["plans"][0]["flaw"]["disproof"];
    assert_eq!(disproof["kind"], "dead_end", "{disproof}");
    // the refused instance's timing: the timeline in conflict, and the chain behind it
    let overlaps: Vec<&Value> = disproof["tasks"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|t| t["deviations"].as_array().unwrap())
        .filter(|d| d["kind"] == "gives" && d["refused"]["kind"] == "timing")
        .flat_map(|d| d["refused"]["timing"]["overlaps"].as_array().unwrap())
        .collect();
    let battery = overlaps
        .iter()
        .find(|o| o["timeline"] == serde_json::json!({"predicate": "battery", "key": ["uav1"]}))
        .unwrap_or_else(|| panic!("{disproof:#}"));
    assert_eq!(battery["access"], "writes");
    let wait = &battery["chain"][0];
    assert!(
        wait["step"]["text"]
            .as_str()
            .unwrap()
            .starts_with("(!synchro_wait uav1 box004 box010 "),
        "{wait}"
    );
    assert!(
        wait["waits_for"]["text"]
            .as_str()
            .unwrap()
            .starts_with("(!assemble uav4 box010 20.0 "),
        "{wait}"
    );
    assert_eq!(
        wait["timeline"],
        serde_json::json!({"predicate": "assembled", "key": ["box010"]})
    );
    assert!(wait["until"].as_f64().is_some(), "{wait}");
}

/// The JSON of one plan per verdict and per flaw (`--format json`), as written: keys in the
/// documented order, each object with only the fields of its kind.
#[test]
fn json_of_each_verdict_and_flaw_kind() {
    let cases: [(&str, &str, &[&str]); 10] = [
        ("valid", "(!a)\n(!b)\n", &[]),
        ("refuted, dead end, not the next step", "(!b)\n(!a)\n", &[]),
        ("refuted, too long", "(!z)\n", &[]),
        ("refuted, tasks left", "(!a)\n", &[]),
        ("refuted, the plan goes on", "(!a)\n(!b)\n(!a)\n", &[]),
        ("wrong arity", "(!a x)\n(!b)\n", &[]),
        (
            "wrong cost",
            "Plan cost: 5.0\n\n(!a)\n(!b)\n--------------------\n",
            &[],
        ),
        ("not executable", "(!b)\n(!a)\n", &["--replay"]),
        ("executable", "(!a)\n(!b)\n", &["--replay", "--no-tree"]),
        ("undecided", "(!a)\n(!b)\n", &["--max-nodes", "1"]),
    ];
    let mut out = String::new();
    for (what, plan, extra) in cases {
        let mut args = vec!["--format", "json"];
        args.extend_from_slice(extra);
        let (code, json) = validate(plan, &args);
        let at = json.find("\"mode\"").unwrap();
        let json = format!("{{\"plan_file\":\"plan.txt\",{}", &json[at..]);
        out.push_str(&format!("{what} (exit {}):\n{json}\n", code.unwrap()));
    }
    insta::assert_snapshot!("validate_json_verdicts", out);
}
