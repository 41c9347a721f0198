//! The mission's timing model (`allocation::timing`) against the HTN planner, and the makespan
//! lower bounds (`allocation::bounds`): on arcas11 and the scenes of `problems/`, with several
//! fleet sizes, short batteries (swaps, missions that cannot be flown) and random part orders,
//! the model's makespan is the planner's to the bit and no mission beats the bound.

use crate::support::candidates::{Rng, candidate};
use aerie::allocation::{Candidate, Model, bounds, paper, timing};
use aerie::mission::{Limits, MissionDomain, optimise::PlannerCost};
use aerie::scene::{self, Scene};

fn scene_of(name: &str) -> Scene {
    let path = format!("{}/problems/{name}/scene.toml", env!("CARGO_MANIFEST_DIR"));
    scene::load_mission(path.as_ref()).unwrap()
}

/// Plans `count` random candidates of `scene` with `uavs` UAVs of `battery` seconds: the
/// model's makespan is the planner's (both "no plan" when a battery is too small), and the
/// bound is below each. Returns how many could be flown.
fn compare(scene: &Scene, uavs: usize, battery: Option<f64>, count: usize) -> usize {
    let mut scene = scene.with_fleet(uavs).unwrap();
    if let Some(b) = battery {
        scene.uavs.iter_mut().for_each(|u| u.battery = b);
    }
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let model = Model::new(&scene, &plan).unwrap();
    let domain = MissionDomain::embedded().unwrap();
    let cost = PlannerCost::new(&domain, &scene, &plan, &model, Limits::default()).unwrap();
    let bound = bounds::lower_bound(&model).unwrap();
    assert!(bound.value > 0.0 && bound.value >= bound.chain.max(bound.work).max(bound.pairs));
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ uavs as u64);
    let mut flown = 0;
    for i in 0..count {
        let c = candidate(&model, &mut rng, i % 2 == 1);
        let planned = cost.plan_makespan(&model, &c);
        let modelled = timing::makespan(&model, &c).unwrap();
        let what = format!(
            "{} with {uavs} UAVs, battery {battery:?}: {c:?}",
            scene.name
        );
        assert_eq!(planned, modelled.ok(), "{what}");
        if let Some(makespan) = planned {
            flown += 1;
            assert!(
                bound.value <= makespan,
                "bound {bound:?} above {makespan}: {what}"
            );
            assert!(bound.gap(makespan) >= 0.0);
        }
    }
    flown
}

#[test]
fn the_timing_model_is_the_planners_makespan_on_arcas11() {
    let arcas = scene::arcas11_mission();
    for uavs in [2, 3, 4, 6] {
        assert_eq!(compare(&arcas, uavs, None, 24), 24);
    }
    // 200 s batteries: swaps at home on most trips; 60 s: some trips cannot be flown at all.
    assert_eq!(compare(&arcas, 4, Some(200.0), 24), 24);
    let flown = compare(&arcas, 4, Some(60.0), 24);
    assert!(flown < 24, "{flown}");
}

#[test]
fn the_timing_model_is_the_planners_makespan_on_the_problem_scenes() {
    for name in ["wall32", "tower30"] {
        let s = scene_of(name);
        for uavs in [2, 5, 8] {
            assert_eq!(compare(&s, uavs, None, 6), 6, "{name}");
        }
        assert_eq!(compare(&s, 3, Some(150.0), 6), 6, "{name}");
    }
}

#[test]
fn the_papers_allocation_is_within_the_bound_and_its_gap_is_reported() {
    let scene = scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let model = Model::new(&scene, &plan).unwrap();
    let c = paper::candidate(&model, &paper::ARCAS11).unwrap();
    let makespan = timing::makespan(&model, &c).unwrap().unwrap();
    let bound = bounds::lower_bound(&model).unwrap();
    let gap = bound.gap(makespan);
    assert!(
        bound.value <= makespan && (0.0..1.0).contains(&gap),
        "{bound:?} {makespan}"
    );
    assert_eq!(bound.gap(bound.value), 0.0);
}

#[test]
fn without_durations_there_is_no_timing_and_no_bound() {
    let mut scene = scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    scene.durations = None;
    let model = Model::new(&scene, &plan).unwrap();
    let c = Candidate {
        assignment: vec![0; model.tasks.len()],
        order: None,
    };
    assert!(timing::makespan(&model, &c).is_none());
    assert!(bounds::lower_bound(&model).is_none());
}

/// The planner in the loop on arcas11 with its 4 UAVs, part orders searched, a fixed seed and
/// a step limit (the same result on any machine).
fn optimised(seed: u64) -> aerie::mission::Mission {
    let settings = aerie::allocation::Settings {
        seed,
        orders: true,
        restart: aerie::mission::optimise::RESTART,
        step_limit: 3_000,
        ..aerie::allocation::Settings::default()
    };
    let options = aerie::mission::MissionOptions {
        allocator: aerie::mission::Allocator::Optimise(settings),
        ..aerie::mission::MissionOptions::default()
    };
    aerie::mission::run(&scene::arcas11_mission(), &options, &mut |_| {}).unwrap()
}

#[test]
fn the_planner_in_the_loop_beats_the_papers_allocation_and_objective_on_arcas11() {
    let paper = super::run(
        &scene::arcas11_mission(),
        Some(super::paper_allocation()),
        None,
    );
    let paper = paper.schedule.schedule.makespan;
    let seed = 0;
    let m = optimised(seed);
    let makespan = m.schedule.schedule.makespan;
    // the mission flies the plan the search scored, and it passes the mission checks
    assert_eq!(m.allocation.score.cost, Some(makespan), "seed {seed}");
    assert_eq!(m.allocation.objective.name, "makespan");
    assert!(m.allocation.order.is_some());
    super::checked(&m);
    let travel_balance = m.travel_balance.unwrap().unwrap();
    assert!(
        makespan <= travel_balance,
        "seed {seed}: {makespan} > {travel_balance}"
    );
    assert!(
        makespan < paper,
        "seed {seed}: {makespan} against Listing 4's {paper}"
    );
    let bound = m.bound.unwrap();
    assert!(bound.value <= makespan && bound.gap(makespan) >= 0.0);
}

/// The planner-in-the-loop cost plans each candidate on a problem taken from its pool, whose
/// candidate facts it rewrites: planning the same candidates again, in another order and on
/// several threads, gives the same makespans (nothing of the previous candidate is left).
#[test]
fn a_candidates_makespan_does_not_depend_on_what_was_planned_before() {
    use rayon::prelude::*;
    let scene = scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let model = Model::new(&scene, &plan).unwrap();
    let domain = MissionDomain::embedded().unwrap();
    let cost = PlannerCost::new(&domain, &scene, &plan, &model, Limits::default()).unwrap();
    let mut rng = Rng(0x0dd_ba11);
    let list: Vec<Candidate> = (0..24)
        .map(|i| candidate(&model, &mut rng, i % 3 == 0))
        .collect();
    let once: Vec<Option<f64>> = list.iter().map(|c| cost.plan_makespan(&model, c)).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap();
    let again: Vec<Option<f64>> = pool.install(|| {
        list.par_iter()
            .rev()
            .map(|c| cost.plan_makespan(&model, c))
            .collect()
    });
    let again: Vec<Option<f64>> = again.into_iter().rev().collect();
    assert_eq!(once, again);
    for (c, m) in list.iter().zip(&once) {
        assert_eq!(*m, timing::makespan(&model, c).unwrap().ok(), "{c:?}");
    }
}
