//! `aerie allocate --time-limit` and `aerie mission --allocation-time-limit` hold for the work
//! before the search too: the limit counts from the command's start (for `mission`, from its
//! allocation stage's), and a limit that runs out before any allocation exists ends the
//! command with the limit's exit code, naming the phase. (Not speed tests: the bounds on the
//! wall time are ten times what the work takes here, the margin for a loaded machine.)

use super::allocate::generated_scene;
use assert_cmd::Command;
use std::time::Instant;

fn aerie() -> Command {
    Command::cargo_bin("aerie").expect("the binary builds")
}

/// Runs `command` on one thread: its exit code, standard error (the message's lines, which the
/// rendering wraps, joined again) and wall time.
fn run(command: &mut Command) -> (Option<i32>, String, f64) {
    let clock = Instant::now();
    let out = command.env("RAYON_NUM_THREADS", "1").output().unwrap();
    let seconds = clock.elapsed().as_secs_f64();
    let said = String::from_utf8(out.stderr).unwrap();
    let said = said
        .lines()
        .map(|l| l.trim_start_matches([' ', '│', '×']).trim())
        .collect::<Vec<_>>()
        .join(" ");
    (out.status.code(), said, seconds)
}

#[test]
fn a_time_limit_that_runs_out_before_any_allocation_ends_allocate_with_exit_4() {
    // A 3,000-part stack on 100 UAVs: its assembly plan takes seconds, its replay about one,
    // and `--time-limit 0.2` counted neither (the command took 5 to 10 s and said it kept to
    // its limit). Both now stop at the limit, which counts from the command's start.
    let dir = tempfile::tempdir().unwrap();
    let scene = generated_scene(dir.path(), 3000, 100);
    let out = dir.path().join("allocation.json");
    let allocate = |limit: &str, extra: &[&std::ffi::OsStr]| {
        let mut command = aerie();
        command
            .args(["allocate", "--no-progress", "--time-limit", limit])
            .args(extra)
            .arg(&scene)
            .arg("-o")
            .arg(&out);
        run(&mut command)
    };
    let (code, said, seconds) = allocate("0.2", &[]);
    assert_eq!(code, Some(4), "{said}");
    assert!(
        said.contains("aerie::allocation::time_limit_in_setup"),
        "{said}"
    );
    assert!(
        said.contains("the time limit of 0.2 s ran out while planning the assembly, before any allocation existed"),
        "{said}"
    );
    assert!(seconds < 10.0, "stopped after {seconds:.1} s: {said}");
    assert!(!out.exists(), "nothing written");

    let plan = dir.path().join("plan.xml");
    let mut assemble = aerie();
    assemble.arg("assemble").arg(&scene).arg("-o").arg(&plan);
    let (code, said, _) = run(&mut assemble);
    assert_eq!(code, Some(0), "{said}");
    let with_plan = ["--assembly".as_ref(), plan.as_os_str()];
    let (code, said, seconds) = allocate("0.2", &with_plan);
    assert_eq!(code, Some(4), "{said}");
    assert!(
        said.contains("the time limit of 0.2 s ran out while replaying the assembly plan, before any allocation existed"),
        "{said}"
    );
    assert!(seconds < 10.0, "stopped after {seconds:.1} s: {said}");
    assert!(!out.exists(), "nothing written");

    // A limit of 0 asks for the first allocation built, whatever the setup takes (of the
    // travel + balance objective here: the makespan objective's plans its result, seconds).
    let travel_balance = [
        with_plan[0],
        with_plan[1],
        "--objective".as_ref(),
        "travel-balance".as_ref(),
    ];
    let (code, said, _) = allocate("0", &travel_balance);
    assert_eq!(code, Some(0), "{said}");
    assert!(out.exists());
}

#[test]
fn mission_counts_its_allocation_time_limit_from_the_allocation_stage() {
    // The assembly stage has the scene's own limit; the allocation's starts after it, and its
    // model comes first: a microsecond is over by then.
    let dir = tempfile::tempdir().unwrap();
    let mut mission = aerie();
    mission
        .args([
            "mission",
            "--no-progress",
            "--allocation-time-limit",
            "0.000001",
        ])
        .arg("--out")
        .arg(dir.path());
    let (code, said, _) = run(&mut mission);
    assert_eq!(code, Some(4), "{said}");
    assert!(
        said.contains("the time limit of 0.000001 s ran out while building the allocation's model"),
        "{said}"
    );
    assert!(
        said.contains("allocation stage"),
        "the help says where it counts from: {said}"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing written"
    );
}
