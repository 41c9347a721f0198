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
