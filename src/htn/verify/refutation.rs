//! A refutation in words: the first step no decomposition gives, and why, or the tasks left
//! undone when the plan ends too early.

use super::{Miss, Missed, Refutation, Reject};
use crate::htn::Domain;
use crate::htn::explain::task_failure;
use crate::htn::network::{Net, Task};
use crate::htn::plan::{Step, TreeEvent, task_text};
use crate::htn::search::follow::Stop;
use crate::htn::term::{Names, Show};
use crate::syntax::ast;
use std::collections::HashMap;
use std::rc::Rc;

fn step_text(s: &Step, names: Names<'_>) -> String {
    let mut out = format!("({}", names.symbols.name(s.name));
    for a in s.args.iter() {
        out.push_str(&format!(" {}", Show(a, names)));
    }
    out.push(')');
    out
}

/// `(task), a subtask of (parent) by method M branch B, ...` up to the problem's task list.
fn ancestry(events: &[TreeEvent], task: &Rc<Task>, domain: &Domain, names: Names<'_>) -> String {
    let mut parent: HashMap<*const Task, (&Rc<Task>, usize, usize)> = HashMap::new();
    for e in events {
        if let TreeEvent::Reduction {
            task,
            method,
            branch,
            subtasks,
        } = e
        {
            for t in Net::prepend(subtasks.clone(), Net::default()).tasks() {
                parent.insert(Rc::as_ptr(&t), (task, *method, *branch));
            }
        }
    }
    let mut out = task_text(task, names);
    let mut cur = Rc::as_ptr(task);
    while let Some((p, m, b)) = parent.get(&cur) {
        let label = &domain.methods[*m].branches[*b].label;
        out.push_str(&format!(", in {} (branch {label})", task_text(p, names)));
        cur = Rc::as_ptr(p);
    }
    out
}

fn misses_of<'a>(missed: &'a [Missed], task: &Rc<Task>) -> impl Iterator<Item = &'a Miss> {
    let task = Rc::as_ptr(task);
    missed
        .iter()
        .filter(move |m| Rc::as_ptr(&m.task) == task)
        .map(|m| &m.miss)
}

impl Refutation {
    /// The refutation in words: a sentence, then indented details. `step` describes step `k`
    /// (0-based) of the plan, such as `step 5 (plan.txt:7): (!drive t1 a b)`.
    pub fn lines(
        &self,
        ast: &ast::DomainAst,
        domain: &Domain,
        names: Names<'_>,
        step: &dyn Fn(usize) -> String,
    ) -> Vec<String> {
        let Some(f) = &self.furthest else {
            return vec![format!("no decomposition gives {}", step(0))];
        };
        let k = f.steps;
        let left = f.net.tasks();
        if k == self.steps && !left.is_empty() {
            let ends = if k == 0 {
                "the plan has no steps, but the problem has tasks".to_string()
            } else {
                format!("the plan ends after step {k} with tasks left undone")
            };
            let mut out = vec![format!(
                "{ends}; the first task left undone: {}",
                ancestry(&f.events, &left[0], domain, names)
            )];
            if left.len() > 1 {
                let more: Vec<String> = left[1..]
                    .iter()
                    .take(4)
                    .map(|t| task_text(t, names))
                    .collect();
                let etc = if left.len() > 5 { " ..." } else { "" };
                out.push(format!("  then: {}{etc}", more.join(" ")));
            }
            return out;
        }
        match &f.stop {
            Stop::Complete => vec![format!(
                "the decomposition is complete after step {k}, but the plan goes on with {}",
                step(k)
            )],
            Stop::TooLong { needs, left } => vec![format!(
                "no decomposition gives {}: after step {k} the tasks left need at least {needs} more steps, the plan has {left}",
                step(k)
            )],
            Stop::DeadEnd { dead, missed } => {
                let mut out = vec![
                    format!("no decomposition gives {}", step(k)),
                    if k == 0 {
                        "  the first tasks of the problem, and why none leads there:".to_string()
                    } else {
                        format!(
                            "  where a decomposition got furthest (steps 1 to {k}), the next tasks and why none leads on:"
                        )
                    },
                ];
                for t in &dead.tasks {
                    let mut lines = task_failure(t, ast, domain, names);
                    let misses: Vec<&Miss> = misses_of(missed, &t.task).collect();
                    if !misses.is_empty() {
                        lines.retain(|l| !l.ends_with("(its effects or the tasks after it fail)"));
                    }
                    for m in misses {
                        lines.push(match m {
                            Miss::NotNext => "    it is not the plan's next step".to_string(),
                            Miss::Instance(s, Reject::Differs) => {
                                format!("    it gives {}, not the plan's step", step_text(s, names))
                            }
                            Miss::Instance(s, Reject::PlanEnded) => {
                                format!(
                                    "    it gives {}, after the plan's end",
                                    step_text(s, names)
                                )
                            }
                            Miss::Instance(s, Reject::Other(why)) => {
                                // a reason of several lines goes on under its first
                                let why = why.replace('\n', "\n        ");
                                format!("    it gives {}: {why}", step_text(s, names))
                            }
                        });
                    }
                    out.extend(lines.into_iter().map(|l| format!("  {l}")));
                }
                if let Some(t) = dead.tasks.first() {
                    out.push(format!(
                        "  (the first of them: {})",
                        ancestry(&f.events, &t.task, domain, names)
                    ));
                }
                out
            }
        }
    }
}
