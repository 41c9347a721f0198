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
//!
//! The search removes one part at a time from a set that stands, so it asks only about the
//! groups that removal changes ([`Checker::check_removal`]): the work of a step is that of the
//! removed part's group, not of the whole structure.

use super::analysis::Relations;
use super::error::{AssemblyError, AssemblyLimit, AssemblyPhase};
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
            limit: AssemblyLimit::Memory { budget: m.budget() },
        }),
        _ => Ok(()),
    }
}

/// Sets checked at once by [`Checker::first_fall`] and [`Checker::first_prefix_fall`].
const CHUNK: usize = 256;

/// One simulation's outcome and its wall time in seconds.
type Simulated = (physics::Simulation, f64);

/// A check's verdict, or the limit that stopped it.
pub type Verdict = Result<Result<(), Moved>, AssemblyError>;

pub struct Checker<'a> {
    structure: &'a Structure,
    relations: &'a Relations,
    /// The parts each part is bound to (see the module's text); `touching` until learnt.
    bonds: Vec<Vec<usize>>,
    /// Every group simulated (its parts in ascending order) and its outcome.
    memo: HashMap<Vec<usize>, Result<(), Moved>>,
    /// All false between calls: the parts of the set being split into groups.
    inside: Vec<bool>,
    /// Wall time of every simulation made, in seconds.
    pub times: Vec<f64>,
    /// Steps simulated by all of them ([`physics::Simulation::steps`]).
    pub steps: u64,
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
            inside: vec![false; structure.len()],
            times: Vec::new(),
            steps: 0,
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
            limit: AssemblyLimit::Time {
                seconds: self.structure.settings.time_limit,
                phase: AssemblyPhase::Search,
            },
        }
    }

    /// Simulates `groups` in parallel (each with its wall time), within the limits.
    fn simulate(&self, groups: &[&[usize]]) -> Result<Vec<Simulated>, AssemblyError> {
        let max = self.structure.settings.max_checks;
        if self.checks() + groups.len() > max {
            return Err(AssemblyError::Limit {
                checks: self.checks(),
                limit: AssemblyLimit::Checks { max },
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

    /// The groups of parts of `set` bound to each other, in the order of their first part in
    /// `set`; the work is that of `set` and its bonds.
    fn groups(&mut self, set: &[usize]) -> Vec<Vec<usize>> {
        let mut inside = std::mem::take(&mut self.inside);
        set.iter().for_each(|&p| inside[p] = true);
        let mut groups = Vec::new();
        for &p in set {
            if inside[p] {
                // Clears `inside` for every part it reaches.
                groups.push(self.group(p, |r| std::mem::take(&mut inside[r])));
            }
        }
        self.inside = inside;
        groups
    }

    /// The group of `p` (ascending): the parts reached from it through bonds, each taken once
    /// by `take`, which says whether it is in the set and not yet taken.
    fn group(&self, p: usize, mut take: impl FnMut(usize) -> bool) -> Vec<usize> {
        take(p);
        let (mut group, mut stack) = (vec![p], vec![p]);
        while let Some(q) = stack.pop() {
            for &r in &self.bonds[q] {
                if take(r) {
                    group.push(r);
                    stack.push(r);
                }
            }
        }
        group.sort_unstable();
        group
    }

    /// The groups of the set `within` (a part is in it when `within` says so) that contain a
    /// part bound to `removed` (not in the set): when the set with `removed` added is known to
    /// stand, the only groups of the set that may be new. In the order of their first part.
    fn groups_around(&self, removed: usize, within: impl Fn(usize) -> bool) -> Vec<Vec<usize>> {
        let mut taken = HashSet::new();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for &r in &self.bonds[removed] {
            if within(r) && !taken.contains(&r) {
                groups.push(self.group(r, |q| within(q) && taken.insert(q)));
            }
        }
        groups.sort_unstable_by_key(|g| g[0]);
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
        let results: Vec<(Vec<usize>, Simulated)> = groups.into_iter().zip(simulated).collect();
        let (structure, relations) = (self.structure, self.relations);
        let mut bonds: Vec<Vec<usize>> = vec![Vec::new(); structure.len()];
        let mut moved = Vec::new();
        for (group, (sim, t)) in results {
            self.times.push(t);
            self.steps += sim.steps as u64;
            let r = sim.verdict;
            self.memo
                .insert(group, r.as_ref().map(drop).map_err(Clone::clone));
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
        let groups: Vec<Vec<Vec<usize>>> = sets.iter().map(|s| self.groups(s)).collect();
        self.check_groups(&groups)
    }

    pub fn check(&mut self, set: &[usize]) -> Verdict {
        Ok(self.check_all(&[set.to_vec()])?.remove(0))
    }

    /// For each part of `removals`, whether the set `standing` (a part is in it when
    /// `standing` says so, the removed parts included) stands without it, or which of its
    /// parts move. Only the groups each removal changes are looked at: the set must be known
    /// to stand, every one of its groups checked since [`Checker::learn`] (as every set the
    /// search has kept is); any other set goes through [`Checker::check_all`].
    pub fn check_removals(
        &mut self,
        standing: impl Fn(usize) -> bool,
        removals: &[usize],
    ) -> Result<Vec<Result<(), Moved>>, AssemblyError> {
        let groups: Vec<Vec<Vec<usize>>> = removals
            .iter()
            .map(|&q| self.groups_around(q, |i| i != q && standing(i)))
            .collect();
        self.check_groups(&groups)
    }

    /// [`Checker::check_removals`] of one part.
    pub fn check_removal(&mut self, standing: impl Fn(usize) -> bool, removed: usize) -> Verdict {
        Ok(self.check_removals(standing, &[removed])?.remove(0))
    }

    /// The first set of `sets` that does not stand (its index and the parts that move), or
    /// `None` if all do. They are checked [`CHUNK`] at a time in parallel, so that only that
    /// many are held at once, and none after the chunk where one fails.
    pub fn first_fall(
        &mut self,
        sets: impl Iterator<Item = Vec<usize>>,
    ) -> Result<Option<(usize, Moved)>, AssemblyError> {
        let mut sets = sets.peekable();
        let mut done = 0;
        while sets.peek().is_some() {
            let chunk: Vec<Vec<Vec<usize>>> =
                sets.by_ref().take(CHUNK).map(|s| self.groups(&s)).collect();
            let results = self.check_groups(&chunk)?;
            if let Some((k, Err(moved))) = results.into_iter().enumerate().find(|r| r.1.is_err()) {
                return Ok(Some((done + k, moved)));
            }
            done += chunk.len();
        }
        Ok(None)
    }

    /// The first prefix of `order` that does not stand (its length and the parts that move),
    /// or `None` if every one does. Adding a part changes only the group it joins (the others
    /// are groups of a shorter prefix, already checked), so each prefix is checked in that
    /// group alone: the work is that of the groups, not of the prefixes.
    pub fn first_prefix_fall(
        &mut self,
        order: &[usize],
    ) -> Result<Option<(usize, Moved)>, AssemblyError> {
        let mut placed = vec![false; self.structure.len()];
        for (done, chunk) in order.chunks(CHUNK).enumerate() {
            let joined: Vec<Vec<Vec<usize>>> = chunk
                .iter()
                .map(|&p| {
                    placed[p] = true;
                    let mut taken = HashSet::new();
                    vec![self.group(p, |q| placed[q] && taken.insert(q))]
                })
                .collect();
            let results = self.check_groups(&joined)?;
            if let Some((k, Err(moved))) = results.into_iter().enumerate().find(|r| r.1.is_err()) {
                return Ok(Some((done * CHUNK + k + 1, moved)));
            }
        }
        Ok(None)
    }

    /// Whether each set, given as its groups, stands (or which of its parts move); unknown
    /// groups are simulated in parallel.
    fn check_groups(
        &mut self,
        sets: &[Vec<Vec<usize>>],
    ) -> Result<Vec<Result<(), Moved>>, AssemblyError> {
        let mut todo: Vec<&[usize]> = Vec::new();
        let mut queued: HashSet<&[usize]> = HashSet::new();
        for g in sets.iter().flatten() {
            if !self.memo.contains_key(g) && queued.insert(g) {
                todo.push(g);
            }
        }
        let results = self.simulate(&todo)?;
        for (g, (sim, t)) in todo.iter().zip(results) {
            self.times.push(t);
            self.steps += sim.steps as u64;
            self.memo.insert(g.to_vec(), sim.verdict.map(drop));
        }
        Ok(sets
            .iter()
            .map(|gs| {
                let moved: Moved = gs
                    .iter()
                    .filter_map(|g| self.memo[g].clone().err())
                    .flatten()
                    .collect();
                if moved.is_empty() { Ok(()) } else { Err(moved) }
            })
            .collect())
    }
}
