//! The search (`tests/domains/reduction_focus`) with an explicit stack: one frame per call of JSHOP2's
//! `findPlanHelper`, so plan depth is limited by memory, not by the thread's stack.
//!
//! Depth-first and chronological: for each candidate task (in `getFirst` order), every operator
//! with its name in domain order and every precondition satisfier, or every method in domain
//! order with its branches as an if-then-else and every satisfier of the active branch. After a
//! reduction the next task comes from the reduction; after an operator the whole network is open.

use super::error::PlanError;
use super::network::Net;
use super::plan::{Plan, PlanTree};
use super::prover::Ctx;
use super::state::State;
use super::verify::Follow;
use std::ops::ControlFlow;
use std::time::Instant;

mod advance;
pub(crate) mod by_hand;
pub(crate) mod follow;
mod frame;
mod options;
mod outcome;
pub use by_hand::{DeadEnd, Tracer, Tried};
pub(crate) use follow::{FollowEnd, Furthest, follow_plan};
use frame::{Alt, Child, Frame, Search};
pub use options::{
    ForallMode, Minimise, PlanCount, Progress, ProgressHook, SearchOptions, StepMeasure,
    StepMeasureFn,
};
pub use outcome::{Limit, Outcome, SearchStats};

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

/// The frames the search's stack holds before it first grows: growing it a doubling at a time
/// to the 188 frames of an arcas11 mission copied its frames 7 times per plan (1.8% of a
/// planner-in-the-loop candidate's instructions).
const FRAMES: usize = 256;

/// [`search`]; with `following`, every operator instance applied must be the next step of the
/// plan it follows, a plan counts only when the follower says it is complete, and the furthest
/// point reached is kept (the search's [`follow::Trail`]: [`follow::follow_plan`] reads it).
fn search_following<'a, 'd>(
    cx: &'a Ctx<'d>,
    state: &'a mut State,
    root: Net,
    opts: &'a SearchOptions,
    run: &mut Run,
    found: &mut dyn FnMut(Plan) -> ControlFlow<()>,
    following: Option<Following<'a>>,
) -> Result<(Outcome, follow::Trail), PlanError> {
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
    let mut root_missed = Vec::new();
    let mut frames: Vec<Frame<'d>> = Vec::with_capacity(FRAMES);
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
    } else if let Err(e) = cx.guard.tick() {
        // The root is a node as every other: a limit of 0 stops the search before it.
        limit = Some(e.limit().ok_or(e)?);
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
            Err(e) => match e.limit() {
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
                        Err(e) if e.limit().is_some() => {
                            limit = e.limit();
                            break;
                        }
                        Err(e) => return Err(e),
                    }
                }
                // Following a plan, the root's own dead end is the trail's (`follow::Trail`).
                if s.follow.is_some() && s.depth > 1 {
                    s.note_dead_end(f)?;
                }
                let missed = s.pop_followed(&f.net);
                if s.depth == 1 {
                    root_missed = missed;
                }
                frames.pop();
                stats.backtracks += 1;
            }
            Some(child) if child.cands.is_empty() => {
                if !s.complete(&child.net)? {
                    continue;
                }
                stats.peak_state = stats.peak_state.max(s.state.len());
                // The last plan wanted ends the search: it takes the steps, no copy.
                let last = !opts.optimal && plans + 1 >= want;
                let plan = Plan {
                    steps: if last {
                        std::mem::take(&mut s.steps)
                    } else {
                        s.steps.clone()
                    },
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
                    limit = Some(e.limit().ok_or(e)?);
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
    let trail = follow::Trail {
        furthest: s.furthest.take(),
        root_missed,
    };
    let out = Outcome {
        stats,
        limit,
        dead_end: dead_end.filter(|_| plans == 0),
    };
    Ok((out, trail))
}
