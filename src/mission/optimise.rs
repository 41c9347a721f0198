//! The makespan objective ([`optimise`]): Late Acceptance on the timing model, its result
//! planned by the HTN planner; and the planner in the loop ([`PlannerCost`]), where the
//! makespan of the timed plan that the HTN planner finds for a candidate allocation (and part
//! order) is the allocation's cost ([`allocation::Cost`]).
//!
//! The mission domain is read and transformed by MTP once, the problem generated, printed and
//! lowered once, and its initial state without the `assigned` facts built once per thread
//! (kept in a small pool); a candidate is then planned on a copy of that state (its atoms
//! copied, not hashed and indexed again) to which only its `assigned` facts (and its
//! `priority` facts, for a candidate with a part order) are added, up to the first plan.
//! Candidates are planned on every thread the caller's rayon pool has.

use super::{Limits, MissionDomain, MissionError, problem};
use crate::allocation::timing::{self, TimingCost};
use crate::allocation::{self, Candidate, Cost, Late, Model, Stop};
use crate::assembly::AssemblyPlan;
use crate::htn::{AxiomTable, Limit, Names, Plan, Planner, Problem, State, Sym, Term};
use crate::scene::Scene;
use crate::syntax::{Source, print};
use std::ops::ControlFlow;
use std::sync::Mutex;
use std::time::Instant;

/// The name of the planner-in-the-loop objective in allocation.json.
pub use crate::allocation::timing::MAKESPAN;

/// [`allocation::Cost`]: the makespan of the candidate's MTP plan, `None` when the planner
/// finds no plan within the limits.
pub struct PlannerCost<'d> {
    domain: &'d MissionDomain,
    limits: Limits,
    /// The lowered problem (generated with a placeholder allocation): its tasks, and its state
    /// without the `assigned` facts is every candidate's.
    problem: Problem,
    facts: CandidateFacts,
    /// Initial states without candidate facts, one per thread that is planning.
    pool: Mutex<Vec<Clean>>,
}

/// An initial state without candidate facts: a candidate is planned on a copy of it with its
/// facts added.
struct Clean {
    state: State,
    /// The answers of the domain's static and keyed axioms (those that read no candidate
    /// fact), kept across its candidates.
    table: AxiomTable,
    /// The changes that the last candidate's search left in its copy's undo log: the next
    /// copy's log is made with room for them and an eighth more, not grown a doubling at a time.
    changes: usize,
}

/// Where a candidate's facts go in the problem, and their constants.
struct CandidateFacts {
    pred_assigned: Sym,
    pred_priority: Option<Sym>,
    /// Each part's and each UAV's constant, in the model's order.
    parts: Vec<Sym>,
    uavs: Vec<Sym>,
}

impl<'d> PlannerCost<'d> {
    /// The problem of `scene` and `plan` (generated with some allocation: only its `assigned`
    /// facts change per candidate), for `domain`.
    pub fn new(
        domain: &'d MissionDomain,
        scene: &Scene,
        plan: &AssemblyPlan,
        model: &Model,
        limits: Limits,
    ) -> Result<PlannerCost<'d>, MissionError> {
        // Any allocation with a fact per task will do: the halves of a part are neighbours.
        let n = model.uavs.len();
        let placeholder = Candidate {
            assignment: (0..model.tasks.len()).map(|t| t % n).collect(),
            order: None,
        };
        let assigned = assignment(model, &placeholder);
        let ast = problem::generate(scene, plan, &assigned, &domain.name)?;
        let text = print::problem(&ast);
        let problem = domain.problem(&Source::new("problem.jshop", text))?;
        let facts = CandidateFacts::new(&problem, model)?;
        Ok(PlannerCost {
            domain,
            limits,
            problem,
            facts,
            pool: Mutex::new(Vec::new()),
        })
    }

    /// Plans one candidate: its makespan, `None` without a plan within the limits.
    pub fn plan_makespan(&self, model: &Model, candidate: &Candidate) -> Option<f64> {
        self.plan(model, candidate).map(|plan| plan_makespan(&plan))
    }

    /// Plans one candidate, stopping at `deadline` too (an allocation's time limit; `None`:
    /// only the limits'): its makespan, or why there is none.
    pub fn plan_by(
        &self,
        model: &Model,
        candidate: &Candidate,
        deadline: Option<Instant>,
    ) -> PlannedMakespan {
        match self.search(model, candidate, deadline) {
            (Some(plan), _) => PlannedMakespan::Makespan(plan_makespan(&plan)),
            (None, None) => PlannedMakespan::NoPlan,
            (None, Some(Limit::Time)) if deadline.is_some_and(|d| Instant::now() >= d) => {
                PlannedMakespan::OutOfTime
            }
            (None, Some(limit)) => PlannedMakespan::Stopped(limit),
        }
    }

    /// Plans one candidate: the first plan of the problem with the candidate's facts, `None`
    /// without one within the limits. Its symbols are named by [`PlannerCost::names`].
    pub fn plan(&self, model: &Model, candidate: &Candidate) -> Option<Plan> {
        self.search(model, candidate, None).0
    }

    /// The first plan of the candidate's problem, if any, and the limit that stopped the
    /// search, if one did (a search that fails on the domain's own error has neither).
    fn search(
        &self,
        model: &Model,
        candidate: &Candidate,
        deadline: Option<Instant>,
    ) -> (Option<Plan>, Option<Limit>) {
        // A deadline already passed plans nothing: copying the state alone takes milliseconds
        // (a 10,000-part mission's, 0.3 s), and the planner would stop at its first look.
        if deadline.is_some_and(|d| Instant::now() >= d) {
            return (None, Some(Limit::Time));
        }
        let taken = self.pool.lock().ok().and_then(|mut p| p.pop());
        let mut clean = taken.unwrap_or_else(|| self.clean());
        // A copy to plan on (cheaper than undoing the search's changes to the base).
        let mut state = clean.state.clone();
        state.reserve_changes(clean.changes + clean.changes / 8);
        self.facts.add(&mut state, model, candidate);
        // What is left of the deadline once the copy is made: the planner's clock starts now.
        let time = match deadline {
            Some(d) => self
                .limits
                .time
                .min(d.saturating_duration_since(Instant::now())),
            None => self.limits.time,
        };
        let mut planner = Planner::new(self.domain.timed());
        planner
            .time_limit(time)
            .max_nodes(self.limits.nodes)
            .axiom_table(&clean.table);
        let mut first = None;
        let searched = planner.solve_in(&self.problem.parts[0], &mut state, |plan| {
            first = Some(plan);
            ControlFlow::Break(())
        });
        clean.changes = state.mark();
        if let Ok(mut pool) = self.pool.lock() {
            pool.push(clean);
        }
        match searched {
            Ok(solution) => (first, solution.limit),
            Err(_) => (None, None),
        }
    }

    /// The names of the symbols of [`PlannerCost::plan`]'s plans.
    pub fn names(&self) -> Names<'_> {
        self.problem.names()
    }

    /// The problem's initial state without candidate facts (the placeholder's `assigned`),
    /// and an empty table of the static axioms' answers for the searches from it.
    ///
    /// Its atoms are its own ([`Term::unshared`]), not the problem's: every candidate's copy
    /// of the state takes a reference to each of them and its drop gives it back, twice per
    /// atom (its entry and its place in the set of present atoms). Shared by every thread's
    /// state, each atom's count was a cache line that the threads took from each other: on
    /// arcas11 (133 atoms) some 530 times per candidate.
    fn clean(&self) -> Clean {
        let mut state = State::new();
        let candidates = [Some(self.facts.pred_assigned), self.facts.pred_priority];
        for (pred, args) in &self.problem.parts[0].state {
            if !candidates.contains(&Some(*pred)) {
                let own: Vec<Term> = args.iter().map(Term::unshared).collect();
                state.add(*pred, &own);
            }
        }
        state.commit();
        let varying: Vec<Sym> = candidates.into_iter().flatten().collect();
        Clean {
            state,
            table: AxiomTable::new(self.domain.timed(), &varying),
            changes: 0,
        }
    }
}

/// What the planner made of a candidate ([`PlannerCost::plan_by`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlannedMakespan {
    /// The makespan of its first plan.
    Makespan(f64),
    /// The search ended without a plan.
    NoPlan,
    /// The deadline it was given passed first: not planned (nothing is known of its plans).
    OutOfTime,
    /// One of the planner's own limits ([`Limits`]) stopped the search first.
    Stopped(Limit),
}

impl PlannedMakespan {
    /// The makespan, `None` without a plan (for whatever reason).
    pub fn makespan(self) -> Option<f64> {
        match self {
            PlannedMakespan::Makespan(m) => Some(m),
            _ => None,
        }
    }
}

impl std::fmt::Display for PlannedMakespan {
    /// How the summaries say it: `181.4 s`, `no plan`, `not planned (the time limit stopped
    /// the planner)`, `not planned (stopped by the node limit)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PlannedMakespan::Makespan(m) => write!(f, "{m:.1} s"),
            PlannedMakespan::NoPlan => f.write_str("no plan"),
            PlannedMakespan::OutOfTime => {
                f.write_str("not planned (the time limit stopped the planner)")
            }
            PlannedMakespan::Stopped(limit) => write!(f, "not planned (stopped by {limit})"),
        }
    }
}

/// The latest end (start + duration, its last two arguments) of a plan's timed steps.
pub fn plan_makespan(plan: &crate::htn::Plan) -> f64 {
    plan.steps
        .iter()
        .filter_map(|s| match &s.args[..] {
            [.., Term::Num(start), Term::Num(duration)] => Some(start + duration),
            _ => None,
        })
        .fold(0.0, f64::max)
}

/// The `(UAV, parts)` lists of a candidate, as the problem's `assigned` facts are written: per
/// UAV in the fleet's order, its parts in the order of the model.
pub fn assignment(model: &Model, candidate: &Candidate) -> Vec<problem::Assignment> {
    let carriers = candidate.carriers(model);
    model
        .uavs
        .iter()
        .enumerate()
        .map(|(u, info)| {
            let parts = model
                .parts
                .iter()
                .zip(&carriers)
                .filter(|(_, c)| c.contains(&u))
                .map(|(p, _)| p.name.clone())
                .collect();
            (info.name.clone(), parts)
        })
        .collect()
}

impl CandidateFacts {
    fn new(problem: &Problem, model: &Model) -> Result<CandidateFacts, MissionError> {
        let sym = |name: &str| problem.symbols.get(name);
        let pred_priority = sym("priority");
        let part = &problem.parts[0];
        let first = |pred: &str| -> Vec<Sym> {
            let Some(s) = sym(pred) else {
                return Vec::new();
            };
            part.state
                .iter()
                .filter(|(p, _)| *p == s)
                .filter_map(|(_, args)| match args.first() {
                    Some(Term::Sym(c)) => Some(*c),
                    _ => None,
                })
                .collect()
        };
        let (parts, uavs) = (first("object"), first("quadrotor"));
        let pred_assigned = sym("assigned");
        let assigned = part
            .state
            .iter()
            .filter(|(p, _)| Some(*p) == pred_assigned)
            .count();
        let fits = parts.len() == model.parts.len()
            && uavs.len() == model.uavs.len()
            && assigned == model.tasks.len();
        let (Some(pred_assigned), true) = (pred_assigned, fits) else {
            return Err(MissionError::ModelMismatch {
                model_parts: model.parts.len(),
                model_uavs: model.uavs.len(),
                model_tasks: model.tasks.len(),
                problem_parts: parts.len(),
                problem_uavs: uavs.len(),
                problem_tasks: assigned,
            });
        };
        Ok(CandidateFacts {
            pred_assigned,
            pred_priority,
            parts,
            uavs,
        })
    }

    /// Adds the candidate's facts to `state`: `assigned` per UAV in fleet order (a two-UAV
    /// part's first fact is its first UAV's in the fleet), then its `priority` facts, as the
    /// problem's text would have them.
    fn add(&self, state: &mut State, model: &Model, candidate: &Candidate) {
        let carriers = candidate.carriers(model);
        for u in 0..model.uavs.len() {
            for (p, c) in carriers.iter().enumerate() {
                if c.contains(&u) {
                    let args = [Term::Sym(self.parts[p]), Term::Sym(self.uavs[u])];
                    state.add(self.pred_assigned, &args);
                }
            }
        }
        if let (Some(order), Some(pred)) = (&candidate.order, self.pred_priority) {
            for (n, &p) in order.iter().enumerate() {
                state.add(pred, &[Term::Sym(self.parts[p]), Term::Num(n as f64)]);
            }
        }
    }
}

impl Cost for PlannerCost<'_> {
    fn name(&self) -> &str {
        MAKESPAN
    }

    fn cost(&self, model: &Model, candidate: &Candidate) -> Option<f64> {
        self.plan_makespan(model, candidate)
    }

    /// The planner stops at the deadline too: a candidate it cut is late, not without a plan.
    fn cost_by(
        &self,
        model: &Model,
        candidate: &Candidate,
        _plan_order: &[usize],
        deadline: Instant,
    ) -> Result<Option<f64>, Late> {
        match self.plan_by(model, candidate, Some(deadline)) {
            PlannedMakespan::OutOfTime => Err(Late),
            planned => Ok(planned.makespan()),
        }
    }
}

/// The planner in the loop from a start whose plan is known ([`optimise`] has just planned it):
/// the search's scoring of its start takes that value, not a second plan (seconds for a large
/// mission, and past the time limit its search has).
struct FromPlanned<'a, 'd> {
    cost: &'a PlannerCost<'d>,
    start: &'a Candidate,
    planned: Option<f64>,
}

impl Cost for FromPlanned<'_, '_> {
    fn name(&self) -> &str {
        self.cost.name()
    }

    fn cost(&self, model: &Model, candidate: &Candidate) -> Option<f64> {
        match candidate == self.start {
            true => self.planned,
            false => self.cost.cost(model, candidate),
        }
    }

    fn cost_by(
        &self,
        model: &Model,
        candidate: &Candidate,
        plan_order: &[usize],
        deadline: Instant,
    ) -> Result<Option<f64>, Late> {
        match candidate == self.start {
            true => Ok(self.planned),
            false => self.cost.cost_by(model, candidate, plan_order, deadline),
        }
    }
}

/// The planner-in-the-loop allocation of a mission, with what the report compares it to.
pub struct Optimised {
    /// The result; its `construction_seconds` are the wall time of its start (the paper's
    /// objective and the list schedule), its `search_seconds` the rest (the timing model's
    /// runs and the planner's).
    pub solved: allocation::Solved,
    /// What the planner made of the allocation the paper's objective (travel + balance) finds
    /// with the same settings.
    pub travel_balance: PlannedMakespan,
    /// The makespan of the optimised allocation: its plan's, or the timing model's when the
    /// time limit stopped the planner first ([`ScoredBy::Unconfirmed`]); `None`: no plan.
    pub makespan: Option<f64>,
    /// How the result was scored: by the timing model, which the planner confirmed on it (or
    /// had no time to), or by the planner in the loop, after it disagreed with the model.
    pub scored_by: ScoredBy,
}

/// Which makespan the optimiser's search minimised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScoredBy {
    /// [`timing::TimingCost`]: the planner's makespan of the result is the model's.
    TimingModel,
    /// [`timing::TimingCost`], and the time limit passed while the planner planned the result
    /// ([`allocation::Stop::TimeLimitInPlanner`]): its makespan is the model's, unconfirmed.
    Unconfirmed,
    /// The model's result planned to another makespan (a domain that is not the model's), so
    /// the search went on from it with the planner's makespan as the cost ([`PlannerCost`]).
    Planner,
}

impl ScoredBy {
    /// How the summaries say it.
    pub fn describe(self) -> &'static str {
        match self {
            ScoredBy::TimingModel => "searched on the timing model, confirmed by the planner",
            ScoredBy::Unconfirmed => {
                "searched on the timing model, not confirmed: the time limit stopped the planner"
            }
            ScoredBy::Planner => {
                "the planner disagreed with the timing model: searched with the planner in the loop"
            }
        }
    }
}

/// Steps without an accepted move before the planner-in-the-loop search restarts from its
/// best candidate ([`allocation::Settings::restart`]).
pub const RESTART: u64 = 400;

/// Independent runs of the timing model's search ([`allocation::solve_runs`]).
pub const RUNS: u64 = 4;

/// The makespan objective's search, per run: 400,000 steps (or 200,000 without a new best),
/// a history of 20,000 steps (a long history: the makespan is flat, set by one UAV, and a
/// short one settles on the first plateau), part orders searched, moves one at a time and no
/// cache (a candidate costs microseconds on the timing model).
pub fn settings() -> allocation::Settings {
    allocation::Settings {
        step_limit: 400_000,
        unimproved_limit: 200_000,
        history: 20_000,
        orders: true,
        batch: 1,
        cache_limit: 0,
        ..allocation::Settings::default()
    }
}

/// Runs the paper's objective (travel + balance, its default settings with the seed and
/// balance weight of `settings`), then [`RUNS`] Late Acceptance runs with the makespan of the
/// timing model ([`TimingCost`]) as the cost, with `settings`, from the better of its result
/// and the timing model's list schedule ([`timing::earliest_finish`]); then plans the best
/// candidate. When the planner's makespan is the model's, that is the result; otherwise (a
/// domain the model does not describe) the search goes on from it with the planner in the
/// loop (batches on rayon's threads, its cache, restarts). The makespan is never worse than
/// the paper objective's. Last, it plans the paper objective's allocation, for comparison.
///
/// `settings.time_limit` holds for all of it, the planner's runs included (a plan of a large
/// mission takes seconds): the paper's objective has up to a quarter of it, the timing model's
/// runs until three quarters have passed, the planner what is left. A plan that the limit
/// cuts counts for nothing: the result's leaves the timing model's result unconfirmed
/// ([`ScoredBy::Unconfirmed`]), the planner in the loop stops at a candidate it cut and keeps
/// its best, and the paper objective's allocation is [`PlannedMakespan::OutOfTime`]. Past the
/// limit, each stage stops within milliseconds (a plan that finds the limit passed still
/// copies the problem's state). A limit of 0 asks for each stage's first result, planned
/// whatever the time.
pub fn optimise(
    cost: &PlannerCost,
    model: &Model,
    settings: &allocation::Settings,
    progress: &mut dyn FnMut(&allocation::AllocationProgress),
) -> Result<Optimised, MissionError> {
    let clock = Instant::now();
    let left = |share: f64| (share * settings.time_limit - clock.elapsed().as_secs_f64()).max(0.0);
    let deadline = allocation::deadline(clock, settings.time_limit);
    let defaults = allocation::Settings::default();
    let paper = allocation::Settings {
        seed: settings.seed,
        balance_weight: settings.balance_weight,
        time_limit: defaults.time_limit.min(settings.time_limit / 4.0),
        ..defaults.clone()
    };
    let plain = allocation::solve(model, &paper, None, &mut |_| {})?;
    let modelled = |c: &Candidate| timing::makespan(model, c).and_then(Result::ok);
    let start = match timing::earliest_finish(model, deadline) {
        Some(greedy)
            if modelled(&greedy)
                .is_some_and(|g| modelled(&plain.candidate).is_none_or(|p| g < p)) =>
        {
            greedy
        }
        _ => plain.candidate.clone(),
    };
    let started = clock.elapsed().as_secs_f64();
    let timing = Some(&TimingCost as &dyn Cost);
    let runs = allocation::Settings {
        time_limit: left(0.75),
        ..settings.clone()
    };
    let mut modelled = allocation::solve_runs(model, &runs, RUNS, Some(&start), timing, progress)?;
    let planned = cost.plan_by(model, &modelled.candidate, deadline);
    let by_model = modelled.allocation.score.cost;
    let paper_planned = (modelled.candidate == plain.candidate).then_some(planned);
    let (mut solved, makespan, scored_by) = match by_model {
        _ if planned == PlannedMakespan::OutOfTime => {
            if let Some(search) = &mut modelled.allocation.search {
                search.stopped_by = Stop::TimeLimitInPlanner;
            }
            (modelled, by_model, ScoredBy::Unconfirmed)
        }
        Some(m) if timing::agrees(m, planned.makespan()) => {
            (modelled, planned.makespan(), ScoredBy::TimingModel)
        }
        _ => {
            let in_the_loop = allocation::Settings {
                batch: defaults.batch,
                cache_limit: defaults.cache_limit,
                history: defaults.history,
                restart: RESTART,
                time_limit: left(1.0),
                ..settings.clone()
            };
            let from = FromPlanned {
                cost,
                start: &modelled.candidate,
                planned: planned.makespan(),
            };
            let start = Some(&modelled.candidate);
            let solved = allocation::solve_from(model, &in_the_loop, start, Some(&from), progress)?;
            let makespan = solved.allocation.score.cost;
            (solved, makespan, ScoredBy::Planner)
        }
    };
    let travel_balance =
        paper_planned.unwrap_or_else(|| cost.plan_by(model, &plain.candidate, deadline));
    // The caller's limit, not what was left of it when a stage began: allocation.json is the
    // same for the same seed.
    if let Some(search) = &mut solved.allocation.search {
        search.settings.time_limit = settings.time_limit;
    }
    solved.construction_seconds = started;
    solved.search_seconds = clock.elapsed().as_secs_f64() - started;
    Ok(Optimised {
        solved,
        travel_balance,
        makespan,
        scored_by,
    })
}
