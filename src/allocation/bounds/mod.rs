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
//! * **work**: the work left over the fleet, after each release time. A part's pick starts no
//!   earlier than its release (the chain's earliest pick); the parts released at `t` or later
//!   cost their carriers, after `t`, their pick, carry and placing and the flight to their
//!   stock (the shortest from another part's assembly location, or from home when the UAV's
//!   charge may run short and force a swap), less the one flight per UAV that may have begun
//!   before `t`; a UAV's first trip from home costs its take-off and that flight instead, and
//!   every UAV used ends with the shortest flight home and landing. That work, poured into the
//!   UAVs' time after `t` (or after their clocks), gives the bound for `t`; the largest counts.
//!   With **tails**: a part's tail is the least time from the end of its placing to the end
//!   of the mission (its carriers' flight home and landing, or the tail of a part that needs
//!   it plus that part's pick, carry and placing, which start no earlier). The parts of a set
//!   whose release is `t` or later and whose tail is `q` or more are picked, carried and placed
//!   (and flown to, less the straddling flights) between `t` and `makespan - q`, so that work
//!   poured into the UAVs' time after `t`, plus `q`, bounds the makespan too: for each release
//!   threshold (the parts released then or later, `q` their least tail) and for each tail
//!   threshold (the parts with that tail or more, `t` their earliest release).
//!   With **whole trips**: the same work is also poured as indivisible jobs, each trip done
//!   wholly by one UAV (a two-UAV part is a trip for each of its carriers, which no UAV can do
//!   twice). UAV u's trips after `t` cost it at least the sum of its cheapest ones (a trip's
//!   cost: its charged flight, pick, carry and placing, the least over the ways to carry the
//!   part with u), from the same start as above; so by a time `T` it has done at most as many
//!   trips as it has `k` with start + its `k` cheapest trips `<= T`. If those counts sum to
//!   fewer than the trips, no mission is done by `T`: the least `T` where they reach the
//!   number of trips (the count-th smallest start + k cheapest over every UAV and `k`) bounds
//!   the makespan as the poured work does, with and without the tails (on arcas11 with 4
//!   UAVs: 175.5 s instead of 158.8 s; the optimum is 181.4 s). Each threshold is first
//!   tested against the largest level known in O(UAVs log parts) and computed only when it
//!   may be larger (the same bound, bit for bit: the submodule `work`).
//! * **pairs**: what the cooperative pairs force. At most ⌊UAVs/2⌋ two-UAV parts are carried
//!   at once, so their pick-carry-placing times, shared over that many pairs, follow the
//!   earliest moment a pair can start and precede the last flight home.

mod work;

use super::Model;
use super::timing::{Place, Timeline};
use std::time::{Duration, Instant};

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
        gap(makespan, self.value)
    }
}

/// `(makespan - bound) / bound`, 0 (never -0) for a makespan at or below the bound or a bound
/// of 0 (a bound a float rounding put above the makespan is still no gap).
pub fn gap(makespan: f64, bound: f64) -> f64 {
    if bound > 0.0 && makespan > bound {
        (makespan - bound) / bound
    } else {
        0.0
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

    /// Every way to carry part `p` of a model: each UAV whose payload carries it, or, for a
    /// two-UAV part, each pair (in fleet order) whose payloads together do. Made one by one:
    /// a two-UAV part of a fleet of 10,000 has some 50 million.
    pub fn of(model: &Model, p: usize) -> impl Iterator<Item = Carriers> + '_ {
        let m = model.uavs.len();
        let first = model.parts[p].tasks[0];
        let count = model.parts[p].tasks.len();
        (0..m)
            .flat_map(move |u| {
                match count {
                    1 => u..u + 1,
                    _ => u + 1..m,
                }
                .map(move |w| (u, w))
            })
            .filter(move |&(u, w)| match count {
                1 => model.can_carry(first, u, None),
                _ => model.can_carry(first, u, Some(w)),
            })
            .map(move |(u, w)| Carriers {
                uavs: [u, w],
                count,
            })
    }
}

/// Ways to carry the parts the bounds' tables keep, over all parts (a UAV, or a pair of UAVs,
/// for each part; a two-UAV part of a fleet of 3,000 has 4.5 million pairs): a model with more
/// has no [`Tables`], so no [`lower_bound`] and no exact mode.
pub const MAX_WAYS: usize = 1 << 21;

/// The ways to carry the parts of a model ([`Carriers::of`]), counted up to `max`: `None` past
/// it (the count stops there).
pub fn ways(model: &Model, max: usize) -> Option<usize> {
    let mut ways = 0usize;
    for p in 0..model.parts.len() {
        ways += Carriers::of(model, p).take(max - ways + 1).count();
        if ways > max {
            return None;
        }
    }
    Some(ways)
}

/// What the bounds need of a model, computed once.
#[derive(Debug, Clone)]
pub struct Tables {
    /// Per part, every way to carry it, and the pick + carry + placing time of each.
    pub options: Vec<Vec<(Carriers, f64)>>,
    /// `least_handle[p][u]`: the least of those times over the ways with UAV u (infinite if
    /// none): a two-UAV part of a fleet of m has m(m-1)/2 ways, too many to scan per UAV.
    least_handle: Vec<Vec<f64>>,
    /// `inbound[u][p]`: UAV u's shortest flight to part p's stock from another part's
    /// assembly location (infinite in a one-part mission).
    inbound: Vec<Vec<f64>>,
    /// `back[u][p]`: UAV u's flight home from part p's assembly location, and landing.
    back: Vec<Vec<f64>>,
    /// `max_trip[u][p]`: the most charge a trip of p can take from UAV u, with the flights
    /// and take-off of a battery swap: a UAV whose charge covers the sum over the parts left
    /// never swaps again.
    pub max_trip: Vec<Vec<f64>>,
    /// Parts in an order where each comes after its dependencies.
    pub topological: Vec<usize>,
    /// `tail[p]`: the least time from the end of part p's placing to the end of the mission.
    tail: Vec<f64>,
}

impl Tables {
    /// `None` without the scene's durations, or with more than [`MAX_WAYS`] ways to carry the
    /// parts.
    pub fn new(model: &Model) -> Option<Tables> {
        let d = model.durations?;
        ways(model, MAX_WAYS)?;
        let (n, m) = (model.parts.len(), model.uavs.len());
        let mut options = Vec::with_capacity(n);
        for p in 0..n {
            let ways: Vec<(Carriers, f64)> = Carriers::of(model, p)
                .map(|c| {
                    let handle = match c.count {
                        1 => d.pick + model.carry_time(c.uavs[0], None, p) + d.assembly,
                        _ => {
                            let (u, w) = (c.uavs[0], c.uavs[1]);
                            d.cooperative_pick
                                + model.carry_time(u, Some(w), p)
                                + d.cooperative_assembly
                        }
                    };
                    (c, handle)
                })
                .collect();
            options.push(ways);
        }
        // For each part: the shortest and the longest leg to its stock from another part's or
        // its own assembly location, in metres (n^2 once: per speed of the fleet, 3,000 parts
        // and 100 speeds took 0.9 billion steps), then per UAV in seconds.
        let legs = model.legs_to_stock();
        let inbound = (0..m)
            .map(|u| legs.iter().map(|&(s, _)| model.flight_time(u, s)).collect())
            .collect();
        let back: Vec<Vec<f64>> = (0..m)
            .map(|u| {
                (0..n)
                    .map(|p| model.to_home(u, Place::Assembly(p)) + d.landing)
                    .collect()
            })
            .collect();
        // The longest handling of each part, over its ways to carry it (once per part: a
        // two-UAV part of a large fleet has millions of pairs).
        let longest: Vec<f64> = (0..n)
            .map(|p| options[p].iter().map(|(_, h)| *h).fold(0.0, f64::max))
            .collect();
        let max_trip = (0..m)
            .map(|u| {
                let home_from = back[u].iter().fold(0.0, |a: f64, &b| a.max(b));
                (0..n)
                    .map(|p| {
                        let longest_leg = model.flight_time(u, legs[p].1);
                        let to = model.to_stock(u, Place::Home, p).max(longest_leg);
                        to + longest[p] + 2.0 * home_from + 2.0 * d.take_off
                    })
                    .collect()
            })
            .collect();
        let topological = model.plan_order(None);
        let mut tail = vec![0.0; n];
        for &p in topological.iter().rev() {
            let home = options[p]
                .iter()
                .map(|(c, _)| c.as_slice().iter().map(|&u| back[u][p]).fold(0.0, f64::max))
                .fold(f64::INFINITY, f64::min);
            let after = model.parts[p]
                .needed_by
                .iter()
                .map(|&s| {
                    let handle = options[s].iter().map(|(_, h)| *h);
                    handle.fold(f64::INFINITY, f64::min) + tail[s]
                })
                .fold(0.0, f64::max);
            tail[p] = home.max(after);
        }
        let least_handle = options
            .iter()
            .map(|ways| {
                let mut least = vec![f64::INFINITY; m];
                for (c, h) in ways {
                    for &u in c.as_slice() {
                        least[u] = least[u].min(*h);
                    }
                }
                least
            })
            .collect();
        Some(Tables {
            options,
            least_handle,
            inbound,
            back,
            max_trip,
            topological,
            tail,
        })
    }

    /// The bounds from a point of a mission where the parts with `left[p]` remain.
    pub fn bound(&self, timeline: &Timeline, left: &[bool]) -> Bound {
        self.bound_in(&mut BoundScratch::default(), timeline, left)
    }

    /// [`Tables::bound`], its work bound's thresholds each computed as [`Thresholds`] says
    /// (the same bound, bit for bit, either way).
    pub fn bound_with(&self, timeline: &Timeline, left: &[bool], thresholds: Thresholds) -> Bound {
        let s = &mut BoundScratch::default();
        self.bound_by(s, timeline, left, None, thresholds).bound
    }

    /// [`Tables::bound`] in `scratch`'s buffers (a search computing many bounds allocates
    /// nothing once they have grown).
    pub(crate) fn bound_in(
        &self,
        scratch: &mut BoundScratch,
        timeline: &Timeline,
        left: &[bool],
    ) -> Bound {
        self.bound_by(scratch, timeline, left, None, Thresholds::Tested)
            .bound
    }

    /// [`Tables::bound_in`], its work bound stopped at `deadline` (the chain and pairs bounds
    /// are linear in the ways to carry the parts, and always complete).
    fn bound_by(
        &self,
        scratch: &mut BoundScratch,
        timeline: &Timeline,
        left: &[bool],
        deadline: Option<Instant>,
        thresholds: Thresholds,
    ) -> LimitedBound {
        let model = timeline.model();
        let d = timeline.durations();
        let m = model.uavs.len();
        let n = left.len();
        let clocks = &timeline.uavs;
        let s = scratch;
        let mut finish = (0..m).map(|u| timeline.finish_time(u)).fold(0.0, f64::max);
        // each UAV's earliest arrival at each part's stock from where it is
        s.arrival.clear();
        for (u, c) in clocks.iter().enumerate() {
            let take_off = if c.landed { d.take_off } else { 0.0 };
            s.arrival
                .extend((0..n).map(|p| c.time + take_off + model.to_stock(u, c.at, p)));
        }
        // chain, and each part's release: the earliest start of its pick
        s.placed.clear();
        s.placed
            .extend(timeline.assembled.iter().map(|a| a.unwrap_or(0.0)));
        s.release.clear();
        s.release.resize(n, f64::INFINITY);
        let mut chain: f64 = 0.0;
        for &p in &self.topological {
            if !left[p] {
                continue;
            }
            let ready = model.parts[p]
                .needs
                .iter()
                .map(|&q| s.placed[q])
                .fold(0.0, f64::max);
            let (mut earliest, mut end) = (f64::INFINITY, f64::INFINITY);
            // Summed step by step as the timeline sums a mission's steps (pick, carry and
            // placing; then the flight home and landing): rounded as they are, the chain is
            // never above a mission's makespan (grouped, it was one ulp above, the gap -0.0%).
            for (carriers, _) in &self.options[p] {
                let uavs = carriers.as_slice();
                let start = uavs
                    .iter()
                    .map(|&u| s.arrival[u * n + p])
                    .fold(ready, f64::max);
                let done = match *uavs {
                    [u] => start + d.pick + model.carry_time(u, None, p) + d.assembly,
                    [u, w] => {
                        let carry = model.carry_time(u, Some(w), p);
                        start + d.cooperative_pick + carry + d.cooperative_assembly
                    }
                    _ => unreachable!("a part has one or two carriers"),
                };
                let home = |u| done + model.to_home(u, Place::Assembly(p)) + d.landing;
                let landed = uavs.iter().map(|&u| home(u)).fold(0.0, f64::max);
                s.release[p] = s.release[p].min(start);
                earliest = earliest.min(done);
                end = end.min(landed);
            }
            s.placed[p] = earliest;
            chain = chain.max(end);
        }
        let pairs = self.pairs(s, timeline, left);
        let work = self.work(s, timeline, left, deadline, thresholds);
        finish = finish.max(chain).max(work.value).max(pairs);
        LimitedBound {
            bound: Bound {
                value: finish,
                chain,
                work: work.value,
                pairs,
            },
            stopped_by: work.cut.then_some(BoundStop::TimeLimit),
        }
    }

    /// The pairs bound (module doc), from the UAVs' arrivals of [`Tables::bound_in`].
    fn pairs(&self, s: &BoundScratch, timeline: &Timeline, left: &[bool]) -> f64 {
        let model = timeline.model();
        let n = left.len();
        let slots = timeline.uavs.len() / 2;
        let heavy = || (0..n).filter(|&p| left[p] && model.parts[p].tasks.len() == 2);
        let pair_time: f64 = heavy()
            .map(|p| {
                self.options[p]
                    .iter()
                    .map(|(_, h)| *h)
                    .fold(f64::INFINITY, f64::min)
            })
            .sum();
        if pair_time <= 0.0 || slots == 0 {
            return 0.0;
        }
        let start = heavy()
            .flat_map(|p| self.options[p].iter().map(move |(c, _)| (p, *c)))
            .map(|(p, c)| {
                c.as_slice()
                    .iter()
                    .map(|&u| s.arrival[u * n + p])
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min);
        let home = heavy()
            .flat_map(|p| self.back.iter().map(move |b| b[p]))
            .fold(f64::INFINITY, f64::min);
        start + pair_time / slots as f64 + home
    }
}

/// The buffers of [`Tables::bound_in`].
#[derive(Debug, Clone, Default)]
pub(crate) struct BoundScratch {
    /// `arrival[u * parts + p]`: when UAV u can be at part p's stock at the earliest.
    arrival: Vec<f64>,
    placed: Vec<f64>,
    release: Vec<f64>,
    parts: Vec<usize>,
    charged: Vec<f64>,
    own: Vec<f64>,
    fixed: Vec<(f64, f64, f64)>,
    bases: Vec<f64>,
    trips: work::Trips,
}

/// The lower bound of a whole mission; `None` without the scene's durations, or with more
/// than [`MAX_WAYS`] ways to carry its parts (one two-UAV part of a fleet of 2,049 UAVs has
/// more).
pub fn lower_bound(model: &Model) -> Option<Bound> {
    lower_bound_by(model, None).map(|b| b.bound)
}

/// [`lower_bound`], stopped at `deadline` if it comes first: the bound is then the largest
/// proven by that time (the dependency chain, the pairs and the work of the thresholds tested
/// by then), valid but maybe below the whole bound, and says so. The tables ([`Tables::new`])
/// and the chain and pairs bounds run to their end: linear in the ways to carry the parts,
/// but for the tables' shortest and longest legs to each stock, parts^2 (10,000 parts: about
/// half a second).
pub fn lower_bound_by(model: &Model, deadline: Option<Instant>) -> Option<LimitedBound> {
    let tables = Tables::new(model)?;
    let timeline = Timeline::new(model)?;
    let all = vec![true; model.parts.len()];
    let s = &mut BoundScratch::default();
    Some(tables.bound_by(s, &timeline, &all, deadline, Thresholds::Tested))
}

/// How the work bound finds its largest threshold (module doc of `work`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Thresholds {
    /// Each threshold's level computed as the bound defines it: O(UAVs x parts) each, O(UAVs x
    /// parts^2) in all (the reference the tests hold the other to).
    Every,
    /// Each threshold first tested against the largest level known, in O(UAVs log parts), and
    /// computed as defined only when it may be larger (the default).
    Tested,
}

/// The share of an allocation's time limit that its makespan bound has, within it
/// ([`lower_bound_within`]).
pub const TIME_SHARE: f64 = 0.25;

/// [`lower_bound_by`] with [`TIME_SHARE`] of an allocation's `time_limit` seconds from now,
/// and never past `until`, the allocation's own deadline (the limit counted from the start of
/// the command: the bound then takes its time from the search that follows it).
pub fn lower_bound_within(
    model: &Model,
    time_limit: f64,
    until: Option<Instant>,
) -> Option<LimitedBound> {
    let share = Duration::try_from_secs_f64((TIME_SHARE * time_limit).max(0.0)).ok();
    let share = share.and_then(|d| Instant::now().checked_add(d));
    let deadline = match (share, until) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    lower_bound_by(model, deadline)
}

/// A bound and what stopped it before it was complete ([`lower_bound_by`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitedBound {
    pub bound: Bound,
    /// `None`: the bound is complete.
    pub stopped_by: Option<BoundStop>,
}

/// What stopped a bound before it was complete.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundStop {
    /// The time limit: the work bound is the largest level tested by then.
    TimeLimit,
}

impl BoundStop {
    /// How the CLI says it: "the time limit".
    pub fn describe(self) -> &'static str {
        match self {
            BoundStop::TimeLimit => "the time limit",
        }
    }
}
