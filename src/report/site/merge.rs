//! An area's locations as the map draws them: the places where they stand (locations too close
//! together at the map's scale share one) and the smallest distance between two places, both
//! near-linear in the locations (a grid of the places, a sweep in x), not comparing every pair.

use super::position;
use crate::scene::Location;
use std::collections::{BTreeSet, HashMap};

/// A place on the ground and the ids of the locations there.
pub type Spot = ([f64; 2], Vec<u32>);

/// Places of an area: positions with the ids there. A location joins the first place (in the
/// order the places were made) whose position is closer than `merge` pixels at scale `s`, else
/// it makes a new place at its own position.
pub fn places(index: &HashMap<u32, &Location>, ids: &[u32], s: f64, merge: f64) -> Vec<Spot> {
    // A place within `merge / s` of a point lies in the point's cell or one next to it: cells a
    // little larger than that distance, so that rounding never puts it two cells away.
    let side = merge / s * 1.001;
    let cell = |p: [f64; 2]| {
        let at = |v: f64| {
            if side > 0.0 && side.is_finite() {
                (v / side).floor() as i64
            } else {
                0
            }
        };
        (at(p[0]), at(p[1]))
    };
    let near = |p: [f64; 2], q: [f64; 2]| {
        ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt() * s < merge
    };
    let mut out: Vec<Spot> = Vec::new();
    let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for &id in ids {
        let p = position(index, id);
        let (cx, cy) = cell(p);
        let first = (cx.saturating_sub(1)..=cx.saturating_add(1))
            .flat_map(|x| (cy.saturating_sub(1)..=cy.saturating_add(1)).map(move |y| (x, y)))
            .filter_map(|c| cells.get(&c))
            .flatten()
            .copied()
            .filter(|&k| near(p, out[k].0))
            .min();
        match first {
            Some(k) => out[k].1.push(id),
            None => {
                cells.entry((cx, cy)).or_default().push(out.len());
                out.push((p, vec![id]));
            }
        }
    }
    out
}

/// The smallest distance between two places, in metres (infinite for one place): a sweep over
/// the places in x that compares each only with the places less than the best distance so far
/// before it in x and beside it in y.
pub fn spacing(places: &[Spot]) -> f64 {
    let distance =
        |p: [f64; 2], q: [f64; 2]| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
    // f64 in its total order as an integer key.
    let key = |v: f64| {
        let b = v.to_bits() as i64;
        b ^ (((b >> 63) as u64) >> 1) as i64
    };
    let mut order: Vec<usize> = (0..places.len()).collect();
    order.sort_by(|&a, &b| places[a].0[0].total_cmp(&places[b].0[0]));
    // A margin so that a pair pruned here is never one whose distance, as computed, is the
    // smallest.
    let reach = |best: f64| best * (1.0 + 1e-9) + 1e-300;
    let mut best = f64::INFINITY;
    let mut active: BTreeSet<(i64, usize)> = BTreeSet::new();
    let mut left = 0;
    for (n, &i) in order.iter().enumerate() {
        let p = places[i].0;
        while left < n && p[0] - places[order[left]].0[0] > reach(best) {
            let q = places[order[left]].0;
            active.remove(&(key(q[1]), order[left]));
            left += 1;
        }
        let r = reach(best);
        let (lo, hi) = ((key(p[1] - r), 0), (key(p[1] + r), usize::MAX));
        for &(_, j) in active.range(lo..=hi) {
            best = best.min(distance(p, places[j].0));
        }
        active.insert((key(p[1]), i));
    }
    best
}
