//! Steering and explaining a search: `:step` (the reductions of the next tasks, take one) and
//! `:why` (the deepest dead end of the last failed `:plan`).

use super::error::{ReplError, Unexplained};
use super::session::{Done, Session, Stepping, Undo, atom_text, say};
use crate::htn::{Domain, Names, Planner, ReducedBy, Reduction, dead_end, java_double, task_text};

const MAX_CHOICES: usize = 100;

impl Session {
    pub(super) fn why(&self) -> Done {
        let w = self.world()?;
        let last = self.last.as_ref().ok_or(ReplError::NoPlanYet)?;
        let sol = &last.solution;
        let unexplained = |why| ReplError::NothingToExplain { why };
        if !sol.plans.is_empty() {
            return Err(unexplained(Unexplained::PlanFound).into());
        }
        if sol.limit.is_some() {
            return Err(unexplained(Unexplained::Stopped).into());
        }
        let Some(dead) = &sol.dead_end else {
            return Err(unexplained(Unexplained::NoDeadEnd).into());
        };
        let names = last.problem.names();
        say!(
            "no plan: the deepest dead end is at search depth {}; no next task could be reduced there:",
            dead.depth
        );
        for task in dead_end(dead, &w.ast, &w.domain, names) {
            for line in task.to_string().lines() {
                say!("  {line}");
            }
        }
        Ok(())
    }

    pub(super) fn step(&mut self, rest: &str) -> Done {
        if rest == "stop" {
            self.stepping.take().ok_or(ReplError::NotStepping)?;
            say!(
                "stopped stepping; the state keeps the effects of the steps (`:undo` reverts them)"
            );
            return Ok(());
        }
        let pick = match rest {
            "" => None,
            k => Some(k.parse::<usize>().ok().filter(|&k| k > 0).ok_or_else(|| {
                ReplError::BadArgument {
                    command: ":step",
                    given: super::input::excerpt(k).into_owned(),
                    usage: ":step, :step K (from 1) or :step stop",
                }
            })?),
        };
        let w = self.world.as_mut().ok_or(ReplError::NoDomain)?;
        if w.problem.parts.is_empty() {
            return Err(ReplError::NoProblem.into());
        }
        let planner = Planner::new(&w.domain);
        if self.stepping.is_none() {
            let net = planner
                .initial_net(&w.problem, 0)
                .map_err(|e| e.diagnostics(&w.domain, Some(&w.problem)))?;
            self.stepping = Some(Stepping {
                net,
                steps: Vec::new(),
            });
            say!("stepping through the first task list from the current state");
        }
        let s = self.stepping.as_mut().expect("stepping");
        let names = w.problem.names();
        if let Some(k) = pick {
            let mark = w.state.mark();
            let taken = planner
                .take(&mut w.state, &s.net, k - 1)
                .map_err(|e| e.diagnostics(&w.domain, Some(&w.problem)))?;
            let Some(c) = taken else {
                return Err(ReplError::NoSuchReduction { asked: k }.into());
            };
            let what = format!(
                "step {}: {}",
                s.steps.len() + 1,
                choice_text(&c, &w.domain, names)
            );
            say!("took {}", choice_text(&c, &w.domain, names));
            let old = std::mem::replace(&mut s.net, c.net);
            self.undo.push(Undo::Step {
                mark,
                net: old,
                steps: s.steps.len(),
                what,
            });
            if let ReducedBy::Operator { step, .. } = c.how {
                s.steps.push(step);
            }
        }
        if s.net.is_empty() {
            say!("the decomposition is complete; the plan:");
            for st in &s.steps {
                say!(
                    "  {}",
                    atom_text(names.symbols.name(st.name), &st.args, names)
                );
            }
            self.stepping = None;
            return Ok(());
        }
        let pending: Vec<String> = s
            .net
            .tasks()
            .iter()
            .take(8)
            .map(|t| task_text(t, names))
            .collect();
        say!(
            "tasks: {}{}",
            pending.join(" "),
            if s.net.tasks().len() > 8 { " ..." } else { "" }
        );
        let cs = planner
            .reductions(&mut w.state, &s.net, MAX_CHOICES)
            .map_err(|e| e.diagnostics(&w.domain, Some(&w.problem)))?;
        if cs.is_empty() {
            say!("dead end: no operator or method applies to the next tasks (`:undo` goes back)");
        }
        for (i, c) in cs.iter().enumerate() {
            say!("  {:>3}. {}", i + 1, choice_text(c, &w.domain, names));
        }
        Ok(())
    }
}

/// `(task) by method NAME branch LABEL` or `(task) as (!op args)`.
fn choice_text(c: &Reduction, d: &Domain, names: Names<'_>) -> String {
    let task = task_text(&c.task, names);
    match &c.how {
        ReducedBy::Operator { step, .. } => {
            let op = names.symbols.name(step.name);
            format!("{task} by operator {op} (cost {})", java_double(step.cost))
        }
        ReducedBy::Method { method, branch } => {
            let m = &d.methods[*method];
            let then: Vec<String> = c
                .net
                .tasks()
                .iter()
                .take(4)
                .map(|t| task_text(t, names))
                .collect();
            let then = if then.is_empty() {
                "nothing".into()
            } else {
                then.join(" ")
            };
            format!(
                "{task} by method {} branch {}, then {then}",
                names.symbols.name(m.name),
                m.branches[*branch].label
            )
        }
    }
}
