//! The time limit before the local search: First Fit Decreasing and the makespan objective's
//! first mission read the clock (with 1,000 UAVs they overran a 0.5 s limit by seconds); and
//! inside it, a cost function that answers late.

use super::generated;
use aerie::allocation::{self, Candidate, Cost, Late, Model, Settings, Stop, timing};
use aerie::{assembly, scene};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

fn travel_balance(time_limit: f64) -> Settings {
    Settings {
        time_limit,
        ..Settings::default()
    }
}

#[test]
fn a_time_limit_that_passes_in_the_construction_cuts_it_and_says_so() {
    // 200 parts (and their halves) on 50 UAVs: the clock is read before every task, and a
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

/// A cost that answers its first `known` questions (the candidate's travel) and then only late,
/// as the planner past its deadline ([`Cost::cost_by`]).
struct LateAfter {
    known: usize,
    asked: AtomicUsize,
}

impl Cost for LateAfter {
    fn name(&self) -> &str {
        "late after"
    }

    fn cost(&self, model: &Model, candidate: &Candidate) -> Option<f64> {
        Some(allocation::evaluate(model, candidate, 10.0, None).travel)
    }

    fn cost_by(
        &self,
        model: &Model,
        candidate: &Candidate,
        _plan_order: &[usize],
        _deadline: Instant,
    ) -> Result<Option<f64>, Late> {
        match self.asked.fetch_add(1, Ordering::Relaxed) < self.known {
            true => Ok(self.cost(model, candidate)),
            false => Err(Late),
        }
    }
}

#[test]
fn a_cost_that_answers_late_ends_the_search_and_nothing_is_scored_with_it() {
    // The search stops at the first late answer and keeps its best: the same allocation and
    // score as a search of the same seed stopped by a step limit just before that round (no
    // move taken, nor a candidate kept, on a value not known).
    let (s, plan) = generated(3, 30, 6);
    let model = Model::new(&s, &plan).unwrap();
    for batch in [1, 8] {
        let settings = Settings {
            batch,
            time_limit: 1e9,
            ..Settings::default()
        };
        let late = LateAfter {
            known: 60,
            asked: AtomicUsize::new(0),
        };
        let cut = allocation::solve(&model, &settings, Some(&late), &mut |_| {}).unwrap();
        let search = cut.allocation.search.as_ref().unwrap();
        assert_eq!(search.stopped_by, Stop::TimeLimit, "batch {batch}");
        // The start's (scored whatever the time, with `Cost::cost`) and the 60 known.
        assert!(search.evaluations <= 61, "batch {batch}: {search:?}");
        let steps = Settings {
            step_limit: search.steps,
            ..settings.clone()
        };
        let known = LateAfter {
            known: usize::MAX,
            asked: AtomicUsize::new(0),
        };
        let stopped = allocation::solve(&model, &steps, Some(&known), &mut |_| {}).unwrap();
        assert_eq!(cut.candidate, stopped.candidate, "batch {batch}");
        assert_eq!(
            cut.allocation.score, stopped.allocation.score,
            "batch {batch}"
        );
        let travel = allocation::evaluate(&model, &cut.candidate, 10.0, None).travel;
        assert_eq!(cut.allocation.score.cost, Some(travel), "batch {batch}");
    }
}

#[test]
fn runs_that_would_start_after_the_time_limit_are_not_made() {
    // On one thread the makespan objective's four runs go one after the other, and each scored
    // its start and built its result past the limit (tens of milliseconds each on a
    // 10,000-part mission). A run that would start after the limit is not made: from a start,
    // it would have returned that start, as run 0 does.
    let (s, plan) = generated(3, 200, 50);
    let model = Model::new(&s, &plan).unwrap();
    let start = allocation::solve(&model, &travel_balance(0.0), None, &mut |_| {}).unwrap();
    let start = Some(&start.candidate);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let late = pool
        .install(|| {
            allocation::solve_runs(&model, &travel_balance(1e-9), 4, start, None, &mut |_| {})
        })
        .unwrap();
    let search = late.allocation.search.as_ref().unwrap();
    assert_eq!((search.runs, search.steps), (1, 0), "{search:?}");
    assert_eq!(Some(&late.candidate), start);
    // A limit of 0 (each run's first allocation) makes every run.
    let all = pool
        .install(|| {
            allocation::solve_runs(&model, &travel_balance(0.0), 4, start, None, &mut |_| {})
        })
        .unwrap();
    assert_eq!(all.allocation.search.as_ref().unwrap().runs, 4);
}

#[test]
fn the_makespan_bound_stops_at_the_allocations_deadline_whatever_its_share() {
    // The bound has a quarter of the limit, but never past the command's deadline: `allocate`
    // ran it after its search with a quarter on top (1.25 times the limit in all), and with
    // the setup counted a quarter from "now" could end after the whole limit had passed.
    use aerie::allocation::bounds::{self, BoundStop};
    let s = scene::arcas11_mission();
    let model = Model::new(&s, &assembly::plan(&s).unwrap().plan).unwrap();
    let whole = bounds::lower_bound(&model).unwrap();
    let passed = bounds::lower_bound_within(&model, 1e6, Some(Instant::now())).unwrap();
    assert_eq!(passed.stopped_by, Some(BoundStop::TimeLimit));
    assert!(passed.bound.value <= whole.value, "{passed:?} {whole:?}");
    let later = Instant::now() + std::time::Duration::from_secs(3600);
    for until in [None, Some(later)] {
        let given = bounds::lower_bound_within(&model, 1e6, until).unwrap();
        assert_eq!(given.stopped_by, None);
        assert_eq!(given.bound.value.to_bits(), whole.value.to_bits());
    }
}
