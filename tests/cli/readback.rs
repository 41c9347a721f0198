//! Aerie reads back every plan it writes (issue 16): a step argument nested as deep as the
//! planner lets it (`aerie::syntax::MAX_TERM_DEPTH` lists) is accepted by `aerie validate` in
//! JSHOP2 text and in JSON, and by `aerie gantt`; one level deeper, `aerie plan` refuses to
//! write the step (`aerie::htn::step_too_deep`) rather than a plan no reader takes.

use crate::run::{aerie, fails, write};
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
        assert!(shown.starts_with("plan 1: valid: 1 steps"), "{shown}");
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
    assert!(shown.contains("valid: 1 steps"), "{shown}");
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
    // 5,000 levels: two JSON levels each, 10,000 in all, past the 4,096 the readers take; the
    // tree is not read back (no reader uses it), the plan is.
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
    assert!(shown.starts_with("plan 1: valid: 1 steps"), "{shown}");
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
