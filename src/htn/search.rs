//! The search (`tests/domains/reduction_focus`) with an explicit stack: one frame per call of JSHOP2's
//! `findPlanHelper`, so plan depth is limited by memory, not by the thread's stack.
//!
//! Depth-first and chronological: for each candidate task (in `getFirst` order), every operator
//! with its name in domain order and every precondition satisfier, or every method in domain
//! order with its branches as an if-then-else and every satisfier of the active branch. After a
//! reduction the next task comes from the reduction; after an operator the whole network is open.

use super::domain::{Method, Operator};
use super::error::PlanError;
use super::guard::{Budget, MemoryLimit};
use super::network::{Candidate, Net, build};
use super::operator::{apply, cost, step_args};
use super::plan::{Plan, PlanTree, Step, TreeEvent};
use super::prover::{Ctx, PreIt};
use super::state::State;
use super::term::{Term, java_double};
use super::unify::{Bindings, matches_all};
use super::verify::{Follow, Instance, Miss, Missed};
use std::ops::ControlFlow;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

pub(crate) mod by_hand;
pub(crate) mod follow;
pub use by_hand::{DeadEnd, Tracer, Tried};
pub(crate) use follow::Furthest;

/// How many plans to look for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanCount {
    /// The first `n` plans in depth-first order (duplicates kept, as JSHOP2).
    First(usize),
    All,
}

/// Search options (see [`super::Planner`]).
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
    /// Set from elsewhere (a REPL's Ctrl-C) to stop the search with [`Limit::Interrupted`].
    pub cancel: Option<Arc<AtomicBool>>,
    /// Told of every operator, method and axiom tried ([`Tried`]).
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

/// Where a search is, for a progress display ([`super::Planner::progress`]).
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

/// Which limit stopped a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    Time,
    Nodes,
    Depth,
    /// [`SearchOptions::cancel`] was set.
    Interrupted,
    /// The process reached the memory budget ([`SearchOptions::memory`]).
    Memory(Budget),
}

impl std::fmt::Display for Limit {
    /// `the time limit`, `the node limit`, `the depth limit`, `an interruption`, `the memory
    /// limit (N MiB of memory)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Limit::Time => f.write_str("the time limit"),
            Limit::Nodes => f.write_str("the node limit"),
            Limit::Depth => f.write_str("the depth limit"),
            Limit::Interrupted => f.write_str("an interruption"),
            Limit::Memory(b) => write!(f, "the memory limit ({b})"),
        }
    }
}

/// Search statistics.
#[derive(Clone, Debug, Default)]
pub struct SearchStats {
    /// Search nodes (calls of JSHOP2's `findPlanHelper`).
    pub nodes: u64,
    /// Nodes left without a plan.
    pub backtracks: u64,
    /// The deepest search stack.
    pub max_depth: usize,
    /// The most atoms in the state at any node.
    pub peak_state: usize,
    /// The most resident memory the process gained over its start, at the memory checks
    /// (bytes; 0 without a memory budget).
    pub peak_memory: u64,
    pub time: Duration,
}

/// The result of searching one problem.
pub struct Outcome {
    pub stats: SearchStats,
    pub limit: Option<Limit>,
    /// With [`SearchOptions::why`], the deepest node at which no task could be reduced.
    pub dead_end: Option<DeadEnd>,
}

struct OpTry<'d> {
    op: &'d Operator,
    b: Bindings,
    it: PreIt<'d>,
    /// While an applied instance is explored: the state mark, and the plan's cost and latest
    /// measure ([`Minimise::Latest`]) before it (restored, never subtracted: `1 + 1e20 - 1e20`
    /// is 0).
    applied: Option<(usize, f64, f64)>,
}

/// A step cost the search cannot sum: one that makes the plan's cost NaN, or a negative one
/// under branch and bound (which prunes on the cost so far, so a later negative step could
/// make a pruned prefix the cheapest plan).
fn bad_cost(op: &Operator, step: &Step, before: f64) -> PlanError {
    let mut atom = vec![Term::Sym(step.name)];
    atom.extend(step.args.iter().cloned());
    let e = if step.cost.is_nan() {
        PlanError::new(
            "aerie::htn::cost_not_a_number",
            "the cost of `{}` is NaN (not a number)",
        )
        .help("a cost must be a number: check the operator's cost expression (0/0, inf - inf)")
    } else if step.cost < 0.0 && !(before + step.cost).is_nan() {
        PlanError::new(
            "aerie::htn::negative_cost",
            format!(
                "`{{}}` costs {}: `--optimal` (branch and bound) needs costs of 0 or more",
                java_double(step.cost)
            ),
        )
        .help(
            "plan without `--optimal` (every plan with `--plans all`), or make costs non-negative",
        )
    } else {
        PlanError::new(
            "aerie::htn::cost_not_a_number",
            format!(
                "the plan's cost becomes NaN when `{{}}` (cost {}) follows steps costing {}",
                java_double(step.cost),
                java_double(before)
            ),
        )
        .help("infinite costs of both signs cannot be summed")
    };
    e.with_term(Term::list(atom, Term::Nil))
        .in_scope(&op.vars)
        .at(op.span)
}

struct MethodTry<'d> {
    m: &'d Method,
    b: Bindings,
    branch: usize,
    found: bool,
    it: Option<PreIt<'d>>,
}

enum Alt<'d> {
    /// Move on to the candidate `ci`.
    Next,
    Op {
        cand: Candidate,
        after: Net,
        ops: &'d [usize],
        oi: usize,
        cur: Option<OpTry<'d>>,
    },
    Method {
        cand: Candidate,
        ms: &'d [usize],
        mi: usize,
        cur: Option<MethodTry<'d>>,
    },
}

struct Frame<'d> {
    net: Net,
    /// The candidates (JSHOP2's `getFirst`), freed while a child is explored and recomputed
    /// from `net` and `origin` on backtracking, so that a wide network costs no memory per frame.
    cands: Vec<Candidate>,
    /// For a frame made by a reduction: the reduction's subtasks and their path, where the
    /// candidates come from.
    origin: Option<(Net, Box<[u32]>)>,
    ci: usize,
    alt: Alt<'d>,
    /// The tree events of this frame's current alternative.
    events: usize,
}

struct Search<'a, 'd> {
    cx: &'a Ctx<'d>,
    state: &'a mut State,
    steps: Vec<Step>,
    cost: f64,
    /// The latest measure of a step so far ([`Minimise::Latest`]).
    latest: f64,
    events: Vec<TreeEvent>,
    opts: &'a SearchOptions,
    best: Option<f64>,
    /// The depth of the frame being advanced (for the trace).
    depth: usize,
    /// Verification: the plan every applied operator instance must be the next step of.
    follow: Option<&'a mut (dyn Follow + 'a)>,
    /// Verification: the furthest point of the plan a decomposition reached.
    furthest: Option<Furthest>,
    /// Verification: see [`Following::bound`].
    bound: bool,
    /// Verification: the fingerprints of the nodes whose every continuation failed.
    refuted: follow::Refuted,
    /// Verification: what the verifier keeps per frame, a stack beside the frames (a frame
    /// of a plain search carries nothing for it).
    followed: Vec<follow::Followed>,
}

/// A child of a frame: its network, its candidates (empty: a plan is complete), and its origin.
struct Child {
    net: Net,
    cands: Vec<Candidate>,
    origin: Option<(Net, Box<[u32]>)>,
    /// Following a plan: its primitive tasks that must become steps of the plan.
    prims: usize,
}

impl Frame<'_> {
    fn candidates(&self) -> Vec<Candidate> {
        if let Some((items, path)) = &self.origin {
            let c = items.first(path);
            if !c.is_empty() {
                return c;
            }
        }
        self.net.first(&[])
    }
}

impl<'a, 'd> Search<'a, 'd> {
    /// A search with an empty plan, its frame at `depth`.
    fn new(cx: &'a Ctx<'d>, state: &'a mut State, opts: &'a SearchOptions, depth: usize) -> Self {
        Search {
            cx,
            state,
            steps: Vec::new(),
            cost: 0.0,
            latest: 0.0,
            events: Vec::new(),
            opts,
            best: None,
            depth,
            follow: None,
            furthest: None,
            bound: true,
            refuted: follow::Refuted::default(),
            followed: Vec::new(),
        }
    }

    /// What an optimal search minimises, of the plan so far.
    fn measure(&self) -> f64 {
        match self.opts.minimise {
            Minimise::Cost => self.cost,
            Minimise::Latest(_) => self.latest,
        }
    }

    /// The next child of `f`: its network and candidates (empty: a plan is complete).
    fn advance(&mut self, f: &mut Frame<'d>) -> Result<Option<Child>, PlanError> {
        let cx = self.cx;
        let dom = cx.dom;
        if self.opts.tree {
            self.events.truncate(f.events);
        }
        loop {
            match &mut f.alt {
                Alt::Next => {
                    if f.cands.is_empty() {
                        f.cands = f.candidates();
                    }
                    let Some(cand) = f.cands.get(f.ci).cloned() else {
                        return Ok(None);
                    };
                    if cand.task.primitive
                        && let Some(fw) = self.follow.as_deref()
                        && !fw.may_take(&cand.task)
                    {
                        self.top().missed.push(Missed {
                            task: cand.task,
                            miss: Miss::NotNext,
                        });
                        f.ci += 1;
                        continue;
                    }
                    f.alt = if cand.task.primitive {
                        Alt::Op {
                            after: f.net.replace(&cand.path, Vec::new()),
                            ops: dom.operators_for(cand.task.name),
                            cand,
                            oi: 0,
                            cur: None,
                        }
                    } else {
                        Alt::Method {
                            ms: dom.methods_for(cand.task.name),
                            cand,
                            mi: 0,
                            cur: None,
                        }
                    };
                }
                Alt::Op {
                    cand,
                    after,
                    ops,
                    oi,
                    cur,
                } => {
                    if let Some(t) = cur
                        && let Some((mark, before, latest)) = t.applied.take()
                    {
                        self.steps.pop();
                        self.cost = before;
                        self.latest = latest;
                        self.state.undo(mark);
                        if let Some(fw) = self.follow.as_deref_mut() {
                            fw.untake();
                        }
                    }
                    let task = &cand.task;
                    if cur.is_none() {
                        let Some(&i) = ops.get(*oi) else {
                            f.alt = Alt::Next;
                            f.ci += 1;
                            continue;
                        };
                        let op = &dom.operators[i];
                        let mut b = Bindings::new(op.vars.len());
                        if !matches_all(&op.params, &task.args, &mut b, cx.fns)? {
                            *oi += 1;
                            continue;
                        }
                        self.tell(Tried::Operator { task, op: i }, false);
                        let it = PreIt::new(&op.pre, cx, self.state, &mut b)
                            .map_err(|e| e.in_scope(&op.vars))?;
                        *cur = Some(OpTry {
                            op,
                            b,
                            it,
                            applied: None,
                        });
                    }
                    let t = cur.as_mut().expect("operator try");
                    let found = t.it.next(cx, self.state, &mut t.b);
                    if !found.map_err(|e| e.in_scope(&t.op.vars))? {
                        *cur = None;
                        *oi += 1;
                        continue;
                    }
                    let mark = self.state.mark();
                    let applied = apply(t.op, &mut t.b, cx, self.state, self.opts.forall);
                    if !applied.map_err(|e| e.in_scope(&t.op.vars))? {
                        self.state.undo(mark);
                        continue;
                    }
                    let c = cost(t.op, &t.b, cx)?;
                    let args = step_args(t.op, &t.b, cx).map_err(|e| e.in_scope(&t.op.vars))?;
                    let step = Step {
                        name: t.op.name,
                        args: args.into_boxed_slice(),
                        cost: c,
                    };
                    let total = self.cost + c;
                    let by_cost = matches!(self.opts.minimise, Minimise::Cost);
                    if total.is_nan() || (c < 0.0 && self.opts.optimal && by_cost) {
                        return Err(bad_cost(t.op, &step, self.cost));
                    }
                    if let Some(fw) = self.follow.as_deref_mut() {
                        let at = Instance {
                            step: &step,
                            op: t.op,
                            b: &t.b,
                            fns: cx.fns,
                        };
                        if let Err(why) = fw.take(&at)? {
                            follow::miss(&mut self.top().missed, task, step, why);
                            self.state.undo(mark);
                            continue;
                        }
                    }
                    self.tell(Tried::Operator { task, op: ops[*oi] }, true);
                    self.steps.push(step);
                    t.applied = Some((mark, self.cost, self.latest));
                    self.cost = total;
                    if let Minimise::Latest(m) = &self.opts.minimise
                        && let Some(x) = (m.0)(self.steps.last().expect("a step"))
                    {
                        self.latest = self.latest.max(x);
                    }
                    if self.best.is_some_and(|best| self.measure() >= best) {
                        continue; // branch and bound: this prefix cannot beat the best plan
                    }
                    if self.opts.tree {
                        self.events.push(TreeEvent::Operator {
                            task: task.clone(),
                            step: self.steps.len() - 1,
                        });
                    }
                    f.cands = Vec::new();
                    return Ok(Some(Child {
                        net: after.clone(),
                        cands: after.first(&[]),
                        origin: None,
                        prims: self.prims().saturating_sub(1),
                    }));
                }
                Alt::Method { cand, ms, mi, cur } => {
                    if cur.is_none() {
                        let Some(&i) = ms.get(*mi) else {
                            f.alt = Alt::Next;
                            f.ci += 1;
                            continue;
                        };
                        let m = &dom.methods[i];
                        let mut b = Bindings::new(m.vars.len());
                        if !matches_all(&m.params, &cand.task.args, &mut b, cx.fns)? {
                            *mi += 1;
                            continue;
                        }
                        self.tell(
                            Tried::Method {
                                task: &cand.task,
                                method: i,
                                branch: None,
                            },
                            false,
                        );
                        *cur = Some(MethodTry {
                            m,
                            b,
                            branch: 0,
                            found: false,
                            it: None,
                        });
                    }
                    let t = cur.as_mut().expect("method try");
                    if t.it.is_none() {
                        if t.found || t.branch >= t.m.branches.len() {
                            *cur = None;
                            *mi += 1;
                            continue;
                        }
                        let pre = &t.m.branches[t.branch].pre;
                        let it = PreIt::new(pre, cx, self.state, &mut t.b);
                        t.it = Some(it.map_err(|e| e.in_scope(&t.m.vars))?);
                    }
                    let it = t.it.as_mut().expect("branch iterator");
                    let found = it.next(cx, self.state, &mut t.b);
                    if !found.map_err(|e| e.in_scope(&t.m.vars))? {
                        t.it = None;
                        t.branch += 1;
                        continue;
                    }
                    t.found = true;
                    let (method, branch) = (ms[*mi], Some(t.branch));
                    self.tell(
                        Tried::Method {
                            task: &cand.task,
                            method,
                            branch,
                        },
                        true,
                    );
                    let items = build(&t.m.branches[t.branch].tasks, &t.b, cx.fns, false)
                        .map_err(|e| e.in_scope(&t.m.vars))?;
                    let child = f.net.replace(&cand.path, items.clone());
                    if self.opts.tree {
                        self.events.push(TreeEvent::Reduction {
                            task: cand.task.clone(),
                            method: dom.methods_for(cand.task.name)[*mi],
                            branch: t.branch,
                            subtasks: items.clone(),
                        });
                    }
                    let sub = Net::prepend(items, Net::default());
                    let mut cands = sub.first(&cand.path);
                    if cands.is_empty() {
                        cands = child.first(&[]);
                    }
                    f.cands = Vec::new();
                    let prims = match self.follow.as_deref() {
                        Some(fw) => self.prims() + follow::primitives(&sub, fw),
                        None => 0,
                    };
                    return Ok(Some(Child {
                        net: child,
                        cands,
                        origin: Some((sub, cand.path.clone())),
                        prims,
                    }));
                }
            }
        }
    }
}

/// Counts one more search node against the node limit; `false` when none is left (so a limit
/// of `n` nodes explores exactly `n`, over all the parts of a problem).
fn take_node(nodes_left: &mut Option<u64>) -> bool {
    match nodes_left {
        Some(0) => false,
        Some(n) => {
            *n -= 1;
            true
        }
        None => true,
    }
}

/// What the parts of one problem share: the node budget, and the counts for progress.
pub(crate) struct Run {
    pub nodes_left: Option<u64>,
    /// Nodes and plans of the parts searched before.
    pub nodes: u64,
    pub plans: u64,
    pub start: Instant,
}

/// Searches one problem from `root` in `state`, giving each plan to `found` as soon as it is
/// complete (with [`SearchOptions::optimal`], the cheapest once the search is over); `found`
/// returning `Break` ends the search.
pub(crate) fn search<'d>(
    cx: &Ctx<'d>,
    state: &mut State,
    root: Net,
    opts: &SearchOptions,
    run: &mut Run,
    found: &mut dyn FnMut(Plan) -> ControlFlow<()>,
) -> Result<Outcome, PlanError> {
    search_following(cx, state, root, opts, run, found, None).map(|(out, _)| out)
}

/// Following a plan (the verifier): the plan every applied operator instance must be the next
/// step of, and whether to cut off networks with more primitive tasks than the plan has steps
/// left (off to explain a refutation: then the plan is followed as far as it goes).
pub(crate) struct Following<'a> {
    pub follow: &'a mut dyn Follow,
    pub bound: bool,
}

/// [`search`]; with `following`, every operator instance applied must be the next step of the
/// plan it follows, a plan counts only when the follower says it is complete, and the furthest
/// point reached is kept.
pub(crate) fn search_following<'a, 'd>(
    cx: &'a Ctx<'d>,
    state: &'a mut State,
    root: Net,
    opts: &'a SearchOptions,
    run: &mut Run,
    found: &mut dyn FnMut(Plan) -> ControlFlow<()>,
    following: Option<Following<'a>>,
) -> Result<(Outcome, Option<Furthest>), PlanError> {
    let start = Instant::now();
    let mut s = Search::new(cx, state, opts, 0);
    if let Some(f) = following {
        s.follow = Some(f.follow);
        s.bound = f.bound;
    }
    let mut stats = SearchStats::default();
    let want = match (opts.optimal, opts.plans) {
        (true, _) | (false, PlanCount::All) => u64::MAX,
        (false, PlanCount::First(n)) => n as u64,
    };
    let mut plans = 0;
    let mut best: Option<Plan> = None;
    let mut limit = None;
    let mut dead_end: Option<DeadEnd> = None;
    let mut frames: Vec<Frame<'d>> = Vec::new();
    let first = root.first(&[]);
    let prims = match s.follow.as_deref() {
        Some(fw) => follow::primitives(&root, fw),
        None => 0,
    };
    let tree_root = opts.tree.then(|| root.clone());
    stats.peak_state = s.state.len();
    if first.is_empty() {
        if s.complete(&root)? {
            plans = 1;
            let empty = Plan {
                tree: tree_root.as_ref().map(|r| PlanTree::build(r, &[])),
                ..Plan::default()
            };
            if opts.optimal {
                best = Some(empty);
            } else {
                let _ = found(empty);
            }
        }
    } else if !s.within_bound(&root, prims)? {
    } else if !take_node(&mut run.nodes_left) {
        limit = Some(Limit::Nodes);
    } else {
        frames.push(Frame {
            net: root,
            cands: first,
            origin: None,
            ci: 0,
            alt: Alt::Next,
            events: 0,
        });
        s.push_followed(prims, None);
        stats.nodes = 1;
    }
    loop {
        s.depth = frames.len();
        let Some(f) = frames.last_mut() else { break };
        let child = match s.advance(f) {
            Ok(c) => c,
            Err(e) => match e.limit {
                Some(l) => {
                    limit = Some(l);
                    break;
                }
                None => return Err(e),
            },
        };
        match child {
            None => {
                if opts.why && dead_end.as_ref().is_none_or(|d| d.depth < s.depth) {
                    match by_hand::dead_end(cx, s.state, s.depth, &f.cands) {
                        Ok(d) => dead_end = Some(d),
                        Err(e) if e.limit.is_some() => {
                            limit = e.limit;
                            break;
                        }
                        Err(e) => return Err(e),
                    }
                }
                if s.follow.is_some() {
                    s.note_dead_end(f)?;
                }
                s.pop_followed(&f.net);
                frames.pop();
                stats.backtracks += 1;
            }
            Some(child) if child.cands.is_empty() => {
                if !s.complete(&child.net)? {
                    continue;
                }
                stats.peak_state = stats.peak_state.max(s.state.len());
                let plan = Plan {
                    steps: s.steps.clone(),
                    cost: s.cost,
                    tree: tree_root.as_ref().map(|r| PlanTree::build(r, &s.events)),
                };
                drop(child);
                plans += 1;
                if opts.optimal {
                    s.best = Some(s.measure());
                    best = Some(plan);
                } else if found(plan).is_break() || plans >= want {
                    break;
                }
            }
            Some(Child {
                net,
                cands,
                origin,
                prims,
            }) => {
                if !s.within_bound(&net, prims)? {
                    continue;
                }
                let key = s.memo_key(&net);
                if s.is_refuted(&net, key) {
                    stats.backtracks += 1;
                    continue;
                }
                if opts.max_depth.is_some_and(|d| frames.len() >= d) {
                    limit = Some(Limit::Depth);
                    break;
                }
                if !take_node(&mut run.nodes_left) {
                    limit = Some(Limit::Nodes);
                    break;
                }
                if let Err(e) = cx.guard.tick() {
                    limit = e.limit;
                    break;
                }
                stats.nodes += 1;
                if cx.guard.progress_due()
                    && let Some(p) = &opts.progress
                {
                    (p.hook)(&Progress {
                        nodes: run.nodes + stats.nodes,
                        depth: frames.len() + 1,
                        plans: run.plans + plans,
                        elapsed: run.start.elapsed(),
                    });
                }
                stats.peak_state = stats.peak_state.max(s.state.len());
                let events = s.events.len();
                frames.push(Frame {
                    net,
                    cands,
                    origin,
                    ci: 0,
                    alt: Alt::Next,
                    events,
                });
                s.push_followed(prims, key);
                stats.max_depth = stats.max_depth.max(frames.len());
            }
        }
    }
    if let Some(plan) = best {
        let _ = found(plan);
    }
    run.nodes += stats.nodes;
    run.plans += plans;
    stats.time = start.elapsed();
    let furthest = s.furthest.take();
    let out = Outcome {
        stats,
        limit,
        dead_end: dead_end.filter(|_| plans == 0),
    };
    Ok((out, furthest))
}
