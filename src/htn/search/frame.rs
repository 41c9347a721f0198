//! The search's frames (one per call of JSHOP2's `findPlanHelper`: the network, its candidate
//! tasks, the alternative being tried for one of them) and what the search keeps beside them
//! (the plan so far, its cost, the tree events, the verifier's data).

use super::{Furthest, SearchOptions, follow};
use crate::htn::domain::{Method, Operator};
use crate::htn::network::{Candidate, Net};
use crate::htn::plan::{Step, TreeEvent};
use crate::htn::prover::{Ctx, PreIt};
use crate::htn::state::State;
use crate::htn::unify::Bindings;
use crate::htn::verify::Follow;

pub(super) struct OpTry<'d> {
    pub(super) op: &'d Operator,
    pub(super) b: Bindings,
    pub(super) it: PreIt<'d>,
    /// While an applied instance is explored: the state mark, and the plan's cost and latest
    /// measure ([`super::Minimise::Latest`]) before it (restored, never subtracted:
    /// `1 + 1e20 - 1e20` is 0).
    pub(super) applied: Option<(usize, f64, f64)>,
}

pub(super) struct MethodTry<'d> {
    pub(super) m: &'d Method,
    pub(super) b: Bindings,
    pub(super) branch: usize,
    pub(super) found: bool,
    pub(super) it: Option<PreIt<'d>>,
}

pub(super) enum Alt<'d> {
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

pub(super) struct Frame<'d> {
    pub(super) net: Net,
    /// The candidates (JSHOP2's `getFirst`), freed while a child is explored and recomputed
    /// from `net` and `origin` on backtracking, so that a wide network costs no memory per frame.
    pub(super) cands: Vec<Candidate>,
    /// For a frame made by a reduction: the reduction's subtasks and their path, where the
    /// candidates come from.
    pub(super) origin: Option<(Net, Box<[u32]>)>,
    pub(super) ci: usize,
    pub(super) alt: Alt<'d>,
    /// The tree events of this frame's current alternative.
    pub(super) events: usize,
}

pub(super) struct Search<'a, 'd> {
    pub(super) cx: &'a Ctx<'d>,
    pub(super) state: &'a mut State,
    pub(super) steps: Vec<Step>,
    pub(super) cost: f64,
    /// The latest measure of a step so far ([`super::Minimise::Latest`]).
    pub(super) latest: f64,
    pub(super) events: Vec<TreeEvent>,
    pub(super) opts: &'a SearchOptions,
    pub(super) best: Option<f64>,
    /// The depth of the frame being advanced (for the trace).
    pub(super) depth: usize,
    /// Verification: the plan every applied operator instance must be the next step of.
    pub(super) follow: Option<&'a mut (dyn Follow + 'a)>,
    /// Verification: the furthest point of the plan a decomposition reached.
    pub(super) furthest: Option<Furthest>,
    /// Verification: see [`Following::bound`].
    pub(super) bound: bool,
    /// Verification: the fingerprints of the nodes whose every continuation failed.
    pub(super) refuted: follow::Refuted,
    /// Verification: what the verifier keeps per frame, a stack beside the frames (a frame
    /// of a plain search carries nothing for it).
    pub(super) followed: Vec<follow::Followed>,
}

/// A child of a frame: its network, its candidates (empty: a plan is complete), and its origin.
pub(super) struct Child {
    pub(super) net: Net,
    pub(super) cands: Vec<Candidate>,
    pub(super) origin: Option<(Net, Box<[u32]>)>,
    /// Following a plan: its primitive tasks that must become steps of the plan.
    pub(super) prims: usize,
}

impl Frame<'_> {
    pub(super) fn candidates(&self) -> Vec<Candidate> {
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
    pub(super) fn new(
        cx: &'a Ctx<'d>,
        state: &'a mut State,
        opts: &'a SearchOptions,
        depth: usize,
    ) -> Self {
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
    pub(super) fn measure(&self) -> f64 {
        match self.opts.minimise {
            super::Minimise::Cost => self.cost,
            super::Minimise::Latest(_) => self.latest,
        }
    }
}
