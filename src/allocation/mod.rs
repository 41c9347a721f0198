//! Task allocation (the paper's task planner): which UAV carries which part.
//!
//! Every operation of the assembly plan is a part to carry from its stock location to its
//! assembly location. A part heavier than the strongest UAV's payload becomes two half-weight
//! tasks, for two distinct UAVs whose payloads together carry it. Each UAV flies a route: from
//! its home, to the stock and then the assembly location of each of its parts in turn, back
//! home. A UAV visits its parts in the order in which the mission's HTN domain assembles them
//! (its precedence rule, which a candidate's priority order of parts steers; see
//! [`Model::ranks`]). Travel times come from the scene's rule
//! ([`Location::travel_time`](crate::scene::Location::travel_time): straight-line
//! distance over speed); a two-UAV carry flies at the slower UAV's speed.
//!
//! The [`Score`] puts hard constraints (payloads; the halves of a part on two distinct UAVs)
//! before the soft score: the total flight time of the routes plus `balance_weight` times a
//! penalty that grows as the task counts per UAV diverge from an equal split. A [`Cost`]
//! function, when given, comes between the two (issue 14 plugs the planner's makespan in).
//!
//! [`solve`] builds a first allocation by First Fit Decreasing (heaviest part first, each task
//! on the UAV that scores best so far), then improves it by Late Acceptance over change and
//! swap moves, seeded and deterministic. [`json`] writes and reads `allocation.json`.
//!
//! ```
//! use aerie::{allocation, assembly};
//! let scene = aerie::scene::arcas11();
//! let plan = assembly::plan(&scene)?.plan;
//! let model = allocation::Model::new(&scene, &plan)?;
//! let solved = allocation::solve(&model, &allocation::Settings::default(), None, &mut |_| {})?;
//! let box001 = &solved.allocation.parts.iter().find(|p| p.part == "Box001").unwrap();
//! assert_eq!(box001.uavs.len(), 2); // 0.9 kg: two UAVs of 0.6 kg payload
//! assert_eq!(solved.allocation.score.hard, 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod bounds;
mod construct;
pub mod error;
pub mod exact;
pub mod json;
pub mod model;
mod order;
pub mod paper;
mod search;
mod state;
pub mod timing;
mod travel;

pub use error::AllocationError;
pub use json::{Allocation, PartAllocation, Route, Search};
pub use model::{CarryTask, Model, PartInfo, UavInfo};

use serde::{Deserialize, Serialize};
use state::State;
use std::cmp::Ordering;
use std::time::{Duration, Instant};

/// Settings of the search. `Settings::default()` is the paper's objective's (`aerie allocate
/// --objective travel-balance`); `mission::optimise::settings` the makespan objective's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Seed of the local search's random moves: the same seed gives the same allocation.
    pub seed: u64,
    /// Seconds of travel one unit of the balance penalty costs.
    pub balance_weight: f64,
    /// Late Acceptance's history length (Timefold's default: 400).
    pub history: usize,
    /// The search stops after this many steps (moves tried) ...
    pub step_limit: u64,
    /// ... after this many steps without a new best ...
    pub unimproved_limit: u64,
    /// ... or after this many seconds, 0 to [`crate::input::MAX_SECONDS`] (then the result
    /// depends on the machine's speed; 0 stops before the first step: the construction's
    /// allocation). A positive limit holds for the construction too
    /// ([`Stop::TimeLimitInConstruction`]).
    pub time_limit: f64,
    /// At most this many evaluated candidates are remembered (with a cost function).
    pub cache_limit: usize,
    /// With a cost function: moves drawn and scored together, on rayon's threads. The first
    /// one accepted is taken and the rest of the round dropped, so a seed and a batch give the
    /// same allocation on any number of threads. Without a cost function, moves go one by one.
    pub batch: usize,
    /// Search the order of the parts too: the candidate carries a priority order (the
    /// problem's `priority` facts), starting from the domain's own order, and a third kind of
    /// move shifts one part in it.
    #[serde(default)]
    pub orders: bool,
    /// After this many steps without an accepted move, the search goes back to its best
    /// candidate and makes a few random moves from it (the search's kick); 0: never.
    #[serde(default)]
    pub restart: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            seed: 0,
            balance_weight: 10.0,
            history: 400,
            step_limit: 200_000,
            unimproved_limit: 20_000,
            time_limit: 60.0,
            cache_limit: 1 << 20,
            batch: 8,
            orders: false,
            restart: 0,
        }
    }
}

impl Settings {
    fn check(&self) -> Result<(), AllocationError> {
        let bad = |name, value: String, expected| {
            Err(AllocationError::Setting {
                name,
                value,
                expected,
            })
        };
        if !(self.balance_weight.is_finite() && self.balance_weight >= 0.0) {
            return bad(
                "balance_weight",
                self.balance_weight.to_string(),
                "a finite number, 0 or more",
            );
        }
        if self.history == 0 || self.history > 1 << 24 {
            return bad("history", self.history.to_string(), "1 to 16777216 steps");
        }
        if self.batch == 0 || self.batch > 4096 {
            return bad("batch", self.batch.to_string(), "1 to 4096 moves");
        }
        if !(0.0..=crate::input::MAX_SECONDS).contains(&self.time_limit) {
            return bad(
                "time_limit",
                self.time_limit.to_string(),
                "0 to 1e9 seconds (0: the first allocation built)",
            );
        }
        Ok(())
    }
}

/// A candidate allocation, in the model's indices.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Candidate {
    /// The UAV (index into [`Model::uavs`]) of each task (of [`Model::tasks`]).
    pub assignment: Vec<usize>,
    /// A priority order of parts (indices into [`Model::parts`]) that the mission follows
    /// (the problem's `priority` facts; see [`Model::ranks`]); `None`: no priorities.
    pub order: Option<Vec<usize>>,
}

impl Candidate {
    /// The same mission with the UAVs of each two-UAV part's halves in increasing order (the
    /// halves are interchangeable) and the priority order replaced by the order in which the
    /// mission then assembles the parts ([`Model::plan_order`]): candidates that give the same
    /// mission are equal.
    pub fn canonical(self, model: &Model) -> Candidate {
        let plan_order = self.order.as_deref().map(|o| model.plan_order(Some(o)));
        self.canonical_in(model, plan_order.as_deref().unwrap_or(&[]))
    }

    /// [`Candidate::canonical`], given the order in which the mission assembles the
    /// candidate's parts ([`Model::plan_order`] of its priority order).
    pub(crate) fn canonical_in(mut self, model: &Model, plan_order: &[usize]) -> Candidate {
        for part in &model.parts {
            if let [a, b] = part.tasks[..]
                && self.assignment[a] > self.assignment[b]
            {
                self.assignment.swap(a, b);
            }
        }
        if let Some(order) = &mut self.order {
            order.clear();
            order.extend_from_slice(plan_order);
        }
        self
    }

    /// The UAVs (indices) carrying each part, in [`Model::parts`] order.
    pub fn carriers(&self, model: &Model) -> Vec<Vec<usize>> {
        model
            .parts
            .iter()
            .map(|p| p.tasks.iter().map(|&t| self.assignment[t]).collect())
            .collect()
    }
}

/// The expensive part of the soft score, passed in by the caller (the optimiser of issue 14
/// plugs the HTN planner's makespan in here; the allocation stage never imports the planner).
/// Called from the search's thread; `Send + Sync` so that a caller may evaluate candidates on
/// several threads.
pub trait Cost: Send + Sync {
    /// Names the objective in allocation.json (e.g. `"makespan"`).
    fn name(&self) -> &str;
    /// The cost of a complete candidate (lower is better), or `None` if it cannot be carried
    /// out (no plan): the search then counts it as one hard violation.
    fn cost(&self, model: &Model, candidate: &Candidate) -> Option<f64>;
    /// [`Cost::cost`] of a candidate whose parts the mission assembles in `plan_order` (its
    /// [`Model::plan_order`], which the search keeps up to date move by move): a cost that
    /// needs that order overrides this rather than compute it again.
    fn cost_in_order(
        &self,
        model: &Model,
        candidate: &Candidate,
        _plan_order: &[usize],
    ) -> Option<f64> {
        self.cost(model, candidate)
    }
    /// [`Cost::cost_in_order`] given up at `deadline` (the local search's time limit): `Err(Late)`
    /// when it passed before the value was known. The local search stops at a late answer and
    /// scores nothing with it: no move is taken, nor a candidate kept, on a value not known. The
    /// default takes the time it takes (a cost of microseconds, as the timing model's).
    fn cost_by(
        &self,
        model: &Model,
        candidate: &Candidate,
        plan_order: &[usize],
        _deadline: Instant,
    ) -> Result<Option<f64>, Late> {
        Ok(self.cost_in_order(model, candidate, plan_order))
    }
}

/// A cost function's answer when the deadline it was given passed first ([`Cost::cost_by`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Late;

/// A score: compared by `hard`, then `cost` (when a cost function is given), then `soft`,
/// then `travel`. With a cost function, ties of its value are broken by the paper's objective.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Score {
    /// Hard-constraint violations: 0 for a feasible allocation.
    pub hard: u32,
    /// The cost function's value, if one was given.
    pub cost: Option<f64>,
    /// Total flight time of the routes, seconds (a two-UAV carry counts once per UAV).
    pub travel: f64,
    /// Sum over UAVs of the square of their task counts, minus that sum for the most equal
    /// split: 0 when no two UAVs' counts differ by more than one.
    pub balance: u64,
    /// The paper's objective: `travel + balance_weight * balance`.
    pub soft: f64,
}

impl Score {
    /// The order of scores (lower is better).
    pub fn compare(&self, other: &Score) -> Ordering {
        self.hard
            .cmp(&other.hard)
            .then(
                self.cost
                    .unwrap_or(0.0)
                    .total_cmp(&other.cost.unwrap_or(0.0)),
            )
            .then(self.soft.total_cmp(&other.soft))
            .then(self.travel.total_cmp(&other.travel))
    }

    pub fn lt(&self, other: &Score) -> bool {
        self.compare(other) == Ordering::Less
    }

    pub fn le(&self, other: &Score) -> bool {
        self.compare(other) != Ordering::Greater
    }

    /// Adds the cost function's value: `None` (no plan) is one more hard violation.
    fn add_cost(&mut self, value: Option<f64>) {
        match value {
            Some(v) => self.cost = Some(v),
            None => self.hard += 1,
        }
    }
}

/// What ended the local search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    StepLimit,
    UnimprovedLimit,
    TimeLimit,
    /// The time limit passed while First Fit Decreasing built the first allocation: the tasks
    /// it had not placed went each to the least loaded UAV that can carry it, unscored, and
    /// the local search did not start.
    TimeLimitInConstruction,
    /// A fleet of one UAV: no move changes anything.
    NoMoves,
    /// The time limit passed while the HTN planner planned the result of a search on the
    /// timing model, before it confirmed the model's makespan (`mission::optimise`): the
    /// result and its makespan are the timing model's.
    TimeLimitInPlanner,
}

impl Stop {
    /// How the CLI says it: "step limit", "unimproved limit", "time limit", "time limit, in
    /// the construction", "no moves", "time limit, in the planner's run of the result".
    pub fn describe(self) -> &'static str {
        match self {
            Stop::StepLimit => "step limit",
            Stop::UnimprovedLimit => "unimproved limit",
            Stop::TimeLimit => "time limit",
            Stop::TimeLimitInConstruction => "time limit, in the construction",
            Stop::NoMoves => "no moves",
            Stop::TimeLimitInPlanner => "time limit, in the planner's run of the result",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Construction,
    LocalSearch,
}

/// Reported to the caller's callback after the construction and every 1024 steps.
#[derive(Debug, Clone, Copy)]
pub struct AllocationProgress {
    pub phase: Phase,
    pub step: u64,
    pub step_limit: u64,
    pub best: Score,
    pub current: Score,
    /// Seconds since [`solve`] started.
    pub seconds: f64,
}

/// The result of [`solve`].
#[derive(Debug, Clone)]
pub struct Solved {
    /// What allocation.json holds.
    pub allocation: Allocation,
    /// The same allocation in the model's indices.
    pub candidate: Candidate,
    /// Wall time of the construction and of the local search, seconds (not in
    /// allocation.json, which is the same for the same seed on every machine).
    pub construction_seconds: f64,
    pub search_seconds: f64,
}

/// Allocates the tasks of a model: First Fit Decreasing, then Late Acceptance, within the
/// settings' limits. `cost`, if given, is the soft score's first level; `progress` is called
/// after the construction and every 1024 steps.
pub fn solve(
    model: &Model,
    settings: &Settings,
    cost: Option<&dyn Cost>,
    progress: &mut dyn FnMut(&AllocationProgress),
) -> Result<Solved, AllocationError> {
    solve_from(model, settings, None, cost, progress)
}

/// [`solve`], with the local search starting from `start` (e.g. another objective's result)
/// instead of First Fit Decreasing's construction: the result is never worse than `start`.
pub fn solve_from(
    model: &Model,
    settings: &Settings,
    start: Option<&Candidate>,
    cost: Option<&dyn Cost>,
    progress: &mut dyn FnMut(&AllocationProgress),
) -> Result<Solved, AllocationError> {
    settings.check()?;
    let clock = Instant::now();
    let deadline = deadline(clock, settings.time_limit);
    let mut built = true;
    let mut state = match start {
        Some(c) => State::of(model, &c.clone().canonical(model)),
        None => {
            let mut state = State::empty(model, None);
            built = construct::first_fit_decreasing(&mut state, settings.balance_weight, deadline);
            state
        }
    };
    if settings.orders && state.order.is_none() {
        state.set_order(model.plan_order(None));
    }
    let mut eval = search::Evaluator::new(settings, cost, &state, deadline);
    let start = eval.score(&state);
    let construction_seconds = clock.elapsed().as_secs_f64();
    progress(&AllocationProgress {
        phase: Phase::Construction,
        step: 0,
        step_limit: settings.step_limit,
        best: start,
        current: start,
        seconds: construction_seconds,
    });
    let (candidate, score, counters, stopped_by) =
        search::late_acceptance(state, start, settings, &mut eval, progress, clock);
    let stopped_by = match built {
        true => stopped_by,
        false => Stop::TimeLimitInConstruction,
    };
    let candidate = candidate.canonical(model);
    let search = Search {
        settings: settings.clone(),
        construction: start,
        steps: counters.steps,
        accepted: counters.accepted,
        improvements: counters.improvements,
        best_step: counters.best_step,
        restarts: counters.restarts,
        runs: 1,
        stopped_by,
        evaluations: eval.evaluations,
        cache_hits: eval.cache_hits,
    };
    let objective = json::Objective {
        name: cost.map_or(TRAVEL_BALANCE, |c| c.name()).to_string(),
        balance_weight: settings.balance_weight,
    };
    let allocation = json::allocation(model, &candidate, score, objective, Some(search));
    Ok(Solved {
        allocation,
        candidate,
        construction_seconds,
        search_seconds: clock.elapsed().as_secs_f64() - construction_seconds,
    })
}

/// [`solve_from`] `runs` times, independently, on rayon's threads: run `k` (from 0) with the
/// seed `settings.seed * runs + k`, only run 0 reporting `progress`. Returns the best result
/// (ties: the earliest run), the same on any number of threads when no run stops on the time
/// limit. The time limit is one for all the runs, from this call: a run that waits for a
/// thread (more runs than threads) has what is left of it, and one that would start after a
/// positive limit passed is not run (from `start` it would return `start`, as run 0 does;
/// each run's scoring of its start and its result, tens of milliseconds on a 10,000-part
/// mission, made the limit's overrun grow with the runs on one thread). The result's
/// [`Search::runs`] counts the runs made.
pub fn solve_runs(
    model: &Model,
    settings: &Settings,
    runs: u64,
    start: Option<&Candidate>,
    cost: Option<&dyn Cost>,
    progress: &mut dyn FnMut(&AllocationProgress),
) -> Result<Solved, AllocationError> {
    let clock = Instant::now();
    let runs = runs.max(1);
    let run = |k: u64| Settings {
        seed: settings.seed.wrapping_mul(runs).wrapping_add(k),
        time_limit: left(settings.time_limit, clock),
        ..settings.clone()
    };
    let mut results: Vec<Option<Result<Solved, AllocationError>>> =
        (0..runs).map(|_| None).collect();
    let late = || settings.time_limit > 0.0 && clock.elapsed().as_secs_f64() >= settings.time_limit;
    rayon::in_place_scope(|scope| {
        let (first, rest) = results.split_first_mut().expect("one run at least");
        for (k, slot) in (1..).zip(rest) {
            let (run, late) = (&run, &late);
            scope.spawn(move |_| {
                if !late() {
                    *slot = Some(solve_from(model, &run(k), start, cost, &mut |_| {}));
                }
            });
        }
        *first = Some(solve_from(model, &run(0), start, cost, progress));
    });
    let solved = results
        .into_iter()
        .flatten()
        .collect::<Result<Vec<Solved>, _>>()?;
    let made = solved.len() as u64;
    let mut best = solved
        .into_iter()
        .reduce(
            |best, s| match s.allocation.score.lt(&best.allocation.score) {
                true => s,
                false => best,
            },
        )
        .expect("one run at least");
    if let Some(search) = &mut best.allocation.search {
        search.runs = made;
        // The limit as given, not what was left of it when the run began.
        search.settings.time_limit = settings.time_limit;
    }
    best.search_seconds = clock.elapsed().as_secs_f64() - best.construction_seconds;
    Ok(best)
}

/// When a limit of `limit` seconds from `clock` passes, for the work before a local search (a
/// construction, a first mission): `None` for a limit of 0, which asks for that work's result
/// ([`Settings::time_limit`]).
pub(crate) fn deadline(clock: Instant, limit: f64) -> Option<Instant> {
    (limit > 0.0)
        .then(|| clock.checked_add(Duration::from_secs_f64(limit)))
        .flatten()
}

/// What is left at `clock`'s elapsed time of a limit of `limit` seconds from it: a positive
/// limit that has run out stays positive (the smallest positive number), so that it still
/// bounds a construction ([`Settings::time_limit`]), where a limit of 0 would not.
fn left(limit: f64, clock: Instant) -> f64 {
    match limit > 0.0 {
        true => (limit - clock.elapsed().as_secs_f64()).max(f64::MIN_POSITIVE),
        false => 0.0,
    }
}

/// The name of the paper's objective in allocation.json.
pub const TRAVEL_BALANCE: &str = "travel+balance";

/// Scores a complete candidate (e.g. one read from allocation.json, or the paper's).
pub fn evaluate(
    model: &Model,
    candidate: &Candidate,
    balance_weight: f64,
    cost: Option<&dyn Cost>,
) -> Score {
    let state = State::of(model, candidate);
    let mut score = state.score(balance_weight);
    if let Some(c) = cost {
        score.add_cost(c.cost(model, candidate));
    }
    score
}
