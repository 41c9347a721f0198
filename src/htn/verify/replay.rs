//! The applicability-only check: the plan's steps replayed in order from the initial state.

use super::{Follow, Instance, Miss, Missed};
use crate::htn::error::PlanError;
use crate::htn::network::{Candidate, Task};
use crate::htn::operator::{apply, cost};
use crate::htn::plan::{Plan, Step};
use crate::htn::prover::{Ctx, PreIt};
use crate::htn::search::DeadEnd;
use crate::htn::search::by_hand::dead_end;
use crate::htn::unify::{Bindings, instantiate_all, matches_all};
use crate::htn::{Planner, Problem};
use std::rc::Rc;

/// The outcome of [`Planner::replay`].
#[derive(Debug)]
pub enum Replayed {
    /// Every step executed: the plan with the costs of its instances.
    Done(Plan),
    /// Step `step` (0-based) could not be executed: why its operators failed there, and the
    /// instances that applied but were refused.
    Failed {
        step: usize,
        dead: DeadEnd,
        missed: Vec<Missed>,
    },
}

impl Planner<'_> {
    /// Replays the steps that `follow` holds (an [`super::Ordered`] follower, possibly wrapped)
    /// from the initial state of part `part`, with no decomposition: for each step, the
    /// operators of its name in domain order, each precondition satisfier in order, the first
    /// instance whose effects apply and that the follower takes. It does not search: a plan that
    /// is only executable with a later satisfier of an earlier step fails at the step that
    /// cannot be executed.
    pub fn replay(
        &self,
        problem: &Problem,
        part: usize,
        steps: &[super::Expected],
        follow: &mut dyn Follow,
    ) -> Result<Replayed, PlanError> {
        let (fns, cmps) = self.tables()?;
        let cx = Ctx::new(self.domain, &fns, &cmps);
        let dom = self.domain;
        let mut state = Self::initial_state(&problem.parts[part]);
        let mut plan = Plan::default();
        for (k, e) in steps.iter().enumerate() {
            let task = Rc::new(Task {
                name: e.name,
                args: e.args.clone(),
                primitive: true,
                immediate: false,
            });
            let mut missed = Vec::new();
            let mut done = None;
            'ops: for &oi in dom.operators_for(e.name) {
                let op = &dom.operators[oi];
                let mut b = Bindings::new(op.vars.len());
                if !matches_all(&op.params, &e.args, &mut b, cx.fns)? {
                    continue;
                }
                let mut it = PreIt::new(&op.pre, &cx, &state, &mut b)?;
                while it.next(&cx, &state, &mut b)? {
                    let mark = state.mark();
                    if !apply(op, &mut b, &cx, &mut state, self.options.forall)? {
                        state.undo(mark);
                        continue;
                    }
                    let step = Step {
                        name: op.name,
                        args: instantiate_all(&op.params, &b, cx.fns)?.into_boxed_slice(),
                        cost: cost(op, &b, &cx)?,
                    };
                    let at = Instance {
                        step: &step,
                        op,
                        b: &b,
                        fns: cx.fns,
                    };
                    match follow.take(&at)? {
                        Ok(()) => {
                            done = Some(step);
                            break 'ops;
                        }
                        Err(why) => {
                            state.undo(mark);
                            if missed.len() < 16 {
                                missed.push(Missed {
                                    task: task.clone(),
                                    miss: Miss::Instance(step, why),
                                });
                            }
                        }
                    }
                }
            }
            state.commit();
            let Some(step) = done else {
                let cand = Candidate {
                    task,
                    path: Box::new([]),
                };
                let dead = dead_end(&cx, &state, 1, &[cand])?;
                return Ok(Replayed::Failed {
                    step: k,
                    dead,
                    missed,
                });
            };
            plan.cost += step.cost;
            plan.steps.push(step);
        }
        Ok(Replayed::Done(plan))
    }
}
