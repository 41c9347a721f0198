//! The mission's reach checks: every UAV flies each trip it is given on a full battery
//! (`check_batteries`, after the allocation), and, before any planning, some UAV that may carry
//! each part flies its trip ([`check_reach`]).

use super::MissionError;
use crate::scene::{Durations, Location, Scene, Uav};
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
/// UAVs of one payload, speed and battery are one class (`ReachClasses`): a part is tried on
/// each class that may lift it, first on the UAV that flew the class's last trip, and a class
/// whose battery falls short of the part's trip even from a home on its way is passed over, so
/// a fleet that can build the structure costs parts × classes, not parts × UAVs (3,000 parts
/// and 10,000 UAVs took seconds). The closest UAV of a part no UAV reaches is looked for over
/// the whole fleet, once.
pub fn check_reach(scene: &Scene) -> Result<(), MissionError> {
    let Some(d) = scene.durations else {
        return Ok(());
    };
    let strongest = scene.uavs.iter().map(|u| u.payload).fold(0.0, f64::max);
    let places = scene.location_index();
    let mut classes = ReachClasses::new(&scene.uavs);
    for part in &scene.parts {
        let (Some(stock), Some(target)) = (part.stock, part.assembly_location) else {
            continue;
        };
        let pair = part.mass > strongest;
        let lifts = |u: &Uav| pair || u.payload >= part.mass;
        let shortfall = |u: &Uav| {
            let needed = trip(&places, &d, u, (stock, target), u.speed, pair);
            (needed - u.battery, needed)
        };
        // The trip's least flight, from a home on the way (the triangle inequality), less a
        // margin for its rounding: a UAV whose battery is short of it is short of the trip.
        let least = |u: &Uav| {
            let carry = match (places.get(&stock), places.get(&target)) {
                (Some(s), Some(t)) => s.travel_time(t, u.speed),
                _ => f64::INFINITY,
            };
            let (pick, place) = match pair {
                true => (d.cooperative_pick, d.cooperative_assembly),
                false => (d.pick, d.assembly),
            };
            (d.take_off + pick + place + d.landing + 2.0 * carry) * (1.0 - 1e-9)
        };
        let may = |u: &Uav| lifts(u) && least(u) <= u.battery;
        let reached = classes.any(&scene.uavs, may, |u| shortfall(u).0 <= 0.0);
        if reached {
            continue;
        }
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
    Ok(())
}

/// The fleet's UAVs grouped by payload, speed and battery (in the order of their first UAV;
/// each class's UAVs in fleet order), and in each the UAV that made the class's last trip.
struct ReachClasses {
    uavs: Vec<Vec<usize>>,
    last: Vec<usize>,
}

impl ReachClasses {
    fn new(fleet: &[Uav]) -> ReachClasses {
        let mut index: HashMap<[u64; 3], usize> = HashMap::new();
        let mut uavs: Vec<Vec<usize>> = Vec::new();
        for (i, u) in fleet.iter().enumerate() {
            let key = [u.payload, u.speed, u.battery].map(f64::to_bits);
            let class = *index.entry(key).or_insert_with(|| {
                uavs.push(Vec::new());
                uavs.len() - 1
            });
            uavs[class].push(i);
        }
        let last = vec![0; uavs.len()];
        ReachClasses { uavs, last }
    }

    /// Whether some UAV makes `trip`, tried only in the classes whose first UAV `may` (a test
    /// of what a class's UAVs share), first the class's last to make one, then the others.
    fn any(
        &mut self,
        fleet: &[Uav],
        may: impl Fn(&Uav) -> bool,
        trip: impl Fn(&Uav) -> bool,
    ) -> bool {
        for (class, last) in self.uavs.iter().zip(&mut self.last) {
            if !may(&fleet[class[0]]) {
                continue;
            }
            let order = std::iter::once(*last).chain((0..class.len()).filter(|k| k != last));
            for k in order {
                if trip(&fleet[class[k]]) {
                    *last = k;
                    return true;
                }
            }
        }
        false
    }
}
