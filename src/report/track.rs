//! Where the UAVs fly: per UAV, its flights between locations in time order, read from the
//! schedule, and its place at any instant.
//!
//! The rule (the step schema of `domains/uav_assembly.jshop`, `domains/README.md`): a step
//! whose operator starts with `!move` and whose last two arguments are locations flies its
//! UAVs from the first of them to the second, from the step's start to its end (`!move U FROM
//! TO`, and `!move2 U W P FROM TO` for two UAVs carrying a part together: a cooperative leg);
//! a UAV is at the last place it flew to between flights, and at its home before its first.

use crate::scene::{Location, Scene};
use crate::temporal::{Schedule, TimedStep};
use std::collections::HashMap;

/// One flight of one UAV.
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    /// Position of the step in `schedule.steps`.
    pub step: usize,
    pub start: f64,
    pub end: f64,
    pub from: u32,
    pub to: u32,
    /// Two UAVs fly it together, carrying a part.
    pub cooperative: bool,
}

/// One UAV's flights.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    pub uav: String,
    /// Where it is before its first flight.
    pub home: u32,
    pub legs: Vec<Leg>,
}

/// A printed argument that is a location id of the scene (`places`: its
/// [`Scene::location_index`]).
fn location(places: &HashMap<u32, &Location>, arg: &str) -> Option<u32> {
    let x: f64 = arg.parse().ok()?;
    let id = x as u32;
    (x.fract() == 0.0 && x >= 0.0 && places.contains_key(&id)).then_some(id)
}

/// The flight of a step: `(from, to)`.
fn flight(places: &HashMap<u32, &Location>, step: &TimedStep) -> Option<(u32, u32)> {
    if !step.operator.trim_start_matches('!').starts_with("move") {
        return None;
    }
    let [.., a, b] = step.args.as_slice() else {
        return None;
    };
    Some((location(places, a)?, location(places, b)?))
}

/// Every UAV's track, in the fleet's order.
pub fn tracks(scene: &Scene, schedule: &Schedule) -> Vec<Track> {
    let places = scene.location_index();
    // Each row's steps (once each, in schedule order), in one pass over the schedule.
    let mut by_row: HashMap<&str, Vec<(usize, &TimedStep)>> = HashMap::new();
    for (i, s) in schedule.steps.iter().enumerate() {
        for row in &s.rows {
            let steps = by_row.entry(row.as_str()).or_default();
            if steps.last().is_none_or(|&(j, _)| j != i) {
                steps.push((i, s));
            }
        }
    }
    scene
        .uavs
        .iter()
        .map(|u| {
            let mut mine = by_row.get(u.name.as_str()).cloned().unwrap_or_default();
            mine.sort_by(|a, b| a.1.start.total_cmp(&b.1.start).then(a.0.cmp(&b.0)));
            let legs = mine
                .into_iter()
                .filter_map(|(i, s)| {
                    let (from, to) = flight(&places, s)?;
                    Some(Leg {
                        step: i,
                        start: s.start,
                        end: s.end,
                        from,
                        to,
                        cooperative: s.rows.len() > 1,
                    })
                })
                .collect();
            Track {
                uav: u.name.clone(),
                home: u.home,
                legs,
            }
        })
        .collect()
}

impl Track {
    /// Where the UAV is at time `t` (x, y, z in metres): on the leg it flies then, else at the
    /// end of its last leg, else at home. Looks up only the one or two locations it needs.
    pub fn position(&self, scene: &Scene, t: f64) -> [f64; 3] {
        let at = |id: u32| {
            scene
                .location(id)
                .map_or([0.0; 3], |l| [l.position.x, l.position.y, l.position.z])
        };
        let mut here = self.home;
        for leg in &self.legs {
            if t < leg.start {
                break;
            }
            if t < leg.end && leg.end > leg.start {
                let (a, b) = (at(leg.from), at(leg.to));
                let f = (t - leg.start) / (leg.end - leg.start);
                return [0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * f);
            }
            here = leg.to;
        }
        at(here)
    }
}
