//! Looking into the search by hand (a REPL's `:step`, `:apply`, `:trace` and `:why`): the
//! reductions of a network's next tasks, enumerated by the search's own code in its order; a
//! trace hook; and the deepest dead end of a failed search, with the precondition conjuncts
//! that failed there.

use super::{Alt, Frame, Search, SearchOptions};
use crate::htn::domain::{Axiom, Expr, Precondition};
use crate::htn::error::PlanError;
use crate::htn::network::{Candidate, Net, Task};
use crate::htn::plan::Step;
use crate::htn::prover::{Ctx, make};
use crate::htn::state::State;
use crate::htn::term::Term;
use crate::htn::unify::{Bindings, matches_all};
use std::fmt;
use std::rc::Rc;

/// Something the search or the prover tried. The trace hook gets it with `ok = false` when a
/// head matched (the precondition is tested next) and `ok = true` when an operator instance was
/// applied or a method branch chosen; axioms are reported when their head matches a query.
pub enum Tried<'a> {
    /// `op` indexes the domain's operators, in domain order.
    Operator {
        task: &'a Task,
        op: usize,
    },
    /// `method` indexes the domain's methods, in domain order ([`crate::htn::Domain::branch_label`]);
    /// `branch` is set once one is chosen.
    Method {
        task: &'a Task,
        method: usize,
        branch: Option<usize>,
    },
    Axiom {
        axiom: &'a Axiom,
        query: &'a [Term],
    },
}

/// The trace hook of [`SearchOptions::trace`]: what was tried, `ok`, and the search depth (0 for
/// axioms).
#[derive(Clone)]
pub struct Tracer(pub Rc<TraceFn>);

/// What a trace hook is called as.
pub type TraceFn = dyn Fn(&Tried<'_>, bool, usize);

impl fmt::Debug for Tracer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Tracer")
    }
}

impl Search<'_, '_> {
    pub(super) fn tell(&self, t: Tried<'_>, ok: bool) {
        if let Some(tr) = &self.opts.trace {
            (tr.0)(&t, ok, self.depth);
        }
    }
}

/// How a task is reduced.
#[derive(Clone, Debug)]
pub enum ReducedBy {
    /// An operator instance: the operator's index and the plan step it adds.
    Operator { op: usize, step: Step },
    /// A method's index and the branch whose precondition held.
    Method { method: usize, branch: usize },
}

/// One reduction of one of the next tasks of a network.
#[derive(Clone, Debug)]
pub struct Reduction {
    pub task: Rc<Task>,
    pub how: ReducedBy,
    /// The network after the reduction.
    pub net: Net,
}

/// Runs the search's own enumeration of one node for at most `upto` children; the state is left
/// as the last child found left it.
fn enumerate(
    cx: &Ctx<'_>,
    state: &mut State,
    net: &Net,
    upto: usize,
) -> Result<Vec<Reduction>, PlanError> {
    let opts = SearchOptions::default();
    let mut s = Search::new(cx, state, &opts, 1);
    let mut f = Frame {
        net: net.clone(),
        cands: net.first(&[]),
        origin: None,
        ci: 0,
        alt: Alt::Next,
        events: 0,
    };
    let mut out = Vec::new();
    while out.len() < upto {
        let Some(child) = s.advance(&mut f)? else {
            break;
        };
        let (task, how) = match &f.alt {
            Alt::Op { cand, ops, oi, .. } => (
                cand.task.clone(),
                ReducedBy::Operator {
                    op: ops[*oi],
                    step: s.steps.last().expect("an applied operator").clone(),
                },
            ),
            Alt::Method { cand, ms, mi, cur } => (
                cand.task.clone(),
                ReducedBy::Method {
                    method: ms[*mi],
                    branch: cur.as_ref().expect("a method try").branch,
                },
            ),
            Alt::Next => unreachable!("a child comes from an operator or a method"),
        };
        out.push(Reduction {
            task,
            how,
            net: child.net,
        });
    }
    Ok(out)
}

/// The reductions of `net`'s next tasks in `state` (at most `max`), in the order the search
/// tries them. The state is unchanged afterwards.
pub fn reductions(
    cx: &Ctx<'_>,
    state: &mut State,
    net: &Net,
    max: usize,
) -> Result<Vec<Reduction>, PlanError> {
    let mark = state.mark();
    let out = enumerate(cx, state, net, max);
    state.undo(mark);
    out
}

/// Takes the `k`-th reduction of [`reductions`]: an operator's effects stay in the state (undo them
/// with a [`State::mark`] taken before). `None` (state unchanged) when there are fewer.
pub fn take(
    cx: &Ctx<'_>,
    state: &mut State,
    net: &Net,
    k: usize,
) -> Result<Option<Reduction>, PlanError> {
    let mark = state.mark();
    let mut out = enumerate(cx, state, net, k + 1).inspect_err(|_| state.undo(mark))?;
    if out.len() <= k {
        state.undo(mark);
        return Ok(None);
    }
    Ok(out.pop())
}

/// The deepest node of a search that found no plan: no next task there could be reduced.
#[derive(Clone, Debug)]
pub struct DeadEnd {
    /// The search depth of the node (1 for the problem's task list).
    pub depth: usize,
    pub tasks: Vec<TaskFailure>,
}

/// Why one candidate task could not be reduced: one entry per operator or method branch whose
/// head matches it (none: nothing of that name matches).
#[derive(Clone, Debug)]
pub struct TaskFailure {
    pub task: Rc<Task>,
    pub tries: Vec<Failure>,
}

/// One operator or method branch that did not apply. Conjuncts are indices into the top-level
/// `and` of its precondition (a precondition that is not an `and` is one conjunct).
#[derive(Clone, Debug)]
pub struct Failure {
    /// An operator, or a method with the branch tried.
    pub how: FailedAt,
    /// The first conjunct that fails once the ones before it hold; `None` when the whole
    /// precondition holds (the failure is then in the effects, or further down the search).
    pub first_failing: Option<usize>,
    /// The conjuncts that fail even on their own.
    pub failing_alone: Vec<usize>,
    /// The variables the head bound (by slot; `None`: unbound), to show the conjuncts with.
    pub head: Vec<Option<Term>>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FailedAt {
    Operator { op: usize },
    Method { method: usize, branch: usize },
}

pub(crate) fn dead_end(
    cx: &Ctx<'_>,
    state: &State,
    depth: usize,
    cands: &[Candidate],
) -> Result<DeadEnd, PlanError> {
    let dom = cx.dom;
    let mut tasks = Vec::new();
    for c in cands {
        let t = &c.task;
        let mut tries = Vec::new();
        if t.primitive {
            for &op in dom.operators_for(t.name) {
                let o = &dom.operators[op];
                let mut b = Bindings::new(o.vars.len());
                if matches_all(&o.params, &t.args, &mut b, cx.fns)? {
                    let how = FailedAt::Operator { op };
                    let why = conjuncts(cx, state, &o.pre, &mut b, how);
                    tries.push(why.map_err(|e| e.in_scope(&o.vars))?);
                }
            }
        } else {
            for &method in dom.methods_for(t.name) {
                let m = &dom.methods[method];
                let mut b = Bindings::new(m.vars.len());
                if matches_all(&m.params, &t.args, &mut b, cx.fns)? {
                    for (branch, br) in m.branches.iter().enumerate() {
                        let how = FailedAt::Method { method, branch };
                        let why = conjuncts(cx, state, &br.pre, &mut b, how);
                        tries.push(why.map_err(|e| e.in_scope(&m.vars))?);
                    }
                }
            }
        }
        tasks.push(TaskFailure {
            task: t.clone(),
            tries,
        });
    }
    Ok(DeadEnd { depth, tasks })
}

fn conjuncts(
    cx: &Ctx<'_>,
    state: &State,
    pre: &Precondition,
    b: &mut Bindings,
    how: FailedAt,
) -> Result<Failure, PlanError> {
    let e = match pre {
        Precondition::Plain(e) | Precondition::First(e) | Precondition::SortBy { expr: e, .. } => e,
    };
    let items: &[Expr] = match e {
        Expr::And(items) => items,
        e => std::slice::from_ref(e),
    };
    let mut first_failing = None;
    let mut failing_alone = Vec::new();
    for k in 0..items.len() {
        if !holds(cx, state, &items[k], b)? {
            failing_alone.push(k);
        }
        if first_failing.is_none() && !holds(cx, state, &Expr::And(items[..=k].into()), b)? {
            first_failing = Some(k);
        }
    }
    Ok(Failure {
        how,
        first_failing,
        failing_alone,
        head: (0..b.len() as u32).map(|v| b.get(v).cloned()).collect(),
    })
}

fn holds(cx: &Ctx<'_>, state: &State, e: &Expr, b: &mut Bindings) -> Result<bool, PlanError> {
    let mark = b.mark();
    let mut it = make(e, cx, state, b)?;
    let found = it.next(cx, state, b)?;
    b.undo(mark);
    Ok(found)
}
