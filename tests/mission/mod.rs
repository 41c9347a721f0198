//! The mission end to end (`aerie::mission`, `aerie mission`): the problem generated for arcas11
//! against the hand-written Listing 4 fixture, the mission checks of
//! `tests/support/uav_assembly.rs` on the paper's allocation, on ours and on every scene of
//! `problems/` with 2, 4, 6 and 8 UAVs (checked from schedule.json), the six files, `aerie
//! validate` on them, the Gantt chart of Fig. 3, determinism and infeasible missions.

mod bounds;
mod cli;
mod exact;
mod limits;
mod optimise;
mod pipeline;
mod problem;
mod reach;

use crate::support;
use aerie::mission::{self, Allocator, Mission, MissionOptions};
use aerie::scene::Scene;

/// Listing 4's allocation, as data.
fn paper_allocation() -> Vec<(String, Vec<String>)> {
    aerie::allocation::paper::ARCAS11
        .iter()
        .map(|(u, parts)| (u.to_string(), parts.iter().map(|p| p.to_string()).collect()))
        .collect()
}

/// Runs a mission with the given allocation (or ours when `None`) and fleet size.
fn run(scene: &Scene, given: Option<Vec<(String, Vec<String>)>>, uavs: Option<usize>) -> Mission {
    let mut options = MissionOptions {
        uavs,
        ..MissionOptions::default()
    };
    if let Some(a) = given {
        options.allocator = Allocator::Given(a);
    }
    mission::run(scene, &options, &mut |_| {})
        .unwrap_or_else(|e| panic!("{}: {:?}", scene.name, miette::Report::new(e)))
}

/// The mission checks on what the mission wrote: its problem.jshop and schedule.json.
fn checked(m: &Mission) -> support::uav_assembly::Summary {
    let files = m.files();
    let text = |name: &str| files.iter().find(|(f, _)| *f == name).unwrap().1.clone();
    let source = aerie::syntax::Source::new("problem.jshop", text("problem.jshop"));
    let facts = support::uav_assembly::Facts::of(&aerie::syntax::parse_problem(&source).unwrap());
    let schedule =
        aerie::temporal::Schedule::from_json("schedule.json", &text("schedule.json"), 1).unwrap();
    support::uav_assembly::check(&facts, &schedule).unwrap_or_else(|e| {
        panic!(
            "{} with {} UAVs:\n{}",
            m.scene.name,
            m.scene.uavs.len(),
            e.join("\n")
        )
    })
}
