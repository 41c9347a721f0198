//! `aerie assemble` through the real binary.

use assert_cmd::Command;
use predicates::prelude::*;

fn aerie() -> Command {
    Command::cargo_bin("aerie").expect("the binary builds")
}

#[test]
fn assemble_without_scene_plans_the_embedded_arcas11() {
    aerie()
        .args(["assemble", "--check"])
        .assert()
        .success()
        .stdout(predicate::str::starts_with("<plans>\n  <assemblyPlan>\n"))
        .stderr(predicate::str::contains(
            "arcas11: 11 parts, 3 levels, widest level 5,",
        ))
        .stderr(predicate::str::contains("check: every prefix"));
}

#[test]
fn assemble_writes_the_plan_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plan.xml");
    let scene = format!("{}/problems/wall32/scene.toml", env!("CARGO_MANIFEST_DIR"));
    aerie()
        .args(["assemble", &scene, "-o"])
        .arg(&out)
        .assert()
        .success()
        .stdout("")
        .stderr(predicate::str::contains("wall32: 32 parts"));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.matches("<assemblyOperation ").count(), 32);
}

#[test]
fn assemble_reports_bad_scenes_with_their_position() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("bad.toml");
    std::fs::write(
        &scene,
        "[[part]]\nname = \"a\"\nshape = { sphere = 1.0 }\nposition = [0.0, 0.0, 0.0]\n",
    )
    .unwrap();
    aerie()
        .arg("assemble")
        .arg(&scene)
        .assert()
        .failure()
        .stderr(predicate::str::contains("bad.toml:3:"));
    aerie()
        .args(["assemble", "/nonexistent/scene.toml"])
        .assert()
        .failure()
        .stderr(predicate::str::contains("/nonexistent/scene.toml"));
}

#[test]
fn assemble_stops_at_the_scenes_memory_limit_with_the_limit_code() {
    // A flat layer of 1,000 cubes: their shapes and relations, and then the search's lists of
    // candidates (one per removed part, half a million entries in all), take far more than
    // a budget of 1 MiB.
    let dir = tempfile::tempdir().unwrap();
    let cubes: String = (0..1000)
        .map(|k| {
            format!(
                "[[part]]\nname = \"c{k}\"\nshape = {{ box = [0.1, 0.1, 0.1] }}\nposition = [{}, {}, 0.05]\nmass = 0.5\n",
                0.1 * (k % 40) as f64,
                0.1 * (k / 40) as f64
            )
        })
        .collect();
    let scene = super::run::write(
        dir.path(),
        "layer.toml",
        format!("[planner]\nmax_memory = 1\n{cubes}"),
    );
    let out = super::run::aerie(&[&"assemble", &scene]);
    super::run::fails(
        &out,
        4,
        &[
            "aerie::assembly::limit",
            "the assembly planner stopped after",
            "the memory limit (1",
            "`max_memory`",
        ],
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn a_mesh_still_being_read_at_the_time_limit_exits_with_the_limit_code() {
    // 400,000 vertex lines take far more than the scene's 1 ms to read; the time limit is a
    // limit (exit 4), not an error of the file (exit 1).
    let dir = tempfile::tempdir().unwrap();
    let mut obj = "v 0 0 0\n".repeat(400_000);
    obj.push_str("v 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 400001 400002\nf 1 400002 400003\n");
    super::run::write(dir.path(), "big.obj", obj);
    let scene = super::run::write(
        dir.path(),
        "s.toml",
        "[planner]\ntime_limit = 0.001\n[[part]]\nname = \"big\"\nshape = { mesh = { file = \"big.obj\" } }\nposition = [0.0, 0.0, 0.5]\n",
    );
    let out = super::run::aerie(&[&"assemble", &scene]);
    super::run::fails(
        &out,
        4,
        &[
            "aerie::scene::time_limit",
            "s.toml:5:9",
            "part `big`: the scene's time_limit = 0.001 s",
            "big.obj",
        ],
    );
    assert!(out.stdout.is_empty());
}
