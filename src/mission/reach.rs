//! The mission's reach checks: every UAV flies each trip it is given on a full battery
//! (`check_batteries`, after the allocation), and, before any planning, some UAV that may carry
//! each part flies its trip ([`check_reach`]).

use super::MissionError;
use super::homes::HomeTree;
use crate::scene::{Durations, Location, Scene, Uav};
use std::cell::Cell;
use std::collections::HashMap;

/// The seconds of flight `u` needs for the trip of a part from `stock` to `target`: take off at
/// home, fly to the stock, pick it, carry it at `carry_speed`, place it, fly home, land (with
/// the two-UAV pick and placing for a pair). `places` is [`Scene::location_index`].
fn trip(
    places: &HashMap<u32, &Location>,
    d: &Durations,
    u: &Uav,
    (stock, target): (u32, u32),
    carry_speed: f64,
    pair: bool,
) -> f64 {
    let (pick, place) = if pair {
        (d.cooperative_pick, d.cooperative_assembly)
    } else {
        (d.pick, d.assembly)
    };
    let leg = |a, b, v| match (places.get(&a), places.get(&b)) {
        (Some(a), Some(b)) => a.travel_time(b, v),
        _ => f64::INFINITY,
    };
    d.take_off
        + leg(u.home, stock, u.speed)
        + pick
        + leg(stock, target, carry_speed)
        + place
        + leg(target, u.home, u.speed)
        + d.landing
}

/// Every UAV must fly the trip of each of its parts on a full battery ([`trip`], at the pair's
/// slower speed for a part two UAVs carry).
pub(super) fn check_batteries(
    scene: &Scene,
    carriers: &HashMap<String, Vec<String>>,
) -> Result<(), MissionError> {
    let Some(d) = scene.durations else {
        return Ok(());
    };
    let places = scene.location_index();
    let uavs: HashMap<&str, &Uav> = scene.uavs.iter().map(|u| (u.name.as_str(), u)).collect();
    let uav = |name: &str| uavs.get(name).copied();
    for part in &scene.parts {
        let Some(uavs) = carriers.get(&part.name) else {
            continue;
        };
        let (Some(stock), Some(target)) = (part.stock, part.assembly_location) else {
            continue;
        };
        let flying: Vec<_> = uavs.iter().filter_map(|n| uav(n)).collect();
        let carry_speed = flying.iter().map(|u| u.speed).fold(f64::MAX, f64::min);
        for u in &flying {
            let needed = trip(
                &places,
                &d,
                u,
                (stock, target),
                carry_speed,
                flying.len() == 2,
            );
            if needed > u.battery {
                return Err(MissionError::BatteryTooSmall {
                    uav: u.name.clone(),
                    part: part.name.clone(),
                    capacity: u.battery,
                    needed,
                });
            }
        }
    }
    Ok(())
}

/// Before any planning: some UAV that may carry each part (one whose payload lifts it, or, for a
/// part heavier than every payload, any UAV of a pair) flies its trip on a full battery, even
/// at its own speed (a pair flies no faster). A fleet for which some part has none cannot
/// build the structure whatever the allocation: the error names the UAV that comes closest.
/// Exact for a fleet of alike UAVs, a necessary condition for any fleet (the allocation's
/// `check_batteries` has the last word).
///
/// A part is tried first on the UAV that flew the last part's trip, then on the UAVs near its
/// trip, found in a k-d tree of the homes (`HomeTree`), whose bounds pass over only UAVs
/// that cannot fly it: a fleet that can build the structure costs about parts × log(UAVs)
/// trips, also when each UAV is of its own payload, speed and battery and reaches only the
/// parts near its home (10,000 parts and 1,000 such UAVs: 10 million trips before it). The
/// closest UAV of a part no UAV reaches is looked for over the whole fleet, once; what the
/// check did is its [`ReachStats`].
pub fn check_reach(scene: &Scene) -> Result<ReachStats, MissionError> {
    let trips = Cell::new(0);
    let mut fleet_scans = 0;
    let Some(d) = scene.durations else {
        return Ok(ReachStats::default());
    };
    let strongest = scene.uavs.iter().map(|u| u.payload).fold(0.0, f64::max);
    let places = scene.location_index();
    let homes = HomeTree::new(&scene.uavs, &scene.locations, &places, &d);
    let mut last = None;
    for part in &scene.parts {
        let (Some(stock), Some(target)) = (part.stock, part.assembly_location) else {
            continue;
        };
        let pair = part.mass > strongest;
        let lifts = |u: &Uav| pair || u.payload >= part.mass;
        let shortfall = |u: &Uav| {
            trips.set(trips.get() + 1);
            let needed = trip(&places, &d, u, (stock, target), u.speed, pair);
            (needed - u.battery, needed)
        };
        let flies = |i: usize| {
            let u: &Uav = &scene.uavs[i];
            lifts(u) && shortfall(u).0 <= 0.0
        };
        // a trip to or from a location the scene does not have is never flown
        if let (Some(s), Some(t)) = (places.get(&stock), places.get(&target)) {
            if last.is_some_and(flies) {
                continue;
            }
            last = homes.find((&s.position, &t.position), pair, part.mass, flies);
            if last.is_some() {
                continue;
            }
        }
        fleet_scans += 1;
        let closest = scene
            .uavs
            .iter()
            .filter(|u| lifts(u))
            .map(|u| (u, shortfall(u)))
            .min_by(|a, b| a.1.0.total_cmp(&b.1.0));
        if let Some((u, (short, needed))) = closest
            && short > 0.0
        {
            return Err(MissionError::BatteryTooSmall {
                uav: u.name.clone(),
                part: part.name.clone(),
                capacity: u.battery,
                needed,
            });
        }
    }
    Ok(ReachStats {
        trips: trips.get(),
        fleet_scans,
    })
}

/// What [`check_reach`] did (its cost; the verdict is the same whatever it is).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReachStats {
    /// The trips it worked out, a UAV's flight for a part against its battery.
    pub trips: usize,
    /// The parts for which it tried every UAV: a part that no UAV reaches (the error's), and
    /// one whose every trip against its battery is NaN (a NaN position); none when the search
    /// over the homes misses no UAV.
    pub fleet_scans: usize,
}
