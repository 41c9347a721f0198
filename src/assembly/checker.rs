//! Memoised, counted stability checks: the same set of parts is never simulated twice, and
//! sets not yet known are simulated in parallel on rayon's threads.

use super::physics::{self, Moved};
use super::structure::Structure;
use rayon::prelude::*;
use std::collections::HashMap;
use std::time::Instant;

/// A set of parts as a bit set (the memo key).
pub type PartSet = Vec<u64>;

pub fn part_set(parts: &[usize], n: usize) -> PartSet {
    let mut set = vec![0u64; n.div_ceil(64)];
    for &p in parts {
        set[p / 64] |= 1 << (p % 64);
    }
    set
}

pub struct Checker<'a> {
    structure: &'a Structure,
    memo: HashMap<PartSet, Result<(), Moved>>,
    /// Wall time of every simulation made, in seconds.
    pub times: Vec<f64>,
}

impl<'a> Checker<'a> {
    pub fn new(structure: &'a Structure) -> Self {
        Checker {
            structure,
            memo: HashMap::new(),
            times: Vec::new(),
        }
    }

    /// Number of simulations made so far.
    pub fn checks(&self) -> usize {
        self.times.len()
    }

    /// Median cost of one simulation in seconds (0 when none was made).
    pub fn median(&self) -> f64 {
        let mut t = self.times.clone();
        t.sort_by(f64::total_cmp);
        t.get(t.len() / 2).copied().unwrap_or(0.0)
    }

    /// Whether each set stands; unknown sets are simulated in parallel.
    pub fn check_all(&mut self, sets: &[Vec<usize>]) -> Vec<Result<(), Moved>> {
        let n = self.structure.len();
        let keys: Vec<PartSet> = sets.iter().map(|s| part_set(s, n)).collect();
        let mut todo: Vec<(usize, &Vec<usize>)> = Vec::new();
        for (i, set) in sets.iter().enumerate() {
            if !self.memo.contains_key(&keys[i]) && !todo.iter().any(|(j, _)| keys[*j] == keys[i]) {
                todo.push((i, set));
            }
        }
        let structure = self.structure;
        let results: Vec<(usize, Result<(), Moved>, f64)> = todo
            .par_iter()
            .map(|(i, set)| {
                let start = Instant::now();
                let r = physics::check(structure, set);
                (*i, r, start.elapsed().as_secs_f64())
            })
            .collect();
        for (i, r, t) in results {
            self.times.push(t);
            self.memo.insert(keys[i].clone(), r);
        }
        keys.iter().map(|k| self.memo[k].clone()).collect()
    }

    pub fn check(&mut self, set: &[usize]) -> Result<(), Moved> {
        self.check_all(&[set.to_vec()]).remove(0)
    }
}
