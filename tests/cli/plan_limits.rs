//! `aerie plan` under hostile searches (issue 16), each run under a 4 GB address-space limit
//! (`ulimit -v`) and a time-out: a hang or a runaway allocation fails as such; each case ends
//! with its message and exit code 4 (`Exit::Limit`).

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The address-space limit of every run, in KiB (4 GB).
const MEMORY_KIB: u64 = 4 * 1024 * 1024;

fn command(kib: u64, args: &[&dyn AsRef<std::ffi::OsStr>]) -> Command {
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(assert_cmd::cargo::cargo_bin("aerie"))
        .args(args.iter().map(|a| a.as_ref()));
    cmd
}

/// `aerie plan DOMAIN PROBLEM EXTRA...` under `kib` of address space, stopped after 120 s.
fn plan_under(kib: u64, dir: &Path, domain: &str, problem: &str, extra: &[&str]) -> Output {
    let (d, p) = (
        write(dir, "d.jshop", domain),
        write(dir, "p.jshop", problem),
    );
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![&"plan", &d, &p];
    args.extend(extra.iter().map(|a| a as &dyn AsRef<std::ffi::OsStr>));
    let out = assert_cmd::Command::from_std(command(kib, &args))
        .timeout(Duration::from_secs(120))
        .output()
        .unwrap();
    assert!(out.status.code().is_some(), "killed: {out:?}");
    out
}

fn plan(domain: &str, problem: &str, extra: &[&str]) -> Output {
    let dir = tempfile::tempdir().unwrap();
    plan_under(MEMORY_KIB, dir.path(), domain, problem, extra)
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Asserts exit code 4 and that stderr has every needle and no panic; returns stderr.
#[track_caller]
fn stopped(out: &Output, needles: &[&str]) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(4), "stderr: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "`{n}` not in stderr:\n{stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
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
fn the_default_memory_budget_respects_the_address_space_limit() {
    let dir = tempfile::tempdir().unwrap();
    let out = plan_under(
        2 * 1024 * 1024,
        dir.path(),
        "(defdomain d ((:operator (!s ?x) () () ())
           (:method (loop ?n) () ((!s ?n) (loop (call + ?n 1))))))",
        "(defproblem p d () ((loop 0)))",
        &[],
    );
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
        &format!("(defproblem p d () ({tasks}))"),
    );
    let mut child = command(MEMORY_KIB, &[&"plan", &d, &p, &"--plans", &"all"])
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
