//! What a search is asked for: how many plans, its limits, the semantics of `forall` effects,
//! its progress hook (the options of [`crate::htn::Planner`]).

use super::Tracer;
use crate::htn::guard::MemoryLimit;
use crate::htn::plan::Step;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// How many plans to look for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanCount {
    /// The first `n` plans in depth-first order (duplicates kept, as JSHOP2).
    First(usize),
    All,
}

/// Search options (see [`crate::htn::Planner`]).
#[derive(Clone, Debug)]
pub struct SearchOptions {
    pub plans: PlanCount,
    /// Branch and bound on [`SearchOptions::minimise`]: the best plan.
    pub optimal: bool,
    /// What [`SearchOptions::optimal`] minimises (default: the cost).
    pub minimise: Minimise,
    pub time_limit: Option<Duration>,
    pub max_nodes: Option<u64>,
    pub max_depth: Option<usize>,
    /// Keep the decomposition trees of the plans.
    pub tree: bool,
    /// How `forall` effects iterate (default: live, as JSHOP2).
    pub forall: ForallMode,
    /// Set from elsewhere (a REPL's Ctrl-C) to stop the search with
    /// [`crate::htn::Limit::Interrupted`].
    pub cancel: Option<Arc<AtomicBool>>,
    /// Told of every operator, method and axiom tried ([`crate::htn::Tried`]).
    pub trace: Option<Tracer>,
    /// Keep the deepest dead end of a search that finds no plan ([`crate::htn::Solution::dead_end`]).
    pub why: bool,
    /// The memory budget ([`MemoryLimit::Auto`]: a share of the machine's memory).
    pub memory: MemoryLimit,
    /// Called between search nodes, at most once per interval.
    pub progress: Option<ProgressHook>,
}

/// What an optimal search minimises.
#[derive(Clone, Debug, Default)]
pub enum Minimise {
    /// The plan's cost, the sum of its steps' costs (which must be non-negative).
    #[default]
    Cost,
    /// The latest value the function gives a step of the plan (0 for a plan where it gives
    /// none), such as the end of a timed step: a schedule's makespan. Exact for any function:
    /// a plan's latest value is never below its prefix's, so a prefix at or past the best plan
    /// found is cut off.
    Latest(StepMeasure),
}

/// What a step measures for [`Minimise::Latest`] (`None`: the step does not count).
pub type StepMeasureFn = dyn Fn(&Step) -> Option<f64> + Send + Sync;

/// A [`StepMeasureFn`], shared.
#[derive(Clone)]
pub struct StepMeasure(pub Arc<StepMeasureFn>);

impl std::fmt::Debug for StepMeasure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("StepMeasure")
    }
}

/// Where a search is, for a progress display ([`crate::htn::Planner::progress`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Search nodes so far (all parts of the problem).
    pub nodes: u64,
    /// The depth of the search stack now.
    pub depth: usize,
    /// Plans found so far.
    pub plans: u64,
    pub elapsed: Duration,
}

/// What a progress hook is called as.
pub type ProgressFn = dyn Fn(&Progress) + Send + Sync;

/// A progress hook and its interval.
#[derive(Clone)]
pub struct ProgressHook {
    pub every: Duration,
    pub hook: Arc<ProgressFn>,
}

impl std::fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ProgressHook(every {:?})", self.every)
    }
}

/// The semantics of a `forall` effect, `(forall V L (atoms...))` in a delete or add list.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ForallMode {
    /// JSHOP2's: the satisfiers of `L` are enumerated while the atoms are deleted or added,
    /// so deleting atoms of the predicate being iterated removes only every other one, and
    /// added atoms are iterated too (`tests/domains/forall_effects`). Reproduces JSHOP2's plans exactly.
    #[default]
    Live,
    /// The SHOP2 manual's (§5.2.1): every satisfier of `L` is collected first, then the
    /// atoms of each are deleted or added, in the same order.
    Snapshot,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            plans: PlanCount::First(1),
            optimal: false,
            minimise: Minimise::Cost,
            time_limit: None,
            max_nodes: None,
            max_depth: None,
            tree: false,
            forall: ForallMode::Live,
            cancel: None,
            trace: None,
            why: false,
            memory: MemoryLimit::Auto,
            progress: None,
        }
    }
}
