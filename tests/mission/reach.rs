//! `mission::check_reach`, the check before any planning that some UAV that may carry each part
//! flies its trip on a full battery: against a reference written here from its definition (each
//! part in the scene's order, the closest of every UAV that may lift it), on fleets of a few
//! classes of UAVs (payload, speed, battery) with a home each; and on 3,000 parts and 10,000
//! UAVs, where it took seconds (parts × UAVs trips) before it tried UAVs by class.

use crate::support::candidates::Rng;
use aerie::mission::{self, MissionError};
use aerie::scene::{self, Scene};
use std::time::Instant;

/// The first part (in the scene's order) for which every UAV that may lift it (any UAV for a
/// part heavier than every payload) is short of its trip, with the UAV that comes closest
/// (the first of them in the fleet on a tie) and what the trip needs.
fn reference(scene: &Scene) -> Option<(String, String, f64, f64)> {
    let d = scene.durations.unwrap();
    let strongest = scene.uavs.iter().map(|u| u.payload).fold(0.0, f64::max);
    let places = scene.location_index();
    let at = |id: u32| places[&id];
    for part in &scene.parts {
        let pair = part.mass > strongest;
        let (pick, place) = match pair {
            true => (d.cooperative_pick, d.cooperative_assembly),
            false => (d.pick, d.assembly),
        };
        let (s, t) = (at(part.stock.unwrap()), at(part.assembly_location.unwrap()));
        let mut closest: Option<(&aerie::scene::Uav, f64, f64)> = None;
        for u in scene.uavs.iter().filter(|u| pair || u.payload >= part.mass) {
            let h = at(u.home);
            let v = u.speed;
            let needed = d.take_off
                + h.travel_time(s, v)
                + pick
                + s.travel_time(t, v)
                + place
                + t.travel_time(h, v)
                + d.landing;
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

fn checked(scene: &Scene) -> Option<(String, String, f64, f64)> {
    match mission::check_reach(scene) {
        Ok(()) => None,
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
fn ten_thousand_uavs_are_checked_against_three_thousand_parts_promptly() {
    // 30 million trips, each looking its three locations up: seconds before. Not a speed test:
    // the bound is many times what the check takes now on a loaded machine.
    let mut scene = grid_scene(3000).with_fleet(10_000).unwrap();
    let clock = Instant::now();
    mission::check_reach(&scene).unwrap();
    // all but the last UAV short of every trip: one class is passed over at once
    let last = scene.uavs.len() - 1;
    scene.uavs[..last].iter_mut().for_each(|u| u.battery = 10.0);
    mission::check_reach(&scene).unwrap();
    let seconds = clock.elapsed().as_secs_f64();
    assert!(seconds < 1.0, "{seconds:.2} s");
    // and without it, the closest of the fleet is named, for the first part
    scene.uavs[last].battery = 10.0;
    let (uav, part, capacity, _) = checked(&scene).unwrap();
    assert_eq!((part.as_str(), capacity), ("p0", 10.0));
    assert_eq!(Some(uav), reference(&scene).map(|r| r.0));
}
