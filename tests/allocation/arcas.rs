//! The paper's mission (arcas11): its own allocation scored, ours no worse on its objective,
//! determinism, the search's limits and reports, the cost-function hook, allocation.json.

use super::*;
use std::sync::atomic::{AtomicU64, Ordering};

fn arcas11() -> Model {
    let s = scene::arcas11();
    let plan = assembly::plan(&s).unwrap().plan;
    Model::new(&s, &plan).unwrap()
}

#[test]
fn the_papers_allocation_is_feasible_balanced_and_no_better_than_ours() {
    let model = arcas11();
    let paper = paper::candidate(&model, &paper::ARCAS11).unwrap();
    let weight = Settings::default().balance_weight;
    let theirs = allocation::evaluate(&model, &paper, weight, None);
    assert_eq!(theirs.hard, 0, "{theirs:?}");
    assert_eq!(
        theirs.balance, 0,
        "4, 3, 4 and 3 tasks: the most equal split of 14"
    );
    let carriers = paper.carriers(&model);
    let box001 = model.parts.iter().position(|p| p.name == "Box001").unwrap();
    assert_eq!(carriers[box001], [0, 3], "Box001 by uav1 and uav4");
    let ours = allocation::solve(&model, &Settings::default(), None, &mut |_| {}).unwrap();
    let ours = ours.allocation.score;
    assert!(ours.le(&theirs), "ours {ours:?} vs the paper's {theirs:?}");
    assert!(
        ours.travel < theirs.travel,
        "{} vs {}",
        ours.travel,
        theirs.travel
    );
}

#[test]
fn the_same_seed_gives_a_byte_identical_allocation_json() {
    let model = arcas11();
    let run = |seed| {
        let settings = Settings {
            seed,
            ..Settings::default()
        };
        let solved = allocation::solve(&model, &settings, None, &mut |_| {}).unwrap();
        json::to_json(&solved.allocation)
    };
    assert_eq!(run(7), run(7));
    let (s, plan) = generated(3, 60, 6);
    let model = Model::new(&s, &plan).unwrap();
    let run = |seed| {
        let settings = Settings {
            seed,
            step_limit: 3000,
            ..Settings::default()
        };
        let solved = allocation::solve(&model, &settings, None, &mut |_| {}).unwrap();
        (json::to_json(&solved.allocation), solved.candidate)
    };
    let (a, ca) = run(1);
    assert_eq!(a, run(1).0);
    let (b, cb) = run(2);
    assert_ne!(ca, cb, "two seeds, two searches");
    assert_ne!(a, b);
}

#[test]
fn late_acceptance_never_returns_worse_than_its_start() {
    let (s, plan) = generated(11, 40, 5);
    let model = Model::new(&s, &plan).unwrap();
    for seed in 0..4 {
        let settings = Settings {
            seed,
            step_limit: 2000,
            ..Settings::default()
        };
        let solved = allocation::solve(&model, &settings, None, &mut |_| {}).unwrap();
        let a = &solved.allocation;
        let search = a.search.as_ref().unwrap();
        assert!(a.score.le(&search.construction), "{a:?}");
        assert!(search.improvements > 0 && a.score.lt(&search.construction));
    }
}

#[test]
fn the_step_and_unimproved_limits_stop_the_search_and_are_reported() {
    let (s, plan) = generated(5, 30, 4);
    let model = Model::new(&s, &plan).unwrap();
    let mut reports = Vec::new();
    let settings = Settings {
        step_limit: 5000,
        unimproved_limit: u64::MAX,
        ..Settings::default()
    };
    let solved = allocation::solve(&model, &settings, None, &mut |p| reports.push(*p)).unwrap();
    let search = solved.allocation.search.unwrap();
    assert_eq!((search.steps, search.stopped_by), (5000, Stop::StepLimit));
    assert!(search.accepted <= 5000 && search.best_step < 5000);
    assert_eq!(
        reports.first().unwrap().phase,
        allocation::Phase::Construction
    );
    let last = reports.last().unwrap();
    assert_eq!(
        (last.phase, last.step),
        (allocation::Phase::LocalSearch, 5000)
    );
    assert_eq!(last.best, solved.allocation.score);
    assert!(reports.len() >= 5000 / 1024, "{} reports", reports.len());

    let settings = Settings {
        unimproved_limit: 300,
        ..Settings::default()
    };
    let search = allocation::solve(&model, &settings, None, &mut |_| {})
        .unwrap()
        .allocation
        .search
        .unwrap();
    assert_eq!(search.stopped_by, Stop::UnimprovedLimit);
    assert_eq!(search.steps, search.best_step + 1 + 300);

    let settings = Settings {
        time_limit: 1e-9,
        ..Settings::default()
    };
    let search = allocation::solve(&model, &settings, None, &mut |_| {})
        .unwrap()
        .allocation
        .search
        .unwrap();
    // A nanosecond is over before the construction's first look at the clock.
    assert_eq!(
        (search.stopped_by, search.steps),
        (Stop::TimeLimitInConstruction, 0)
    );
}

#[test]
fn a_fleet_of_one_uav_has_no_moves() {
    let s = site(
        &[("solo", [0.0, 0.0], 1.0, 1.0)],
        &[
            ("P", 0.5, [1.0, 0.0], [2.0, 0.0]),
            ("Q", 0.5, [3.0, 0.0], [2.0, 0.0]),
        ],
    );
    let model = Model::new(&s, &in_order(&s)).unwrap();
    let solved = allocation::solve(&model, &Settings::default(), None, &mut |_| {}).unwrap();
    let search = solved.allocation.search.unwrap();
    assert_eq!((search.stopped_by, search.steps), (Stop::NoMoves, 0));
}

/// A cost that counts its calls: the makespan-like maximum route length in tasks.
struct LongestRoute(AtomicU64);

impl Cost for LongestRoute {
    fn name(&self) -> &str {
        "longest route"
    }
    fn cost(&self, model: &Model, candidate: &Candidate) -> Option<f64> {
        self.0.fetch_add(1, Ordering::Relaxed);
        let mut n = vec![0; model.uavs.len()];
        candidate.assignment.iter().for_each(|&u| n[u] += 1);
        n.into_iter().max().map(f64::from)
    }
}

#[test]
fn a_cost_function_comes_first_and_its_evaluations_are_cached() {
    let model = arcas11();
    let cost = LongestRoute(AtomicU64::new(0));
    let settings = Settings {
        balance_weight: 0.0,
        step_limit: 4000,
        batch: 1,
        ..Settings::default()
    };
    let solved = allocation::solve(&model, &settings, Some(&cost), &mut |_| {}).unwrap();
    let a = &solved.allocation;
    assert_eq!(a.objective.name, "longest route");
    assert_eq!(
        a.score.cost,
        Some(4.0),
        "14 tasks on 4 UAVs: at best 4 on one"
    );
    let search = a.search.as_ref().unwrap();
    assert_eq!(search.evaluations, cost.0.load(Ordering::Relaxed));
    assert!(search.cache_hits > 0, "{search:?}");
    let looked_up = search.evaluations + search.cache_hits;
    assert!(
        looked_up <= search.steps + 1 && looked_up > search.steps / 2,
        "{search:?}"
    );
}

#[test]
fn batches_of_candidates_give_the_same_allocation_on_any_number_of_threads() {
    let (s, plan) = generated(9, 40, 6);
    let model = Model::new(&s, &plan).unwrap();
    let settings = Settings {
        step_limit: 3000,
        batch: 8,
        ..Settings::default()
    };
    let run = |threads: usize| {
        let cost = LongestRoute(AtomicU64::new(0));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let solved = pool
            .install(|| allocation::solve(&model, &settings, Some(&cost), &mut |_| {}))
            .unwrap();
        let search = solved.allocation.search.as_ref().unwrap();
        assert_eq!(search.evaluations, cost.0.load(Ordering::Relaxed));
        json::to_json(&solved.allocation)
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
    // A batch is not the sequential search: the dropped moves use the random stream too.
    let settings = Settings {
        batch: 1,
        ..settings
    };
    let cost = LongestRoute(AtomicU64::new(0));
    let sequential = allocation::solve(&model, &settings, Some(&cost), &mut |_| {}).unwrap();
    assert_ne!(json::to_json(&sequential.allocation), one);
}

#[test]
fn allocation_json_reads_back_and_names_what_does_not_match() {
    let model = arcas11();
    let solved = allocation::solve(&model, &Settings::default(), None, &mut |_| {}).unwrap();
    let text = json::to_json(&solved.allocation);
    let back = json::from_json(&text, "allocation.json", &model).unwrap();
    assert_eq!(back, solved.allocation);
    assert_eq!(json::to_candidate(&model, &back).unwrap(), solved.candidate);
    let e = json::from_json(&text.replacen("\"uav1\"", "\"uav9\"", 1), "a.json", &model);
    let e = e.unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::allocated_unknown_uav");
    assert!(
        e.to_string().starts_with("a.json: part `Box")
            && e.to_string().ends_with("`: UAV `uav9` is not in the scene"),
        "{e}"
    );
    let e = json::from_json(
        &text.replacen("\"Box004\"", "\"Box099\"", 1),
        "a.json",
        &model,
    );
    assert!(e.unwrap_err().to_string().contains("`Box099`"));
    let broken = text.replacen("\"scene\": \"arcas11\",", "\"scene\": arcas11,", 1);
    let e = json::from_json(&broken, "a.json", &model).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::json");
    assert!(e.to_string().starts_with("a.json:3:12: "), "{e}");
}

#[test]
fn a_given_allocation_that_does_not_fit_names_the_part_and_uav() {
    let model = arcas11();
    let given = |assigned: &[(&str, &[&str])]| {
        let e = paper::candidate(&model, assigned).unwrap_err();
        (code(&e), e.to_string())
    };
    let mut facts = paper::ARCAS11.to_vec();
    facts[0].0 = "uav9";
    assert_eq!(
        given(&facts),
        (
            "aerie::allocation::allocated_unknown_uav".into(),
            "the given allocation: part `Box003`: UAV `uav9` is not in the scene".into()
        )
    );
    // Box001 (two UAVs: uav1 and uav4) given to uav1 alone.
    let mut facts = paper::ARCAS11.to_vec();
    facts[3].1 = &["Box010", "Box005"];
    let (code_, said) = given(&facts);
    assert_eq!(code_, "aerie::allocation::uav_count");
    assert!(
        said.starts_with("the given allocation: part `Box001` needs 2 UAVs (")
            && said.ends_with("kg), the allocation gives 1"),
        "{said}"
    );
    let (code_, said) = given(&paper::ARCAS11[..3]);
    assert_eq!(code_, "aerie::allocation::uav_count", "{said}");
    let facts = [("uav1", &["Box001", "Box099"][..])];
    assert!(
        given(&facts).1.ends_with(
            "an assignment names part `Box099`, which is not in the scene's assembly plan"
        )
    );
    // Box007 (uav2's alone) left out.
    let mut facts = paper::ARCAS11.to_vec();
    facts[1].1 = &["Box002", "Box011"];
    assert_eq!(
        given(&facts),
        (
            "aerie::allocation::not_allocated".into(),
            "the given allocation: part `Box007` has no UAV".into()
        )
    );
}

/// The parts in the order of [`Model::ranks`].
fn sequence(model: &Model, priority: Option<&[usize]>) -> Vec<String> {
    let ranks = model.ranks(priority);
    let mut order: Vec<usize> = (0..model.parts.len()).collect();
    order.sort_by_key(|&p| ranks[p]);
    for &p in &order {
        for &q in &model.parts[p].needs {
            assert!(ranks[q] < ranks[p], "a part before what it needs");
        }
    }
    order
        .into_iter()
        .map(|p| model.parts[p].name.clone())
        .collect()
}

#[test]
fn uavs_visit_their_parts_in_the_order_the_htn_domain_assembles_them() {
    // The orders `domains/uav_assembly.jshop` plans for arcas11 (tests/uav_assembly.rs,
    // a_priority_order_is_followed): without priorities the bases, then the pillars (other
    // parts need them), then the rest, each group in the scene's order ...
    let model = arcas11();
    let boxes = |ks: &[u32]| -> Vec<String> { ks.iter().map(|k| format!("Box{k:03}")).collect() };
    assert_eq!(
        sequence(&model, None),
        boxes(&[1, 2, 8, 9, 10, 11, 3, 4, 5, 6, 7])
    );
    // ... and with a priority for every part, the assemblable part of highest priority.
    let wanted = boxes(&[2, 1, 11, 10, 4, 9, 8, 3, 5, 7, 6]);
    let index = |n: &String| model.parts.iter().position(|p| &p.name == n).unwrap();
    let priority: Vec<usize> = wanted.iter().map(index).collect();
    assert_eq!(sequence(&model, Some(&priority)), wanted);
    // A priority the preconditions hold back: Box003 first in priority still waits for its
    // four pillars, and until then the parts without a priority follow the rule.
    let box003 = index(&"Box003".to_string());
    assert_eq!(
        sequence(&model, Some(&[box003])),
        boxes(&[1, 2, 8, 9, 10, 11, 3, 4, 5, 6, 7])
    );
    let box004 = index(&"Box004".to_string());
    assert_eq!(
        sequence(&model, Some(&[box004])),
        boxes(&[1, 2, 8, 9, 10, 11, 4, 3, 5, 6, 7])
    );
    let solved = allocation::solve(&model, &Settings::default(), None, &mut |_| {}).unwrap();
    let seq = sequence(&model, None);
    for route in &solved.allocation.routes {
        let positions: Vec<usize> = route
            .visits
            .iter()
            .map(|v| seq.iter().position(|s| s == v).unwrap())
            .collect();
        assert!(positions.is_sorted(), "{route:?}");
    }
}
