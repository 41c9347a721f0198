//! Plan verification: is a plan a solution of a problem? [`Planner::verify`] proves that the
//! plan's steps are exactly the primitives of some decomposition of the problem's task network
//! by the domain's methods, with JSHOP2's semantics (ordered and `:unordered` lists,
//! `:immediate`, axioms, if-then-else branches, every binding). It is the planner's own search
//! ([`super::search`]) with a [`Follow`]er: every operator instance the search applies must be
//! the plan's next step, or the search backtracks; a decomposition counts only when the plan is
//! used up. The search is bounded by the plan: a network with more primitive tasks than the plan
//! has steps left is cut off, so recursive domains terminate; and it obeys the planner's time
//! and node limits.
//!
//! When no decomposition gives the plan, the verdict is the furthest point one reached: the
//! first step at which every decomposition fails, with the next tasks there and why each failed
//! (the failing precondition conjunct, as the REPL's `:why` finds it, or the step it gives
//! instead), or the tasks left undone when the plan ends too early.
//!
//! [`Planner::replay`] is the faster applicability-only check: every step in turn must be
//! executable (the first instance whose effects apply), with no decomposition.

use super::builtins::Functions;
use super::domain::{AtomPat, Effect, Effects, Expr, Operator, Precondition};
use super::error::PlanError;
use super::network::{Net, Task, build};
use super::plan::{Plan, Step};
use super::prover::atom_of_value;
use super::search::{self, FollowEnd, Following, Furthest, Limit, Run, SearchStats};
use super::term::{Sym, Term};
use super::unify::{Bindings, instantiate_all};
use super::{Planner, Problem};
use std::rc::Rc;
use std::sync::Arc;
use std::time::Instant;

mod refutation;
mod replay;
pub(crate) use refutation::indented;
pub use refutation::{DeadTask, Deviation, Disproof, TaskOrigin};
pub use replay::Replayed;

/// Decides, step by step, whether the operator instances a search applies are the plan it
/// follows. [`Ordered`] follows a totally ordered plan; a wrapper adds other checks (the
/// timelines of a timed plan, `temporal::validate`).
pub trait Follow {
    /// Whether the primitive task (its arguments possibly not ground) can give the next step;
    /// tested before its operators' preconditions are. `false` prunes it.
    fn may_take(&self, task: &Task) -> bool;
    /// Whether an applied instance is the next step of the plan (`Ok(Err(_))`: it is not, and
    /// why). Accepted steps are taken back with [`Follow::untake`], last first.
    fn take(&mut self, at: &Instance<'_>) -> Result<Result<(), Reject>, PlanError>;
    fn untake(&mut self);
    /// Whether the primitive task must become one of the plan's steps (counted against
    /// [`Follow::left`]).
    fn counts(&self, task: &Task) -> bool;
    /// How many more steps the plan can give.
    fn left(&self) -> usize;
    /// Whether every step of the plan has been taken.
    fn complete(&self) -> bool;
    /// A hash of what the follower holds beyond the number of steps taken (which steps, the
    /// timelines), equal for equal holdings: the search's memo of refuted nodes keys on it.
    fn fingerprint(&self) -> u64;
}

/// An operator instance the search applied (its effects are in the state).
pub struct Instance<'x> {
    pub step: &'x Step,
    pub(crate) op: &'x Operator,
    pub(crate) b: &'x Bindings,
    pub(crate) fns: &'x Functions,
}

/// The atoms an operator instance read (the positive atoms of its precondition's top-level
/// conjunction) and changed (its delete and add lists, outside `forall`).
#[derive(Clone, Debug, Default)]
pub struct Touched {
    pub reads: Vec<(Sym, Vec<Term>)>,
    pub writes: Vec<(Sym, Vec<Term>)>,
}

impl Instance<'_> {
    pub fn touched(&self) -> Result<Touched, PlanError> {
        let mut t = Touched::default();
        let e = match &self.op.pre {
            Precondition::Plain(e) | Precondition::First(e) => e,
            Precondition::SortBy { expr, .. } => expr,
        };
        expr_reads(e, self.b, self.fns, &mut t.reads);
        effect_writes(&self.op.del, self.b, self.fns, &mut t.writes)?;
        effect_writes(&self.op.add, self.b, self.fns, &mut t.writes)?;
        Ok(t)
    }
}

fn expr_reads(e: &Expr, b: &Bindings, f: &Functions, out: &mut Vec<(Sym, Vec<Term>)>) {
    match e {
        Expr::And(items) => items.iter().for_each(|i| expr_reads(i, b, f, out)),
        Expr::Atom(AtomPat::Pred { pred, args, .. }) => {
            if let Ok(a) = instantiate_all(args, b, f) {
                out.push((*pred, a));
            }
        }
        _ => {}
    }
}

fn effect_writes(
    e: &Effects,
    b: &Bindings,
    f: &Functions,
    out: &mut Vec<(Sym, Vec<Term>)>,
) -> Result<(), PlanError> {
    match e {
        Effects::List(items) => {
            for i in items.iter() {
                if let Effect::Atom(AtomPat::Pred { pred, args, .. }) = i {
                    out.push((*pred, instantiate_all(args, b, f)?));
                }
            }
        }
        Effects::Var { var, span } => {
            if let Some(Term::List(l)) = b.get(*var) {
                for a in l.items().iter() {
                    out.push(atom_of_value(Some(a), *span)?);
                }
            }
        }
    }
    Ok(())
}

/// Why an applied instance is not the plan's next step.
#[derive(Clone, Debug)]
pub enum Reject {
    /// Another step (the plan's is [`Follow`]'s to tell).
    Differs,
    /// The plan has no steps left.
    PlanEnded,
    /// A follower's own reason, of the follower's own type (the timeline conflicts of
    /// `temporal::validate`, a `TimingFlaw`): [`Reject::follower`] finds it back.
    Follower(Arc<dyn std::error::Error + Send + Sync>),
}

impl Reject {
    /// A follower's own reason of type `T`.
    pub fn follower<T: std::error::Error + 'static>(&self) -> Option<&T> {
        match self {
            Reject::Follower(why) => why.downcast_ref(),
            _ => None,
        }
    }
}

/// Two follower's reasons are equal when they say the same.
impl PartialEq for Reject {
    fn eq(&self, other: &Reject) -> bool {
        match (self, other) {
            (Reject::Differs, Reject::Differs) | (Reject::PlanEnded, Reject::PlanEnded) => true,
            (Reject::Follower(a), Reject::Follower(b)) => a.to_string() == b.to_string(),
            _ => false,
        }
    }
}

/// What a next task of a dead end gave instead of the plan's next step.
#[derive(Clone, Debug)]
pub struct Missed {
    pub task: Rc<Task>,
    pub miss: Miss,
}

#[derive(Clone, Debug)]
pub enum Miss {
    /// Pruned before its preconditions: it cannot be the plan's next step.
    NotNext,
    /// An instance that applies, and why it is not the plan's next step.
    Instance(Step, Reject),
}

/// One step of a plan to follow. `free` names an argument that is not compared (the start of
/// a timed step, which a follower checks otherwise).
#[derive(Clone, Debug)]
pub struct Expected {
    pub name: Sym,
    pub args: Box<[Term]>,
    pub free: Option<usize>,
}

/// Whether a plan's argument is the instance's: equal terms, and an unbound variable (a plan's
/// `VAR<n>`) for an unbound variable.
pub fn same(expected: &Term, actual: &Term) -> bool {
    match (expected, actual) {
        (Term::Var(_), Term::Var(_)) => true,
        (Term::List(a), Term::List(b)) => {
            a.items().len() == b.items().len()
                && a.items().iter().zip(b.items()).all(|(x, y)| same(x, y))
                && same(&a.tail, &b.tail)
        }
        _ => expected == actual,
    }
}

impl Expected {
    /// Whether `args` fit this step: an instance's, or with `ground_only` a task's, whose
    /// arguments that are not ground yet fit anything.
    pub fn fits(&self, args: &[Term], ground_only: bool) -> bool {
        self.args.len() == args.len()
            && self.args.iter().zip(args).enumerate().all(|(i, (e, a))| {
                Some(i) == self.free || (ground_only && !a.is_ground()) || same(e, a)
            })
    }

    /// Whether the instance `step` is this step.
    pub fn is(&self, step: &Step) -> bool {
        self.name == step.name && self.fits(&step.args, false)
    }
}

/// Follows a totally ordered plan: each instance must be the next step.
#[derive(Clone, Debug)]
pub struct Ordered {
    pub steps: Vec<Expected>,
    taken: usize,
}

impl Ordered {
    pub fn new(steps: Vec<Expected>) -> Self {
        Ordered { steps, taken: 0 }
    }
    /// The number of steps taken.
    pub fn taken(&self) -> usize {
        self.taken
    }
}

impl Follow for Ordered {
    fn may_take(&self, task: &Task) -> bool {
        self.steps
            .get(self.taken)
            .is_some_and(|e| e.name == task.name && e.fits(&task.args, true))
    }
    fn take(&mut self, at: &Instance<'_>) -> Result<Result<(), Reject>, PlanError> {
        Ok(match self.steps.get(self.taken) {
            None => Err(Reject::PlanEnded),
            Some(e) if e.is(at.step) => {
                self.taken += 1;
                Ok(())
            }
            Some(_) => Err(Reject::Differs),
        })
    }
    fn untake(&mut self) {
        self.taken -= 1;
    }
    fn counts(&self, _: &Task) -> bool {
        true
    }
    fn left(&self) -> usize {
        self.steps.len() - self.taken
    }
    fn complete(&self) -> bool {
        self.taken == self.steps.len()
    }
    fn fingerprint(&self) -> u64 {
        0
    }
}

/// The least node budget of the search that explains a refutation.
const DIAGNOSIS_NODES: u64 = 100_000;

/// The outcome of [`Planner::verify`].
#[derive(Debug)]
pub enum Verification {
    /// A decomposition whose primitives are the plan's steps: the plan as the domain makes it,
    /// with its tree.
    Proved(Plan),
    /// No decomposition gives the plan: the furthest one got.
    Refuted(Refutation),
    /// A limit stopped the search before it was decided.
    Undecided(Limit),
}

/// Why no decomposition gives the plan.
#[derive(Clone, Debug)]
pub struct Refutation {
    pub(crate) furthest: Furthest,
    /// The plan's length.
    pub steps: usize,
}

impl Refutation {
    /// The number of the plan's steps that some decomposition gave, in order (0: not even
    /// the first).
    pub fn reached(&self) -> usize {
        self.furthest.steps
    }
}

impl Planner<'_> {
    /// Proves or refutes that a plan is a solution of part `part` of `problem` (see the module
    /// documentation); `follow` holds the plan. The time and node limits of the planner apply.
    pub fn verify(
        &self,
        problem: &Problem,
        part: usize,
        follow: &mut dyn Follow,
    ) -> Result<(Verification, SearchStats), PlanError> {
        let (fns, cmps) = self.tables()?;
        let start = Instant::now();
        let cx = self.context(&fns, &cmps, start);
        let p = &problem.parts[part];
        let items = build(&p.tasks, &Bindings::new(p.vars), &fns, true)?;
        let root = Net::prepend(items, Net::default());
        let mut opts = self.options.clone();
        opts.tree = true;
        opts.optimal = false;
        opts.plans = search::PlanCount::First(1);
        let mut run = Run {
            nodes_left: opts.max_nodes,
            nodes: 0,
            plans: 0,
            start,
        };
        let steps = follow.left();
        let following = Following {
            follow: &mut *follow,
            bound: true,
        };
        let mut state = Self::initial_state(p);
        let (end, stats) =
            search::follow_plan(&cx, &mut state, root.clone(), &opts, &mut run, following)?;
        let verdict = match end {
            FollowEnd::Found(plan) => Verification::Proved(plan),
            FollowEnd::Stopped(limit, _) => Verification::Undecided(limit),
            FollowEnd::Refuted(mut furthest) => {
                // To explain it, follow the plan as far as it goes: the same search without
                // the cut-off, within a budget (the verdict stands whatever it finds).
                let budget = (4 * stats.nodes).max(DIAGNOSIS_NODES);
                run.nodes_left = Some(run.nodes_left.map_or(budget, |n| n.min(budget)));
                let mut state = Self::initial_state(p);
                let following = Following {
                    follow,
                    bound: false,
                };
                let (further, _) =
                    search::follow_plan(&cx, &mut state, root, &opts, &mut run, following)?;
                let further = match further {
                    FollowEnd::Refuted(f) | FollowEnd::Stopped(_, Some(f)) => Some(f),
                    FollowEnd::Stopped(_, None) | FollowEnd::Found(_) => None,
                };
                if let Some(f) = further.filter(|f| f.steps > furthest.steps) {
                    furthest = f;
                }
                Verification::Refuted(Refutation { furthest, steps })
            }
        };
        Ok((verdict, stats))
    }
}
