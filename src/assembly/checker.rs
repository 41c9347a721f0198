//! Memoised, counted stability checks: the same set of parts is never simulated twice, and
//! sets not yet known are simulated in parallel on rayon's threads.
//!
//! A set is split into its groups of parts bound to each other (through each other, not
//! through the ground), each simulated on its own and remembered. Removing a part from one
//! column of a structure then re-simulates only that column. Before the complete structure
//! has been simulated, parts are bound when they touch. Once it has ([`Checker::learn`]), only
//! when one rests on the other or their contact carried load in the complete structure: a part
//! standing beside another without pressing on it (a layer of cubes side by side) is then a
//! group of its own. This is sound: a group that stands alone also stands next to parts that
//! do not press on it (the same forces balance), and a group that needed a neighbour's push
//! is reported as moving, never as standing.

use super::analysis::Relations;
use super::error::AssemblyError;
use super::physics::{self, Moved};
use super::structure::Structure;
use crate::memory::Meter;
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};
use std::time::Instant;

/// The error for the memory budget, if the process is over it (after `checks` simulations).
pub fn memory_check(memory: Option<&Meter>, checks: usize) -> Result<(), AssemblyError> {
    match memory {
        Some(m) if m.exceeded() => Err(AssemblyError::Limit {
            checks,
            limit: format!(
                "the memory limit ({}) was reached (raise `max_memory` in the scene's [planner], in MiB)",
                m.budget()
            ),
        }),
        _ => Ok(()),
    }
}

/// One simulation's outcome and its wall time in seconds.
type Simulated = (Result<physics::Loads, Moved>, f64);

/// A check's verdict, or the limit that stopped it.
pub type Verdict = Result<Result<(), Moved>, AssemblyError>;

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
    relations: &'a Relations,
    /// The parts each part is bound to (see the module's text); `touching` until learnt.
    bonds: Vec<Vec<usize>>,
    memo: HashMap<PartSet, Result<(), Moved>>,
    /// Wall time of every simulation made, in seconds.
    pub times: Vec<f64>,
    /// No simulation starts or goes on after this, and no more than `max_checks` are made.
    deadline: Instant,
    /// The memory budget of the planning run (none where the process cannot be measured).
    memory: Option<Meter>,
}

impl<'a> Checker<'a> {
    /// A checker within the limits of a planning run: its `deadline` and the `memory` budget
    /// started with it.
    pub fn new(
        structure: &'a Structure,
        relations: &'a Relations,
        deadline: Instant,
        memory: Option<Meter>,
    ) -> Self {
        Checker {
            structure,
            relations,
            bonds: relations.touching.clone(),
            memo: HashMap::new(),
            times: Vec::new(),
            deadline,
            memory,
        }
    }

    /// The error for the scene's time limit, if it has passed, or for its memory limit, if
    /// the process is over it.
    pub fn in_limits(&self) -> Result<(), AssemblyError> {
        if Instant::now() > self.deadline {
            return Err(self.out_of_time());
        }
        memory_check(self.memory.as_ref(), self.checks())
    }

    fn out_of_time(&self) -> AssemblyError {
        AssemblyError::Limit {
            checks: self.checks(),
            limit: format!(
                "time_limit = {} s reached",
                self.structure.settings.time_limit
            ),
        }
    }

    /// Simulates `groups` in parallel (each with its wall time), within the limits.
    fn simulate(&self, groups: &[&[usize]]) -> Result<Vec<Simulated>, AssemblyError> {
        let max = self.structure.settings.max_checks;
        if self.checks() + groups.len() > max {
            return Err(AssemblyError::Limit {
                checks: self.checks(),
                limit: format!("max_checks = {max} reached"),
            });
        }
        self.in_limits()?;
        let (structure, relations, deadline) = (self.structure, self.relations, self.deadline);
        let results: Vec<Option<Simulated>> = groups
            .par_iter()
            .map(|group| {
                let start = Instant::now();
                let r = physics::check(structure, relations, group, deadline)?;
                Some((r, start.elapsed().as_secs_f64()))
            })
            .collect();
        results
            .into_iter()
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| self.out_of_time())
    }

    /// The groups of parts of `set` in contact with each other.
    fn groups(&self, set: &[usize]) -> Vec<Vec<usize>> {
        let n = self.structure.len();
        let mut inside = vec![false; n];
        set.iter().for_each(|&p| inside[p] = true);
        let mut groups = Vec::new();
        for &p in set {
            if !inside[p] {
                continue;
            }
            inside[p] = false;
            let (mut group, mut stack) = (vec![p], vec![p]);
            while let Some(q) = stack.pop() {
                for &r in &self.bonds[q] {
                    if inside[r] {
                        inside[r] = false;
                        group.push(r);
                        stack.push(r);
                    }
                }
            }
            group.sort_unstable();
            groups.push(group);
        }
        groups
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

    /// Checks the complete structure `all` and, if it stands, binds from then on only the
    /// parts that rest on each other or pressed on each other in it.
    pub fn learn(&mut self, all: &[usize]) -> Verdict {
        let groups = self.groups(all);
        let views: Vec<&[usize]> = groups.iter().map(Vec::as_slice).collect();
        let simulated = self.simulate(&views)?;
        let results: Vec<(Vec<usize>, Result<physics::Loads, Moved>, f64)> = groups
            .into_iter()
            .zip(simulated)
            .map(|(g, (r, t))| (g, r, t))
            .collect();
        let (structure, relations) = (self.structure, self.relations);
        let n = structure.len();
        let mut bonds: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut moved = Vec::new();
        for (group, r, t) in results {
            self.times.push(t);
            self.memo.insert(
                part_set(&group, n),
                r.as_ref().map(drop).map_err(Clone::clone),
            );
            match r {
                Ok(loads) => {
                    for (i, j) in loads {
                        bonds[i].push(j);
                        bonds[j].push(i);
                    }
                }
                Err(m) => moved.extend(m),
            }
        }
        if !moved.is_empty() {
            return Ok(Err(moved));
        }
        for (i, below) in relations.rests_on.iter().enumerate() {
            for &j in below {
                bonds[i].push(j);
                bonds[j].push(i);
            }
        }
        for b in &mut bonds {
            b.sort_unstable();
            b.dedup();
        }
        self.bonds = bonds;
        Ok(Ok(()))
    }

    /// Whether each set stands (or which of its parts move); unknown groups are simulated in
    /// parallel.
    pub fn check_all(
        &mut self,
        sets: &[Vec<usize>],
    ) -> Result<Vec<Result<(), Moved>>, AssemblyError> {
        let n = self.structure.len();
        let groups: Vec<Vec<(PartSet, Vec<usize>)>> = sets
            .iter()
            .map(|s| {
                self.groups(s)
                    .into_iter()
                    .map(|g| (part_set(&g, n), g))
                    .collect()
            })
            .collect();
        let mut todo: Vec<&(PartSet, Vec<usize>)> = Vec::new();
        let mut queued: HashSet<&PartSet> = HashSet::new();
        for g in groups.iter().flatten() {
            if !self.memo.contains_key(&g.0) && queued.insert(&g.0) {
                todo.push(g);
            }
        }
        let views: Vec<&[usize]> = todo.iter().map(|g| g.1.as_slice()).collect();
        let results = self.simulate(&views)?;
        for (g, (r, t)) in todo.iter().zip(results) {
            self.times.push(t);
            self.memo.insert(g.0.clone(), r.map(drop));
        }
        Ok(groups
            .iter()
            .map(|gs| {
                let moved: Moved = gs
                    .iter()
                    .filter_map(|g| self.memo[&g.0].clone().err())
                    .flatten()
                    .collect();
                if moved.is_empty() { Ok(()) } else { Err(moved) }
            })
            .collect())
    }

    pub fn check(&mut self, set: &[usize]) -> Verdict {
        Ok(self.check_all(&[set.to_vec()])?.remove(0))
    }
}
