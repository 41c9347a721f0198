//! The allocation problem as plain data: the parts to assemble (in assembly-plan order), the
//! tasks they make (a part heavier than the strongest payload becomes two half-weight tasks),
//! the UAVs, and the travel times between the locations a route visits.

use super::AllocationError;
use super::order::AssemblyOrder;
use super::timing::Place;
use super::travel::Travel;
use crate::assembly::AssemblyPlan;
use crate::scene::{Durations, Scene};
use std::collections::HashMap;

/// A part to assemble.
#[derive(Debug, Clone, PartialEq)]
pub struct PartInfo {
    pub name: String,
    /// Weight in kilograms.
    pub weight: f64,
    /// Location ids of its stock and assembly locations.
    pub stock: u32,
    pub assembly: u32,
    /// Parts (indices into [`Model::parts`]) that must be assembled before it.
    pub needs: Vec<usize>,
    /// Parts that need it (the converse of `needs`), in increasing order.
    pub needed_by: Vec<usize>,
    /// Its tasks (indices into [`Model::tasks`]): one, or two halves for a two-UAV carry.
    pub tasks: Vec<usize>,
}

/// A UAV of the fleet.
#[derive(Debug, Clone, PartialEq)]
pub struct UavInfo {
    pub name: String,
    /// Location id of its home.
    pub home: u32,
    /// Payload in kilograms.
    pub payload: f64,
    /// Cruise speed in m/s.
    pub speed: f64,
    /// Battery capacity (seconds of flight), also its charge at the start.
    pub battery: f64,
}

/// One UAV's share of a part: the whole part, or one half of a two-UAV carry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarryTask {
    /// Index into [`Model::parts`].
    pub part: usize,
    /// The weight this task carries: the part's, or half of it.
    pub weight: f64,
    /// For half of a two-UAV carry, the other half's task index.
    pub partner: Option<usize>,
}

/// The allocation problem of one scene and assembly plan.
#[derive(Debug, Clone)]
pub struct Model {
    /// The scene's name.
    pub scene: String,
    /// Parts in the scene's order.
    pub parts: Vec<PartInfo>,
    /// UAVs in the scene's order.
    pub uavs: Vec<UavInfo>,
    /// Tasks in part order (the two halves of a part next to each other).
    pub tasks: Vec<CarryTask>,
    /// The scene's `[durations]`, which the mission's timing needs ([`super::timing`]).
    pub durations: Option<Durations>,
    /// The UAVs of largest payload ([`strongest_two`]): a half's best partner is one of them.
    strongest: Vec<usize>,
    travel: Travel,
}

impl Model {
    /// Builds the problem: every operation of the assembly plan is a part to carry, weighed
    /// from the scene. A part heavier than the strongest UAV's payload becomes two half-weight
    /// tasks; errors name a part no pair can carry (and the two strongest UAVs), a part with no
    /// stock or assembly location, and a plan that does not match the scene's parts.
    pub fn new(scene: &Scene, plan: &AssemblyPlan) -> Result<Model, AllocationError> {
        if scene.uavs.is_empty() {
            return Err(AllocationError::NoUavs);
        }
        let locations = scene.location_index();
        let place = |id: u32, what: String| {
            locations
                .get(&id)
                .copied()
                .ok_or(AllocationError::UnknownLocation { what, id })
        };
        let index: HashMap<&str, usize> = scene
            .parts
            .iter()
            .enumerate()
            .map(|(i, p)| (p.name.as_str(), i))
            .collect();
        let mut operations = HashMap::new();
        for op in &plan.operations {
            if !index.contains_key(op.part.as_str()) {
                return Err(AllocationError::UnknownPart {
                    part: op.part.clone(),
                });
            }
            operations.insert(op.part.as_str(), op);
        }
        let uavs: Vec<UavInfo> = scene
            .uavs
            .iter()
            .map(|u| UavInfo {
                name: u.name.clone(),
                home: u.home,
                payload: u.payload,
                speed: u.speed,
                battery: u.battery,
            })
            .collect();
        let strongest = strongest_two(&uavs);
        let mut parts = Vec::with_capacity(scene.parts.len());
        let mut tasks = Vec::new();
        let mut stock_at = Vec::new();
        let mut assembly_at = Vec::new();
        for part in &scene.parts {
            let Some(op) = operations.get(part.name.as_str()) else {
                return Err(AllocationError::PartNotPlanned {
                    part: part.name.clone(),
                });
            };
            let missing = |what| AllocationError::NoLocation {
                part: part.name.clone(),
                what,
            };
            let stock = part.stock.ok_or_else(|| missing("stock"))?;
            let assembly = part.assembly_location.ok_or_else(|| missing("assembly"))?;
            stock_at.push(place(stock, format!("part `{}`", part.name))?);
            assembly_at.push(place(assembly, format!("part `{}`", part.name))?);
            let weight = part.mass;
            let p = parts.len();
            let first = &uavs[strongest[0]];
            let task_ids = if weight <= first.payload {
                tasks.push(CarryTask {
                    part: p,
                    weight,
                    partner: None,
                });
                vec![tasks.len() - 1]
            } else {
                let Some(second) = strongest.get(1).map(|&s| &uavs[s]) else {
                    return Err(AllocationError::NeedsPair {
                        part: part.name.clone(),
                        weight,
                        uav: first.name.clone(),
                        payload: first.payload,
                    });
                };
                if weight > first.payload + second.payload {
                    return Err(AllocationError::TooHeavy {
                        part: part.name.clone(),
                        weight,
                        first: first.name.clone(),
                        first_payload: first.payload,
                        second: second.name.clone(),
                        second_payload: second.payload,
                    });
                }
                let t = tasks.len();
                for partner in [t + 1, t] {
                    tasks.push(CarryTask {
                        part: p,
                        weight: weight / 2.0,
                        partner: Some(partner),
                    });
                }
                vec![t, t + 1]
            };
            parts.push(PartInfo {
                name: part.name.clone(),
                weight,
                stock,
                assembly,
                needs: op
                    .preconditions
                    .iter()
                    .filter_map(|n| index.get(n.as_str()).copied())
                    .collect(),
                needed_by: Vec::new(),
                tasks: task_ids,
            });
        }
        for p in 0..parts.len() {
            for q in parts[p].needs.clone() {
                parts[q].needed_by.push(p);
            }
        }
        let homes = uavs
            .iter()
            .map(|u| place(u.home, format!("UAV `{}`", u.name)))
            .collect::<Result<Vec<_>, _>>()?;
        let travel = Travel::new(&uavs, &homes, &stock_at, &assembly_at);
        Ok(Model {
            scene: scene.name.clone(),
            parts,
            uavs,
            tasks,
            durations: scene.durations,
            strongest,
            travel,
        })
    }

    /// The UAVs that may carry a task given where its partner half is (if it has one): a
    /// single task needs the payload for the whole part; a half needs a UAV other than its
    /// partner's whose payload, with the partner's, carries the part.
    pub fn can_carry(&self, task: usize, uav: usize, partner_uav: Option<usize>) -> bool {
        let t = &self.tasks[task];
        let weight = self.parts[t.part].weight;
        match partner_uav {
            None if t.partner.is_none() => self.uavs[uav].payload >= weight,
            // The strongest other UAV, if any pair with `uav` carries it.
            None => self
                .strongest
                .iter()
                .find(|&&v| v != uav)
                .is_some_and(|&v| self.uavs[uav].payload + self.uavs[v].payload >= weight),
            Some(v) => v != uav && self.uavs[uav].payload + self.uavs[v].payload >= weight,
        }
    }

    /// The order in which the mission assembles the parts, so the order in which every UAV
    /// visits its own: the precedence rule of `domains/uav_assembly.jshop` (the paper's), whose
    /// HTN planner assembles one part at a time. Next comes, of the parts not yet assembled,
    /// the assemblable part earliest in `priority` (parts without a place in it have no
    /// priority); else a part without preconditions; else a part whose preconditions are all
    /// assembled; among the last two, first a part that another part needs, then the others,
    /// ties in the scene's order (the order of the problem's `object` facts). Returns each
    /// part's position in that order.
    pub fn ranks(&self, priority: Option<&[usize]>) -> Vec<usize> {
        AssemblyOrder::new(self, priority).into_rank()
    }

    /// The parts in the order the mission assembles them ([`Model::ranks`]).
    pub fn plan_order(&self, priority: Option<&[usize]>) -> Vec<usize> {
        AssemblyOrder::new(self, priority).into_sequence()
    }

    /// Flight time of a route: home, then the stock and assembly location of each part in
    /// turn, then home again. `visits` are task indices in visit order; `partner(t)` is the
    /// UAV carrying the other half of a two-UAV task (the carry flies at the pair's speed).
    pub(crate) fn route_time(
        &self,
        uav: usize,
        visits: &[usize],
        partner: impl Fn(usize) -> Option<usize>,
    ) -> f64 {
        let tr = &self.travel;
        let (Some(&first), Some(&last)) = (visits.first(), visits.last()) else {
            return 0.0;
        };
        let mut time = tr.start(uav, self.tasks[first].part);
        for (k, &t) in visits.iter().enumerate() {
            let p = self.tasks[t].part;
            time += tr.carry(uav, partner(t), p);
            if let Some(&next) = visits.get(k + 1) {
                time += tr.link(uav, p, self.tasks[next].part);
            }
        }
        time + tr.finish(uav, self.tasks[last].part)
    }
}

impl Model {
    /// Flight time of UAV `u` alone from `from` to part `p`'s stock location.
    pub(crate) fn to_stock(&self, u: usize, from: Place, p: usize) -> f64 {
        match from {
            Place::Home => self.travel.start(u, p),
            Place::Assembly(q) => self.travel.link(u, q, p),
        }
    }

    /// Flight time of UAV `u` (with the UAV `partner`, at the slower speed) carrying part `p`
    /// from its stock to its assembly location.
    pub(crate) fn carry_time(&self, u: usize, partner: Option<usize>, p: usize) -> f64 {
        self.travel.carry(u, partner, p)
    }

    /// Flight time of UAV `u` alone from `from` back to its home.
    pub(crate) fn to_home(&self, u: usize, from: Place) -> f64 {
        match from {
            Place::Home => 0.0,
            Place::Assembly(q) => self.travel.finish(u, q),
        }
    }

    /// Flight time of UAV `u` over `metres` (a leg that long takes as long as
    /// [`Model::to_stock`] says).
    pub(crate) fn flight_time(&self, u: usize, metres: f64) -> f64 {
        self.travel.over(u, metres)
    }

    /// Per part p, the shortest distance to its stock from another part's assembly location
    /// (infinite in a one-part mission) and the longest from any part's, its own too: UAV u's
    /// shortest and longest such legs take [`Model::flight_time`] these. Parts² steps, once.
    pub(crate) fn legs_to_stock(&self) -> Vec<(f64, f64)> {
        self.travel.legs_to_stock()
    }
}

/// Indices of the two UAVs of largest payload (first the strongest; ties by fleet order).
fn strongest_two(uavs: &[UavInfo]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..uavs.len()).collect();
    order.sort_by(|&a, &b| uavs[b].payload.total_cmp(&uavs[a].payload).then(a.cmp(&b)));
    order.truncate(2);
    order
}
