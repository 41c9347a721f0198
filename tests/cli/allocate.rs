//! `aerie allocate` through the real binary.

use assert_cmd::Command;
use predicates::prelude::*;

fn aerie() -> Command {
    Command::cargo_bin("aerie").expect("the binary builds")
}

/// What `command` writes on standard output and on standard error; it must succeed.
fn succeeded(command: &mut Command) -> (String, String) {
    let out = command.assert().success().get_output().clone();
    let text = |bytes: Vec<u8>| String::from_utf8(bytes).unwrap();
    (text(out.stdout), text(out.stderr))
}

/// The standard output of `aerie ARGS`, which succeeds and says `said` on standard error.
fn output_saying(args: &[&str], said: &str) -> String {
    let (out, err) = succeeded(aerie().args(args));
    assert!(err.contains(said), "{said:?} in {err}");
    out
}

#[test]
fn allocate_without_a_scene_allocates_the_embedded_arcas11_for_the_least_makespan() {
    let args = ["allocate", "--seed", "3", "--allocation-steps", "3000"];
    let text = output_saying(&args, "arcas11: 11 parts, 14 tasks, 4 UAVs;");
    assert!(text.contains("\"name\": \"makespan\""), "{text}");
    assert!(text.contains("\"step_limit\": 3000"), "{text}");
    let again = aerie().args(args).output().unwrap();
    assert_eq!(again.stdout, text.as_bytes(), "same seed, same bytes");
}

#[test]
fn a_makespan_equal_to_its_bound_has_a_gap_of_zero_not_minus_zero() {
    // arcas11 with 16 UAVs: the best mission is as long as the dependency chain, which the
    // bound summed in another order: one ulp above the makespan, printed `gap -0.0%`.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.json");
    let o = aerie()
        .args(["allocate", "--uavs", "16", "--no-progress", "-o"])
        .arg(&out)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{said}");
    assert!(said.contains("makespan 132.5 s"), "{said}");
    assert!(said.contains("bound 132.5 s, gap 0.0%"), "{said}");
    assert!(!said.contains("-0.0"), "{said}");
}

#[test]
fn allocate_reads_an_assembly_plan_and_writes_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let (plan, out) = (
        dir.path().join("plan.xml"),
        dir.path().join("allocation.json"),
    );
    aerie()
        .args(["assemble", "-o"])
        .arg(&plan)
        .assert()
        .success();
    let scene = format!("{}/problems/arcas11/scene.toml", env!("CARGO_MANIFEST_DIR"));
    aerie()
        .args([
            "allocate",
            &scene,
            "--no-progress",
            "--steps",
            "500",
            "--assembly",
        ])
        .arg(&plan)
        .arg("-o")
        .arg(&out)
        .assert()
        .success()
        .stdout("")
        .stderr(predicate::str::contains("500 steps, stopped by step limit"));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("\"stopped_by\": \"step_limit\""));
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        2,
        "no temporary file left"
    );
}

#[test]
fn allocate_flies_the_fleet_size_asked_for() {
    let scene = format!("{}/problems/wall32/scene.toml", env!("CARGO_MANIFEST_DIR"));
    let text = output_saying(
        &["allocate", &scene, "--uavs", "6", "--steps", "2000"],
        "wall32: 32 parts, 32 tasks, 6 UAVs;",
    );
    assert!(text.contains("\"uav\": \"uav6\""), "{text}");
}

#[test]
fn allocate_never_writes_over_its_input() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("plan.xml");
    aerie()
        .args(["assemble", "-o"])
        .arg(&plan)
        .assert()
        .success();
    let before = std::fs::read(&plan).unwrap();
    aerie()
        .args(["allocate", "--assembly"])
        .arg(&plan)
        .arg("-o")
        .arg(&plan)
        .assert()
        .failure()
        .stderr(predicate::str::contains("aerie::output::overwrites_input"));
    assert_eq!(std::fs::read(&plan).unwrap(), before);
}

#[test]
fn allocate_reports_bad_settings_and_plans() {
    // a setting out of range is a bad command line (the library's own check,
    // `aerie::allocation::setting`, is tests/allocation's)
    aerie()
        .args(["allocate", "--history", "0"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "`0` is not a history length: 1 to 16777216 steps",
        ));
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("plan.xml");
    std::fs::write(
        &plan,
        "<plans><assemblyPlan>\n<oops/></assemblyPlan></plans>",
    )
    .unwrap();
    aerie()
        .args(["allocate", "--assembly"])
        .arg(&plan)
        .assert()
        .failure()
        .stderr(predicate::str::contains("plan.xml:2:1: unexpected <oops>"));
}

#[test]
fn allocate_replays_an_assembly_plan_edited_by_hand() {
    // arcas11's plan with the precondition of Box011 (it rests on Box002) deleted by hand was
    // allocated as it was; it is now replayed in the physics first, as `assemble --check`.
    let plan = format!(
        "{}/tests/fixtures/bad_input/edited_plan.xml",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = aerie()
        .args(["allocate", "--no-progress", "--assembly", &plan])
        .assert()
        .code(1)
        .stdout("")
        .get_output()
        .stderr
        .clone();
    super::run::says(
        &String::from_utf8_lossy(&out),
        &[
            "aerie::allocation::plan_does_not_stand",
            "edited_plan.xml: not an assembly plan of this scene: replayed, with Box011 \
             assembled, Box011 moved",
        ],
    );
}

#[test]
fn allocate_refuses_a_plan_that_brings_a_part_in_through_another() {
    // The crate's precondition of the beam deleted by hand, the crate moved last: every prefix
    // stands, and the physics alone accepted it (`tests/assembly/replay.rs` has the plans).
    let fixture = |path: &str| format!("{}/tests/fixtures/{path}", env!("CARGO_MANIFEST_DIR"));
    let allocate = |plan: &str| {
        aerie()
            .args(["allocate", "--no-progress", "--objective", "travel-balance"])
            .arg(fixture("scenes/beam_over_crate.toml"))
            .arg("--assembly")
            .arg(fixture(plan))
            .output()
            .unwrap()
    };
    let out = allocate("bad_input/beam_over_crate_blocked.xml");
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    assert!(out.stdout.is_empty());
    super::run::says(
        &String::from_utf8_lossy(&out.stderr),
        &[
            "aerie::assembly::replay_blocked",
            "replay: step 4 brings Crate in from above, through Beam, which the plan may place \
             before it",
            "give Beam the precondition Crate",
        ],
    );
    let good = allocate("scenes/beam_over_crate_reordered.xml");
    assert!(good.status.success(), "{good:?}");
}

#[test]
fn allocate_keeps_to_its_time_limit_with_fewer_threads_than_runs() {
    // The makespan objective's four runs each had the whole `--time-limit` from their own
    // start: queued on two threads they took twice the limit (on one, four times). One limit
    // now holds for all of them (and for the command's setup). (Not a speed test: the limit is
    // the search's wall clock.)
    let (_, said) = succeeded(
        aerie()
            .args([
                "allocate",
                "--no-progress",
                "--time-limit",
                "1",
                "--steps",
                "100000000",
            ])
            .args(["--unimproved", "100000000"])
            .env("RAYON_NUM_THREADS", "1"),
    );
    let seconds: f64 = said
        .split("stopped by time limit; ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no time in {said}"));
    assert!(
        seconds < 2.0,
        "searched {seconds} s for a limit of 1 s: {said}"
    );
}

/// A generated stack of `parts` boxes with generated locations and a fleet of `uavs` alike
/// UAVs with arcas11's durations, written into `dir`.
pub(super) fn generated_scene(
    dir: &std::path::Path,
    parts: usize,
    uavs: usize,
) -> std::path::PathBuf {
    let mut text = aerie::assembly::generate::random_stack(1, parts);
    text.push_str(&format!(
        "\n[site]\n\n[fleet]\ncount = {uavs}\npayload = 4.0\nspeed = 1.0\nbattery = 1e6\n\n\
         [durations]\ntake_off = 5.0\npick = 8.0\nassembly = 10.0\nlanding = 5.0\n\
         cooperative_pick = 12.0\ncooperative_assembly = 15.0\nbattery_swap = 30.0\n"
    ));
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn allocate_exact_keeps_its_start_and_its_search_within_one_time_limit() {
    // The exact mode's travel + balance start ran outside `--time-limit`, and its branch and
    // bound read the clock every 1024 nodes: a node of this 120-part, 12-UAV stack bounds
    // hundreds of children, and `--time-limit 0.5` ran 40 s. The clock is now read before every
    // child's bound, one limit holds for both phases, and the summary says which one it
    // stopped. (Not a speed test: the limit is the command's own wall clock, its margin wide;
    // 1.5 s, as the limit counts the command's setup too: the assembly plan, some 0.2 s.)
    let dir = tempfile::tempdir().unwrap();
    let scene = generated_scene(dir.path(), 120, 12);
    let run = |limit: &str| {
        let mut command = aerie();
        command
            .args([
                "allocate",
                "--no-progress",
                "--exact",
                "--time-limit",
                limit,
            ])
            .args(["--steps", "100"])
            .arg(&scene)
            .arg("-o")
            .arg(dir.path().join("allocation.json"))
            .env("RAYON_NUM_THREADS", "1");
        succeeded(&mut command).1
    };
    // A start of 100 steps (milliseconds), then the branch and bound up to the limit.
    let said = run("1.5");
    assert!(
        said.contains("proof not finished, stopped by the time limit, in the branch and bound"),
        "{said}"
    );
    let seconds: f64 = said
        .rsplit(", ")
        .next()
        .and_then(|s| s.trim_end().strip_suffix(" s"))
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no time in {said}"));
    assert!(
        seconds < 3.0,
        "the exact mode ran {seconds} s for a limit of 1.5 s: {said}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("allocation.json")).unwrap())
            .unwrap();
    assert_eq!(json["exact"]["stopped_by"], "time_limit", "{json}");
    assert_eq!(json["exact"]["settings"]["time_limit"], 1.5, "{json}");
    // No time at all: the start stops at its first allocation, the search before its first.
    let said = run("0");
    assert!(
        said.contains("stopped by the time limit, in the travel + balance start"),
        "{said}"
    );
}

/// `aerie allocate` in a pseudo-terminal, long enough for the progress bar to be drawn.
fn in_a_terminal(extra: &[&str]) -> String {
    let scene = format!("{}/problems/wall32/scene.toml", env!("CARGO_MANIFEST_DIR"));
    let out = tempfile::tempdir().unwrap();
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_aerie"));
    cmd.args([
        "allocate",
        &scene,
        "--objective",
        "travel-balance",
        "--steps",
        "1000000",
        "--unimproved",
        "1000000",
    ])
    .args(extra)
    .arg("-o")
    .arg(out.path().join("allocation.json"));
    let mut p = crate::repl::pty::on_terminal(cmd, 60);
    p.exp_eof().expect("the command ends")
}

#[test]
fn allocate_shows_a_progress_bar_on_a_terminal_unless_told_not_to() {
    let shown = in_a_terminal(&[]);
    assert!(shown.contains("steps best travel"), "{shown}");
    assert!(
        shown.contains("1000000 steps, stopped by step limit"),
        "{shown}"
    );
    let hidden = in_a_terminal(&["--no-progress"]);
    assert!(!hidden.contains("steps best travel"), "{hidden}");
    assert!(
        hidden.contains("1000000 steps, stopped by step limit"),
        "{hidden}"
    );
}

/// The allocation.json of `aerie allocate ARGS`, and what it printed on standard error.
fn allocated(args: &[&str]) -> (serde_json::Value, String) {
    let (out, err) = succeeded(aerie().arg("allocate").args(args));
    (serde_json::from_str(&out).unwrap(), err)
}

#[test]
fn allocate_exact_proves_the_optimum_and_records_it() {
    let (json, said) = allocated(&["--exact", "--uavs", "3"]);
    assert_eq!(json["objective"]["name"], "makespan");
    let exact = &json["exact"];
    assert_eq!(exact["proven"], true, "{json}");
    let makespan = exact["makespan"].as_f64().unwrap();
    assert!((makespan - 221.799).abs() < 1e-3, "{makespan}");
    assert_eq!(exact["bound"], exact["makespan"]);
    assert_eq!(json["score"]["cost"], exact["makespan"]);
    assert!(json["order"].is_array());
    assert!(
        said.contains("exact: proven optimal, makespan 221.8 s"),
        "{said}"
    );
    // a limit too short for the proof (of 8 UAVs; the limit counts the setup too, some 0.1 s):
    // the best allocation found and a bound below it
    let (json, said) = allocated(&["--exact", "--uavs", "8", "--allocation-time-limit", "1"]);
    let exact = &json["exact"];
    assert_eq!(exact["proven"], false, "{json}");
    let (best, bound) = (exact["makespan"].as_f64().unwrap(), exact["bound"].as_f64());
    assert!(
        bound.unwrap() < best && bound >= exact["root_bound"].as_f64(),
        "{json}"
    );
    assert!(
        said.contains("proof not finished, stopped by the time limit, in the"),
        "{said}"
    );
}

#[test]
fn allocate_objective_makespan_searches_the_timing_model_and_the_planner_confirms() {
    let args = ["--objective", "makespan", "--steps", "3000"];
    let (json, said) = allocated(&args);
    assert_eq!(json["objective"]["name"], "makespan");
    assert!(json["score"]["cost"].as_f64().unwrap() >= 181.353, "{json}");
    let search = &json["search"];
    assert_eq!(search["runs"], 4, "{json}");
    assert_eq!(search["steps"], 3000, "{json}");
    assert_eq!(search["evaluations"], 3001, "{json}");
    assert_eq!(search["settings"]["orders"], true);
    assert_eq!(search["settings"]["history"], 20000);
    for key in [
        "searched on the timing model, confirmed by the planner",
        "travel + balance's allocation: 277.9 s), bound 175.5 s",
    ] {
        assert!(said.contains(key), "{key} in {said}");
    }
    let (json, _) = allocated(&[
        "--objective",
        "makespan",
        "--domain-order",
        "--steps",
        "300",
    ]);
    assert_eq!(json["search"]["settings"]["orders"], false);
    assert_eq!(json["order"], serde_json::Value::Null);
    aerie()
        .args([
            "allocate",
            "--objective",
            "travel-balance",
            "--domain-order",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("aerie::usage::domain_order"));
}

#[test]
fn allocate_exact_says_when_no_mission_can_be_flown() {
    let dir = tempfile::tempdir().unwrap();
    let scene = format!("{}/problems/arcas11/scene.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(scene).unwrap();
    let path = dir.path().join("scene.toml");
    // Two UAVs, the second slow: each trip fits a battery at the first's speed (so the check
    // before planning, `mission::check_reach`, passes), but a heavy part carried by the pair
    // flies at the second's, and that trip does not.
    let slow = text.replace("battery = 1200.0", "battery = 80.0").replace(
        "name = \"uav2\"\nhome = 24\npayload = 0.6\nspeed = 1.0",
        "name = \"uav2\"\nhome = 24\npayload = 0.6\nspeed = 0.25",
    );
    assert!(slow.contains("speed = 0.25"));
    std::fs::write(&path, slow).unwrap();
    aerie()
        .args(["allocate", "--exact", "--uavs", "2"])
        .arg(&path)
        .assert()
        .failure()
        .stderr(predicate::str::contains("aerie::allocation::no_mission"));
}

#[test]
fn the_makespan_bound_has_a_quarter_of_the_time_limit_and_says_when_it_was_cut() {
    // The makespan's lower bound ran after the allocation in O(UAVs x parts^2), with no limit:
    // on this 7,000-part stack with 100 UAVs, some 20 s past `--time-limit 1`. It is now
    // near-linear in the parts and has a quarter of the limit before the search: complete,
    // or cut short and said so, in the summary and in allocation.json. (Not a speed test. The
    // limit counts the command's setup too, this stack's assembly planning some 10 s: 30 s, and
    // a short search, so that the bound is reached; the bound on the wall time is ten times
    // what the command takes on a quiet machine.)
    let dir = tempfile::tempdir().unwrap();
    let scene = generated_scene(dir.path(), 7000, 100);
    let out = dir.path().join("allocation.json");
    let read =
        || -> serde_json::Value { serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap() };
    let clock = std::time::Instant::now();
    let (_, said) = succeeded(
        aerie()
            .args(["allocate", "--no-progress", "--time-limit", "30"])
            .args(["--steps", "1000", "--unimproved", "1000"])
            .arg(&scene)
            .arg("-o")
            .arg(&out)
            .env("RAYON_NUM_THREADS", "1"),
    );
    let seconds = clock.elapsed().as_secs_f64();
    assert!(seconds < 150.0, "{seconds} s for a limit of 30 s: {said}");
    let json = read();
    let cut = said.contains("(cut short by the time limit: the largest proven by then)");
    assert!(said.contains(", bound "), "{said}");
    assert_eq!(
        json["bound"]["stopped_by"] == "time_limit",
        cut,
        "{json} {said}"
    );
    // No time at all: the dependency chain's bound (and the pairs'), no work bound.
    let (_, said) = succeeded(
        aerie()
            .args(["allocate", "--no-progress", "--time-limit", "0", "-o"])
            .arg(&out),
    );
    assert!(
        said.contains("bound 132.5 s (cut short by the time limit: the largest proven by then)"),
        "{said}"
    );
    let bound = &read()["bound"];
    assert_eq!(bound["stopped_by"], "time_limit", "{bound}");
    assert_eq!(bound["work"], 0.0, "{bound}");
    assert_eq!(bound["value"], bound["chain"], "{bound}");
    // Given the time, the bound is whole: allocation.json has no `bound`, the summary its value.
    let (_, said) = succeeded(
        aerie()
            .args(["allocate", "--no-progress", "--steps", "100", "-o"])
            .arg(&out),
    );
    assert!(said.contains(", bound 175.5 s, gap "), "{said}");
    assert!(read().get("bound").is_none());
}
