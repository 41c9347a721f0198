//! Lower bounds on the makespan of a mission, over every allocation and part order, from any
//! point of its [`Timeline`] (the whole mission: every UAV landed at home at time 0).
//!
//! Each holds for every plan of `domains/uav_assembly.jshop` because of how such a plan flies:
//! a UAV does one step at a time, each trip goes home or an assembly location → the part's
//! stock → its assembly location, a two-UAV part keeps both UAVs busy from its pick to its
//! placing, a part is picked only after its dependencies are placed, and every UAV ends landed
//! at home. Flights are straight lines, so a detour (another part first, a battery swap at
//! home) never makes a leg shorter (the triangle inequality).
//!
//! * **chain**: the dependency chain of minimal trips. A part is placed no earlier than its
//!   carriers can reach its stock (from where they are now), nor than its dependencies are
//!   placed, plus its pick, carry and placing; then its carriers still fly home and land.
//! * **work**: the work left over the fleet. Each part left costs its carriers at least the
//!   shortest flight to its stock from any place a UAV can come from, plus its pick, carry and
//!   placing (twice for a two-UAV part); filled into the UAVs' free time after their clocks,
//!   each ending with the shortest flight home and landing.
//! * **pairs**: what the cooperative pairs force. At most ⌊UAVs/2⌋ two-UAV parts are carried
//!   at once, so their pick-carry-placing times, shared over that many pairs, follow the
//!   earliest moment a pair can start and precede the last flight home.

use super::Model;
use super::timing::{Place, Timeline};

/// A makespan lower bound and the bounds it is the largest of, in seconds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bound {
    pub value: f64,
    pub chain: f64,
    pub work: f64,
    pub pairs: f64,
}

impl Bound {
    /// `(makespan - bound) / bound`: how far a makespan is at most from the optimum.
    pub fn gap(&self, makespan: f64) -> f64 {
        if self.value > 0.0 {
            (makespan - self.value) / self.value
        } else {
            0.0
        }
    }
}

/// One way to carry a part: one UAV, or two (in fleet order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Carriers {
    pub uavs: [usize; 2],
    pub count: usize,
}

impl Carriers {
    pub fn as_slice(&self) -> &[usize] {
        &self.uavs[..self.count]
    }
}

/// What the bounds need of a model, computed once.
#[derive(Debug, Clone)]
pub struct Tables {
    /// Per part, every way to carry it, and the pick + carry + placing time of each.
    pub options: Vec<Vec<(Carriers, f64)>>,
    /// Per part, the work of its cheapest way: per carrier, the shortest flight to its stock
    /// from home or any other part's assembly location, plus the handling.
    work: Vec<f64>,
    /// `back[u][p]`: UAV u's flight home from part p's assembly location, and landing.
    back: Vec<Vec<f64>>,
    /// Parts in an order where each comes after its dependencies.
    pub topological: Vec<usize>,
}

impl Tables {
    /// `None` without the scene's durations.
    pub fn new(model: &Model) -> Option<Tables> {
        let d = model.durations?;
        let (n, m) = (model.parts.len(), model.uavs.len());
        let mut options = Vec::with_capacity(n);
        let mut work = Vec::with_capacity(n);
        for (p, part) in model.parts.iter().enumerate() {
            let mut ways = Vec::new();
            let first = part.tasks[0];
            let inbound = |u: usize| {
                (0..n)
                    .filter(|&q| q != p)
                    .map(|q| model.to_stock(u, Place::Assembly(q), p))
                    .fold(model.to_stock(u, Place::Home, p), f64::min)
            };
            let mut cheapest = f64::INFINITY;
            if part.tasks.len() == 1 {
                for u in (0..m).filter(|&u| model.can_carry(first, u, None)) {
                    let handle = d.pick + model.carry_time(u, None, p) + d.assembly;
                    cheapest = cheapest.min(inbound(u) + handle);
                    ways.push((
                        Carriers {
                            uavs: [u, u],
                            count: 1,
                        },
                        handle,
                    ));
                }
            } else {
                for u in 0..m {
                    for w in (u + 1..m).filter(|&w| model.can_carry(first, u, Some(w))) {
                        let handle = d.cooperative_pick
                            + model.carry_time(u, Some(w), p)
                            + d.cooperative_assembly;
                        cheapest = cheapest.min(inbound(u) + inbound(w) + 2.0 * handle);
                        ways.push((
                            Carriers {
                                uavs: [u, w],
                                count: 2,
                            },
                            handle,
                        ));
                    }
                }
            }
            options.push(ways);
            work.push(cheapest);
        }
        let back = (0..m)
            .map(|u| {
                (0..n)
                    .map(|p| model.to_home(u, Place::Assembly(p)) + d.landing)
                    .collect()
            })
            .collect();
        Some(Tables {
            options,
            work,
            back,
            topological: topological(model),
        })
    }

    /// The bounds from a point of a mission where the parts with `left[p]` remain.
    pub fn bound(&self, timeline: &Timeline, left: &[bool]) -> Bound {
        let model = timeline.model();
        let d = timeline.durations();
        let m = model.uavs.len();
        let clocks = &timeline.uavs;
        let mut finish = (0..m).map(|u| timeline.finish_time(u)).fold(0.0, f64::max);
        // chain
        let mut placed: Vec<f64> = timeline
            .assembled
            .iter()
            .map(|a| a.unwrap_or(0.0))
            .collect();
        let arrival = |u: usize, p: usize| {
            let c = &clocks[u];
            let take_off = if c.landed { d.take_off } else { 0.0 };
            c.time + take_off + model.to_stock(u, c.at, p)
        };
        let mut chain: f64 = 0.0;
        for &p in &self.topological {
            if !left[p] {
                continue;
            }
            let ready = model.parts[p]
                .needs
                .iter()
                .map(|&q| placed[q])
                .fold(0.0, f64::max);
            let (mut earliest, mut end) = (f64::INFINITY, f64::INFINITY);
            for (carriers, handle) in &self.options[p] {
                let uavs = carriers.as_slice();
                let start = uavs.iter().map(|&u| arrival(u, p)).fold(ready, f64::max);
                let done = start + handle;
                let home = uavs.iter().map(|&u| self.back[u][p]).fold(0.0, f64::max);
                earliest = earliest.min(done);
                end = end.min(done + home);
            }
            placed[p] = earliest;
            chain = chain.max(end);
        }
        // work, filled into the UAVs' free time
        let left_work: f64 = (0..left.len())
            .filter(|&p| left[p])
            .map(|p| self.work[p])
            .sum();
        let mut bases: Vec<f64> = (0..m)
            .map(|u| {
                let c = &clocks[u];
                if c.landed {
                    return c.time;
                }
                let here = model.to_home(u, c.at) + d.landing;
                let later = (0..left.len())
                    .filter(|&p| left[p])
                    .map(|p| self.back[u][p])
                    .fold(here, f64::min);
                c.time + later
            })
            .collect();
        let work = water_level(&mut bases, left_work);
        // pairs
        let slots = m / 2;
        let pair_time: f64 = (0..left.len())
            .filter(|&p| left[p] && model.parts[p].tasks.len() == 2)
            .map(|p| {
                self.options[p]
                    .iter()
                    .map(|(_, h)| *h)
                    .fold(f64::INFINITY, f64::min)
            })
            .sum();
        let pairs = if pair_time > 0.0 && slots > 0 {
            let start = (0..left.len())
                .filter(|&p| left[p] && model.parts[p].tasks.len() == 2)
                .flat_map(|p| self.options[p].iter().map(move |(c, _)| (p, *c)))
                .map(|(p, c)| {
                    c.as_slice()
                        .iter()
                        .map(|&u| arrival(u, p))
                        .fold(0.0, f64::max)
                })
                .fold(f64::INFINITY, f64::min);
            let home = (0..left.len())
                .filter(|&p| left[p] && model.parts[p].tasks.len() == 2)
                .flat_map(|p| self.back.iter().map(move |b| b[p]))
                .fold(f64::INFINITY, f64::min);
            start + pair_time / slots as f64 + home
        } else {
            0.0
        };
        finish = finish.max(chain).max(work).max(pairs);
        Bound {
            value: finish,
            chain,
            work,
            pairs,
        }
    }
}

/// The lower bound of a whole mission; `None` without the scene's durations.
pub fn lower_bound(model: &Model) -> Option<Bound> {
    let tables = Tables::new(model)?;
    let timeline = Timeline::new(model)?;
    Some(tables.bound(&timeline, &vec![true; model.parts.len()]))
}

/// The least time `T` with `sum over i of max(0, T - bases[i]) >= work`: `work` poured into
/// machines free from `bases` (sorted in place).
fn water_level(bases: &mut [f64], work: f64) -> f64 {
    bases.sort_by(f64::total_cmp);
    let Some(&first) = bases.first() else {
        return 0.0;
    };
    if work <= 0.0 {
        return first;
    }
    let mut poured = 0.0;
    for k in 1..=bases.len() {
        // level rises from bases[k-1] with k machines filling
        let next = bases.get(k).copied().unwrap_or(f64::INFINITY);
        let room = (next - bases[k - 1]) * k as f64;
        if poured + room >= work {
            return bases[k - 1] + (work - poured) / k as f64;
        }
        poured += room;
    }
    unreachable!("the last machine has infinite room")
}

/// The parts in an order where each follows its dependencies (a cycle, which no assembly
/// plan has, is broken in the model's order).
fn topological(model: &Model) -> Vec<usize> {
    let n = model.parts.len();
    let mut missing: Vec<usize> = model.parts.iter().map(|p| p.needs.len()).collect();
    let mut dependents = vec![Vec::new(); n];
    for (p, part) in model.parts.iter().enumerate() {
        for &q in &part.needs {
            dependents[q].push(p);
        }
    }
    let mut out = Vec::with_capacity(n);
    let mut done = vec![false; n];
    while out.len() < n {
        let p = (0..n)
            .find(|&p| !done[p] && missing[p] == 0)
            .or_else(|| (0..n).find(|&p| !done[p]))
            .expect("a part is left");
        done[p] = true;
        out.push(p);
        for &q in &dependents[p] {
            missing[q] = missing[q].saturating_sub(1);
        }
    }
    out
}
