//! The exact mode (`allocation::exact`): branch and bound over allocations and part orders on
//! arcas11 with 2, 3 and 4 UAVs proves the least makespan, every new best mission planned by
//! the HTN planner (which must agree with the timing model), and no random mission, nor the
//! paper's allocation, beats it. A node limit stops the proof with the best mission and a bound.

use aerie::allocation::{Candidate, Model, bounds, exact, paper, timing};
use aerie::mission::{Limits, MissionDomain, optimise::PlannerCost};
use aerie::scene::{self, Scene};

fn arcas(uavs: usize) -> (Scene, aerie::assembly::AssemblyPlan, Model) {
    let scene = scene::arcas11_mission().with_fleet(uavs).unwrap();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let model = Model::new(&scene, &plan).unwrap();
    (scene, plan, model)
}

/// A seeded xorshift over the allocations that keep the payloads, with random part orders.
fn random(model: &Model, state: &mut u64) -> Candidate {
    let mut below = |k: usize| {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state % k as u64) as usize
    };
    let m = model.uavs.len();
    let mut assignment = vec![0; model.tasks.len()];
    for part in &model.parts {
        match part.tasks[..] {
            [t] => assignment[t] = below(m),
            [t, s] => {
                let u = below(m);
                assignment[t] = u;
                assignment[s] = (u + 1 + below(m - 1)) % m;
            }
            _ => unreachable!("a part has one or two tasks"),
        }
    }
    let mut order: Vec<usize> = (0..model.parts.len()).collect();
    for k in (1..order.len()).rev() {
        order.swap(k, below(k + 1));
    }
    Candidate {
        assignment,
        order: Some(order),
    }
}

/// Proves arcas11's optimum with `uavs` UAVs, planning each new best mission.
fn proven(uavs: usize) -> (Model, exact::Exact) {
    let (scene, plan, model) = arcas(uavs);
    let domain = MissionDomain::embedded().unwrap();
    let cost = PlannerCost::new(&domain, &scene, &plan, &model, Limits::default()).unwrap();
    let settings = exact::ExactSettings {
        time_limit: 600.0,
        ..exact::ExactSettings::default()
    };
    let result = exact::solve(&model, &settings, None, Some(&cost)).unwrap();
    assert!(result.proven, "{uavs} UAVs: {result:?}");
    let (candidate, best) = result.best.clone().unwrap();
    assert_eq!(result.bound, best);
    assert!(result.root.value <= best, "{:?} above {best}", result.root);
    // the bound is tight (whole trips: within 4% of the optimum, 14% before them with 4 UAVs)
    assert!(
        result.root.value >= 0.96 * best,
        "{:?} for {best}",
        result.root
    );
    assert_eq!(cost.plan_makespan(&model, &candidate), Some(best));
    (model, result)
}

#[test]
fn the_exact_mode_proves_arcas11s_optimum_with_2_3_and_4_uavs() {
    for (uavs, optimum) in [(2, 301.296), (3, 221.799), (4, 181.353)] {
        let (model, result) = proven(uavs);
        let best = result.best.unwrap().1;
        assert!((best - optimum).abs() < 1e-3, "{uavs} UAVs: {best}");
        let mut state = 0x2545_f491_4f6c_dd1d ^ uavs as u64;
        for _ in 0..300 {
            let c = random(&model, &mut state);
            if let Ok(m) = timing::makespan(&model, &c).unwrap() {
                assert!(m >= best - 1e-9, "{uavs} UAVs: {c:?} gives {m} < {best}");
            }
        }
        if uavs == 4 {
            let c = paper::candidate(&model, &paper::ARCAS11).unwrap();
            let listing4 = timing::makespan(&model, &c).unwrap().unwrap();
            assert!(best < listing4, "{best} against Listing 4's {listing4}");
        }
    }
}

#[test]
fn a_node_limit_stops_the_proof_with_the_best_mission_and_a_bound() {
    let (_, _, model) = arcas(4);
    let settings = exact::ExactSettings {
        node_limit: 2_000,
        ..exact::ExactSettings::default()
    };
    let result = exact::solve(&model, &settings, None, None).unwrap();
    assert!(!result.proven);
    let best = result.best.unwrap().1;
    let root = bounds::lower_bound(&model).unwrap().value;
    assert!(
        root <= result.bound && result.bound <= best,
        "{root} {} {best}",
        result.bound
    );
    assert!(
        result.nodes >= 2_000 && result.nodes < 4_000,
        "{}",
        result.nodes
    );
}

/// A cost function one second off the timing model: the exact mode's check catches it.
struct OffByOne;

impl aerie::allocation::Cost for OffByOne {
    fn name(&self) -> &str {
        "off by one"
    }
    fn cost(&self, model: &Model, candidate: &Candidate) -> Option<f64> {
        timing::makespan(model, candidate)?.ok().map(|m| m + 1.0)
    }
}

#[test]
fn the_exact_mode_refuses_what_it_cannot_model() {
    let code =
        |e: aerie::allocation::AllocationError| miette::Diagnostic::code(&e).unwrap().to_string();
    let settings = exact::ExactSettings::default();
    let (_, _, model) = arcas(2);
    let e = exact::solve(&model, &settings, None, Some(&OffByOne)).unwrap_err();
    assert_eq!(code(e), "aerie::allocation::model_mismatch");

    let mut scene = scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    scene.durations = None;
    let model = Model::new(&scene, &plan).unwrap();
    let e = exact::solve(&model, &settings, None, None).unwrap_err();
    assert_eq!(code(e), "aerie::allocation::no_durations");

    let text = aerie::assembly::generate::random_stack(1, exact::MAX_PARTS + 2);
    let mut scene = scene::parse(&text, "generated", ".".as_ref()).unwrap();
    scene.generate_site(&scene::SiteRule::default(), 4);
    let fleet = scene::FleetRule {
        count: 4,
        payload: 4.0,
        speed: 1.0,
        battery: 1e6,
    };
    scene.uavs = fleet.uavs(&scene.locations).unwrap();
    scene.durations = scene::arcas11_mission().durations;
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let model = Model::new(&scene, &plan).unwrap();
    let e = exact::solve(&model, &settings, None, None).unwrap_err();
    assert_eq!(code(e), "aerie::allocation::too_big_for_exact");
    // ... refused before the travel + balance start, which would have run first
    let start = aerie::allocation::Settings::default();
    let e = exact::allocate(&model, &settings, &start, None, &mut |_| {}).unwrap_err();
    assert_eq!(code(e), "aerie::allocation::too_big_for_exact");

    // arcas11's 0.9 kg parts with 2,100 UAVs: 2.2 million pairs each (the tables of carriers
    // took gigabytes, and a time quadratic in them, before the first node).
    let (_, _, model) = arcas(2_100);
    let e = exact::allocate(&model, &settings, &start, None, &mut |_| {}).unwrap_err();
    assert_eq!(code(e), "aerie::allocation::too_many_ways_for_exact");
}

/// The planner as a cost whose every run is long: planned without a deadline it takes
/// `SLOW`; by a deadline it runs up to it and answers late ([`Cost::cost_by`]).
struct SlowPlanner {
    undeadlined: std::sync::atomic::AtomicUsize,
    by_deadline: std::sync::atomic::AtomicUsize,
}

const SLOW: std::time::Duration = std::time::Duration::from_secs(5);

impl aerie::allocation::Cost for SlowPlanner {
    fn name(&self) -> &str {
        "slow planner"
    }
    fn cost(&self, model: &Model, candidate: &Candidate) -> Option<f64> {
        self.undeadlined
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        std::thread::sleep(SLOW);
        timing::makespan(model, candidate)?.ok()
    }
    fn cost_by(
        &self,
        _model: &Model,
        _candidate: &Candidate,
        _plan_order: &[usize],
        deadline: std::time::Instant,
    ) -> Result<Option<f64>, aerie::allocation::Late> {
        self.by_deadline
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        std::thread::sleep(deadline.saturating_duration_since(std::time::Instant::now()));
        Err(aerie::allocation::Late)
    }
}

#[test]
fn the_exact_modes_planner_runs_stop_at_its_time_limit() {
    // Each new best mission was planned with no deadline (`Cost::cost`): a plan of a large
    // mission takes seconds, and the exact mode ran on past its limit. It now plans by the
    // limit's deadline; a plan the limit cuts ends the search with its best so far (here the
    // travel + balance start), stopped by the time limit. (Not a speed test: the bound on the
    // wall time is ten times the limit.)
    let (_, _, model) = arcas(4);
    let slow = SlowPlanner {
        undeadlined: 0.into(),
        by_deadline: 0.into(),
    };
    let limit = exact::ExactSettings {
        time_limit: 0.3,
        ..exact::ExactSettings::default()
    };
    let start = aerie::allocation::Settings {
        step_limit: 100,
        ..aerie::allocation::Settings::default()
    };
    let clock = std::time::Instant::now();
    let done = exact::allocate(&model, &limit, &start, Some(&slow), &mut |_| {}).unwrap();
    let seconds = clock.elapsed().as_secs_f64();
    let count = |n: &std::sync::atomic::AtomicUsize| n.load(std::sync::atomic::Ordering::Relaxed);
    assert_eq!(count(&slow.undeadlined), 0, "planned without a deadline");
    assert_eq!(count(&slow.by_deadline), 1, "one plan, cut by the limit");
    let e = &done.exact;
    assert_eq!(e.stopped_by, Some(exact::ExactStop::TimeLimit), "{e:?}");
    assert!(!e.proven && e.improvements == 0, "{e:?}");
    let start_makespan = timing::makespan(&model, &done.start.candidate)
        .unwrap()
        .ok();
    assert_eq!(e.best.as_ref().map(|b| b.1), start_makespan);
    assert!(e.bound <= e.best.as_ref().unwrap().1, "{e:?}");
    assert!(seconds < 3.0, "{seconds} s for a limit of 0.3 s");
}
