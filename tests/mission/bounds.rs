//! The makespan lower bounds (`allocation::bounds`) are valid: on random small missions (random
//! fleets, parts, dependencies, durations and batteries small enough to force swaps) every
//! allocation and part order is tried, and at every prefix of every mission the bound is at
//! most that mission's makespan (so the root bound is at most the optimum, and no node the
//! exact mode cuts could have led to a better mission); the exact mode proves the brute
//! force's optimum. On arcas11 and tower30, random missions and the list schedule keep the
//! same property. The work bound's thresholds tested before they are computed give the bound
//! computed at every threshold, bit for bit, on random missions of 33 to 64 parts.

use crate::support::candidates::{self, Rng};
use aerie::allocation::bounds::{Bound, Carriers, Tables, Thresholds};
use aerie::allocation::timing::{self, Timeline};
use aerie::allocation::{Candidate, Model, exact};
use aerie::assembly::{Action, AssemblyPlan, Operation};
use aerie::scene::{self, Direction, Durations, Scene};
use proptest::prelude::*;
use std::fmt::Write;

/// A UAV: payload, speed, battery, home.
type U = (f64, f64, f64, [f64; 2]);
/// A part: weight, stock, assembly location, and a mask of the earlier parts it needs.
type P = (f64, [f64; 2], [f64; 2], u64);

fn mission(uavs: &[U], parts: &[P], durations: Durations) -> Model {
    let mut t = String::from("name = \"random\"\n");
    let mut id = 0;
    let mut loc = |t: &mut String, kind: &str, [x, y]: [f64; 2]| {
        id += 1;
        let _ = writeln!(
            t,
            "[[location]]\nid = {id}\nkind = \"{kind}\"\nposition = [{x}, {y}, 0.0]"
        );
        id
    };
    for (k, &(payload, speed, battery, home)) in uavs.iter().enumerate() {
        let h = loc(&mut t, "home", home);
        let _ = writeln!(
            t,
            "[[uav]]\nname = \"u{k}\"\nhome = {h}\npayload = {payload}\nspeed = {speed}\nbattery = {battery}"
        );
    }
    for (k, &(weight, stock, at, _)) in parts.iter().enumerate() {
        let (s, a) = (loc(&mut t, "stock", stock), loc(&mut t, "assembly", at));
        let _ = writeln!(
            t,
            "[[part]]\nname = \"P{k}\"\nshape = {{ box = [0.1, 0.1, 0.1] }}\nposition = [{}, 0.0, 0.05]\nmass = {weight}\nstock = {s}\nassembly_location = {a}",
            k as f64 * 0.5
        );
    }
    let mut scene = scene::parse(&t, "random.toml", ".".as_ref()).unwrap();
    scene.durations = Some(durations);
    let plan = AssemblyPlan {
        operations: parts
            .iter()
            .enumerate()
            .map(|(k, &(_, _, _, needs))| Operation {
                part: format!("P{k}"),
                action: Action::Base,
                preconditions: (0..k)
                    .filter(|&q| needs & (1 << q) != 0)
                    .map(|q| format!("P{q}"))
                    .collect(),
                approach: Direction::Up,
            })
            .collect(),
    };
    Model::new(&scene, &plan).unwrap()
}

/// Flies a candidate part by part, checking at every prefix (the whole mission first) that the
/// bound of what is left is at most the mission's makespan; `None` when a battery cannot fly
/// a trip.
fn checked_makespan(model: &Model, tables: &Tables, candidate: &Candidate) -> Option<f64> {
    let makespan = timing::makespan(model, candidate).unwrap().ok()?;
    let mut timeline = Timeline::new(model).unwrap();
    let mut left = vec![true; model.parts.len()];
    for p in model.plan_order(candidate.order.as_deref()) {
        let bound = tables.bound(&timeline, &left);
        assert!(
            bound.value <= makespan + 1e-9,
            "{bound:?} above the makespan {makespan} of {candidate:?} with {left:?} left"
        );
        let mut carriers: Vec<usize> = model.parts[p]
            .tasks
            .iter()
            .map(|&t| candidate.assignment[t])
            .collect();
        carriers.sort();
        timeline.assemble(p, &carriers).unwrap();
        left[p] = false;
    }
    assert_eq!(timeline.finish(), makespan);
    Some(makespan)
}

/// Every allocation (each part by each UAV or pair that can carry it) and every order of the
/// parts that keeps their dependencies.
fn every_mission(model: &Model) -> Vec<Candidate> {
    let n = model.parts.len();
    let mut orders: Vec<Vec<usize>> = vec![vec![]];
    for _ in 0..n {
        orders = orders
            .into_iter()
            .flat_map(|o| {
                (0..n)
                    .filter(|p| !o.contains(p))
                    .filter(|&p| model.parts[p].needs.iter().all(|q| o.contains(q)))
                    .map(|p| [o.clone(), vec![p]].concat())
                    .collect::<Vec<_>>()
            })
            .collect();
    }
    let mut assignments = vec![vec![0; model.tasks.len()]];
    for p in 0..n {
        assignments = assignments
            .into_iter()
            .flat_map(|a| {
                Carriers::of(model, p).map(move |c| {
                    let mut a = a.clone();
                    for (&t, &u) in model.parts[p].tasks.iter().zip(c.as_slice()) {
                        a[t] = u;
                    }
                    a
                })
            })
            .collect();
    }
    assignments
        .iter()
        .flat_map(|a| {
            orders.iter().map(|o| Candidate {
                assignment: a.clone(),
                order: Some(o.clone()),
            })
        })
        .collect()
}

fn uavs() -> impl Strategy<Value = Vec<U>> {
    prop::collection::vec(
        (
            0.3f64..1.5,
            0.5f64..3.0,
            60.0f64..600.0,
            (-10.0f64..10.0, -10.0f64..10.0),
        )
            .prop_map(|(p, s, b, (x, y))| (p, s, b, [x, y])),
        2..4,
    )
}

fn parts() -> impl Strategy<Value = Vec<P>> {
    prop::collection::vec(
        (
            0.05f64..2.0,
            (-10.0f64..10.0, -10.0f64..10.0),
            (-10.0f64..10.0, -10.0f64..10.0),
            any::<u8>().prop_map(u64::from),
        )
            .prop_map(|(w, (sx, sy), (ax, ay), needs)| (w, [sx, sy], [ax, ay], needs)),
        1..6,
    )
}

fn durations() -> impl Strategy<Value = Durations> {
    prop::array::uniform7(0.5f64..20.0).prop_map(|d| Durations {
        take_off: d[0],
        pick: d[1],
        assembly: d[2],
        landing: d[3],
        cooperative_pick: d[4],
        cooperative_assembly: d[5],
        battery_swap: d[6],
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn no_mission_is_shorter_than_its_bound_and_the_exact_mode_finds_the_best(
        uavs in uavs(), parts in parts(), durations in durations()
    ) {
        let heaviest = parts.iter().map(|p| p.0).fold(0.0, f64::max);
        let mut payloads: Vec<f64> = uavs.iter().map(|u| u.0).collect();
        payloads.sort_by(|a, b| b.total_cmp(a));
        prop_assume!(heaviest <= payloads[0] + payloads[1]);
        let model = mission(&uavs, &parts, durations);
        let tables = Tables::new(&model).unwrap();
        let best = every_mission(&model)
            .iter()
            .filter_map(|c| checked_makespan(&model, &tables, c))
            .fold(f64::INFINITY, f64::min);
        let settings = exact::ExactSettings::default();
        let proof = exact::solve(&model, &settings, None, None).unwrap();
        prop_assert!(proof.proven);
        match proof.best {
            Some((_, m)) => {
                prop_assert!((m - best).abs() <= 1e-9 * best, "exact {m}, brute force {best}");
                prop_assert!(proof.root.value <= best + 1e-9, "{:?} above {best}", proof.root);
            }
            None => prop_assert!(best.is_infinite(), "exact found none, brute force {best}"),
        }
    }
}

fn scene_with(scene: Scene, uavs: usize) -> Model {
    let scene = scene.with_fleet(uavs).unwrap();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    Model::new(&scene, &plan).unwrap()
}

#[test]
fn random_missions_and_the_list_schedule_of_larger_scenes_stay_above_their_bounds() {
    let tower = || scene::load_mission("problems/tower30/scene.toml".as_ref()).unwrap();
    let cases = [2, 3, 4, 6]
        .map(|u| (scene_with(scene::arcas11_mission(), u), 300))
        .into_iter()
        .chain([4, 8].map(|u| (scene_with(tower(), u), 60)));
    for (model, count) in cases {
        let tables = Tables::new(&model).unwrap();
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ model.uavs.len() as u64);
        let greedy = timing::earliest_finish(&model, None).unwrap();
        let flown = (0..count)
            .map(|k| candidates::candidate(&model, &mut rng, k % 2 == 1))
            .chain([greedy])
            .filter_map(|c| checked_makespan(&model, &tables, &c))
            .count();
        assert!(flown > count / 2, "{} of {count} flown", flown);
    }
}

/// Missions of 33 to 64 parts (longer than the trip lists the work bound computes at every
/// threshold anyway), each part needing about one in sixteen of the earlier ones, with a
/// fleet any two of which carry any part.
fn long_missions() -> impl Strategy<Value = (Vec<U>, Vec<P>, Durations, u64)> {
    let uav = (
        0.6f64..1.5,
        0.5f64..3.0,
        60.0f64..2000.0,
        (-10.0f64..10.0, -10.0f64..10.0),
    )
        .prop_map(|(p, s, b, (x, y))| (p, s, b, [x, y]));
    let part = (
        0.05f64..1.2,
        (-10.0f64..10.0, -10.0f64..10.0),
        (-10.0f64..10.0, -10.0f64..10.0),
        prop::array::uniform4(any::<u64>()),
    )
        .prop_map(|(w, (sx, sy), (ax, ay), m)| (w, [sx, sy], [ax, ay], m[0] & m[1] & m[2] & m[3]));
    (
        prop::collection::vec(uav, 2..6),
        prop::collection::vec(part, 33..64),
        durations(),
        any::<u64>(),
    )
}

fn bits(b: &Bound) -> [u64; 4] {
    [b.value, b.chain, b.work, b.pairs].map(f64::to_bits)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn the_tested_thresholds_give_the_bound_of_every_threshold_bit_for_bit(
        (uavs, parts, durations, seed) in long_missions()
    ) {
        let model = mission(&uavs, &parts, durations);
        let tables = Tables::new(&model).unwrap();
        let mut rng = Rng(seed | 1);
        let mut timeline = Timeline::new(&model).unwrap();
        let mut left = vec![true; model.parts.len()];
        // The whole mission, then every fifth prefix of a random mission (UAVs busy till
        // different times, some landed, some not, batteries spent).
        for (k, p) in model.plan_order(None).into_iter().enumerate() {
            if k % 5 == 0 {
                let every = tables.bound_with(&timeline, &left, Thresholds::Every);
                let tested = tables.bound_with(&timeline, &left, Thresholds::Tested);
                prop_assert_eq!(bits(&every), bits(&tested), "{:?} {:?} after {}", every, tested, k);
                prop_assert_eq!(bits(&tables.bound(&timeline, &left)), bits(&tested));
            }
            let ways: Vec<Carriers> = Carriers::of(&model, p).collect();
            let carriers = ways[rng.below(ways.len())];
            if timeline.assemble(p, carriers.as_slice()).is_err() {
                break;
            }
            left[p] = false;
        }
    }
}
