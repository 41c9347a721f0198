//! `aerie plan` as a person runs it: on a terminal (a pseudo-terminal, rexpect), Ctrl-C stops a
//! long search: the plans found so far and the statistics are printed, exit code 4.

use rexpect::session::spawn_command;

const DOMAIN: &str = "tests/fixtures/bad_input/long_search.jshop";
const PROBLEM: &str = "tests/fixtures/bad_input/long_search_problem.jshop";

#[test]
fn ctrl_c_stops_the_search_and_prints_what_it_found() {
    // The shell ignores SIGINT itself (its child sets its own handler) and reports the exit code.
    let script = format!(
        "trap '' INT; '{}' plan {DOMAIN} {PROBLEM} --time-limit 60; echo \"exit code $?\"",
        env!("CARGO_BIN_EXE_aerie")
    );
    let mut cmd = std::process::Command::new("sh");
    cmd.args(["-c", &script])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("TERM", "xterm");
    let mut p = spawn_command(cmd, Some(30_000)).expect("spawn in a pty");
    std::thread::sleep(std::time::Duration::from_millis(1500));
    p.send_control('c').unwrap();
    p.exp_string("stats: 0 plans, ")
        .expect("the statistics so far");
    p.exp_string("search stopped: interrupted (Ctrl-C) after ")
        .unwrap();
    p.exp_string("exit code 4").expect("the limit exit code");
}
