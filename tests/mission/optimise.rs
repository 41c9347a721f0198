//! The mission's timing model (`allocation::timing`) against the HTN planner, and the makespan
//! lower bounds (`allocation::bounds`): on arcas11 and the scenes of `problems/`, with several
//! fleet sizes, short batteries (swaps, missions that cannot be flown) and random part orders,
//! the model's makespan is the planner's to the bit and no mission beats the bound.

use crate::support::candidates::{Rng, candidate};
use aerie::allocation::{Candidate, Model, Stop, bounds, paper, timing};
use aerie::mission::optimise::{self, PlannerCost};
use aerie::mission::{Limits, MissionDomain, problem};
use aerie::scene::{self, Scene};
use aerie::syntax::Source;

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

/// A cost that plans every candidate and asserts that the timing model agrees: a search run
/// with it checks the model on the candidates a search visits (near the best ones, which
/// random candidates seldom are).
struct Agreeing<'d> {
    planner: PlannerCost<'d>,
    checked: std::sync::atomic::AtomicUsize,
}

impl aerie::allocation::Cost for Agreeing<'_> {
    fn name(&self) -> &str {
        "makespan"
    }

    fn cost(&self, model: &Model, candidate: &Candidate) -> Option<f64> {
        let planned = self.planner.plan_makespan(model, candidate);
        let modelled = timing::makespan(model, candidate).unwrap().ok();
        assert_eq!(planned, modelled, "{candidate:?}");
        self.checked
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        planned
    }
}

/// Runs 600 steps of the makespan search on arcas11 with `uavs` UAVs of `battery` seconds,
/// every candidate planned and modelled; returns how many were compared.
fn search_agrees(uavs: usize, battery: f64, seed: u64) -> usize {
    let mut scene = scene::arcas11_mission().with_fleet(uavs).unwrap();
    scene.uavs.iter_mut().for_each(|u| u.battery = battery);
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let model = Model::new(&scene, &plan).unwrap();
    let domain = MissionDomain::embedded().unwrap();
    let cost = Agreeing {
        planner: PlannerCost::new(&domain, &scene, &plan, &model, Limits::default()).unwrap(),
        checked: 0.into(),
    };
    let settings = aerie::allocation::Settings {
        seed,
        step_limit: 600,
        history: 50,
        ..aerie::mission::optimise::settings()
    };
    aerie::allocation::solve(&model, &settings, Some(&cost), &mut |_| {}).unwrap();
    cost.checked.into_inner()
}

#[test]
fn the_timing_model_is_the_planners_makespan_on_the_candidates_a_search_visits() {
    // 4 UAVs as the scene; 3 with 250 s batteries (swaps at home); 6 (two-UAV parts by pairs
    // from more homes)
    let mut checked = 0;
    for (uavs, battery, seed) in [(4, 1200.0, 0), (3, 250.0, 1), (6, 1200.0, 2)] {
        let n = search_agrees(uavs, battery, seed);
        assert!(n > 500, "{uavs} UAVs: {n} candidates");
        checked += n;
    }
    assert!(checked > 1_800, "{checked}");
}

/// The makespan objective on arcas11 with its 4 UAVs, a fixed seed and its default step
/// budget (the same result on any machine).
fn optimised(seed: u64) -> aerie::mission::Mission {
    let settings = aerie::allocation::Settings {
        seed,
        ..aerie::mission::optimise::settings()
    };
    let options = aerie::mission::MissionOptions {
        allocator: aerie::mission::Allocator::Optimise(settings),
        ..aerie::mission::MissionOptions::default()
    };
    aerie::mission::run(&scene::arcas11_mission(), &options, &mut |_| {}).unwrap()
}

#[test]
fn the_makespan_objective_reaches_arcas11s_proven_optimum_and_beats_the_papers() {
    let paper = super::run(
        &scene::arcas11_mission(),
        Some(super::paper_allocation()),
        None,
    );
    let paper = paper.schedule.schedule.makespan;
    for seed in [3, 4] {
        let m = optimised(seed);
        let makespan = m.schedule.schedule.makespan;
        // the proven optimum (tests/mission/exact.rs), within the default budget
        assert!((makespan - 181.353).abs() < 1e-3, "seed {seed}: {makespan}");
        let search = m.allocation.search.as_ref().unwrap();
        assert_eq!(search.runs, aerie::mission::optimise::RUNS);
        assert!(search.steps <= 400_000 && search.stopped_by != Stop::TimeLimit);
        // the mission flies the plan the search scored, and it passes the mission checks
        assert_eq!(m.allocation.score.cost, Some(makespan), "seed {seed}");
        assert_eq!(m.allocation.objective.name, "makespan");
        assert!(m.allocation.order.is_some());
        super::checked(&m);
        let travel_balance = m.travel_balance.unwrap().makespan().unwrap();
        assert!(
            makespan < travel_balance,
            "seed {seed}: {makespan} > {travel_balance}"
        );
        assert!(
            makespan < paper,
            "seed {seed}: {makespan} against Listing 4's {paper}"
        );
        let bound = m.bound.unwrap();
        assert!(bound.value <= makespan && bound.gap(makespan) >= 0.0);
    }
}

/// A domain the timing model does not describe (its landing takes a second longer than the
/// scene's `landing`): the planner's makespan of the model's best differs, so the optimiser
/// goes on with the planner in the loop, and the mission flies the makespan that search
/// scored.
#[test]
fn when_the_planner_disagrees_with_the_timing_model_the_planner_scores_the_search() {
    let slow_landing = aerie::mission::DOMAIN.replace(
        "((landed ?u) (battery ?u (call - ?b ?d)))\n    ?d)",
        "((landed ?u) (battery ?u (call - ?b ?d)))\n    (call + ?d 1))",
    );
    assert_ne!(slow_landing, aerie::mission::DOMAIN);
    let settings = aerie::allocation::Settings {
        step_limit: 200,
        ..aerie::mission::optimise::settings()
    };
    let options = aerie::mission::MissionOptions {
        allocator: aerie::mission::Allocator::Optimise(settings),
        domain: Some(aerie::syntax::Source::new("slow.jshop", slow_landing)),
        ..aerie::mission::MissionOptions::default()
    };
    let m = aerie::mission::run(&scene::arcas11_mission(), &options, &mut |_| {}).unwrap();
    assert_eq!(
        m.scored_by,
        Some(aerie::mission::optimise::ScoredBy::Planner)
    );
    let makespan = m.schedule.schedule.makespan;
    assert_eq!(m.allocation.score.cost, Some(makespan));
    let search = m.allocation.search.as_ref().unwrap();
    assert!(search.evaluations > 0 && search.runs == 1, "{search:?}");
    assert!(makespan <= m.travel_balance.unwrap().makespan().unwrap());
}

/// The planner-in-the-loop cost plans each candidate on an initial state built once per thread
/// (a copy of it, with the candidate's facts added): every candidate's plan is the one planned
/// from the problem's text written for it alone, whatever was planned before it, in any order
/// and on several threads (nothing of another candidate is left), also with batteries that
/// some candidates' trips do not fit (exhausted searches between the plans).
#[test]
fn a_candidates_plan_is_its_own_problems_whatever_was_planned_before() {
    use rayon::prelude::*;
    let arcas = scene::arcas11_mission();
    let plan = aerie::assembly::plan(&arcas).unwrap().plan;
    let model = Model::new(&arcas, &plan).unwrap();
    let mut rng = Rng(0x0dd_ba11);
    let list: Vec<Candidate> = (0..48)
        .map(|i| candidate(&model, &mut rng, i % 3 != 0))
        .collect();
    // The shortest battery (in 1 s steps) with which a quarter of the list flies, by
    // the timing model (the planner's makespan, as the tests above show).
    let with_battery = |b: f64| {
        let mut s = arcas.clone();
        s.uavs.iter_mut().for_each(|u| u.battery = b);
        s
    };
    let flies = |s: &Scene| {
        let m = Model::new(s, &plan).unwrap();
        let flown = list
            .iter()
            .filter(|c| timing::makespan(&m, c).unwrap().is_ok());
        flown.count()
    };
    let short = (10..200)
        .map(|b| with_battery(b as f64))
        .find(|s| flies(s) >= list.len() / 4)
        .unwrap();
    assert!(flies(&short) < list.len(), "{}", short.uavs[0].battery);
    for scene in [arcas.clone(), short] {
        let domain = MissionDomain::embedded().unwrap();
        let cost = PlannerCost::new(&domain, &scene, &plan, &model, Limits::default()).unwrap();
        let what = format!("battery {}", scene.uavs[0].battery);
        let fresh: Vec<Option<String>> = list
            .iter()
            .map(|c| planned_alone(&domain, &scene, &plan, &model, c))
            .collect();
        assert_eq!(fresh.iter().flatten().count(), flies(&scene), "{what}");
        let reused = |c: &Candidate| cost.plan(&model, c).map(|p| p.jshop2(cost.names()));
        // one state, in a shuffled order
        let mut order: Vec<usize> = (0..list.len()).collect();
        for k in (1..order.len()).rev() {
            order.swap(k, rng.below(k + 1));
        }
        for &i in &order {
            assert_eq!(reused(&list[i]), fresh[i], "{what}: {:?}", list[i]);
        }
        // states shared by three threads, in reverse
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        let again: Vec<Option<String>> =
            pool.install(|| list.par_iter().rev().map(reused).collect());
        let again: Vec<Option<String>> = again.into_iter().rev().collect();
        assert_eq!(again, fresh, "{what}");
    }
}

/// The plan (JSHOP2's text) of the problem written for `candidate` alone, as `aerie mission`
/// writes and plans it; `None` when it has no plan.
fn planned_alone(
    domain: &MissionDomain,
    scene: &Scene,
    plan: &aerie::assembly::AssemblyPlan,
    model: &Model,
    candidate: &Candidate,
) -> Option<String> {
    let assigned = optimise::assignment(model, candidate);
    let mut ast = problem::generate(scene, plan, &assigned, &domain.name).unwrap();
    if let Some(order) = &candidate.order {
        let names: Vec<String> = order.iter().map(|&p| model.parts[p].name.clone()).collect();
        problem::add_priority(&mut ast, &names);
    }
    let text = aerie::syntax::print::problem(&ast);
    let problem = domain.problem(&Source::new("problem.jshop", text)).unwrap();
    let planned = domain.plan(problem, Limits::default()).ok()?;
    Some(planned.plan.jshop2(planned.problem.names()))
}

#[test]
fn a_model_of_another_fleet_is_refused() {
    // Only a library caller meets this: `aerie mission` builds the model from its own scene.
    let scene = scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let two = scene.with_fleet(2).unwrap();
    let model = Model::new(&two, &plan).unwrap();
    let domain = MissionDomain::embedded().unwrap();
    let Err(e) = PlannerCost::new(&domain, &scene, &plan, &model, Limits::default()) else {
        panic!("a model of 2 UAVs for a fleet of 4 was taken")
    };
    assert_eq!(
        miette::Diagnostic::code(&e).unwrap().to_string(),
        "aerie::mission::model_mismatch"
    );
    let tasks = model.tasks.len();
    assert_eq!(
        e.to_string(),
        format!(
            "the allocation model has 11 parts, 2 UAVs and {tasks} tasks; the mission's problem \
             11 parts, 4 UAVs and {tasks} `assigned` facts"
        )
    );
}

#[test]
fn a_mission_as_short_as_the_dependency_chain_is_not_below_its_bound() {
    // With 16 UAVs arcas11's best mission flies no longer than its chain of dependencies. The
    // bound summed each part's pick, carry and placing, and the flight home and landing, in
    // groups, the timeline step by step: rounded differently, the bound came out one ulp
    // above the makespan it bounds (and the summaries said `gap -0.0%`).
    let scene = scene::arcas11_mission().with_fleet(16).unwrap();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let model = Model::new(&scene, &plan).unwrap();
    let domain = MissionDomain::embedded().unwrap();
    let cost = PlannerCost::new(&domain, &scene, &plan, &model, Limits::default()).unwrap();
    let settings = aerie::allocation::Settings {
        time_limit: 1e6,
        ..optimise::settings()
    };
    let o = optimise::optimise(&cost, &model, &settings, &mut |_| {}).unwrap();
    let makespan = o.makespan.unwrap();
    let bound = bounds::lower_bound(&model).unwrap();
    assert!(
        bound.value <= makespan,
        "bound {bound:?} above the makespan {makespan}"
    );
    assert!(
        (makespan - bound.chain).abs() < 1e-9,
        "{bound:?} {makespan}: the case is the chain's"
    );
    let gap = bound.gap(makespan);
    assert!(gap == 0.0 && gap.is_sign_positive(), "{gap}");
    // a bound a rounding put above a makespan is still no gap, and never -0
    assert_eq!(
        bounds::gap(makespan, makespan + 1e-12).to_bits(),
        0.0f64.to_bits()
    );
}
