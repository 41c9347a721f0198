//! `mission::check_reach`, the check before any planning that some UAV that may carry each part
//! flies its trip on a full battery: against a reference written here from its definition (each
//! part in the scene's order, the closest of every UAV that may lift it), on fleets of a few
//! classes of UAVs (payload, speed, battery) with a home each; and on 3,000 parts and 10,000
//! UAVs, where it took seconds (parts × UAVs trips) before it tried UAVs by class; against an
//! all-pairs reference on random scenes of UAVs of their own classes (the search over the homes
//! misses none), and on 10,000 parts and 1,000 such UAVs, each near a few parts.

use crate::support::candidates::Rng;
use aerie::mission::{self, MissionError};
use aerie::scene::{self, Scene};
use proptest::prelude::*;
use std::collections::HashMap;

type Places<'a> = HashMap<u32, &'a scene::Location>;

/// The first part (in the scene's order) for which every UAV that may lift it (any UAV for a
/// part heavier than every payload) is short of its trip, with the UAV that comes closest
/// (the first of them in the fleet on a tie) and what the trip needs.
fn reference(scene: &Scene) -> Option<(String, String, f64, f64)> {
    let strongest = scene.uavs.iter().map(|u| u.payload).fold(0.0, f64::max);
    let places = scene.location_index();
    for part in &scene.parts {
        let pair = part.mass > strongest;
        let mut closest: Option<(&scene::Uav, f64, f64)> = None;
        for u in scene.uavs.iter().filter(|u| pair || u.payload >= part.mass) {
            let needed = trip(scene, &places, part, u, pair);
            let short = needed - u.battery;
            if closest.is_none_or(|c| short < c.1) {
                closest = Some((u, short, needed));
            }
        }
        if let Some((u, short, needed)) = closest
            && short > 0.0
        {
            return Some((u.name.clone(), part.name.clone(), u.battery, needed));
        }
    }
    None
}

/// The seconds of flight `u` needs for the trip of `part` (with the two-UAV pick and placing
/// when `pair`): take off, fly to the stock, pick, carry, place, fly home, land. `places` is
/// `scene.location_index()`.
fn trip(scene: &Scene, places: &Places, part: &scene::Part, u: &scene::Uav, pair: bool) -> f64 {
    let d = scene.durations.unwrap();
    let at = |id: u32| places[&id];
    let (pick, place) = match pair {
        true => (d.cooperative_pick, d.cooperative_assembly),
        false => (d.pick, d.assembly),
    };
    let (s, t) = (at(part.stock.unwrap()), at(part.assembly_location.unwrap()));
    let (h, v) = (at(u.home), u.speed);
    d.take_off
        + h.travel_time(s, v)
        + pick
        + s.travel_time(t, v)
        + place
        + t.travel_time(h, v)
        + d.landing
}

fn checked(scene: &Scene) -> Option<(String, String, f64, f64)> {
    match mission::check_reach(scene) {
        Ok(_) => None,
        Err(MissionError::BatteryTooSmall {
            uav,
            part,
            capacity,
            needed,
        }) => Some((uav, part, capacity, needed)),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn the_reach_check_names_the_first_part_out_of_reach_and_the_closest_uav() {
    let mut rng = Rng(0x05ee_d0f7_eac4);
    let (mut passed, mut refused) = (0, 0);
    for case in 0..300 {
        let uavs = 2 + case % 9;
        let mut scene = scene::arcas11_mission().with_fleet(uavs).unwrap();
        // a few classes: homes differ within one
        for u in &mut scene.uavs {
            u.payload = [0.3, 0.6, 1.0][rng.below(3)];
            u.speed = [0.5, 1.0, 1.5][rng.below(3)];
            u.battery = [50.0, 65.0, 80.0, 100.0][rng.below(4)];
        }
        let expected = reference(&scene);
        assert_eq!(checked(&scene), expected, "case {case}: {:?}", scene.uavs);
        match expected {
            None => passed += 1,
            Some(_) => refused += 1,
        }
    }
    assert!(
        passed > 20 && refused > 20,
        "{passed} passed, {refused} refused"
    );
}

/// A scene of `parts` boxes in a grid, with generated locations and four alike UAVs.
fn grid_scene(parts: usize) -> Scene {
    let mut toml = String::from(
        "name = \"grid\"\n[durations]\ntake_off = 5.0\npick = 8.0\nassembly = 10.0\n\
         landing = 5.0\ncooperative_pick = 12.0\ncooperative_assembly = 15.0\n\
         battery_swap = 30.0\n[site]\n[fleet]\ncount = 4\npayload = 0.6\nspeed = 1.0\n\
         battery = 100000.0\n",
    );
    for k in 0..parts {
        let (x, y) = ((k % 60) as f64 * 0.5, (k / 60) as f64 * 0.5);
        toml += &format!(
            "[[part]]\nname = \"p{k}\"\nshape = {{ box = [0.2, 0.2, 0.2] }}\n\
             position = [{x}, {y}, 0.1]\nmass = 0.5\n"
        );
    }
    scene::parse_mission(&toml, "grid.toml", ".".as_ref()).unwrap()
}

#[test]
fn ten_thousand_uavs_are_checked_against_three_thousand_parts_in_a_trip_a_part() {
    // 30 million trips, each looking its three locations up: seconds before
    let mut scene = grid_scene(3000).with_fleet(10_000).unwrap();
    let alike = mission::check_reach(&scene).unwrap();
    // all but the last UAV short of every trip: passed over without trying them
    let last = scene.uavs.len() - 1;
    scene.uavs[..last].iter_mut().for_each(|u| u.battery = 10.0);
    let one = mission::check_reach(&scene).unwrap();
    eprintln!("XX {alike:?} {one:?}");
    assert!(
        alike.trips <= 3000 && one.trips <= 3000,
        "{alike:?} {one:?}"
    );
    // and without it, the closest of the fleet is named, for the first part
    scene.uavs[last].battery = 10.0;
    let (uav, part, capacity, _) = checked(&scene).unwrap();
    assert_eq!((part.as_str(), capacity), ("p0", 10.0));
    assert_eq!(Some(uav), reference(&scene).map(|r| r.0));
}

type Point = [f64; 3];

/// `grid_scene(parts.len())` with its locations and fleet replaced: part k's stock and assembly
/// location at `parts[k].0` and `.1`, of mass `parts[k].2`; one UAV per entry of `uavs` (home,
/// payload, speed, battery), each at a home of its own.
fn spread(parts: &[(Point, Point, f64)], uavs: &[(Point, f64, f64, f64)]) -> Scene {
    let mut scene = grid_scene(parts.len());
    let location = |id: usize, kind, at: Point| scene::Location {
        id: id as u32,
        kind,
        position: at.into(),
        area: None,
    };
    let (stock, assembly, home) = (
        scene::LocationKind::Stock,
        scene::LocationKind::Assembly,
        scene::LocationKind::Home,
    );
    let n = parts.len();
    scene.locations = parts
        .iter()
        .enumerate()
        .flat_map(|(k, &(s, t, _))| {
            [
                location(2 * k + 1, stock, s),
                location(2 * k + 2, assembly, t),
            ]
        })
        .chain(
            uavs.iter()
                .enumerate()
                .map(|(j, u)| location(2 * n + 1 + j, home, u.0)),
        )
        .collect();
    for (k, (part, &(_, _, mass))) in scene.parts.iter_mut().zip(parts).enumerate() {
        (part.stock, part.assembly_location) = (Some(2 * k as u32 + 1), Some(2 * k as u32 + 2));
        part.mass = mass;
    }
    scene.uavs = uavs
        .iter()
        .enumerate()
        .map(|(j, &(_, payload, speed, battery))| scene::Uav {
            name: format!("uav{}", j + 1),
            home: (2 * n + 1 + j) as u32,
            payload,
            speed,
            battery,
        })
        .collect();
    scene
}

fn point(scale: f64) -> impl Strategy<Value = Point> {
    [-50.0..50.0f64, -50.0..50.0f64, 0.0..10.0f64].prop_map(move |p| p.map(|x| x * scale))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// Every UAV with a class (payload, speed, battery) of its own and a battery for a part
    /// `k`'s trip: exactly its need for a third of them (reached with nothing to spare), short
    /// of it for the others (which may reach other parts); its home anywhere, or on the line
    /// of part `k`'s stock and assembly location, beyond them (where the trip is as short as
    /// the tree's bound: `2|h-m| + |s-t|`); coordinates far from the origin too. The check
    /// names what the all-pairs reference names: a UAV its search over the homes missed would
    /// show as a part refused.
    #[test]
    fn the_reach_check_agrees_with_all_pairs_on_random_scenes(
        scale in prop_oneof![Just(1.0), Just(0.01), Just(1e5)],
        parts in prop::collection::vec(
            (point(1.0), point(1.0), prop_oneof![Just(0.3), Just(0.5), Just(0.8), Just(2.0)]),
            1..8,
        ),
        uavs in prop::collection::vec(
            (
                0usize..8,
                // the home: anywhere (Err), or on the line of part k's locations, `Ok(beyond)`
                // times half their distance from their midpoint
                prop_oneof![
                    point(1.0).prop_map(Err),
                    prop_oneof![1.0..4.0, -4.0..-1.0].prop_map(Ok),
                ],
                prop_oneof![Just(0.3), Just(0.6), Just(1.0)],
                prop_oneof![4 => 0.2..3.0f64, 1 => Just(-1.0)],
                prop_oneof![1 => Just(1.0), 2 => 0.3..1.0f64, 1 => Just(f64::INFINITY)],
            ),
            1..12,
        ),
    ) {
        let at = |p: Point| p.map(|x| x * scale);
        let parts: Vec<_> = parts.iter().map(|&(s, t, m)| (at(s), at(t), m)).collect();
        let strongest = uavs.iter().map(|u| u.2).fold(0.0, f64::max);
        let mut fleet = Vec::new();
        for &(k, home, payload, speed, _) in &uavs {
            let (s, t, _) = parts[k % parts.len()];
            let home = match home {
                Err(h) => at(h),
                Ok(beyond) => [0, 1, 2].map(|i| (s[i] + t[i]) / 2.0 + beyond * (t[i] - s[i]) / 2.0),
            };
            fleet.push((home, payload, speed, 0.0));
        }
        let scene = spread(&parts, &fleet);
        let places = scene.location_index();
        for (j, &(k, _, _, _, share)) in uavs.iter().enumerate() {
            let k = k % parts.len();
            let (part, u) = (&scene.parts[k], &scene.uavs[j]);
            fleet[j].3 = trip(&scene, &places, part, u, parts[k].2 > strongest) * share;
        }
        let scene = spread(&parts, &fleet);
        let expected = reference(&scene);
        prop_assert_eq!(checked(&scene), expected.clone(), "{:?}", scene.uavs);
        // and finds a UAV for each part before the first refused (if any) without trying the
        // whole fleet: a UAV the search missed would be found by that scan
        let refused = expected.map(|e| scene.parts.iter().position(|p| p.name == e.1).unwrap());
        let mut reached = scene.clone();
        reached.parts.truncate(refused.unwrap_or(parts.len()));
        let stats = mission::check_reach(&reached).unwrap();
        prop_assert_eq!(stats.fleet_scans, 0, "{:?}", scene.uavs);
    }
}

#[test]
fn ten_thousand_parts_and_a_thousand_uavs_of_their_own_classes_each_near_home_are_checked() {
    // parts over a square kilometre, each stock 1 m from its assembly location; 1,000 UAVs in a
    // grid over it, each of its own speed and battery, a battery for trips within about 35 m of
    // its home: a few UAVs reach each part, the others are far. parts x UAVs = 10 million trips
    // tried (2 s) before the search over the homes; now about one a part (3 ms).
    let mut parts: Vec<_> = (0..10_000)
        .map(|k| {
            let (x, y) = ((k % 100) as f64 * 10.0, (k / 100) as f64 * 10.0);
            ([x, y, 0.0], [x + 1.0, y, 0.0], 0.5)
        })
        .collect();
    let uavs: Vec<_> = (0..1_000)
        .map(|j| {
            let at = [(j % 32) as f64 * 32.0, (j / 32) as f64 * 32.0, 0.0];
            let speed = 1.0 + j as f64 * 1e-4;
            (at, 0.6, speed, 28.0 + 70.0 / speed + j as f64 * 1e-6)
        })
        .collect();
    let scene = spread(&parts, &uavs);
    let stats = mission::check_reach(&scene).unwrap();
    // 12,834 on 24 December 2026: about one UAV a part
    assert!(stats.trips < 50_000 && stats.fleet_scans == 0, "{stats:?}");
    // the last part's stock 4 km away: out of reach, the closest UAV named
    let far = parts.len() - 1;
    parts[far].0 = [4000.0, 4000.0, 0.0];
    let scene = spread(&parts, &uavs);
    let refused = checked(&scene).unwrap();
    assert_eq!(refused.1, format!("p{far}"));
    assert_eq!(Some(refused), reference(&scene));
}
