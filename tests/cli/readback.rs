//! Aerie reads back every plan it writes (issue 16): a step argument nested as deep as the
//! planner lets it (`aerie::syntax::MAX_TERM_DEPTH` lists) is accepted by `aerie validate` in
//! JSHOP2 text and in JSON, and by `aerie gantt`; one level deeper, `aerie plan` refuses to
//! write the step (`aerie::htn::step_too_deep`) rather than a plan no reader takes.

use super::run::{aerie, fails, write};
use aerie::syntax::MAX_TERM_DEPTH;
use std::path::{Path, PathBuf};

/// `(wrap r N a)` ends in the step `(!emit r ((...(a)...)))`, `a` inside N lists; `!emit` takes
/// 2 time units (its cost), so that `--mtp` gives a schedule.
const DOMAIN: &str = "(defdomain deep (
  (:method (wrap ?r ?n ?t) ((call > ?n 0)) ((wrap ?r (call - ?n 1) (?t))) () ((!emit ?r ?t)))
  (:operator (!emit ?r ?t) ((robot ?r)) () ((emitted ?r)) 2)))";

fn files(dir: &Path, depth: usize) -> (PathBuf, PathBuf) {
    let problem = format!("(defproblem p deep ((robot r1)) ((wrap r1 {depth} a)))");
    (
        write(dir, "d.jshop", DOMAIN),
        write(dir, "p.jshop", problem),
    )
}

#[track_caller]
fn ok(out: &std::process::Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    String::from_utf8(out.stdout.clone()).unwrap()
}

#[test]
fn the_deepest_step_reads_back_in_validate_and_gantt() {
    let dir = tempfile::tempdir().unwrap();
    let (d, p) = files(dir.path(), MAX_TERM_DEPTH);
    let nested = format!(
        "{}a{}",
        "(".repeat(MAX_TERM_DEPTH),
        ")".repeat(MAX_TERM_DEPTH)
    );
    for format in ["jshop2", "json"] {
        let plan = ok(&aerie(&[&"plan", &d, &p, &"--format", &format]));
        if format == "jshop2" {
            assert!(plan.contains(&format!("(!emit r1 {nested})")), "{plan}");
        }
        let file = write(dir.path(), &format!("plan.{format}"), plan);
        let shown = ok(&aerie(&[&"validate", &d, &p, &file]));
        assert!(shown.starts_with("plan 1: valid: 1 step"), "{shown}");
    }
    // The schedule, with the decomposition tree (two more JSON levels per level of the tree).
    let json = ok(&aerie(&[
        &"plan",
        &"--mtp",
        &d,
        &p,
        &"--format",
        &"json",
        &"--rows",
        &"robot",
        &"--tree",
    ]));
    let plan = write(dir.path(), "timed.json", json);
    let svg = dir.path().join("chart.svg");
    ok(&aerie(&[&"gantt", &plan, &"-o", &svg]));
    let chart = std::fs::read_to_string(&svg).unwrap();
    assert!(chart.contains("makespan 2"), "{chart}");
    let shown = ok(&aerie(&[&"validate", &"--mtp", &d, &p, &plan]));
    assert!(shown.contains("valid: 1 step"), "{shown}");
}

#[test]
fn a_step_deeper_than_a_plan_file_holds_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let (d, p) = files(dir.path(), MAX_TERM_DEPTH + 1);
    let out = aerie(&[&"plan", &d, &p]);
    fails(
        &out,
        1,
        &[
            "aerie::htn::step_too_deep",
            "a step of `!emit` would nest lists more than 253 deep",
            "d.jshop:3:3",
        ],
    );
    assert!(out.stdout.is_empty());
}

/// `(down N)` recurses N levels before its one step: a decomposition tree N + 1 deep.
const RECURSION: &str = "(defdomain rec (
  (:method (down ?n) ((call > ?n 0)) ((down (call - ?n 1))) () ((!land r1)))
  (:operator (!land ?r) ((robot ?r)) () ((landed ?r)) 2)))";

#[test]
fn a_tree_deeper_than_the_json_reading_limit_reads_back() {
    // 5,000 levels (as nested objects: 10,000 JSON levels, past the 4,096 the readers take;
    // the tree is flat now); the plan is read back.
    let dir = tempfile::tempdir().unwrap();
    let d = write(dir.path(), "d.jshop", RECURSION);
    let p = write(
        dir.path(),
        "p.jshop",
        "(defproblem p rec ((robot r1)) ((down 5000)))",
    );
    let json = ok(&aerie(&[&"plan", &d, &p, &"--format", &"json", &"--tree"]));
    assert_eq!(
        json.matches("\"subtasks\"").count(),
        5001,
        "the whole tree is written"
    );
    let plan = write(dir.path(), "plan.json", json);
    let shown = ok(&aerie(&[&"validate", &"--no-tree", &d, &p, &plan]));
    assert!(shown.starts_with("plan 1: valid: 1 step"), "{shown}");
    let timed = ok(&aerie(&[
        &"plan",
        &"--mtp",
        &d,
        &p,
        &"--format",
        &"json",
        &"--rows",
        &"robot",
        &"--tree",
    ]));
    let timed = write(dir.path(), "timed.json", timed);
    let svg = dir.path().join("chart.svg");
    ok(&aerie(&[&"gantt", &timed, &"-o", &svg]));
    assert!(
        std::fs::read_to_string(&svg)
            .unwrap()
            .contains("makespan 2")
    );
}

#[test]
fn the_tree_text_stays_linear_when_arguments_grow_with_depth() {
    // Each level adds an item to its task's list: 3,000 levels would write 4.5 million items
    // (9 MB) in full; every line shows at most 240 bytes of arguments, and says so.
    let dir = tempfile::tempdir().unwrap();
    let d = write(
        dir.path(),
        "d.jshop",
        "(defdomain grow (
  (:method (grow ?n ?l) ((call > ?n 0)) ((grow (call - ?n 1) (x . ?l))) () ((!stop)))
  (:operator (!stop) () () ())))",
    );
    let p = write(
        dir.path(),
        "p.jshop",
        "(defproblem p grow () ((grow 3000 nil)))",
    );
    let plan = ok(&aerie(&[&"plan", &d, &p, &"--format", &"jshop2"]));
    let plan = write(dir.path(), "plan.txt", plan);
    for out in [
        ok(&aerie(&[&"validate", &d, &p, &plan])),
        ok(&aerie(&[&"plan", &d, &p, &"--tree"])),
    ] {
        assert!(out.len() < 1_500_000, "{} bytes", out.len());
        assert!(
            out.contains("tasks with arguments longer than 240 bytes shown cut short with …"),
            "{}",
            &out[out.len().saturating_sub(500)..]
        );
        assert!(out.contains("(grow 2999.0 (x))"), "short lines stay whole");
    }
}

/// The tree of plan `plan` of `aerie plan --format json --tree` output, each node as
/// `(task, args in full, subtasks)`, depth first: `{"term": T}` replaced by its entry and a
/// dotted list whose tail is a list by one list (README, Formats).
fn decoded(json: &str, plan: usize) -> Vec<(String, serde_json::Value, Vec<usize>)> {
    use serde_json::Value;
    fn full(v: &Value, terms: &[Value]) -> Value {
        match v {
            Value::Object(o) if o.len() == 1 && o.contains_key("term") => {
                terms[o["term"].as_u64().unwrap() as usize].clone()
            }
            Value::Object(o) if o.contains_key("list") => {
                let mut items: Vec<Value> = o["list"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| full(x, terms))
                    .collect();
                match full(&o["tail"], terms) {
                    Value::Array(rest) => {
                        items.extend(rest);
                        Value::Array(items)
                    }
                    tail => serde_json::json!({"list": items, "tail": tail}),
                }
            }
            Value::Array(items) => Value::Array(items.iter().map(|x| full(x, terms)).collect()),
            v => v.clone(),
        }
    }
    let v: Value = serde_json::from_str(json).unwrap();
    let tree = &v["plans"][plan]["tree"];
    let mut terms = Vec::new();
    for t in tree["terms"].as_array().unwrap() {
        // An entry refers only to earlier ones.
        let t = full(t, &terms);
        terms.push(t);
    }
    let index = |v: &Value| -> Vec<usize> {
        v.as_array()
            .map(|a| a.iter().map(|i| i.as_u64().unwrap() as usize).collect())
            .unwrap_or_default()
    };
    let nodes = tree["nodes"].as_array().unwrap();
    for (i, n) in nodes.iter().enumerate() {
        assert!(index(&n["subtasks"]).iter().all(|&c| c > i), "depth first");
    }
    nodes
        .iter()
        .map(|n| {
            let task = n["task"].as_str().unwrap().to_string();
            (task, full(&n["args"], &terms), index(&n["subtasks"]))
        })
        .collect()
}

#[test]
fn a_tree_with_long_arguments_is_written_linear_and_reads_back_whole() {
    // Each level's node repeated its arguments in full: a list growing by an item per level
    // (3,000 levels: 4.5 million items, 18 MB) and a list of 40 items passed on unchanged
    // (20,000 levels: 800,000 items, 7 MB).
    let dir = tempfile::tempdir().unwrap();
    let d = write(
        dir.path(),
        "d.jshop",
        "(defdomain grow (
  (:method (grow ?n ?l ?same) ((call > ?n 0)) ((grow (call - ?n 1) (x . ?l) ?same)) () ((!stop)))
  (:method (pass ?n ?same) ((call > ?n 0)) ((pass (call - ?n 1) ?same)) () ((!stop)))
  (:operator (!stop) () () ())))",
    );
    let items: Vec<String> = (0..40).map(|i| format!("item{i}")).collect();
    let same = serde_json::json!(items);
    // Written linear: 0.4 MB and 1.8 MB (about 90 bytes a node).
    let cases = [("grow", 3_000, 600_000), ("pass", 20_000, 2_500_000)];
    for (task, levels, bytes) in cases {
        let args = match task {
            "grow" => format!("{levels} nil ({})", items.join(" ")),
            _ => format!("{levels} ({})", items.join(" ")),
        };
        let p = write(
            dir.path(),
            "p.jshop",
            format!("(defproblem p grow () (({task} {args})))"),
        );
        let json = ok(&aerie(&[&"plan", &d, &p, &"--format", &"json", &"--tree"]));
        assert!(json.len() < bytes, "{task}: {} bytes", json.len());
        let nodes = decoded(&json, 0);
        assert_eq!(nodes.len(), levels + 2);
        for (k, (name, args, subtasks)) in nodes.iter().enumerate().take(levels + 1) {
            assert_eq!(name, task);
            let n = (levels - k) as f64;
            let want = match task {
                "grow" => serde_json::json!([n, vec!["x"; k], same]),
                _ => serde_json::json!([n, same]),
            };
            assert_eq!(args, &want, "{task}: level {k}");
            assert_eq!(subtasks, &[k + 1]);
        }
        assert_eq!(nodes[levels + 1].0, "!stop");
        // And Aerie reads its own file back.
        let plan = write(dir.path(), "plan.json", &json);
        let shown = ok(&aerie(&[&"validate", &"--no-tree", &d, &p, &plan]));
        assert!(shown.starts_with("plan 1: valid: 1 step"), "{shown}");
    }
}
