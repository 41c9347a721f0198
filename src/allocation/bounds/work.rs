//! The work bound (the module doc of `bounds`), in time near-linear in the parts.
//!
//! Each release threshold (and each tail threshold) is a query: the parts of its set, poured
//! as a liquid (`water_level`, O(UAVs log UAVs)) and as whole trips (`Trips`: the count-th
//! smallest end of a UAV's k cheapest trips, over every UAV and k). The whole trips' level
//! computed as the bound defines it (each end summed trip by trip from its UAV's start, all of
//! them selected) takes O(UAVs x parts) per query, O(UAVs x parts^2) in all. So a query is
//! first tested against the largest bound known so far: per UAV, Fenwick trees over its trips
//! sorted by cost count in O(log parts) how many of its ends are surely (and possibly) at
//! most a time, and a query whose level is surely no higher than what is known cannot raise
//! the bound. The rest are bracketed the same way, and only those whose bracket reaches above
//! the best level known are computed as the bound defines them, largest bracket first. The
//! result is the defined bound, bit for bit; the brackets only decide which queries cannot
//! be the largest. The sums' rounding is covered by a margin (`Trips::margin`) well above
//! the error of either way of summing.

use super::{BoundScratch, Tables, Thresholds};
use crate::allocation::timing::{Place, Timeline};
use std::time::Instant;

/// The work bound, and whether `deadline` cut it short (it is then the largest level proven by
/// then, a valid bound below the whole one).
pub(super) struct Work {
    pub value: f64,
    pub cut: bool,
}

/// Lists this short are computed as defined, query by query: testing costs about as much.
const SHORT: usize = 32;

/// Bisection steps that bracket a query's level (each a count over every UAV).
const STEPS: usize = 24;

/// Queries between two reads of the clock.
const CLOCK_EVERY: usize = 64;

impl Tables {
    /// The work bound (module doc of `bounds`), the largest over the parts' release times and
    /// tails; stopped at `deadline` with the largest level proven by then.
    pub(super) fn work(
        &self,
        s: &mut BoundScratch,
        timeline: &Timeline,
        left: &[bool],
        deadline: Option<Instant>,
        thresholds: Thresholds,
    ) -> Work {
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
            trips,
            ..
        } = s;
        parts.clear();
        parts.extend((0..n).filter(|&p| left[p]));
        if parts.is_empty() {
            return Work {
                value: 0.0,
                cut: false,
            };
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
        trips.sort(self, charged, parts, m, n);
        let mut levels = Levels {
            trips,
            bases,
            fixed,
            timeline,
            work: 0.0,
            known: 0.0,
            floor: 0.0,
            candidates: Vec::new(),
            queries: 0,
            deadline,
            every: thresholds == Thresholds::Every,
        };
        let sorted = parts;
        // The release thresholds: the parts released at `t` or later.
        sorted.sort_by(|&a, &b| release[b].total_cmp(&release[a]));
        let (mut work, mut least_tail) = (0.0, f64::INFINITY);
        levels.trips.start(Sweep::Release, sorted);
        for (k, &p) in sorted.iter().enumerate() {
            work += own[p];
            levels.trips.add(self, p);
            least_tail = least_tail.min(self.tail[p]);
            let t = release[p];
            if sorted.get(k + 1).is_some_and(|&q| release[q] == t) || !work.is_finite() {
                continue;
            }
            levels.work = work;
            let query = |home, add| Query {
                sweep: Sweep::Release,
                prefix: k,
                t,
                home,
                add,
            };
            if levels.query(query(true, None)).is_err()
                || levels.query(query(false, Some(least_tail))).is_err()
            {
                return levels.cut();
            }
        }
        // The tail thresholds: the parts whose tail is `q` or more, from their earliest release.
        sorted.sort_by(|&a, &b| self.tail[b].total_cmp(&self.tail[a]));
        let (mut work, mut earliest) = (0.0, f64::INFINITY);
        levels.trips.start(Sweep::Tail, sorted);
        for (k, &p) in sorted.iter().enumerate() {
            work += own[p];
            levels.trips.add(self, p);
            earliest = earliest.min(release[p]);
            let q = self.tail[p];
            if sorted.get(k + 1).is_some_and(|&s| self.tail[s] == q) || !work.is_finite() {
                continue;
            }
            levels.work = work;
            let query = Query {
                sweep: Sweep::Tail,
                prefix: k,
                t: earliest,
                home: false,
                add: Some(q),
            };
            if levels.query(query).is_err() {
                return levels.cut();
            }
        }
        levels.finish()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Sweep {
    Release,
    Tail,
}

/// One threshold's level: the parts of the first `prefix + 1` of its sweep, begun no earlier
/// than `t`, each UAV then landed at home (`home`) or the threshold's least tail added (`add`).
#[derive(Debug, Clone, Copy)]
struct Query {
    sweep: Sweep,
    prefix: usize,
    t: f64,
    home: bool,
    add: Option<f64>,
}

impl Query {
    /// The level `whole` as the bound counts it: with the tail added.
    fn value(&self, whole: f64) -> f64 {
        match self.add {
            Some(q) => whole + q,
            None => whole,
        }
    }

    /// The largest time whose value is at most `v` (`value` rounds, monotonically).
    fn below(&self, v: f64) -> f64 {
        let Some(q) = self.add else {
            return v;
        };
        let mut t = v - q;
        while t + q > v {
            t = t.next_down();
        }
        t
    }
}

/// A query whose level may be the largest: computed as defined once the sweeps are done.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    query: Query,
    /// Its liquid level, its jobs, and an upper bound on its value.
    water: f64,
    count: usize,
    above: f64,
}

/// The sweeps' state: the largest value computed exactly (`known`), the largest proven below
/// some query's value (`floor`, at least `known`), and the queries left to compute.
struct Levels<'s, 't, 'm> {
    trips: &'s mut Trips,
    bases: &'s mut Vec<f64>,
    fixed: &'s [(f64, f64, f64)],
    timeline: &'t Timeline<'m>,
    work: f64,
    known: f64,
    floor: f64,
    candidates: Vec<Candidate>,
    queries: usize,
    deadline: Option<Instant>,
    /// Every query computed as defined ([`Thresholds::Every`]).
    every: bool,
}

/// The deadline passed.
struct Late;

impl Levels<'_, '_, '_> {
    /// Each UAV's start of its work for `query` (the closure `level` of the bound's definition).
    fn bases(&mut self, query: &Query) {
        let clocks = &self.timeline.uavs;
        self.bases.clear();
        for (u, c) in clocks.iter().enumerate() {
            let (from_clock, from_t, back) = self.fixed[u];
            let back = if query.home { back } else { 0.0 };
            self.bases.push(
                back + if c.time >= query.t {
                    c.time + from_clock
                } else {
                    query.t + from_t
                },
            );
        }
    }

    fn late(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Tests (or computes) one query of the current sweep's set.
    fn query(&mut self, query: Query) -> Result<(), Late> {
        self.queries += 1;
        if (self.queries - 1).is_multiple_of(CLOCK_EVERY) && self.late() {
            return Err(Late);
        }
        self.bases(&query);
        let water = water_level(self.trips.sorted_bases(self.bases), self.work);
        let count = self.trips.count;
        if count == 0 || self.trips.entries < count {
            // no whole-trip level: the liquid's is the value
            self.raise(query.value(water.max(0.0)), true);
            return Ok(());
        }
        let short = self.trips.longest <= SHORT;
        if self.every || short || !self.bases.iter().all(|b| b.is_finite()) {
            let v = query.value(water.max(self.trips.level(self.bases, &query, count)));
            self.raise(v, true);
            return Ok(());
        }
        let liquid = query.value(water);
        let at_most = self.floor.max(liquid);
        let t = query.below(at_most);
        let (surely, possibly) = self.trips.counts(self.bases, t);
        if surely >= count {
            // no higher than `at_most`; exactly `liquid` when that is the larger
            self.raise(at_most, at_most == liquid);
            return Ok(());
        }
        // Bracket the level: above `lo` (when `strict`), at most `hi`.
        let (mut lo, mut strict) = (t, possibly < count);
        let mut hi = self.trips.highest(self.bases);
        if !(hi.is_finite() && self.trips.counts(self.bases, hi).0 >= count) {
            hi = f64::INFINITY;
        }
        for _ in 0..STEPS {
            let mid = lo + (hi - lo) / 2.0;
            if !mid.is_finite() || mid <= lo || mid >= hi {
                break;
            }
            let (surely, possibly) = self.trips.counts(self.bases, mid);
            if surely >= count {
                hi = mid;
            } else if possibly < count {
                (lo, strict) = (mid, true);
            } else {
                break;
            }
        }
        let least = match strict {
            true => query.value(water.max(lo)),
            false => liquid,
        };
        self.raise(at_most.max(least), false);
        self.candidates.push(Candidate {
            query,
            water,
            count,
            above: query.value(water.max(hi)),
        });
        Ok(())
    }

    /// `v` is at most some query's value (and is one, `exact`).
    fn raise(&mut self, v: f64, exact: bool) {
        self.floor = self.floor.max(v);
        if exact {
            self.known = self.known.max(v);
        }
    }

    /// The queries that may be the largest, computed as defined, the highest bracket first.
    fn finish(mut self) -> Work {
        let mut candidates = std::mem::take(&mut self.candidates);
        candidates.sort_by(|a, b| b.above.total_cmp(&a.above));
        for c in &candidates {
            if c.above <= self.known {
                break;
            }
            if self.late() {
                return self.cut();
            }
            self.bases(&c.query);
            let whole = self.trips.level(self.bases, &c.query, c.count);
            let v = c.query.value(c.water.max(whole));
            self.raise(v, true);
        }
        Work {
            value: self.known,
            cut: false,
        }
    }

    /// Cut by the deadline: the largest value proven by then.
    fn cut(&self) -> Work {
        Work {
            value: self.floor.max(self.known),
            cut: true,
        }
    }
}

/// The trips of the parts left as whole jobs (the work bound's integral level): a one-UAV part
/// is one job, a two-UAV part two (one per carrier, done at the same time). Per UAV, the least
/// time each job would cost it (its charged flight to the stock, then the pick, carry and
/// placing of its best way to carry the part with that UAV), sorted once; a sweep adds its
/// parts one by one to Fenwick trees over those sorted lists. Every table is laid out place
/// by place with the UAVs side by side: UAVs alike (one home, one speed) have their trips in
/// the same order and walk their trees through the same memory.
#[derive(Debug, Clone, Default)]
pub(super) struct Trips {
    /// `cost[r * m + u]`, `part[r * m + u]`: UAV u's r-th cheapest trip, for r below `len[u]`.
    cost: Vec<f64>,
    part: Vec<u32>,
    len: Vec<usize>,
    /// `rank[p * m + u]`: where part p's trip is in UAV u's list (`u32::MAX`: none).
    rank: Vec<u32>,
    m: usize,
    n: usize,
    /// The longest list.
    longest: usize,
    /// Per sweep, each part's place in it.
    place: [Vec<u32>; 2],
    /// The Fenwick trees of the current set, node i of UAV u at `(i - 1) * m + u`: the trips
    /// of the set and their summed costs over the node's places.
    tree: Vec<Node>,
    /// Per UAV, the summed cost of its trips in the set.
    total: Vec<f64>,
    /// Jobs in the set, and trips some UAV can do.
    count: usize,
    entries: usize,
    /// Scratch: the ends of each UAV's first k jobs; the bases, sorted; a sorting buffer.
    ends: Vec<f64>,
    sorted_bases: Vec<f64>,
    list: Vec<(f64, u32)>,
}

impl Trips {
    /// Each UAV's trips to the parts left, sorted by cost.
    fn sort(&mut self, tables: &Tables, charged: &[f64], parts: &[usize], m: usize, n: usize) {
        (self.m, self.n) = (m, n);
        self.rank.clear();
        self.rank.resize(n * m, u32::MAX);
        self.longest = parts.len();
        self.cost.clear();
        self.cost.resize(self.longest * m, f64::INFINITY);
        self.part.clear();
        self.part.resize(self.longest * m, u32::MAX);
        self.len.clear();
        for u in 0..m {
            let list = &mut self.list;
            list.clear();
            list.extend(parts.iter().filter_map(|&p| {
                let least = charged[u * n + p] + tables.least_handle[p][u];
                least.is_finite().then_some((least, p as u32))
            }));
            list.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for (r, &(c, p)) in list.iter().enumerate() {
                self.rank[p as usize * m + u] = r as u32;
                self.cost[r * m + u] = c;
                self.part[r * m + u] = p;
            }
            self.len.push(list.len());
        }
        self.longest = self.len.iter().copied().max().unwrap_or(0);
    }

    /// Starts a sweep over `order` with an empty set.
    fn start(&mut self, sweep: Sweep, order: &[usize]) {
        let place = &mut self.place[sweep as usize];
        place.clear();
        place.resize(self.n, u32::MAX);
        for (k, &p) in order.iter().enumerate() {
            place[p] = k as u32;
        }
        let nodes = self.longest * self.m;
        self.tree.clear();
        self.tree.resize(nodes, Node::default());
        self.total.clear();
        self.total.resize(self.m, 0.0);
        self.count = 0;
        self.entries = 0;
    }

    /// Adds part `p`'s jobs to the set.
    fn add(&mut self, tables: &Tables, p: usize) {
        let m = self.m;
        self.count += tables.options[p].first().map_or(1, |(c, _)| c.count);
        for u in 0..m {
            let r = self.rank[p * m + u];
            if r == u32::MAX {
                continue;
            }
            let c = self.cost[r as usize * m + u];
            let mut i = r as usize + 1;
            while i <= self.longest {
                let node = &mut self.tree[(i - 1) * m + u];
                node.count += 1;
                node.cost += c;
                i += i & i.wrapping_neg();
            }
            self.total[u] += c;
            self.entries += 1;
        }
    }

    fn sorted_bases(&mut self, bases: &[f64]) -> &mut [f64] {
        self.sorted_bases.clear();
        self.sorted_bases.extend_from_slice(bases);
        &mut self.sorted_bases
    }

    /// The level as the bound defines it: every UAV's ends summed job by job from its base,
    /// the `count`-th smallest of them (0 when the UAVs cannot do them all).
    fn level(&mut self, bases: &[f64], query: &Query, count: usize) -> f64 {
        let (m, place) = (self.m, &self.place[query.sweep as usize]);
        self.ends.clear();
        for (u, &base) in bases.iter().enumerate() {
            let mut end = base;
            for r in 0..self.len[u] {
                if place[self.part[r * m + u] as usize] as usize <= query.prefix {
                    end += self.cost[r * m + u];
                    self.ends.push(end);
                }
            }
        }
        if count == 0 || self.ends.len() < count {
            return 0.0;
        }
        let (_, kth, _) = self.ends.select_nth_unstable_by(count - 1, f64::total_cmp);
        *kth
    }

    /// How far a UAV's end computed from the trees may be from the defined one, and from the
    /// exact sum, for a time `t` from `base`: each sum has at most `longest` + 64 roundings,
    /// each of at most 2^-53 of the sums (at most |t| + |base| where it matters), a margin of
    /// four times that.
    fn margin(&self, t: f64, base: f64) -> f64 {
        (self.longest as f64 + 64.0) * 4.0 * 2.0 * f64::EPSILON * (t.abs() + base.abs())
            + f64::MIN_POSITIVE
    }

    /// How many ends are surely, and possibly, at most `t`.
    fn counts(&self, bases: &[f64], t: f64) -> (usize, usize) {
        let (mut surely, mut possibly) = (0, 0);
        for (u, &base) in bases.iter().enumerate() {
            let (x, margin) = (t - base, self.margin(t, base));
            let (a, b) = self.prefix(u, [x - margin, x + margin]);
            surely += a;
            possibly += b;
        }
        (surely, possibly)
    }

    /// For each of two sums `x`, the most of UAV u's cheapest trips in the set whose costs (as
    /// the tree sums them) are at most `x` (both walks in one pass: they mostly share nodes).
    fn prefix(&self, u: usize, x: [f64; 2]) -> (usize, usize) {
        let (m, len) = (self.m, self.longest);
        let (mut at, mut sum, mut count) = ([0; 2], [0.0; 2], [0; 2]);
        let mut step = if len == 0 { 0 } else { 1 << len.ilog2() };
        while step > 0 {
            for k in 0..2 {
                let next = at[k] + step;
                if x[k] >= 0.0 && next <= len {
                    let node = self.tree[(next - 1) * m + u];
                    if sum[k] + node.cost <= x[k] {
                        at[k] = next;
                        sum[k] += node.cost;
                        count[k] += node.count as usize;
                    }
                }
            }
            step >>= 1;
        }
        (count[0], count[1])
    }

    /// A time no end is surely above: the latest UAV's end of all its trips, with its margin.
    fn highest(&self, bases: &[f64]) -> f64 {
        bases
            .iter()
            .zip(&self.total)
            .map(|(&b, &total)| {
                let end = b + total;
                end + 2.0 * self.margin(end, b)
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// A node of a Fenwick tree: the trips of the set over its places, and their summed cost.
#[derive(Debug, Clone, Copy, Default)]
struct Node {
    cost: f64,
    count: u32,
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
