//! The exact mode: branch and bound over allocations and part orders, which proves the least
//! makespan of a mission or says how far its search got.
//!
//! A node is a prefix of the plan: the parts assembled so far, in order, each with its
//! carriers, and the mission's [`Timeline`] after them (the times of a prefix do not depend on
//! what follows). A child assembles one more part whose dependencies are all assembled, with
//! one UAV or pair that can carry it. A node is cut when its lower bound ([`Tables::bound`])
//! is no better than the best mission found, or when an earlier node with the same parts done
//! and every UAV in the same place was no later in anything that matters (each UAV's clock,
//! the placing times the parts left wait for, and the charge of every UAV that might still
//! need a battery swap): whatever follows the later node also follows the earlier one, no
//! later. Children are searched cheapest bound first, so good missions come early.
//!
//! A leaf is a complete mission: its candidate has the allocation and, as its priority order,
//! the order of the prefix (a linear extension of the dependencies, which the domain then
//! follows exactly). Each new best leaf is planned by the caller's [`Cost`] (the HTN planner)
//! and must have the makespan its timeline says, or the search stops with
//! [`AllocationError::ModelMismatch`].
//!
//! [`allocate`] is the exact mode as the commands run it: the travel + balance local search,
//! whose allocation is the first best mission, then the branch and bound, both within one time
//! limit. The clock is read at every node and before each child's bound (a child's bound is
//! the costly step: a node of a 120-part, 300-UAV mission has thousands of children, each
//! bound up to a tenth of a second), and the cost function plans each new best by the limit's
//! deadline ([`Cost::cost_by`]: a plan of a large mission takes seconds), so the search ends
//! within one bound's or one plan's time of the limit, and [`ExactStop`] says which phase the
//! limit ended. A new best whose plan the limit cut is not taken: the best so far stays.

use super::bounds::{self, Bound, BoundScratch, Carriers, Tables};
use super::timing::{Place, Timeline};
use super::{AllocationError, AllocationProgress, Candidate, Cost, Late, Model, Settings, Solved};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::time::Instant;

/// Limits of the exact search ([`allocate`]: of the whole exact mode, its travel + balance
/// start included).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ExactSettings {
    /// Seconds before the search gives up its proof.
    pub time_limit: f64,
    /// Nodes before it gives up.
    pub node_limit: u64,
    /// At most this many nodes are remembered for the dominance cut.
    pub memo_limit: usize,
}

impl Default for ExactSettings {
    fn default() -> Self {
        ExactSettings {
            time_limit: 60.0,
            node_limit: u64::MAX,
            memo_limit: 4_000_000,
        }
    }
}

/// What the exact search found.
#[derive(Debug, Clone)]
pub struct Exact {
    /// The best mission found, with its makespan (`None`: no mission can be flown, or none was
    /// found before a limit).
    pub best: Option<(Candidate, f64)>,
    /// A lower bound on every mission's makespan: the best makespan itself once proven.
    pub bound: f64,
    /// The bounds of the whole mission, before any search.
    pub root: Bound,
    /// True when the search was complete: `best` is optimal (or no mission exists).
    pub proven: bool,
    /// What stopped it before its end (`None` when `proven`).
    pub stopped_by: Option<ExactStop>,
    pub nodes: u64,
    /// Nodes cut by the bound and by dominance.
    pub cut_by_bound: u64,
    pub cut_by_dominance: u64,
    /// New best missions found (each planned by the cost function, when one was given).
    pub improvements: u64,
    pub seconds: f64,
}

/// What ended an exact search before its proof was complete.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExactStop {
    /// The time limit, during the travel + balance search the branch and bound starts from
    /// ([`allocate`]): the branch and bound had no time left (its bound is the root's).
    TimeLimitInStart,
    /// The time limit, during the branch and bound.
    TimeLimit,
    /// [`ExactSettings::node_limit`].
    NodeLimit,
}

impl ExactStop {
    /// How the CLI says it: "the time limit, in the travel + balance start", "the time limit,
    /// in the branch and bound", "the node limit".
    pub fn describe(self) -> &'static str {
        match self {
            ExactStop::TimeLimitInStart => "the time limit, in the travel + balance start",
            ExactStop::TimeLimit => "the time limit, in the branch and bound",
            ExactStop::NodeLimit => "the node limit",
        }
    }
}

/// Parts the exact mode can search (the node's set of assembled parts is a 128-bit mask).
pub const MAX_PARTS: usize = 128;

/// Tolerance of "no better than the best": a node must promise at least this much less.
const EPSILON: f64 = 1e-9;

/// Runs the branch and bound from `start` (a known mission and its makespan, e.g. the local
/// search's, which only its betters replace). `cost`, if given, plans every new best mission
/// by the time limit's deadline and must agree with the timeline; a plan the limit cut ends
/// the search as the limit does ([`ExactStop::TimeLimit`]), its mission not taken.
pub fn solve(
    model: &Model,
    settings: &ExactSettings,
    start: Option<(Candidate, f64)>,
    cost: Option<&dyn Cost>,
) -> Result<Exact, AllocationError> {
    let clock = Instant::now();
    let n = model.parts.len();
    fits(model)?;
    let tables = Tables::new(model).ok_or(AllocationError::NoDurations)?;
    let root_timeline = Timeline::new(model).ok_or(AllocationError::NoDurations)?;
    let all = vec![true; n];
    let root = tables.bound(&root_timeline, &all);
    let mut search = Search {
        model,
        tables: &tables,
        settings,
        cost,
        best: start,
        memo: HashMap::new(),
        memo_size: 0,
        scratch: BoundScratch::default(),
        nodes: 0,
        cut_by_bound: 0,
        cut_by_dominance: 0,
        improvements: 0,
        clock,
        deadline: super::deadline(clock, settings.time_limit),
    };
    let complete = search.run(root_timeline, root.value)?;
    let best_value = search.best.as_ref().map_or(f64::INFINITY, |b| b.1);
    let bound = match complete {
        None => best_value,
        Some(open) => open.min(best_value).max(root.value),
    };
    let stopped_by = complete.map(|_| match search.nodes >= settings.node_limit {
        true => ExactStop::NodeLimit,
        false => ExactStop::TimeLimit,
    });
    Ok(Exact {
        proven: complete.is_none(),
        stopped_by,
        bound: if bound.is_finite() { bound } else { root.value },
        root,
        nodes: search.nodes,
        cut_by_bound: search.cut_by_bound,
        cut_by_dominance: search.cut_by_dominance,
        improvements: search.improvements,
        seconds: clock.elapsed().as_secs_f64(),
        best: search.best,
    })
}

pub use super::bounds::MAX_WAYS;

/// Whether the exact mode can search a model: at most [`MAX_PARTS`] parts (its node's set of
/// assembled parts is a 128-bit mask) and [`MAX_WAYS`] ways to carry them (counted up to the
/// limit only: a fleet of 10,000 has 50 million pairs per two-UAV part).
fn fits(model: &Model) -> Result<(), AllocationError> {
    let n = model.parts.len();
    if n > MAX_PARTS {
        return Err(AllocationError::TooBigForExact {
            parts: n,
            max: MAX_PARTS,
        });
    }
    match bounds::ways(model, MAX_WAYS) {
        Some(_) => Ok(()),
        None => Err(AllocationError::TooManyWaysForExact {
            uavs: model.uavs.len(),
            max: MAX_WAYS,
        }),
    }
}

struct Search<'a> {
    model: &'a Model,
    tables: &'a Tables,
    settings: &'a ExactSettings,
    cost: Option<&'a dyn Cost>,
    best: Option<(Candidate, f64)>,
    memo: HashMap<Key, Vec<Vec<f64>>>,
    memo_size: usize,
    scratch: BoundScratch,
    nodes: u64,
    cut_by_bound: u64,
    cut_by_dominance: u64,
    improvements: u64,
    clock: Instant,
    /// The time limit's deadline, which the cost function's plans are given (`None` for a
    /// limit of 0, which stops the search at its first node).
    deadline: Option<Instant>,
}

/// The places of the UAVs (and whether each is landed) with the parts assembled.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct Key {
    done: u128,
    places: Vec<(Place, bool)>,
}

/// One child waiting on the stack.
struct Child<'m> {
    part: usize,
    carriers: Carriers,
    timeline: Timeline<'m>,
    bound: f64,
}

impl<'a> Search<'a> {
    /// Depth-first search from the root. `Ok(None)` when complete; `Ok(Some(b))` when a limit
    /// stopped it, `b` the least bound of the nodes left open.
    fn run(&mut self, root: Timeline<'a>, root_bound: f64) -> Result<Option<f64>, AllocationError> {
        let n = self.model.parts.len();
        let mut stack: Vec<Vec<Child<'a>>> = Vec::with_capacity(n + 1);
        let mut path: Vec<(usize, Carriers)> = Vec::with_capacity(n);
        let mut done: u128 = 0;
        if root_bound < self.incumbent() - EPSILON {
            match self.children(&root, done) {
                Some(children) => stack.push(children),
                None => return Ok(Some(root_bound)),
            }
        }
        while let Some(frame) = stack.last_mut() {
            let Some(child) = frame.pop() else {
                stack.pop();
                if let Some((p, _)) = path.pop() {
                    done &= !(1u128 << p);
                }
                continue;
            };
            self.nodes += 1;
            // The least bound of the nodes left open: this one's subtree, and the stack's.
            let open = |stack: &[Vec<Child>]| {
                stack
                    .iter()
                    .flatten()
                    .map(|c| c.bound)
                    .fold(child.bound, f64::min)
            };
            if self.out_of_limits() {
                return Ok(Some(open(&stack)));
            }
            if child.bound >= self.incumbent() - EPSILON {
                self.cut_by_bound += 1;
                continue;
            }
            let done_here = done | (1u128 << child.part);
            path.push((child.part, child.carriers));
            if done_here.count_ones() as usize == n {
                let value = child.timeline.finish();
                if self.leaf(&path, value)?.is_err() {
                    // Its plan was cut by the limit: the leaf stays open.
                    return Ok(Some(open(&stack)));
                }
                path.pop();
                continue;
            }
            if self.dominated(&child.timeline, done_here) {
                self.cut_by_dominance += 1;
                path.pop();
                continue;
            }
            let Some(children) = self.children(&child.timeline, done_here) else {
                return Ok(Some(open(&stack)));
            };
            done = done_here;
            stack.push(children);
        }
        Ok(None)
    }

    fn incumbent(&self) -> f64 {
        self.best.as_ref().map_or(f64::INFINITY, |b| b.1)
    }

    fn out_of_limits(&self) -> bool {
        self.nodes >= self.settings.node_limit || self.out_of_time()
    }

    fn out_of_time(&self) -> bool {
        self.clock.elapsed().as_secs_f64() >= self.settings.time_limit
    }

    /// The children of a node, the most promising last (popped first); those whose bound is
    /// already no better than the best are left out. `None` when the time limit came first.
    fn children(&mut self, timeline: &Timeline<'a>, done: u128) -> Option<Vec<Child<'a>>> {
        let model = self.model;
        let n = model.parts.len();
        let left: Vec<bool> = (0..n).map(|p| done & (1u128 << p) == 0).collect();
        let mut after = left.clone();
        let best = self.incumbent();
        let mut out = Vec::new();
        for p in 0..n {
            if !left[p] || model.parts[p].needs.iter().any(|&q| left[q]) {
                continue;
            }
            after[p] = false;
            for &(carriers, _) in &self.tables.options[p] {
                // A bound takes a microsecond on arcas11, a clock read some 25 ns; on a fleet of
                // hundreds of UAVs a bound takes milliseconds to a tenth of a second.
                if self.out_of_time() {
                    return None;
                }
                let mut next = timeline.clone();
                if next.assemble(p, carriers.as_slice()).is_err() {
                    continue;
                }
                let bound = self.tables.bound_in(&mut self.scratch, &next, &after).value;
                if bound >= best - EPSILON {
                    self.cut_by_bound += 1;
                    continue;
                }
                out.push(Child {
                    part: p,
                    carriers,
                    timeline: next,
                    bound,
                });
            }
            after[p] = true;
        }
        out.sort_by(|a, b| b.bound.total_cmp(&a.bound));
        Some(out)
    }

    /// A complete mission: a new best replaces the old one, once the planner agrees; `Late`
    /// when the time limit cut the planner's run first (the best is then unchanged).
    fn leaf(
        &mut self,
        path: &[(usize, Carriers)],
        value: f64,
    ) -> Result<Result<(), Late>, AllocationError> {
        if value >= self.incumbent() - EPSILON {
            return Ok(Ok(()));
        }
        let model = self.model;
        let mut assignment = vec![0; model.tasks.len()];
        for &(p, carriers) in path {
            for (&t, &u) in model.parts[p].tasks.iter().zip(carriers.as_slice()) {
                assignment[t] = u;
            }
        }
        let candidate = Candidate {
            assignment,
            order: Some(path.iter().map(|&(p, _)| p).collect()),
        };
        if let Some(cost) = self.cost {
            let planned = match self.deadline {
                Some(deadline) => {
                    let order = model.plan_order(candidate.order.as_deref());
                    match cost.cost_by(model, &candidate, &order, deadline) {
                        Ok(planned) => planned,
                        Err(late) => return Ok(Err(late)),
                    }
                }
                None => cost.cost(model, &candidate),
            };
            if !super::timing::agrees(value, planned) {
                return Err(AllocationError::ModelMismatch {
                    objective: cost.name().to_string(),
                    model: value,
                    planned,
                });
            }
        }
        self.improvements += 1;
        self.best = Some((candidate, value));
        Ok(Ok(()))
    }

    /// Whether an earlier node with the same parts done and the UAVs in the same places was no
    /// later in anything that matters; if not, this node is remembered.
    fn dominated(&mut self, timeline: &Timeline, done: u128) -> bool {
        let model = self.model;
        let n = model.parts.len();
        let key = Key {
            done,
            places: timeline.uavs.iter().map(|c| (c.at, c.landed)).collect(),
        };
        let mut value: Vec<f64> = Vec::with_capacity(2 * timeline.uavs.len() + n);
        for (u, c) in timeline.uavs.iter().enumerate() {
            value.push(c.time);
            // The charge matters only if a swap may still come; then it must be the same (more
            // charge can put off a swap to a worse moment).
            let need: f64 = (0..n)
                .filter(|&p| done & (1u128 << p) == 0)
                .map(|p| self.tables.max_trip[u][p])
                .sum();
            if c.battery >= need {
                value.extend([f64::NEG_INFINITY, f64::NEG_INFINITY]);
            } else {
                value.extend([c.battery, -c.battery]);
            }
        }
        for p in 0..n {
            let waited_for = model.parts[p]
                .needed_by
                .iter()
                .any(|&q| done & (1u128 << q) == 0);
            if done & (1u128 << p) != 0 && waited_for {
                value.push(timeline.assembled[p].unwrap_or(0.0));
            }
        }
        let entries = self.memo.entry(key).or_default();
        if entries
            .iter()
            .any(|e| e.iter().zip(&value).all(|(a, b)| a <= b))
        {
            return true;
        }
        if self.memo_size < self.settings.memo_limit {
            let before = entries.len();
            entries.retain(|e| !value.iter().zip(e).all(|(a, b)| a <= b));
            self.memo_size -= before - entries.len();
            entries.push(value);
            self.memo_size += 1;
        }
        false
    }
}

/// What allocation.json records of an exact search (no wall times).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    pub settings: ExactSettings,
    /// True when the search was complete: the makespan is the least of every allocation and
    /// part order.
    pub proven: bool,
    /// What stopped the search before its end (`time_limit_in_start`, `time_limit` or
    /// `node_limit`); absent when proven.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stopped_by: Option<ExactStop>,
    /// The makespan of the allocation found, and the lower bound the search proved: equal when
    /// proven.
    pub makespan: f64,
    pub bound: f64,
    /// The bound of the whole mission before any search ([`super::bounds::lower_bound`]).
    pub root_bound: f64,
    pub nodes: u64,
    pub cut_by_bound: u64,
    pub cut_by_dominance: u64,
    pub improvements: u64,
}

/// What [`allocate`] found.
#[derive(Debug, Clone)]
pub struct ExactAllocation {
    /// The exact mode's allocation (allocation.json's `exact` has what the search proved).
    pub solved: Solved,
    /// The branch and bound's own result.
    pub exact: Exact,
    /// The travel + balance allocation it started from.
    pub start: Solved,
}

/// The exact mode as `aerie allocate --exact` and `aerie mission --exact` run it, all of it
/// within `settings.time_limit` from this call: the travel + balance local search (`start`'s
/// settings, with at most what is left of the limit; it reports `progress`), whose allocation
/// is the first best mission, then the branch and bound from it with what is left. Fails at
/// once for a mission too big for the exact mode, and when no mission was found (none can be
/// flown, or a limit came first).
pub fn allocate(
    model: &Model,
    settings: &ExactSettings,
    start: &Settings,
    cost: Option<&dyn Cost>,
    progress: &mut dyn FnMut(&AllocationProgress),
) -> Result<ExactAllocation, AllocationError> {
    let clock = Instant::now();
    fits(model)?;
    let left = || (settings.time_limit - clock.elapsed().as_secs_f64()).max(0.0);
    let local = Settings {
        time_limit: start.time_limit.min(left()),
        ..start.clone()
    };
    let plain = super::solve(model, &local, None, progress)?;
    let spent_in_start = left() <= 0.0;
    let first = super::timing::makespan(model, &plain.candidate)
        .and_then(Result::ok)
        .map(|m| (plain.candidate.clone(), m));
    let searched = ExactSettings {
        time_limit: left(),
        ..*settings
    };
    let branch_and_bound = Instant::now();
    let mut exact = solve(model, &searched, first, cost)?;
    if spent_in_start && exact.stopped_by == Some(ExactStop::TimeLimit) {
        exact.stopped_by = Some(ExactStop::TimeLimitInStart);
    }
    let Some((candidate, makespan)) = exact.best.clone() else {
        return Err(AllocationError::NoMission {
            proven: exact.proven,
        });
    };
    let candidate = candidate.canonical(model);
    let mut score = super::evaluate(model, &candidate, start.balance_weight, None);
    score.cost = Some(makespan);
    let objective = super::json::Objective {
        name: cost
            .map_or(super::timing::MAKESPAN, |c| c.name())
            .to_string(),
        balance_weight: start.balance_weight,
    };
    let mut allocation = super::json::allocation(model, &candidate, score, objective, None);
    allocation.exact = Some(Record {
        settings: *settings,
        proven: exact.proven,
        stopped_by: exact.stopped_by,
        makespan,
        bound: exact.bound,
        root_bound: exact.root.value,
        nodes: exact.nodes,
        cut_by_bound: exact.cut_by_bound,
        cut_by_dominance: exact.cut_by_dominance,
        improvements: exact.improvements,
    });
    let solved = Solved {
        allocation,
        candidate,
        construction_seconds: branch_and_bound.duration_since(clock).as_secs_f64(),
        search_seconds: branch_and_bound.elapsed().as_secs_f64(),
    };
    Ok(ExactAllocation {
        solved,
        exact,
        start: plain,
    })
}
