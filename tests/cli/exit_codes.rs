//! The exit-code table of the README ("Exit codes"), one test per row: every subcommand the row
//! names returns that code in the situation it names.

use super::run::{self, ROOT, write};
use std::path::Path;

const DOMAIN: &str = "domains/delivery.jshop";
const PROBLEM: &str = "problems/delivery.jshop";
const BASIC: &str = "(defdomain basic (
  (:operator (!pickup ?a) () () ((have ?a)))
  (:operator (!drop ?a) ((have ?a)) ((have ?a)) ())
  (:method (swap ?x ?y)
    ((have ?x) (not (have ?y))) ((!drop ?x) (!pickup ?y))
    ((have ?y) (not (have ?x))) ((!drop ?y) (!pickup ?x)))))";
const SWAP: &str = "(defproblem problem basic ((have banjo)) ((swap banjo kiwi)))";
const NO_PLAN: &str = "(defproblem problem basic ((have banjo)) ((swap kiwi mango)))";

/// `aerie ARGS...` run as [`run::aerie`] runs it (from the crate root, under its memory limit
/// and time-out); asserts its exit code and returns its stdout.
#[track_caller]
fn exits(code: i32, args: &[run::Arg]) -> Vec<u8> {
    let out = run::aerie(args);
    let shown: Vec<String> = args
        .iter()
        .map(|a| a.as_ref().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        out.status.code(),
        Some(code),
        "aerie {}\n{}",
        shown.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

const KEYSTONE: &str = "tests/fixtures/scenes/keystone_arch.toml";
const TOWER30: &str = "problems/tower30/scene.toml";

/// The parts of `scene` (a scene without site or fleet) with the site, fleet and durations of
/// tower30: a mission.
fn with_mission(scene: &str) -> String {
    let tower = std::fs::read_to_string(Path::new(ROOT).join(TOWER30)).unwrap();
    let head = &tower[..tower.find("[[part]]").unwrap()];
    let parts = &scene[scene.find("[[part]]").unwrap()..];
    format!("{head}{parts}")
}

#[test]
fn row_0_done() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (domain, swap) = (write(d, "d.jshop", BASIC), write(d, "p.jshop", SWAP));
    exits(0, &[&"check", &domain, &swap]);
    exits(0, &[&"fmt", &domain]);
    let plan = exits(0, &[&"plan", &domain, &swap, &"--format", &"jshop2"]);
    let plan = write(d, "plan.txt", plan);
    exits(0, &[&"validate", &domain, &swap, &plan]);
    exits(0, &[&"mtp", &DOMAIN, &"-o", &d.join("timed.jshop")]);
    let json = exits(
        0,
        &[
            &"plan",
            &DOMAIN,
            &PROBLEM,
            &"--mtp",
            &"--rows",
            &"truck",
            &"--format",
            &"json",
        ],
    );
    let json = write(d, "plans.json", json);
    exits(0, &[&"gantt", &json, &"-o", &d.join("chart.svg")]);
    exits(0, &[&"assemble", &"-o", &d.join("plan.xml")]);
    exits(
        0,
        &[
            &"allocate",
            &"--assembly",
            &d.join("plan.xml"),
            &"--no-progress",
        ],
    );
    exits(0, &[&"mission", &"--out", &d.join("mission"), &"--quiet"]);
    exits(0, &[&"report", &d.join("mission"), &"--quiet"]);
    exits(0, &[&"repl", &"--batch", &write(d, "ok.repl", ":help\n")]);
    exits(0, &[&"--help"]);
    exits(0, &[&"plan", &"--help"]);
}

#[test]
fn row_1_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let missing = d.join("missing");
    let domain = write(d, "d.jshop", BASIC);
    let broken = write(
        d,
        "broken.jshop",
        "(defdomain broken ((:operator (!a) () ()",
    );
    exits(1, &[&"check", &broken]);
    exits(1, &[&"fmt", &broken]);
    exits(1, &[&"plan", &broken, &missing]);
    exits(1, &[&"plan", &domain, &missing]);
    exits(1, &[&"validate", &domain, &missing, &missing]);
    exits(1, &[&"mtp", &missing, &"-o", &d.join("out.jshop")]);
    exits(1, &[&"gantt", &missing, &"-o", &d.join("chart.svg")]);
    exits(1, &[&"assemble", &missing]);
    exits(1, &[&"allocate", &missing, &"--no-progress"]);
    exits(1, &[&"mission", &missing]);
    exits(1, &[&"report", &missing]);
    exits(
        1,
        &[&"repl", &"--batch", &write(d, "bad.repl", ":nonsense\n")],
    );
    exits(1, &[&"repl", &"--batch", &missing]);
}

#[test]
fn row_2_usage() {
    for sub in [
        "check", "fmt", "plan", "validate", "mtp", "gantt", "assemble", "allocate", "mission",
        "report", "repl",
    ] {
        exits(2, &[&sub, &"--no-such-option"]);
    }
    exits(2, &[&"no-such-subcommand"]);
    exits(2, &[&"plan", &DOMAIN, &PROBLEM, &"--plans", &"0"]);
    exits(2, &[&"mission", &"--plan-time-limit=-1"]);
    // options that contradict each other
    exits(
        2,
        &[&"plan", &DOMAIN, &PROBLEM, &"--optimal", &"--plans", &"2"],
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    exits(
        2,
        &[
            &"allocate",
            &"--domain-order",
            &"--objective",
            &"travel-balance",
        ],
    );
    exits(
        2,
        &[
            &"mission",
            &"--domain-order",
            &"--objective",
            &"travel-balance",
            &"--out",
            &out,
        ],
    );
    assert!(!out.exists());
}

#[test]
fn row_3_no_result() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let domain = write(d, "d.jshop", BASIC);
    let (swap, none) = (write(d, "p.jshop", SWAP), write(d, "none.jshop", NO_PLAN));
    exits(3, &[&"plan", &domain, &none]);
    exits(3, &[&"plan", &domain, &none, &"--format", &"json"]);
    let wrong = write(d, "plan.txt", "(!drop kiwi)\n(!pickup banjo)\n");
    exits(3, &[&"validate", &domain, &swap, &wrong]);
    exits(
        3,
        &[&"assemble", &"tests/fixtures/scenes/keystone_arch.toml"],
    );
    // the same arch as a mission: its assembly planner finds no sequence
    let arch = std::fs::read_to_string(Path::new(ROOT).join(KEYSTONE)).unwrap();
    let arch = write(d, "arch.toml", with_mission(&arch));
    exits(3, &[&"mission", &arch, &"--out", &d.join("arch")]);
    // a fleet of one UAV, and parts heavier than its payload
    exits(3, &[&"allocate", &"--uavs", &"1", &"--no-progress"]);
    exits(3, &[&"mission", &"--uavs", &"1", &"--out", &d.join("one")]);
    let weak = write(
        d,
        "weak.toml",
        aerie::scene::ARCAS11.replace("payload = 0.6", "payload = 0.3"),
    );
    exits(3, &[&"mission", &weak, &"--out", &d.join("out")]);
    exits(3, &[&"allocate", &weak, &"--no-progress"]);
}

#[test]
fn row_4_limit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    exits(4, &[&"plan", &DOMAIN, &PROBLEM, &"--max-nodes", &"3"]);
    let text = std::fs::read_to_string(Path::new(ROOT).join(TOWER30)).unwrap();
    let limited = write(
        d,
        "scene.toml",
        format!("{text}\n[planner]\nmax_checks = 1\n"),
    );
    exits(4, &[&"assemble", &limited]);
    // the same limit stops the assembly planner of a mission
    exits(4, &[&"mission", &limited, &"--out", &d.join("limited")]);
    let out = d.join("out");
    exits(4, &[&"mission", &"--max-nodes", &"20", &"--out", &out]);
    // a limit of 0 is a limit, not "none": the search stops at once
    exits(4, &[&"plan", &DOMAIN, &PROBLEM, &"--max-nodes", &"0"]);
    exits(4, &[&"plan", &DOMAIN, &PROBLEM, &"--time-limit", &"0"]);
    exits(
        4,
        &[&"mission", &"--max-nodes", &"0", &"--out", &d.join("zero")],
    );
    let out = d.join("zero-time");
    exits(4, &[&"mission", &"--plan-time-limit", &"0", &"--out", &out]);
    // an allocation's limit counts its setup too: run out before any allocation exists
    exits(
        4,
        &[&"allocate", &"--no-progress", &"--time-limit", &"0.000001"],
    );
    let out = d.join("tiny-allocation");
    exits(
        4,
        &[
            &"mission",
            &"--allocation-time-limit",
            &"0.000001",
            &"--out",
            &out,
        ],
    );
}
