//! `aerie plan` as a person runs it: on a terminal (a pseudo-terminal, rexpect), a search that
//! runs over a second shows a progress line, and Ctrl-C stops it: the plans found so far and the
//! statistics are printed, exit code 4. In a pipe there is no progress line.

use crate::repl::pty::on_terminal;
use rexpect::session::PtySession;
use std::process::Command;

/// `sh -c script` on a terminal.
fn shell(script: &str) -> PtySession {
    let mut cmd = Command::new("sh");
    cmd.args(["-c", script]);
    on_terminal(cmd, 30)
}

const DOMAIN: &str = "tests/fixtures/bad_input/long_search.jshop";
const PROBLEM: &str = "tests/fixtures/bad_input/long_search_problem.jshop";

#[test]
fn ctrl_c_stops_the_search_and_prints_what_it_found() {
    // The shell ignores SIGINT itself (its child sets its own handler) and reports the exit code.
    let script = format!(
        "trap '' INT; '{}' plan {DOMAIN} {PROBLEM} --time-limit 60; echo \"exit code $?\"",
        env!("CARGO_BIN_EXE_aerie")
    );
    let mut p = shell(&script);
    p.exp_string("searching: ")
        .expect("a progress line after a second");
    p.exp_string(" nodes, depth ").unwrap();
    p.send_control('c').unwrap();
    p.exp_string("stats: 0 plans, ")
        .expect("the statistics so far");
    p.exp_string("search stopped: interrupted (Ctrl-C) after ")
        .unwrap();
    p.exp_string("exit code 4").expect("the limit exit code");
}

/// The progress line of `aerie plan ARGS` on a terminal, as first drawn after a second.
fn progress_line(args: &[&str]) -> String {
    let mut p = shell(&format!(
        "'{}' plan {}",
        env!("CARGO_BIN_EXE_aerie"),
        args.join(" ")
    ));
    p.exp_string("searching: ")
        .expect("a progress line after a second");
    let (line, _) = p.exp_regex(r"\(Ctrl-C stops\)").expect("the whole line");
    p.send_control('c').unwrap();
    p.exp_eof().unwrap();
    line
}

#[test]
fn the_progress_line_counts_one_plan_in_the_singular() {
    // It spelt "plan{s}" by hand beside "{} nodes" (never "1 node"); both are counted now.
    let none = progress_line(&[DOMAIN, PROBLEM, "--time-limit", "20"]);
    assert!(none.contains(" nodes, depth "), "{none}");
    assert!(none.contains(", 0 plans found, "), "{none}");
    let (domain, problem) = (
        "tests/fixtures/bad_input/long_search_one_plan.jshop",
        "tests/fixtures/bad_input/long_search_one_plan_problem.jshop",
    );
    let line = progress_line(&[domain, problem, "--plans", "all", "--time-limit", "20"]);
    assert!(line.contains(", 1 plan found, "), "{line}");
}

#[test]
fn no_progress_line_in_a_pipe() {
    let out = assert_cmd::Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["plan", DOMAIN, PROBLEM, "--time-limit", "1.5"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(4));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("searching"), "{err}");
    assert!(
        err.contains("search stopped: the time limit reached after"),
        "{err}"
    );
}
