//! `aerie plan` under hostile searches (issue 16), each run under a 4 GB address-space limit
//! (`ulimit -v`) and a time-out: a hang or a runaway allocation fails as such; each case ends
//! with its message and exit code 4 (`Exit::Limit`).

use super::run::{Arg, MEMORY_KIB, aerie, fails, under, write};
use std::io::{BufRead, BufReader};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

/// `aerie plan DOMAIN PROBLEM EXTRA...` (the files written into a fresh folder) under the
/// limits of [`super::run::aerie`].
fn plan(domain: &str, problem: &str, extra: &[&str]) -> Output {
    let dir = tempfile::tempdir().unwrap();
    let (d, p) = (
        write(dir.path(), "d.jshop", domain),
        write(dir.path(), "p.jshop", problem),
    );
    let mut args: Vec<Arg> = vec![&"plan", &d, &p];
    args.extend(extra.iter().map(|a| a as Arg));
    aerie(&args)
}

/// Asserts exit code 4 (`Exit::Limit`) and that stderr has every needle and no panic.
#[track_caller]
fn stopped(out: &Output, needles: &[&str]) {
    fails(out, 4, needles);
}

#[test]
fn time_limit_inside_one_nodes_precondition() {
    let facts: String = (0..3000).map(|i| format!("(p {i}) ")).collect();
    let t = Instant::now();
    let out = plan(
        "(defdomain d ((:operator (!never) ((p ?a) (p ?b) (p ?c) (p ?d) (q ?a)) () ())))",
        &format!("(defproblem p d ({facts}) ((!never)))"),
        &["--time-limit", "0.5"],
    );
    stopped(&out, &["search stopped: the time limit reached"]);
    assert!(t.elapsed() < Duration::from_secs(60));
}

#[test]
fn endless_recursion_ends_at_the_memory_limit() {
    let out = plan(
        "(defdomain d ((:operator (!s ?x) () () ())
           (:method (loop ?n) () ((!s ?n) (loop (call + ?n 1))))))",
        "(defproblem p d () ((loop 0)))",
        &["--max-memory", "200"],
    );
    stopped(
        &out,
        &["search stopped: the memory limit (200 MiB of memory) reached"],
    );
}

#[test]
fn a_memory_limit_of_zero_stops_at_once_as_every_limit_of_zero() {
    // A one-node search ends long before its memory would first be measured; a budget of 0
    // is still a limit (as `--max-nodes 0` and `--time-limit 0`), not a search that finishes.
    for limit in [
        ["--max-memory", "0"],
        ["--max-nodes", "0"],
        ["--time-limit", "0"],
    ] {
        let out = plan(
            "(defdomain d ((:operator (!s) () () ())))",
            "(defproblem p d () ((!s)))",
            &limit,
        );
        stopped(&out, &["search stopped: the", "after 0 nodes"]);
        assert!(out.stdout.is_empty(), "{limit:?}");
    }
    let out = plan(
        "(defdomain d ((:operator (!s) () () ())))",
        "(defproblem p d () ((!s)))",
        &["--max-memory", "0"],
    );
    stopped(
        &out,
        &["search stopped: the memory limit (0 MiB of memory) reached after 0 nodes"],
    );
}

#[test]
fn the_default_memory_budget_respects_the_address_space_limit() {
    let dir = tempfile::tempdir().unwrap();
    let d = write(
        dir.path(),
        "d.jshop",
        "(defdomain d ((:operator (!s ?x) () () ())
           (:method (loop ?n) () ((!s ?n) (loop (call + ?n 1))))))",
    );
    let p = write(dir.path(), "p.jshop", "(defproblem p d () ((loop 0)))");
    // 2 GB: the default budget is then 7/8 of it, below the machine's memory.
    let out = assert_cmd::Command::from_std(under(2 * 1024 * 1024, &[&"plan", &d, &p]))
        .timeout(Duration::from_secs(120))
        .output()
        .unwrap();
    stopped(
        &out,
        &[
            "the memory limit",
            "of address space, 7/8 of the process's limit",
        ],
    );
}

#[test]
fn plans_all_streams_plans_and_stops_on_a_closed_pipe() {
    // 2^30 plans: printed as they are found, never kept.
    let dir = tempfile::tempdir().unwrap();
    let tasks: String = (0..30).map(|i| format!("(one {i}) ")).collect();
    let d = write(
        dir.path(),
        "d.jshop",
        "(defdomain d ((:operator (!x ?i) () () ()) (:operator (!y ?i) () () ())
           (:method (one ?i) () ((!x ?i))) (:method (one ?i) () ((!y ?i)))))",
    );
    let p = write(
        dir.path(),
        "p.jshop",
        format!("(defproblem p d () ({tasks}))"),
    );
    let mut child = under(MEMORY_KIB, &[&"plan", &d, &p, &"--plans", &"all"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let third = lines
        .by_ref()
        .map(|l| l.unwrap())
        .find(|l| l.starts_with("plan 3:"));
    assert_eq!(third.as_deref(), Some("plan 3: cost 30.0, 30 steps"));
    drop(lines);
    let t = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.code().is_some(), "{status:?}");
            break;
        }
        assert!(
            t.elapsed() < Duration::from_secs(30),
            "still planning after a closed pipe"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut stderr).unwrap();
    assert!(!stderr.contains("panicked"), "{stderr}");
}
