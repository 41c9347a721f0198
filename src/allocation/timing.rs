//! The timing of a mission: when each UAV does what in the timed plan that the HTN planner
//! finds with `domains/uav_assembly.jshop` under Multi-Timeline Preprocessing, computed
//! directly from a candidate, in microseconds instead of a plan.
//!
//! The domain assembles one part after the other in the order of its precedence rule
//! ([`Model::ranks`]); MTP then starts each step when its UAVs are free (their `battery`
//! timelines) and, for the waits, when the part's dependencies are assembled (their `assembled`
//! timelines). So each UAV does its own parts in plan order, and a prefix of the plan has the
//! same times whatever follows it. [`Timeline`] replays that, step for step as the domain's
//! methods choose them (take-off, the flight to the stock, the waits, pick, carry and placing;
//! a battery swap at home when the trip would not leave enough charge to fly home and land;
//! the flight home and landing at the end), with the same floating-point operations in the
//! same order, so its makespan is the plan's (`tests/mission/optimise.rs` checks that against
//! the planner, on random candidates and on those a search visits). The bounds, the exact
//! search and the makespan objective's local search ([`TimingCost`]) are built on it; their
//! results are planned by the HTN planner, which must agree.

use super::bounds::Carriers;
use super::{Candidate, Cost, Model};
use crate::scene::Durations;
use std::time::Instant;

/// The name of the makespan objective in allocation.json.
pub const MAKESPAN: &str = "makespan";

/// Where a UAV is between two trips.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Place {
    Home,
    /// The assembly location of a part (index into [`Model::parts`]).
    Assembly(usize),
}

/// One UAV between two steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UavClock {
    /// End of its last step (0 before its first).
    pub time: f64,
    pub at: Place,
    pub landed: bool,
    pub battery: f64,
}

/// Why a mission cannot be flown: a UAV's full battery does not cover the trip of one of its
/// parts (the domain's `!!battery_too_small`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BatteryTooSmall {
    pub uav: usize,
    pub part: usize,
}

/// A mission being flown part by part: each UAV's clock, and when each part was assembled.
#[derive(Debug, Clone)]
pub struct Timeline<'m> {
    model: &'m Model,
    durations: Durations,
    pub uavs: Vec<UavClock>,
    /// End of each part's placing, `None` while it is not assembled.
    pub assembled: Vec<Option<f64>>,
}

impl<'m> Timeline<'m> {
    /// Every UAV landed at home with a full battery; `None` without the scene's durations.
    pub fn new(model: &'m Model) -> Option<Timeline<'m>> {
        Some(Timeline {
            model,
            durations: model.durations?,
            uavs: model
                .uavs
                .iter()
                .map(|u| UavClock {
                    time: 0.0,
                    at: Place::Home,
                    landed: true,
                    battery: u.battery,
                })
                .collect(),
            assembled: vec![None; model.parts.len()],
        })
    }

    pub fn model(&self) -> &'m Model {
        self.model
    }

    pub fn durations(&self) -> &Durations {
        &self.durations
    }

    /// Assembles part `p` with its carriers: one UAV, or two (in fleet order: the first is the
    /// first `assigned` fact's, as the problem generator writes them). Its dependencies must be
    /// assembled.
    pub fn assemble(&mut self, p: usize, carriers: &[usize]) -> Result<(), BatteryTooSmall> {
        let d = self.durations;
        let model = self.model;
        match *carriers {
            [u] => {
                self.prepare(u, None, p)?;
                self.fly_to_stock(u, p);
                self.wait_for_dependencies(u, p);
                let carry = model.carry_time(u, None, p);
                let c = &mut self.uavs[u];
                for step in [d.pick, carry, d.assembly] {
                    c.time += step;
                    c.battery -= step;
                }
                c.at = Place::Assembly(p);
                self.assembled[p] = Some(c.time);
            }
            [u, w] => {
                self.prepare(u, Some(w), p)?;
                self.prepare(w, Some(u), p)?;
                self.fly_to_stock(u, p);
                self.fly_to_stock(w, p);
                let meet = self.uavs[u].time.max(self.uavs[w].time);
                self.uavs[u].time = meet;
                self.uavs[w].time = meet;
                self.wait_for_dependencies(u, p);
                self.wait_for_dependencies(w, p);
                let carry = model.carry_time(u, Some(w), p);
                for step in [d.cooperative_pick, carry, d.cooperative_assembly] {
                    let start = self.uavs[u].time.max(self.uavs[w].time);
                    for x in [u, w] {
                        let c = &mut self.uavs[x];
                        c.time = start + step;
                        c.battery -= step;
                    }
                }
                for x in [u, w] {
                    self.uavs[x].at = Place::Assembly(p);
                }
                self.assembled[p] = self.uavs[u].time.into();
            }
            _ => panic!("a part has one or two carriers"),
        }
        Ok(())
    }

    /// The end of the mission: every UAV in the air flies home and lands; the makespan is the
    /// latest end of a step.
    pub fn finish(&self) -> f64 {
        (0..self.uavs.len())
            .map(|u| self.finish_time(u))
            .fold(0.0, f64::max)
    }

    /// When UAV `u` would be landed at home if it did nothing more.
    pub fn finish_time(&self, u: usize) -> f64 {
        let c = &self.uavs[u];
        if c.landed {
            return c.time;
        }
        let mut t = c.time;
        if c.at != Place::Home {
            t += self.model.to_home(u, c.at);
        }
        t + self.durations.landing
    }

    /// The charge UAV `u` would have left after the trip of part `p` from `from` starting with
    /// `battery`, flying home and landing (the domain's `trip_left`, legs in its order).
    fn trip_left(
        &self,
        u: usize,
        partner: Option<usize>,
        p: usize,
        from: Place,
        battery: f64,
    ) -> f64 {
        let d = &self.durations;
        let (pick, place) = match partner {
            Some(_) => (d.cooperative_pick, d.cooperative_assembly),
            None => (d.pick, d.assembly),
        };
        let m = self.model;
        battery
            - m.to_stock(u, from, p)
            - pick
            - m.carry_time(u, partner, p)
            - place
            - m.to_home(u, Place::Assembly(p))
            - d.landing
    }

    /// The domain's `prepare`: take off, or fly home and swap the battery first, so that the
    /// trip of `p` leaves enough charge to fly home and land.
    fn prepare(
        &mut self,
        u: usize,
        partner: Option<usize>,
        p: usize,
    ) -> Result<(), BatteryTooSmall> {
        let d = self.durations;
        let c = self.uavs[u];
        let capacity = self.model.uavs[u].battery;
        let full = capacity - d.take_off;
        if !c.landed && self.trip_left(u, partner, p, c.at, c.battery) >= 0.0 {
            return Ok(());
        }
        if c.landed && self.trip_left(u, partner, p, c.at, c.battery - d.take_off) >= 0.0 {
            self.step(u, d.take_off);
            self.uavs[u].landed = false;
            return Ok(());
        }
        if self.trip_left(u, partner, p, Place::Home, full) < 0.0 {
            return Err(BatteryTooSmall { uav: u, part: p });
        }
        if !c.landed {
            if c.at != Place::Home {
                let back = self.model.to_home(u, c.at);
                self.step(u, back);
                self.uavs[u].at = Place::Home;
            }
            self.step(u, d.landing);
        }
        let c = &mut self.uavs[u];
        c.time += d.battery_swap;
        c.battery = capacity;
        c.landed = false;
        self.step(u, d.take_off);
        Ok(())
    }

    /// A step of `u` alone taking `duration` (and as much charge).
    fn step(&mut self, u: usize, duration: f64) {
        let c = &mut self.uavs[u];
        c.time += duration;
        c.battery -= duration;
    }

    /// `u` flies to `p`'s stock.
    fn fly_to_stock(&mut self, u: usize, p: usize) {
        let leg = self.model.to_stock(u, self.uavs[u].at, p);
        self.step(u, leg);
    }

    /// `u` waits at `p`'s stock until each dependency is assembled (`!synchro_wait`).
    fn wait_for_dependencies(&mut self, u: usize, p: usize) {
        for &q in &self.model.parts[p].needs {
            let done = self.assembled[q].expect("a part's dependencies are assembled before it");
            let c = &mut self.uavs[u];
            c.time = c.time.max(done);
        }
    }
}

/// The makespan of a candidate's mission: its parts in the domain's order ([`Model::ranks`] of
/// its priority order), or why it cannot be flown. `None` without the scene's durations.
pub fn makespan(model: &Model, candidate: &Candidate) -> Option<Result<f64, BatteryTooSmall>> {
    let plan_order = model.plan_order(candidate.order.as_deref());
    makespan_in_order(model, candidate, &plan_order)
}

/// [`makespan`], given the candidate's plan order ([`Model::plan_order`] of its priority
/// order).
pub fn makespan_in_order(
    model: &Model,
    candidate: &Candidate,
    plan_order: &[usize],
) -> Option<Result<f64, BatteryTooSmall>> {
    let mut timeline = Timeline::new(model)?;
    for &p in plan_order {
        let carriers = match model.parts[p].tasks[..] {
            [t] => [candidate.assignment[t]; 2],
            [t, s] => {
                let (u, w) = (candidate.assignment[t], candidate.assignment[s]);
                [u.min(w), u.max(w)]
            }
            _ => unreachable!("a part has one or two tasks"),
        };
        let count = model.parts[p].tasks.len();
        if let Err(e) = timeline.assemble(p, &carriers[..count]) {
            return Some(Err(e));
        }
    }
    Some(Ok(timeline.finish()))
}

/// A first mission for the makespan objective: the parts in the domain's own order, each given
/// to the UAV (or pair) that would finish placing it earliest after the parts before it (ties:
/// the first in fleet order), list scheduling on the timeline. `None` without the scene's
/// durations, when some part has no carrier whose battery flies its trip, or when `deadline`
/// passes first (a two-UAV part of a fleet of m has m(m-1)/2 pairs to try: 50 million for
/// 10,000 UAVs; the clock is read every 4,096 of them).
pub fn earliest_finish(model: &Model, deadline: Option<Instant>) -> Option<Candidate> {
    let mut timeline = Timeline::new(model)?;
    let mut assignment = vec![0; model.tasks.len()];
    for p in model.plan_order(None) {
        let mut best: Option<(f64, Carriers)> = None;
        for (k, carriers) in Carriers::of(model, p).enumerate() {
            if k % CLOCK_EVERY == 0 && deadline.is_some_and(|d| Instant::now() >= d) {
                return None;
            }
            // Only the carriers' clocks and the part's end change: tried, then put back.
            let uavs = carriers.as_slice();
            let saved = carriers.uavs.map(|u| timeline.uavs[u]);
            let flies = timeline.assemble(p, uavs).is_ok();
            let end = timeline.assembled[p].take();
            for (&u, clock) in uavs.iter().zip(saved) {
                timeline.uavs[u] = clock;
            }
            if let Some(end) = end.filter(|_| flies)
                && best.is_none_or(|(b, _)| end < b)
            {
                best = Some((end, carriers));
            }
        }
        let (_, carriers) = best?;
        timeline
            .assemble(p, carriers.as_slice())
            .expect("its trip was flown just now");
        for (&t, &u) in model.parts[p].tasks.iter().zip(carriers.as_slice()) {
            assignment[t] = u;
        }
    }
    Some(Candidate {
        assignment,
        order: None,
    })
}

/// Ways to carry a part [`earliest_finish`] tries between two looks at the clock (some
/// microseconds each).
const CLOCK_EVERY: usize = 4096;

/// [`Cost`]: the makespan of a candidate's mission from this model ([`makespan`]), `None` when a
/// UAV's battery cannot fly one of its trips (or without the scene's durations). Microseconds
/// per candidate where the planner takes milliseconds, so the local search can try hundreds of
/// thousands; the optimiser then plans its result and checks that the planner agrees
/// ([`agrees`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct TimingCost;

impl Cost for TimingCost {
    fn name(&self) -> &str {
        MAKESPAN
    }

    fn cost(&self, model: &Model, candidate: &Candidate) -> Option<f64> {
        makespan(model, candidate)?.ok()
    }

    fn cost_in_order(
        &self,
        model: &Model,
        candidate: &Candidate,
        plan_order: &[usize],
    ) -> Option<f64> {
        makespan_in_order(model, candidate, plan_order)?.ok()
    }
}

/// Whether a planned makespan is the model's (to a relative 1e-6: the model repeats the
/// planner's floating-point operations, so in practice to the bit).
pub fn agrees(modelled: f64, planned: Option<f64>) -> bool {
    planned.is_some_and(|p| (p - modelled).abs() <= 1e-6 * modelled.abs().max(1.0))
}
