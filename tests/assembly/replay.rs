//! The replay of a plan edited by hand (`aerie allocate --assembly`, `aerie assemble --check`;
//! the command's own test is `tests/cli/allocate.rs`)
//! checks each operation's way in, as the planner's search checks each part's way out: a plan
//! whose every prefix stands, but which may bring a part in through a part placed before it,
//! is refused, naming the step, the part and the part in its way. The plans and the verdicts
//! are judged by hand (the comments of the fixtures say why), not by the planner.

use aerie::assembly::{self, AssemblyError, AssemblyPlan, xml};
use aerie::scene::{self, Direction};
use std::path::Path;

fn fixture(path: &str) -> String {
    format!("{}/tests/fixtures/{path}", env!("CARGO_MANIFEST_DIR"))
}

fn scene() -> scene::Scene {
    scene::load(Path::new(&fixture("scenes/beam_over_crate.toml"))).unwrap()
}

fn plan(scene: &scene::Scene, path: &str) -> AssemblyPlan {
    let names: Vec<String> = scene.parts.iter().map(|p| p.name.clone()).collect();
    let text = std::fs::read_to_string(fixture(path)).unwrap();
    xml::from_xml(&text, path, Some(&names)).unwrap()
}

#[test]
fn a_part_brought_in_through_a_part_placed_before_it_is_refused() {
    let s = scene();
    // Every prefix of both plans stands: the physics alone accepted them.
    for (path, step) in [
        ("bad_input/beam_over_crate_blocked.xml", 4),
        ("bad_input/beam_over_crate_unordered.xml", 1),
    ] {
        match assembly::replay(&s, &plan(&s, path)) {
            Err(AssemblyError::ReplayBlocked {
                step: at,
                part,
                approach,
                blocking,
            }) => {
                assert_eq!(
                    (at, part.as_str(), approach, blocking.as_str()),
                    (step, "Crate", Direction::Up, "Beam"),
                    "{path}"
                );
            }
            other => panic!("{path}: the crate's way in goes through the beam: {other:?}"),
        }
    }
    let e = assembly::replay(&s, &plan(&s, "bad_input/beam_over_crate_blocked.xml")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "replay: step 4 brings Crate in from above, through Beam, which the plan may place \
         before it"
    );
}

#[test]
fn a_reordering_that_keeps_every_way_in_clear_is_accepted() {
    let s = scene();
    let checks = assembly::replay(&s, &plan(&s, "scenes/beam_over_crate_reordered.xml")).unwrap();
    assert!(checks > 0);
}

#[test]
fn a_callers_deadline_stops_the_replay_and_the_planner_as_the_scenes_limit_does() {
    // `aerie allocate --time-limit` counts the replay of `--assembly` (about a second for
    // 3,000 parts) and the assembly planner: its deadline, when earlier than the scene's
    // `time_limit`, ends them with the same limit (the command says which one ran out).
    let s = scene::arcas11();
    let planned = assembly::plan(&s).unwrap().plan;
    let passed = Some(std::time::Instant::now());
    let timed_out = |e: AssemblyError| match e {
        AssemblyError::Limit {
            limit: assembly::AssemblyLimit::Time { .. },
            ..
        } => {}
        e => panic!("not the time limit: {e}"),
    };
    timed_out(assembly::replay_until(&s, &planned, passed).unwrap_err());
    timed_out(assembly::plan_until(&s, passed).unwrap_err());
    // A deadline after the work changes nothing.
    let later = Some(std::time::Instant::now() + std::time::Duration::from_secs(3600));
    assert_eq!(
        assembly::replay_until(&s, &planned, later).unwrap(),
        assembly::replay(&s, &planned).unwrap()
    );
    assert_eq!(assembly::plan_until(&s, later).unwrap().plan, planned);
}
