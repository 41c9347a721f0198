//! The search (SPEC §13) with an explicit stack: one frame per call of JSHOP2's
//! `findPlanHelper`, so plan depth is limited by memory, not by the thread's stack.
//!
//! Depth-first and chronological: for each candidate task (in `getFirst` order), every operator
//! with its name in domain order and every precondition satisfier, or every method in domain
//! order with its branches as an if-then-else and every satisfier of the active branch. After a
//! reduction the next task comes from the reduction; after an operator the whole network is open.

use super::domain::{Method, Operator};
use super::error::PlanError;
use super::network::{Candidate, Net, build};
use super::operator::{apply, cost};
use super::plan::{Plan, PlanTree, Step, TreeEvent};
use super::prover::{Ctx, PreIt};
use super::state::State;
use super::unify::{Bindings, matches_all};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

pub(crate) mod step;
pub use step::{DeadEnd, Tracer, Tried};

/// How many plans to look for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanCount {
    /// The first `n` plans in depth-first order (duplicates kept, as JSHOP2).
    First(usize),
    All,
}

/// Search options (see [`super::Planner`]).
#[derive(Clone, Debug)]
pub struct Options {
    pub plans: PlanCount,
    /// Branch and bound on cost: the cheapest plan (costs are assumed non-negative).
    pub optimal: bool,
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
}

/// The semantics of a `forall` effect, `(forall V L (atoms...))` in a delete or add list.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ForallMode {
    /// JSHOP2's: the satisfiers of `L` are enumerated while the atoms are deleted or added,
    /// so deleting atoms of the predicate being iterated removes only every other one, and
    /// added atoms are iterated too (SPEC §10.2). Reproduces JSHOP2's plans exactly.
    #[default]
    Live,
    /// The SHOP2 manual's (§5.2.1): every satisfier of `L` is collected first, then the
    /// atoms of each are deleted or added, in the same order.
    Snapshot,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            plans: PlanCount::First(1),
            optimal: false,
            time_limit: None,
            max_nodes: None,
            max_depth: None,
            tree: false,
            forall: ForallMode::Live,
            cancel: None,
            trace: None,
            why: false,
        }
    }
}

/// Which limit stopped a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    Time,
    Nodes,
    Depth,
    /// [`Options::cancel`] was set.
    Interrupted,
}

/// Search statistics.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    /// Search nodes (calls of JSHOP2's `findPlanHelper`).
    pub nodes: u64,
    /// Nodes left without a plan.
    pub backtracks: u64,
    /// The deepest search stack.
    pub max_depth: usize,
    /// The most atoms in the state at any node.
    pub peak_state: usize,
    pub time: Duration,
}

/// The result of searching one problem.
pub struct Outcome {
    pub plans: Vec<Plan>,
    pub stats: Stats,
    pub limit: Option<Limit>,
    /// With [`Options::why`], the deepest node at which no task could be reduced.
    pub dead_end: Option<DeadEnd>,
}

struct OpTry<'d> {
    op: &'d Operator,
    b: Bindings,
    it: PreIt<'d>,
    /// State mark and cost of the applied instance being explored.
    applied: Option<(usize, f64)>,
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
    events: Vec<TreeEvent>,
    opts: &'a Options,
    best: Option<f64>,
    /// The depth of the frame being advanced (for the trace).
    depth: usize,
}

/// A child of a frame: its network, its candidates (empty: a plan is complete), and its origin.
struct Child {
    net: Net,
    cands: Vec<Candidate>,
    origin: Option<(Net, Box<[u32]>)>,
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
    fn new(cx: &'a Ctx<'d>, state: &'a mut State, opts: &'a Options, depth: usize) -> Self {
        Search {
            cx,
            state,
            steps: Vec::new(),
            cost: 0.0,
            events: Vec::new(),
            opts,
            best: None,
            depth,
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
                        && let Some((mark, c)) = t.applied.take()
                    {
                        self.steps.pop();
                        self.cost -= c;
                        self.state.undo(mark);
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
                        let it = PreIt::new(&op.pre, cx, self.state, &mut b)?;
                        *cur = Some(OpTry {
                            op,
                            b,
                            it,
                            applied: None,
                        });
                    }
                    let t = cur.as_mut().expect("operator try");
                    if !t.it.next(cx, self.state, &mut t.b)? {
                        *cur = None;
                        *oi += 1;
                        continue;
                    }
                    let mark = self.state.mark();
                    if !apply(t.op, &mut t.b, cx, self.state, self.opts.forall)? {
                        self.state.undo(mark);
                        continue;
                    }
                    let c = cost(t.op, &t.b, cx)?;
                    let op = ops[*oi];
                    self.tell(Tried::Operator { task, op }, true);
                    let args = super::unify::instantiate_all(&t.op.params, &t.b, cx.fns)?;
                    self.steps.push(Step {
                        name: t.op.name,
                        args: args.into_boxed_slice(),
                        cost: c,
                    });
                    self.cost += c;
                    t.applied = Some((mark, c));
                    if self.best.is_some_and(|best| self.cost >= best) {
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
                        t.it = Some(PreIt::new(pre, cx, self.state, &mut t.b)?);
                    }
                    let it = t.it.as_mut().expect("branch iterator");
                    if !it.next(cx, self.state, &mut t.b)? {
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
                    let items = build(&t.m.branches[t.branch].tasks, &t.b, cx.fns, false)?;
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
                    return Ok(Some(Child {
                        net: child,
                        cands,
                        origin: Some((sub, cand.path.clone())),
                    }));
                }
            }
        }
    }
}

/// Searches one problem from `root` in `state`.
pub fn search<'d>(
    cx: &Ctx<'d>,
    state: &mut State,
    root: Net,
    opts: &Options,
    deadline: Option<Instant>,
    nodes_left: &mut Option<u64>,
) -> Result<Outcome, PlanError> {
    let start = Instant::now();
    let mut s = Search::new(cx, state, opts, 0);
    let mut stats = Stats::default();
    let mut plans: Vec<Plan> = Vec::new();
    let want = match (opts.optimal, opts.plans) {
        (true, _) | (false, PlanCount::All) => usize::MAX,
        (false, PlanCount::First(n)) => n,
    };
    let mut limit = None;
    let mut dead_end: Option<DeadEnd> = None;
    let mut frames: Vec<Frame<'d>> = Vec::new();
    let first = root.first(&[]);
    let tree_root = opts.tree.then(|| root.clone());
    if first.is_empty() {
        plans.push(Plan::default());
    } else {
        frames.push(Frame {
            net: root,
            cands: first,
            origin: None,
            ci: 0,
            alt: Alt::Next,
            events: 0,
        });
        stats.nodes = 1;
    }
    loop {
        s.depth = frames.len();
        let Some(f) = frames.last_mut() else { break };
        match s.advance(f)? {
            None => {
                if opts.why && dead_end.as_ref().is_none_or(|d| d.depth < s.depth) {
                    dead_end = Some(step::dead_end(cx, s.state, s.depth, &f.cands)?);
                }
                frames.pop();
                stats.backtracks += 1;
            }
            Some(child) if child.cands.is_empty() => {
                let plan = Plan {
                    steps: s.steps.clone(),
                    cost: s.cost,
                    tree: tree_root.as_ref().map(|r| PlanTree::build(r, &s.events)),
                };
                if opts.optimal {
                    s.best = Some(s.cost);
                    plans.clear();
                }
                plans.push(plan);
                drop(child);
                if plans.len() >= want {
                    break;
                }
            }
            Some(Child { net, cands, origin }) => {
                stats.nodes += 1;
                if let Some(n) = nodes_left {
                    if *n == 0 {
                        limit = Some(Limit::Nodes);
                        break;
                    }
                    *n -= 1;
                }
                if opts.max_depth.is_some_and(|d| frames.len() >= d) {
                    limit = Some(Limit::Depth);
                    break;
                }
                if stats.nodes % 1024 == 0 && deadline.is_some_and(|d| Instant::now() >= d) {
                    limit = Some(Limit::Time);
                    break;
                }
                if stats.nodes % 1024 == 0
                    && opts
                        .cancel
                        .as_ref()
                        .is_some_and(|c| c.load(Ordering::Relaxed))
                {
                    limit = Some(Limit::Interrupted);
                    break;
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
                stats.max_depth = stats.max_depth.max(frames.len());
            }
        }
    }
    stats.time = start.elapsed();
    let no_plan = plans.is_empty();
    Ok(Outcome {
        plans,
        stats,
        limit,
        dead_end: dead_end.filter(|_| no_plan),
    })
}
