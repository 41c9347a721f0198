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
//!   UAVs: 175.5 s instead of 158.8 s; the optimum is 181.4 s).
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

    /// [`Tables::bound`] in `scratch`'s buffers (a search computing many bounds allocates
    /// nothing once they have grown).
    pub(crate) fn bound_in(
        &self,
        scratch: &mut BoundScratch,
        timeline: &Timeline,
        left: &[bool],
    ) -> Bound {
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
        let work = self.work(s, timeline, left);
        let pairs = self.pairs(s, timeline, left);
        finish = finish.max(chain).max(work).max(pairs);
        Bound {
            value: finish,
            chain,
            work,
            pairs,
        }
    }

    /// The work bound (module doc), the largest over the parts' release times.
    fn work(&self, s: &mut BoundScratch, timeline: &Timeline, left: &[bool]) -> f64 {
        let model = timeline.model();
        let d = timeline.durations();
        let clocks = &timeline.uavs;
        let (m, n) = (clocks.len(), left.len());
        let BoundScratch {
            release,
            parts,
            charged,
            own,
            fixed,
            bases,
            jobs,
            ..
        } = s;
        parts.clear();
        parts.extend((0..n).filter(|&p| left[p]));
        if parts.is_empty() {
            return 0.0;
        }
        // What a trip to each part's stock is charged, per UAV: `charged[u * n + p]`.
        charged.clear();
        for (u, c) in clocks.iter().enumerate() {
            let need: f64 = parts.iter().map(|&p| self.max_trip[u][p]).sum();
            let swaps = c.battery < need;
            charged.extend((0..n).map(|p| {
                let home = model.to_stock(u, Place::Home, p);
                match swaps {
                    true => self.inbound[u][p].min(home),
                    false if self.inbound[u][p].is_finite() => self.inbound[u][p],
                    false => home,
                }
            }));
        }
        // Per UAV: its time before its first trip's work (from its clock), and the time after
        // the work, which a UAV free before `t` adds to `t`; each without and with its last
        // flight home and landing (the tail bounds count that in the tail).
        fixed.clear();
        for (u, c) in clocks.iter().enumerate() {
            let charged = &charged[u * n..(u + 1) * n];
            let back = parts
                .iter()
                .map(|&p| self.back[u][p])
                .fold(f64::INFINITY, f64::min);
            // the first trip, from where the UAV is instead of where it was charged from
            let first = parts
                .iter()
                .map(|&p| model.to_stock(u, c.at, p) - charged[p])
                .fold(f64::INFINITY, f64::min);
            let take_off = if c.landed { d.take_off } else { 0.0 };
            let straddle = parts.iter().map(|&p| charged[p]).fold(0.0, f64::max);
            fixed.push((take_off + first, -straddle, back));
        }
        own.clear();
        own.extend((0..n).map(|p| {
            match left[p] {
                true => self.options[p]
                    .iter()
                    .map(|(c, h)| {
                        c.as_slice()
                            .iter()
                            .map(|&u| charged[u * n + p] + h)
                            .sum::<f64>()
                    })
                    .fold(f64::INFINITY, f64::min),
                false => 0.0,
            }
        }));
        bases.clear();
        bases.resize(m, 0.0);
        // The least time by which `work`, begun no earlier than `t`, is done (and, `home`,
        // every UAV landed after it): poured into the UAVs as a liquid, and as the whole
        // trips of `jobs` (the larger).
        let mut level = |t: f64, work: f64, jobs: &mut Jobs, home: bool| {
            for (u, base) in bases.iter_mut().enumerate() {
                let (from_clock, from_t, back) = fixed[u];
                let back = if home { back } else { 0.0 };
                *base = back
                    + if clocks[u].time >= t {
                        clocks[u].time + from_clock
                    } else {
                        t + from_t
                    };
            }
            let whole = jobs.level(bases);
            water_level(bases, work).max(whole)
        };
        let mut best: f64 = 0.0;
        let sorted = parts;
        sorted.sort_by(|&a, &b| release[b].total_cmp(&release[a]));
        let (mut work, mut least_tail) = (0.0, f64::INFINITY);
        jobs.clear(m, n);
        for (k, &p) in sorted.iter().enumerate() {
            work += own[p];
            jobs.add(self, charged, p);
            least_tail = least_tail.min(self.tail[p]);
            let t = release[p];
            if sorted.get(k + 1).is_some_and(|&q| release[q] == t) || !work.is_finite() {
                continue;
            }
            best = best.max(level(t, work, jobs, true));
            best = best.max(level(t, work, jobs, false) + least_tail);
        }
        sorted.sort_by(|&a, &b| self.tail[b].total_cmp(&self.tail[a]));
        let (mut work, mut earliest) = (0.0, f64::INFINITY);
        jobs.clear(m, n);
        for (k, &p) in sorted.iter().enumerate() {
            work += own[p];
            jobs.add(self, charged, p);
            earliest = earliest.min(release[p]);
            let q = self.tail[p];
            if sorted.get(k + 1).is_some_and(|&s| self.tail[s] == q) || !work.is_finite() {
                continue;
            }
            best = best.max(level(earliest, work, jobs, false) + q);
        }
        best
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
    jobs: Jobs,
}

/// The trips of a set of parts as whole jobs (the work bound's integral level): a one-UAV part
/// is one job, a two-UAV part two (one per carrier, done at the same time). Per UAV, the least
/// time each job would cost it (its charged flight to the stock, then the pick, carry and
/// placing of its best way to carry the part with that UAV), sorted.
#[derive(Debug, Clone, Default)]
struct Jobs {
    /// The UAVs' sorted costs, `n` slots each: `cost[u * n..u * n + len[u]]`.
    cost: Vec<f64>,
    len: Vec<usize>,
    n: usize,
    /// Jobs in the set.
    count: usize,
    /// Scratch: the end of each UAV's first k jobs.
    ends: Vec<f64>,
}

impl Jobs {
    fn clear(&mut self, m: usize, n: usize) {
        self.cost.clear();
        self.cost.resize(m * n, 0.0);
        self.len.clear();
        self.len.resize(m, 0);
        self.n = n;
        self.count = 0;
    }

    /// Adds part `p`'s jobs (`charged[u * n + p]`: UAV u's flight to its stock).
    fn add(&mut self, tables: &Tables, charged: &[f64], p: usize) {
        let n = self.n;
        self.count += tables.options[p].first().map_or(1, |(c, _)| c.count);
        for u in 0..self.len.len() {
            let least = charged[u * n + p] + tables.least_handle[p][u];
            if !least.is_finite() {
                continue;
            }
            let costs = &mut self.cost[u * n..u * n + self.len[u] + 1];
            let at = costs[..costs.len() - 1].partition_point(|&c| c <= least);
            costs.copy_within(at..costs.len() - 1, at + 1);
            costs[at] = least;
            self.len[u] += 1;
        }
    }

    /// The least time by which every job is done, each wholly by one UAV that starts its
    /// jobs at `bases[u]`: the `count`-th smallest end of a UAV's k cheapest jobs over every
    /// UAV and k (at a time below it, each UAV has done fewer jobs than it has such ends
    /// below it, so fewer than `count` in all); 0 when the UAVs cannot do them all.
    fn level(&mut self, bases: &[f64]) -> f64 {
        let n = self.n;
        self.ends.clear();
        for (u, &base) in bases.iter().enumerate() {
            let mut end = base;
            for &c in &self.cost[u * n..u * n + self.len[u]] {
                end += c;
                self.ends.push(end);
            }
        }
        if self.count == 0 || self.ends.len() < self.count {
            return 0.0;
        }
        let (_, kth, _) = self
            .ends
            .select_nth_unstable_by(self.count - 1, f64::total_cmp);
        *kth
    }
}

/// The lower bound of a whole mission; `None` without the scene's durations, or with more
/// than [`MAX_WAYS`] ways to carry its parts (one two-UAV part of a fleet of 2,049 UAVs has
/// more).
pub fn lower_bound(model: &Model) -> Option<Bound> {
    let tables = Tables::new(model)?;
    let timeline = Timeline::new(model)?;
    Some(tables.bound(&timeline, &vec![true; model.parts.len()]))
}

/// The least time `T` with `sum over i of max(0, T - bases[i]) >= work`: `work` poured into
/// machines free from `bases` (sorted in place).
fn water_level(bases: &mut [f64], work: f64) -> f64 {
    bases.sort_unstable_by(f64::total_cmp);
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
