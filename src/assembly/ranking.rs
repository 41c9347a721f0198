//! The search's candidates, kept in order as parts are removed and put back.
//!
//! A candidate is a remaining part with a way out: a removal direction along which nothing
//! remaining blocks it (the first such direction of the settings is the one it takes). They
//! are tried in the order that keeps options open: first the part whose removal frees the most
//! blocked parts, then the highest, then by index. Removing or putting back a part changes the
//! rank only of the parts near it in the blocking relation, so each change re-ranks just those
//! ([`Ranking::set`]) and the best candidate is at hand without looking at every part.

use super::analysis::Relations;
use super::structure::Structure;
use std::cmp::Ordering;
use std::collections::BTreeSet;

/// A candidate and its place in the order of trial.
#[derive(Debug, Clone, Copy)]
struct Rank {
    /// Parts its removal frees: blocked now, with a way out once it is gone.
    unlocked: usize,
    /// Its highest point.
    top: f32,
    part: usize,
    /// The first removal direction nothing remaining blocks.
    direction: usize,
}

impl Ord for Rank {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .unlocked
            .cmp(&self.unlocked)
            .then(other.top.total_cmp(&self.top))
            .then(self.part.cmp(&other.part))
    }
}

impl PartialOrd for Rank {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Rank {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Rank {}

/// The parts that remain and their candidates, in order.
pub struct Ranking<'a> {
    rel: &'a Relations,
    tops: Vec<f32>,
    remaining: Vec<bool>,
    /// Each part's entry in `order`, if it is a candidate.
    entry: Vec<Option<Rank>>,
    order: BTreeSet<Rank>,
}

impl<'a> Ranking<'a> {
    /// All the parts of `structure` remaining.
    pub fn new(structure: &Structure, rel: &'a Relations) -> Ranking<'a> {
        let n = structure.len();
        let mut ranking = Ranking {
            rel,
            tops: structure.bodies.iter().map(|b| b.aabb.maxs.z).collect(),
            remaining: vec![true; n],
            entry: vec![None; n],
            order: BTreeSet::new(),
        };
        (0..n).for_each(|p| ranking.rerank(p));
        ranking
    }

    /// Whether part `p` remains.
    pub fn remains(&self, p: usize) -> bool {
        self.remaining[p]
    }

    /// Removes part `p` (`remains = false`) or puts it back, and re-ranks the parts whose rank
    /// depends on it: itself, the parts it blocks (their way out), and the parts blocking it or
    /// them (the parts their removal frees).
    pub fn set(&mut self, p: usize, remains: bool) {
        if self.remaining[p] == remains {
            return;
        }
        self.remaining[p] = remains;
        let rel = self.rel;
        let blocking = |q: usize| {
            rel.blocked_by
                .iter()
                .flat_map(move |by| by[q].iter().copied())
        };
        let mut near: Vec<usize> = std::iter::once(p)
            .chain(rel.blocks[p].iter().copied())
            .chain(blocking(p))
            .chain(rel.blocks[p].iter().flat_map(|&q| blocking(q)))
            .collect();
        near.sort_unstable();
        near.dedup();
        near.into_iter().for_each(|q| self.rerank(q));
    }

    /// The best candidate and its direction.
    pub fn best(&self) -> Option<(usize, usize)> {
        self.order.first().map(|r| (r.part, r.direction))
    }

    /// Every candidate and its direction, best first.
    pub fn all(&self) -> Vec<(usize, usize)> {
        self.order.iter().map(|r| (r.part, r.direction)).collect()
    }

    /// The first removal direction along which nothing remaining but `without` blocks `q`.
    fn way_out(&self, q: usize, without: Option<usize>) -> Option<usize> {
        (0..self.rel.blocked_by.len()).position(|k| {
            let present = |b: usize| self.remaining[b] && Some(b) != without;
            self.rel.blocker(k, q, present).is_none()
        })
    }

    fn rerank(&mut self, p: usize) {
        if let Some(old) = self.entry[p].take() {
            self.order.remove(&old);
        }
        if !self.remaining[p] {
            return;
        }
        let Some(direction) = self.way_out(p, None) else {
            return;
        };
        let unlocked = self.rel.blocks[p]
            .iter()
            .filter(|&&q| {
                self.remaining[q]
                    && self.way_out(q, None).is_none()
                    && self.way_out(q, Some(p)).is_some()
            })
            .count();
        let rank = Rank {
            unlocked,
            top: self.tops[p],
            part: p,
            direction,
        };
        self.order.insert(rank);
        self.entry[p] = Some(rank);
    }
}
