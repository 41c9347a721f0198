//! The makespan objective's planner runs stop at its time limit, and the allocation's time
//! limit counts its setup too (`aerie mission`: from the allocation stage's start; the
//! commands' side is `tests/cli/allocate_limits.rs`). Not speed tests: the bounds on the wall
//! time are ten times the limit, the margin for a loaded machine.

use aerie::allocation::{AllocationError, Model, SetupPhase, Stop};
use aerie::mission::optimise::{self, PlannedMakespan, PlannerCost, ScoredBy};
use aerie::mission::{Allocator, Limits, MissionDomain, MissionError, MissionOptions};
use std::time::{Duration, Instant};

#[test]
fn the_makespan_objectives_planner_runs_stop_at_the_time_limit() {
    // A plan of this 3,000-part mission takes seconds, and the planner's runs (of the search's
    // result and of the travel + balance allocation) ignored the time limit: a limit of 0.2 s
    // spent 6 s in the allocation. The planner now stops at the limit too; the result is the
    // timing model's, unconfirmed, and the allocation says where the limit stopped it.
    let (mut scene, plan) = crate::allocation::generated(1, 3000, 1000);
    scene.durations = aerie::scene::arcas11_mission().durations;
    for uav in &mut scene.uavs {
        uav.battery = 1e6;
    }
    let model = Model::new(&scene, &plan).unwrap();
    let domain = MissionDomain::embedded().unwrap();
    let cost = PlannerCost::new(&domain, &scene, &plan, &model, Limits::default()).unwrap();
    let settings = aerie::allocation::Settings {
        time_limit: 0.2,
        ..optimise::settings()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let clock = Instant::now();
    let o = pool
        .install(|| optimise::optimise(&cost, &model, &settings, &mut |_| {}))
        .unwrap();
    let seconds = clock.elapsed().as_secs_f64();
    assert!(
        seconds < 2.0,
        "allocated in {seconds} s for a limit of 0.2 s"
    );
    assert_eq!(o.scored_by, ScoredBy::Unconfirmed);
    assert_eq!(o.travel_balance, PlannedMakespan::OutOfTime);
    let search = o.solved.allocation.search.as_ref().unwrap();
    assert_eq!(search.stopped_by, Stop::TimeLimitInPlanner);
    assert_eq!(search.settings.time_limit, 0.2, "the limit as given");
    let score = o.solved.allocation.score;
    assert_eq!(score.hard, 0);
    assert!(score.cost.is_some_and(|m| m > 0.0), "{score:?}");
    assert_eq!(o.makespan, score.cost);
}

#[test]
fn an_allocation_time_limit_run_out_before_the_search_names_the_phase() {
    // The allocation stage's limit counts from its start (or from the allocator's own
    // `since`): one that has run out by the time its model is built ends the mission there,
    // with the limit's error, for every allocator that has a limit.
    let scene = aerie::scene::arcas11_mission();
    let past = Instant::now().checked_sub(Duration::from_secs(1));
    let settings = aerie::allocation::Settings {
        time_limit: 0.5,
        since: past,
        ..optimise::settings()
    };
    let exact = aerie::allocation::exact::ExactSettings {
        time_limit: 0.5,
        since: past,
        ..Default::default()
    };
    for allocator in [
        Allocator::Optimise(settings.clone()),
        Allocator::Solve(settings),
        Allocator::Exact(exact),
    ] {
        let options = MissionOptions {
            allocator,
            ..MissionOptions::default()
        };
        let e = aerie::mission::run(&scene, &options, &mut |_| {}).unwrap_err();
        let MissionError::Allocation(AllocationError::TimeLimitInSetup {
            limit,
            phase,
            seconds,
        }) = &e
        else {
            panic!("not the limit: {e}");
        };
        assert_eq!((*limit, *phase), (0.5, SetupPhase::Model));
        assert!(*seconds >= 1.0, "{seconds}");
        let e = aerie::Error::from(e);
        assert_eq!(e.kind(), aerie::error::ErrorKind::Limit);
        assert_eq!(e.code(), "aerie::allocation::time_limit_in_setup");
    }
}
