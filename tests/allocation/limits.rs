//! The time limit before the local search: First Fit Decreasing and the makespan objective's
//! first mission read the clock (with 1,000 UAVs they overran a 0.5 s limit by seconds).

use super::generated;
use aerie::allocation::{self, Model, Settings, Stop, timing};
use aerie::{assembly, scene};
use std::time::Instant;

fn travel_balance(time_limit: f64) -> Settings {
    Settings {
        time_limit,
        ..Settings::default()
    }
}

#[test]
fn a_time_limit_that_passes_in_the_construction_cuts_it_and_says_so() {
    // 200 parts (and their halves) on 50 UAVs: the clock is read every 64 tasks, and a
    // nanosecond is over before the first.
    let (s, plan) = generated(3, 200, 50);
    let model = Model::new(&s, &plan).unwrap();
    let solved = allocation::solve(&model, &travel_balance(1e-9), None, &mut |_| {}).unwrap();
    let search = solved.allocation.search.as_ref().unwrap();
    assert_eq!(search.stopped_by, Stop::TimeLimitInConstruction);
    assert_eq!(search.steps, 0);
    assert_eq!(
        Stop::TimeLimitInConstruction.describe(),
        "time limit, in the construction"
    );
    // Every task placed, none on a UAV that cannot lift it: each went to the least loaded UAV
    // that can carry it, and every UAV here can carry every task, so no two UAVs' counts
    // differ by more than one.
    let score = solved.allocation.score;
    assert_eq!((score.hard, score.balance), (0, 0), "{score:?}");
    assert_eq!(solved.allocation.parts.len(), 200);
    let json = allocation::json::to_json(&solved.allocation);
    assert!(json.contains(r#""stopped_by": "time_limit_in_construction""#));
}

#[test]
fn a_time_limit_of_zero_still_builds_the_whole_construction() {
    // 0 asks for the construction's allocation: no clock cuts it.
    let (s, plan) = generated(3, 200, 50);
    let model = Model::new(&s, &plan).unwrap();
    let zero = allocation::solve(&model, &travel_balance(0.0), None, &mut |_| {}).unwrap();
    let steps_zero = Settings {
        step_limit: 0,
        ..travel_balance(1e9)
    };
    let built = allocation::solve(&model, &steps_zero, None, &mut |_| {}).unwrap();
    assert_eq!(zero.candidate, built.candidate);
    let stop = |s: &allocation::Solved| s.allocation.search.as_ref().unwrap().stopped_by;
    assert_eq!(
        (stop(&zero), stop(&built)),
        (Stop::TimeLimit, Stop::StepLimit)
    );
}

#[test]
fn the_makespan_objectives_first_mission_stops_at_its_deadline() {
    // A two-UAV part of a fleet of m has m(m-1)/2 pairs to try: the list schedule reads the
    // clock among them and gives up (the local search then starts from the travel + balance
    // allocation).
    let s = scene::arcas11_mission().with_fleet(60).unwrap();
    let plan = assembly::plan(&s).unwrap().plan;
    let model = Model::new(&s, &plan).unwrap();
    assert!(timing::earliest_finish(&model, Some(Instant::now())).is_none());
    let greedy = timing::earliest_finish(&model, None).expect("a first mission");
    assert!(timing::makespan(&model, &greedy).unwrap().is_ok());
}
