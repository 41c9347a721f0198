//! The allocation stage: First Fit Decreasing on hand-worked cases, the hard constraints on
//! random fleets, determinism, the search's limits, errors, allocation.json, the paper's
//! allocation (`aerie allocate` is tested in tests/cli/allocate.rs).

use aerie::allocation::{
    self, AllocationError, Candidate, Cost, Model, Settings, Stop, json, paper,
};
use aerie::assembly::{self, Action, AssemblyPlan, Operation};
use aerie::scene::{self, Direction, Scene};
use miette::Diagnostic;
use proptest::prelude::*;
use std::fmt::Write;

/// A UAV for [`site`]: name, home position, payload, speed.
type U<'a> = (&'a str, [f64; 2], f64, f64);
/// A part for [`site`]: name, weight, stock position, assembly position.
type P<'a> = (&'a str, f64, [f64; 2], [f64; 2]);

/// A scene on the ground plane: every UAV with its home, every part (a small box) with its
/// stock and assembly locations.
fn site(uavs: &[U], parts: &[P]) -> Scene {
    let mut t = String::from("name = \"hand\"\n");
    let mut id = 0;
    let mut loc = |t: &mut String, kind: &str, [x, y]: [f64; 2]| {
        id += 1;
        let _ = write!(
            t,
            "[[location]]\nid = {id}\nkind = \"{kind}\"\nposition = [{x}, {y}, 0.0]\n"
        );
        id
    };
    for &(name, home, payload, speed) in uavs {
        let h = loc(&mut t, "home", home);
        let _ = write!(
            t,
            "[[uav]]\nname = \"{name}\"\nhome = {h}\npayload = {payload}\nspeed = {speed}\nbattery = 1000.0\n"
        );
    }
    for (k, &(name, weight, stock, at)) in parts.iter().enumerate() {
        let s = loc(&mut t, "stock", stock);
        let a = loc(&mut t, "assembly", at);
        let _ = write!(
            t,
            "[[part]]\nname = \"{name}\"\nshape = {{ box = [0.1, 0.1, 0.1] }}\nposition = [{}, 0.0, 0.05]\nmass = {weight}\nstock = {s}\nassembly_location = {a}\n",
            k as f64 * 0.5
        );
    }
    scene::parse(&t, "hand.toml", ".".as_ref()).unwrap()
}

/// The parts assembled in the scene's order, none needing another.
fn in_order(scene: &Scene) -> AssemblyPlan {
    AssemblyPlan {
        operations: scene
            .parts
            .iter()
            .map(|p| Operation {
                part: p.name.clone(),
                action: Action::Base,
                preconditions: vec![],
                approach: Direction::Up,
            })
            .collect(),
    }
}

/// Only the construction (no local search step).
fn ffd(balance_weight: f64) -> Settings {
    Settings {
        balance_weight,
        step_limit: 0,
        ..Settings::default()
    }
}

fn uavs_of(solved: &allocation::Solved, part: &str) -> Vec<String> {
    let p = solved.allocation.parts.iter().find(|p| p.part == part);
    p.unwrap().uavs.clone()
}

fn routes(solved: &allocation::Solved) -> Vec<(String, Vec<String>)> {
    let r = &solved.allocation.routes;
    r.iter()
        .map(|r| (r.uav.clone(), r.visits.clone()))
        .collect()
}

fn strs(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// Two UAVs of payload 1 at x = 0 (A) and x = 10 (B); a 1.5 kg part H half-way (split, so one
/// half each: both UAVs are as far from it, the first half goes to A, the first UAV), a
/// 0.9 kg part X and a 0.3 kg part Z near A. Worked out by hand (distances in m, speed 1):
/// X costs A 1.44 s more (B 9.08 s); Z then costs A 3.24 s more (B 7.12 s) but gives A three
/// tasks to B's one: balance 10 + 4 - 8 = 2.
fn hand() -> Scene {
    site(
        &[("A", [0.0, 0.0], 1.0, 1.0), ("B", [10.0, 0.0], 1.0, 1.0)],
        &[
            ("H", 1.5, [5.0, 0.0], [5.0, 1.0]),
            ("X", 0.9, [1.0, 0.0], [1.0, 1.0]),
            ("Z", 0.3, [2.0, 0.0], [2.0, 1.0]),
        ],
    )
}

#[test]
fn ffd_without_balance_puts_both_light_parts_on_the_nearer_uav() {
    let s = hand();
    let model = Model::new(&s, &in_order(&s)).unwrap();
    assert_eq!(model.tasks.len(), 4, "H splits into two halves");
    let solved = allocation::solve(&model, &ffd(0.0), None, &mut |_| {}).unwrap();
    assert_eq!(uavs_of(&solved, "H"), ["A", "B"]);
    assert_eq!(
        routes(&solved),
        [
            ("A".into(), strs(&["H", "X", "Z"])),
            ("B".into(), strs(&["H"]))
        ]
    );
    let (r2, r5, r17) = (2f64.sqrt(), 5f64.sqrt(), 17f64.sqrt());
    let a = 5.0 + 1.0 + r17 + 1.0 + r2 + 1.0 + r5;
    let b = 5.0 + 1.0 + 26f64.sqrt();
    let score = solved.allocation.score;
    assert!((score.travel - (a + b)).abs() < 1e-9, "{score:?}");
    assert_eq!(score.balance, 2);
    assert_eq!(score.hard, 0);
}

#[test]
fn ffd_with_balance_gives_the_last_part_to_the_idle_uav() {
    let s = hand();
    let model = Model::new(&s, &in_order(&s)).unwrap();
    let solved = allocation::solve(&model, &ffd(10.0), None, &mut |_| {}).unwrap();
    assert_eq!(
        routes(&solved),
        [
            ("A".into(), strs(&["H", "X"])),
            ("B".into(), strs(&["H", "Z"]))
        ]
    );
    assert_eq!(solved.allocation.score.balance, 0);
}

#[test]
fn ffd_puts_a_part_only_one_uav_can_lift_on_it_even_when_far() {
    // Y (0.8 kg) is next to A, but only B lifts 0.8 kg; Q (0.2 kg) then goes to A: 4.65 s
    // (home, stock, assembly, home: sqrt 2 + 1 + sqrt 5), against 5.85 s more for B's route
    // (sqrt 442 + 1 + sqrt 8 + 1 + 18 - 38).
    let s = site(
        &[("A", [0.0, 0.0], 0.5, 1.0), ("B", [20.0, 0.0], 1.0, 1.0)],
        &[
            ("Q", 0.2, [-1.0, 1.0], [-1.0, 2.0]),
            ("Y", 0.8, [1.0, 0.0], [2.0, 0.0]),
        ],
    );
    let model = Model::new(&s, &in_order(&s)).unwrap();
    let solved = allocation::solve(&model, &ffd(0.0), None, &mut |_| {}).unwrap();
    assert_eq!(
        routes(&solved),
        [("A".into(), strs(&["Q"])), ("B".into(), strs(&["Y"]))]
    );
}

#[test]
fn a_split_part_goes_to_a_pair_whose_payloads_carry_it() {
    // P (1.4 kg) needs two UAVs; only C (1.0) with A (0.5) or B (0.5) carries it: A + B (1.0)
    // cannot, although A and B are nearest.
    let s = site(
        &[
            ("A", [0.0, 0.0], 0.5, 1.0),
            ("B", [0.0, 1.0], 0.5, 1.0),
            ("C", [30.0, 0.0], 1.0, 2.0),
        ],
        &[("P", 1.4, [1.0, 0.0], [1.0, 1.0])],
    );
    let model = Model::new(&s, &in_order(&s)).unwrap();
    for settings in [ffd(0.0), Settings::default()] {
        let solved = allocation::solve(&model, &settings, None, &mut |_| {}).unwrap();
        let mut uavs = uavs_of(&solved, "P");
        uavs.sort();
        assert!(uavs == ["A", "C"] || uavs == ["B", "C"], "{uavs:?}");
    }
}

#[test]
fn a_cooperative_carry_flies_at_the_slower_speed() {
    // One part carried by A (speed 1) and B (speed 2): its 4 m carry takes 4 s for both.
    let s = site(
        &[("A", [0.0, 0.0], 1.0, 1.0), ("B", [0.0, 0.0], 1.0, 2.0)],
        &[("P", 1.5, [0.0, 3.0], [4.0, 3.0])],
    );
    let model = Model::new(&s, &in_order(&s)).unwrap();
    let solved = allocation::solve(&model, &ffd(0.0), None, &mut |_| {}).unwrap();
    let r = &solved.allocation.routes;
    assert!((r[0].travel - (3.0 + 4.0 + 5.0)).abs() < 1e-12, "{r:?}");
    assert!((r[1].travel - (1.5 + 4.0 + 2.5)).abs() < 1e-12, "{r:?}");
}

fn code(e: &AllocationError) -> String {
    e.code().map(|c| c.to_string()).unwrap_or_default()
}

#[test]
fn a_part_no_pair_can_carry_names_itself_and_the_two_strongest_uavs() {
    let s = site(
        &[
            ("weak", [0.0, 0.0], 0.4, 1.0),
            ("strong", [1.0, 0.0], 1.2, 1.0),
            ("middle", [2.0, 0.0], 1.0, 1.0),
        ],
        &[
            ("Light", 0.3, [1.0, 1.0], [1.0, 2.0]),
            ("Anvil", 2.5, [2.0, 1.0], [2.0, 2.0]),
        ],
    );
    let e = Model::new(&s, &in_order(&s)).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::too_heavy");
    assert_eq!(
        e.to_string(),
        "part `Anvil` weighs 2.5 kg, more than the two strongest UAVs can carry together \
         (strong 1.2 kg + middle 1 kg)"
    );
}

#[test]
fn a_heavy_part_in_a_fleet_of_one_needs_a_second_uav() {
    let s = site(
        &[("solo", [0.0, 0.0], 1.0, 1.0)],
        &[("Big", 1.5, [1.0, 1.0], [1.0, 2.0])],
    );
    let e = Model::new(&s, &in_order(&s)).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::needs_pair");
    assert!(e.to_string().contains("`Big`") && e.to_string().contains("solo"));
}

#[test]
fn masses_in_messages_are_rounded_for_display() {
    // 0.1 + 0.2 kg was said as 0.30000000000000004 kg.
    let s = site(
        &[("solo", [0.0, 0.0], 0.25, 1.0)],
        &[("Sum", 0.1 + 0.2, [1.0, 1.0], [1.0, 2.0])],
    );
    let e = Model::new(&s, &in_order(&s)).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::needs_pair");
    let said = e.to_string();
    assert!(
        said.starts_with("part `Sum` weighs 0.3 kg, more than solo's payload of 0.25 kg"),
        "{said}"
    );
}

#[test]
fn a_scene_without_uavs_or_locations_is_an_error() {
    let two = |u: &[U]| site(u, &[("P", 0.2, [1.0, 0.0], [2.0, 0.0])]);
    let s = two(&[]);
    let e = Model::new(&s, &in_order(&s)).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::no_uavs");
    let mut s = two(&[("A", [0.0, 0.0], 1.0, 1.0)]);
    s.parts[0].stock = None;
    let e = Model::new(&s, &in_order(&s)).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::no_location");
    assert_eq!(e.to_string(), "part `P` has no stock location");
    let mut s = two(&[("A", [0.0, 0.0], 1.0, 1.0)]);
    s.parts[0].assembly_location = Some(99);
    let e = Model::new(&s, &in_order(&s)).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::unknown_location");
}

#[test]
fn a_plan_of_other_parts_is_an_error() {
    let s = hand();
    let mut plan = in_order(&s);
    plan.operations.pop();
    let e = Model::new(&s, &plan).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::part_not_planned");
    assert_eq!(
        e.to_string(),
        "the assembly plan does not assemble part `Z`"
    );
    plan = in_order(&s);
    plan.operations[2].part = "W".into();
    let e = Model::new(&s, &plan).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::unknown_part");
    assert_eq!(
        e.to_string(),
        "the assembly plan assembles part `W`, which the scene does not have"
    );
}

#[test]
fn an_allocation_file_that_cannot_be_read_is_named() {
    let s = hand();
    let model = Model::new(&s, &in_order(&s)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("allocation.json");
    let e = json::load(&missing, &model).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::io");
    assert_eq!(
        e.to_string(),
        format!("{}: no such file", missing.display())
    );
    // a folder is not a file either
    let e = json::load(dir.path(), &model).unwrap_err();
    assert_eq!(code(&e), "aerie::allocation::io");
    assert!(e.to_string().contains("not a regular file"), "{e}");
}

#[test]
fn settings_out_of_range_are_errors() {
    let s = hand();
    let model = Model::new(&s, &in_order(&s)).unwrap();
    for settings in [
        Settings {
            history: 0,
            ..Settings::default()
        },
        Settings {
            balance_weight: -1.0,
            ..Settings::default()
        },
        Settings {
            time_limit: f64::NAN,
            ..Settings::default()
        },
    ] {
        let e = allocation::solve(&model, &settings, None, &mut |_| {}).unwrap_err();
        assert_eq!(code(&e), "aerie::allocation::setting");
    }
}

mod arcas;
mod limits;
mod order;
mod orders;
mod props;

/// A seeded random stack (`aerie::assembly::generate`) with a site by the scene's rule and
/// `uavs` UAVs of 4 kg payload (the heaviest generated boxes, up to 6.75 kg, need two), its
/// parts assembled in the scene's order.
pub(crate) fn generated(seed: u64, parts: usize, uavs: usize) -> (Scene, AssemblyPlan) {
    let text = assembly::generate::random_stack(seed, parts);
    let mut s = scene::parse(&text, "generated", ".".as_ref()).unwrap();
    s.generate_site(&scene::SiteRule::default(), uavs);
    let fleet = scene::FleetRule {
        count: uavs,
        payload: 4.0,
        speed: 1.0,
        battery: 1000.0,
    };
    s.uavs = fleet.uavs(&s.locations).unwrap();
    let plan = in_order(&s);
    (s, plan)
}
