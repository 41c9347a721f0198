//! The search following a plan (the verifier, [`crate::htn::verify`]): the bound on the
//! primitive tasks still to do, the memo of refuted nodes, and the furthest point of the plan a
//! decomposition reached.
//!
//! The memo: a node is the plan steps taken, the follower's own state, the task network and
//! the world state; whether some continuation of it completes the plan depends on nothing
//! else, so once a node's every continuation failed, a node equal to it (reached by another
//! decomposition of the same steps) is not searched again. Without it, refuting a plan costs
//! the product of the ways its prefixes can be decomposed.

use super::by_hand::{self, DeadEnd};
use super::{Following, Frame, Limit, Run, Search, SearchOptions, SearchStats};
use crate::htn::error::PlanError;
use crate::htn::network::{Net, Task};
use crate::htn::plan::{Plan, Step, TreeEvent};
use crate::htn::prover::Ctx;
use crate::htn::state::{FxHasher, State};
use crate::htn::verify::{Follow, Miss, Missed, Reject};
use std::collections::HashSet;
use std::hash::{BuildHasherDefault, Hasher};
use std::ops::ControlFlow;
use std::rc::Rc;

/// The refuted nodes: their memo keys (with the state's order-free digest) and their exact
/// fingerprints (with the atoms in their order), looked up only when the key is known.
#[derive(Default)]
pub(super) struct Refuted {
    digests: HashSet<u64, BuildHasherDefault<FxHasher>>,
    exact: HashSet<u64, BuildHasherDefault<FxHasher>>,
}

/// At most this many misses are kept per search node (to explain a dead end).
const MAX_MISSES: usize = 16;

/// What the verifier keeps per search frame.
pub(super) struct Followed {
    /// The primitive tasks of the frame's network that must each become a step of the plan.
    prims: usize,
    /// What the next tasks gave instead of the plan's next step.
    pub missed: Vec<Missed>,
    /// The node's fingerprint, refuted when the frame is exhausted.
    key: Option<u64>,
}

/// How a search following a plan ended ([`follow_plan`]).
pub(crate) enum FollowEnd {
    /// A decomposition gives the plan: the plan as the domain makes it.
    Found(Plan),
    /// A limit stopped the search, after reaching the point it holds (none: not past the root).
    Stopped(Limit, Option<Furthest>),
    /// No decomposition gives the plan: the furthest point one reached, at the least the root
    /// (no step taken, and why none of the problem's first tasks gives step 1).
    Refuted(Furthest),
}

/// What a search following a plan leaves ([`follow_plan`] makes a [`FollowEnd`] of it): the
/// furthest point noted below the root, and the misses of the root's own tasks.
pub(super) struct Trail {
    pub furthest: Option<Furthest>,
    pub root_missed: Vec<Missed>,
}

/// Searches for a decomposition of `root` (in `state`) whose primitives are the plan that
/// `following` holds ([`crate::htn::verify`]).
pub(crate) fn follow_plan(
    cx: &Ctx<'_>,
    state: &mut State,
    root: Net,
    opts: &SearchOptions,
    run: &mut Run,
    following: Following<'_>,
) -> Result<(FollowEnd, SearchStats), PlanError> {
    let mut proof = None;
    // For as long as the search (the state is read again below).
    let following = Following {
        follow: following.follow,
        bound: following.bound,
    };
    let (out, trail) = super::search_following(
        cx,
        state,
        root.clone(),
        opts,
        run,
        &mut |plan| {
            proof = Some(plan);
            ControlFlow::Break(())
        },
        Some(following),
    )?;
    let end = match (proof, out.limit) {
        (Some(plan), _) => FollowEnd::Found(plan),
        (None, Some(limit)) => FollowEnd::Stopped(limit, trail.furthest),
        // Neither a plan nor a limit: the search is exhausted, back at the root (its state
        // is the initial one again). No point below it was noted: the root is the furthest.
        (None, None) => FollowEnd::Refuted(match trail.furthest {
            Some(f) => f,
            None => Furthest {
                steps: 0,
                stop: Stop::DeadEnd {
                    dead: by_hand::dead_end(cx, state, 1, &root.first(&[]))?,
                    missed: trail.root_missed,
                },
                events: Vec::new(),
                net: root,
            },
        }),
    };
    Ok((end, out.stats))
}

/// The furthest point of the plan that a decomposition reached, and why it went no further.
#[derive(Clone, Debug)]
pub(crate) struct Furthest {
    /// The plan steps taken.
    pub steps: usize,
    pub stop: Stop,
    /// The decomposition up to there (the tree events).
    pub events: Vec<TreeEvent>,
    /// The tasks still to do there.
    pub net: Net,
}

#[derive(Clone, Debug)]
pub(crate) enum Stop {
    /// No next task could be reduced towards the plan's next step.
    DeadEnd { dead: DeadEnd, missed: Vec<Missed> },
    /// The network holds more primitive tasks than the plan has steps left.
    TooLong { needs: usize, left: usize },
    /// The decomposition is complete, the plan is not.
    Complete,
}

/// The primitive tasks of `net` that must each become a step of the followed plan.
pub(super) fn primitives(net: &Net, fw: &dyn Follow) -> usize {
    net.tasks()
        .iter()
        .filter(|t| t.primitive && fw.counts(t))
        .count()
}

pub(super) fn miss(missed: &mut Vec<Missed>, task: &Rc<Task>, step: Step, why: Reject) {
    if missed.len() < MAX_MISSES {
        missed.push(Missed {
            task: task.clone(),
            miss: Miss::Instance(step, why),
        });
    }
}

impl<'d> Search<'_, 'd> {
    fn note(
        &mut self,
        stop: impl FnOnce(&Self) -> Result<Stop, PlanError>,
        net: &Net,
    ) -> Result<(), PlanError> {
        let steps = self.steps.len();
        if self.furthest.as_ref().is_some_and(|f| f.steps >= steps) {
            return Ok(());
        }
        let stop = stop(self)?;
        self.furthest = Some(Furthest {
            steps,
            stop,
            events: self.events.clone(),
            net: net.clone(),
        });
        Ok(())
    }

    /// Whether a plan found is a plan: following a plan, only when it has no steps left.
    pub(super) fn complete(&mut self, net: &Net) -> Result<bool, PlanError> {
        match self.follow.as_deref() {
            None => Ok(true),
            Some(fw) if fw.complete() => Ok(true),
            Some(_) => {
                self.note(|_| Ok(Stop::Complete), net)?;
                Ok(false)
            }
        }
    }

    /// Following a plan: the top frame's own (the frame being advanced).
    pub(super) fn top(&mut self) -> &mut Followed {
        self.followed.last_mut().expect("a followed frame")
    }

    /// Following a plan: the top frame's primitive tasks (0 otherwise).
    pub(super) fn prims(&self) -> usize {
        self.followed.last().map_or(0, |f| f.prims)
    }

    /// A frame was pushed: following a plan, its own data.
    pub(super) fn push_followed(&mut self, prims: usize, key: Option<u64>) {
        if self.follow.is_some() {
            self.followed.push(Followed {
                prims,
                missed: Vec::new(),
                key,
            });
        }
    }

    /// The top frame, whose network is `net`, is exhausted: following a plan, its node is
    /// refuted. (Its every child has been taken back: the state and the follower are the node's.)
    /// Returns what its next tasks gave instead of the plan's next step.
    pub(super) fn pop_followed(&mut self, net: &Net) -> Vec<Missed> {
        let Some(Followed { key, missed, .. }) = self.followed.pop() else {
            return Vec::new();
        };
        if let Some(k) = key {
            self.refuted.digests.insert(k);
            let exact = self.node_hash(net, self.state.fingerprint());
            self.refuted.exact.insert(exact);
        }
        missed
    }

    /// Following a plan: the node's key for the memo (`net` in the current state), with the
    /// state's order-free [`State::digest`](crate::htn::State::digest), which costs nothing.
    pub(super) fn memo_key(&self, net: &Net) -> Option<u64> {
        self.follow.as_deref()?;
        Some(self.node_hash(net, self.state.digest()))
    }

    /// Whether the node of key `key` (from [`Search::memo_key`]) was refuted: its key is known,
    /// and so is its exact one (the atoms in their order, read only then).
    pub(super) fn is_refuted(&self, net: &Net, key: Option<u64>) -> bool {
        key.is_some_and(|k| {
            self.refuted.digests.contains(&k)
                && self
                    .refuted
                    .exact
                    .contains(&self.node_hash(net, self.state.fingerprint()))
        })
    }

    fn node_hash(&self, net: &Net, state: u64) -> u64 {
        let fw = self.follow.as_deref().expect("following a plan");
        let mut h = FxHasher::default();
        h.write_usize(self.steps.len());
        h.write_u64(fw.fingerprint());
        h.write_u64(state);
        net.fingerprint(&mut h);
        h.finish()
    }

    /// Following a plan: a node whose primitive tasks outnumber the steps left is cut off.
    pub(super) fn within_bound(&mut self, net: &Net, prims: usize) -> Result<bool, PlanError> {
        let Some(left) = self.follow.as_deref().map(Follow::left) else {
            return Ok(true);
        };
        if prims <= left || !self.bound {
            return Ok(true);
        }
        self.note(|_| Ok(Stop::TooLong { needs: prims, left }), net)?;
        Ok(false)
    }

    /// A node none of whose next tasks leads on along the plan.
    pub(super) fn note_dead_end(&mut self, f: &Frame<'d>) -> Result<(), PlanError> {
        let depth = self.depth;
        self.note(
            |s| {
                let dead = by_hand::dead_end(s.cx, s.state, depth, &f.cands)?;
                Ok(Stop::DeadEnd {
                    dead,
                    missed: s
                        .followed
                        .last()
                        .map(|f| f.missed.clone())
                        .unwrap_or_default(),
                })
            },
            &f.net,
        )
    }
}
