//! One step of the search: the next child of a frame (the next operator instance applied or
//! the next satisfier of a method branch reduced, in JSHOP2's order), or none when the frame is
//! exhausted.

use super::frame::{Alt, Child, Frame, MethodTry, OpTry, Search};
use super::{Tried, follow};
use crate::htn::domain::Operator;
use crate::htn::error::{PlanError, PlanErrorKind};
use crate::htn::network::{Net, build};
use crate::htn::operator::{apply, cost, step_args};
use crate::htn::plan::{Step, TreeEvent};
use crate::htn::prover::PreIt;
use crate::htn::term::Term;
use crate::htn::unify::matches_all;
use crate::htn::verify::{Instance, Miss, Missed};

/// A step cost the search cannot sum: one that makes the plan's cost NaN, or a negative one
/// under branch and bound (which prunes on the cost so far, so a later negative step could
/// make a pruned prefix the cheapest plan).
fn bad_cost(op: &Operator, step: &Step, before: f64) -> PlanError {
    let mut atom = vec![Term::Sym(step.name)];
    atom.extend(step.args.iter().cloned());
    let step_atom = Term::list(atom, Term::Nil);
    let cost = step.cost;
    let kind = if cost.is_nan() {
        PlanErrorKind::CostIsNaN { step: step_atom }
    } else if cost < 0.0 && !(before + cost).is_nan() {
        PlanErrorKind::NegativeCost {
            step: step_atom,
            cost,
        }
    } else {
        PlanErrorKind::CostSumIsNaN {
            step: step_atom,
            cost,
            before,
        }
    };
    PlanError::new(kind).in_scope(&op.vars).at(op.span)
}

impl<'d> Search<'_, 'd> {
    /// The next child of `f`: its network and candidates (empty: a plan is complete).
    pub(super) fn advance(&mut self, f: &mut Frame<'d>) -> Result<Option<Child>, PlanError> {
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
                            after: f.net.replace(&cand.path, &[]),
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
                        let mut b = cx.bindings.take(op.vars.len());
                        if !matches_all(&op.params, &task.args, &mut b, cx.fns)? {
                            cx.bindings.give(b);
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
                        if let Some(done) = cur.take() {
                            cx.bindings.give(done.b);
                        }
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
                    let by_cost = matches!(self.opts.minimise, super::Minimise::Cost);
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
                    if let super::Minimise::Latest(m) = &self.opts.minimise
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
                        let mut b = cx.bindings.take(m.vars.len());
                        if !matches_all(&m.params, &cand.task.args, &mut b, cx.fns)? {
                            cx.bindings.give(b);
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
                            if let Some(done) = cur.take() {
                                cx.bindings.give(done.b);
                            }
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
                    let child = f.net.replace(&cand.path, &items);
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
