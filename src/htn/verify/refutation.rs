//! A refutation explained ([`Disproof`]): the first step no decomposition gives, and why, or
//! the tasks left undone when the plan ends too early.

use super::{Miss, Missed, Refutation, Reject};
use crate::htn::Domain;
use crate::htn::explain::{BlockedTask, blocked_task};
use crate::htn::network::{Net, Task};
use crate::htn::plan::{TreeEvent, task_text};
use crate::htn::search::follow::Stop;
use crate::htn::term::Names;
use crate::syntax::ast;
use std::collections::HashMap;
use std::fmt;
use std::rc::Rc;

/// Why no decomposition gives a plan ([`Refutation::explain`]), in the texts of its tasks and
/// steps. Steps are counted from 1 (`steps`: how many of the plan's steps some decomposition
/// gave, in order); [`Disproof::describe`] words it with the caller's name for a step.
#[derive(Clone, Debug, PartialEq)]
pub enum Disproof {
    /// The plan ends after `steps` steps (none: an empty plan) with tasks left undone: the first
    /// of them and where it comes from, then up to four more (`more`: and others).
    TasksLeft {
        steps: usize,
        first: TaskOrigin,
        then: Vec<String>,
        more: bool,
    },
    /// A decomposition is complete after `steps` steps, but the plan goes on.
    PlanGoesOn { steps: usize },
    /// After `steps` steps the tasks left need at least `needs` more steps; the plan has `left`.
    TooLong {
        steps: usize,
        needs: usize,
        left: usize,
    },
    /// Where a decomposition got furthest (after `steps` steps), no next task leads on: each of
    /// them and why, and where the first comes from.
    DeadEnd {
        steps: usize,
        tasks: Vec<DeadTask>,
        first: Option<TaskOrigin>,
    },
}

/// A task and the tasks it is a subtask of: `(task), in (parent) (branch L), ...` up to the
/// problem's task list.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskOrigin {
    pub task: String,
    /// Each ancestor, the nearest first: its task and the label of the method branch that made
    /// the subtask.
    pub within: Vec<(String, String)>,
}

/// A next task of a [`Disproof::DeadEnd`]: why its operators or methods fail there, and what
/// it gave instead of the plan's next step. Its attempts whose preconditions hold are left out
/// of the text when it gave something (the deviations say what).
#[derive(Clone, Debug, PartialEq)]
pub struct DeadTask {
    pub task: BlockedTask,
    pub deviations: Vec<Deviation>,
}

/// What a next task did instead of giving the plan's next step.
#[derive(Clone, Debug, PartialEq)]
pub enum Deviation {
    /// It cannot be the plan's next step (pruned before its preconditions).
    NotNext,
    /// It gives the instance `step`, which the plan's follower refused.
    Gives { step: String, refused: Reject },
}

impl fmt::Display for TaskOrigin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.task)?;
        for (parent, branch) in &self.within {
            write!(f, ", in {parent} (branch {branch})")?;
        }
        Ok(())
    }
}

impl fmt::Display for Deviation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Deviation::NotNext => f.write_str("it is not the plan's next step"),
            Deviation::Gives {
                step,
                refused: Reject::Differs,
            } => write!(f, "it gives {step}, not the plan's step"),
            Deviation::Gives {
                step,
                refused: Reject::PlanEnded,
            } => write!(f, "it gives {step}, after the plan's end"),
            Deviation::Gives {
                step,
                refused: Reject::Follower(why),
            } => write!(f, "it gives {step}: {why}"),
        }
    }
}

/// Writes `text`, its first line after `first`, the others after `rest`.
pub(crate) fn indented(
    f: &mut fmt::Formatter<'_>,
    first: &str,
    rest: &str,
    text: &str,
) -> fmt::Result {
    for (i, line) in text.lines().enumerate() {
        let by = if i == 0 { first } else { rest };
        write!(f, "{by}{line}")?;
    }
    Ok(())
}

/// The task's lines, then each deviation (two spaces in, its further lines four).
impl fmt::Display for DeadTask {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let gave = !self.deviations.is_empty();
        self.task.write(f, |a| !gave || a.fails_at.is_some())?;
        for d in &self.deviations {
            indented(f, "\n  ", "\n    ", &d.to_string())?;
        }
        Ok(())
    }
}

impl Disproof {
    /// The disproof in words: a sentence, then indented lines. `step` names step `k` (0-based)
    /// of the plan, such as `step 5`.
    pub fn describe(&self, step: &dyn Fn(usize) -> String) -> String {
        match self {
            Disproof::TasksLeft {
                steps,
                first,
                then,
                more,
            } => {
                let ends = if *steps == 0 {
                    "the plan has no steps, but the problem has tasks".to_string()
                } else {
                    format!("the plan ends after step {steps} with tasks left undone")
                };
                let mut out = format!("{ends}; the first task left undone: {first}");
                if !then.is_empty() {
                    let etc = if *more { " ..." } else { "" };
                    out.push_str(&format!("\n  then: {}{etc}", then.join(" ")));
                }
                out
            }
            Disproof::PlanGoesOn { steps } => format!(
                "the decomposition is complete after step {steps}, but the plan goes on with {}",
                step(*steps)
            ),
            Disproof::TooLong { steps, needs, left } => format!(
                "no decomposition gives {}: after step {steps} the tasks left need at least {needs} more steps, the plan has {left}",
                step(*steps)
            ),
            Disproof::DeadEnd {
                steps,
                tasks,
                first,
            } => {
                let mut out = format!("no decomposition gives {}\n", step(*steps));
                out.push_str(&if *steps == 0 {
                    "  the first tasks of the problem, and why none leads there:".to_string()
                } else {
                    format!(
                        "  where a decomposition got furthest (steps 1 to {steps}), the next tasks and why none leads on:"
                    )
                });
                for t in tasks {
                    for line in t.to_string().lines() {
                        out.push_str(&format!("\n    {line}"));
                    }
                }
                if let Some(first) = first {
                    out.push_str(&format!("\n  (the first of them: {first})"));
                }
                out
            }
        }
    }
}

/// With the plan's steps named `step N`.
impl fmt::Display for Disproof {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(&|k| format!("step {}", k + 1)))
    }
}

/// Where `task` comes from, up to the problem's task list.
fn ancestry(
    events: &[TreeEvent],
    task: &Rc<Task>,
    domain: &Domain,
    names: Names<'_>,
) -> TaskOrigin {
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
    let mut within = Vec::new();
    let mut cur = Rc::as_ptr(task);
    while let Some((p, m, b)) = parent.get(&cur) {
        let label = &domain.methods[*m].branches[*b].label;
        within.push((task_text(p, names), label.clone()));
        cur = Rc::as_ptr(p);
    }
    TaskOrigin {
        task: task_text(task, names),
        within,
    }
}

fn deviations(missed: &[Missed], task: &Rc<Task>, names: Names<'_>) -> Vec<Deviation> {
    let task = Rc::as_ptr(task);
    missed
        .iter()
        .filter(|m| Rc::as_ptr(&m.task) == task)
        .map(|m| match &m.miss {
            Miss::NotNext => Deviation::NotNext,
            Miss::Instance(s, why) => Deviation::Gives {
                step: s.text(names),
                refused: why.clone(),
            },
        })
        .collect()
}

impl Refutation {
    /// The refutation explained; `ast` is the syntax tree `domain` was lowered from.
    pub fn explain(&self, ast: &ast::DomainAst, domain: &Domain, names: Names<'_>) -> Disproof {
        let f = &self.furthest;
        let steps = f.steps;
        let left = f.net.tasks();
        if steps == self.steps && !left.is_empty() {
            return Disproof::TasksLeft {
                steps,
                first: ancestry(&f.events, &left[0], domain, names),
                then: left[1..]
                    .iter()
                    .take(4)
                    .map(|t| task_text(t, names))
                    .collect(),
                more: left.len() > 5,
            };
        }
        match &f.stop {
            Stop::Complete => Disproof::PlanGoesOn { steps },
            Stop::TooLong { needs, left } => Disproof::TooLong {
                steps,
                needs: *needs,
                left: *left,
            },
            Stop::DeadEnd { dead, missed } => Disproof::DeadEnd {
                steps,
                tasks: dead
                    .tasks
                    .iter()
                    .map(|t| DeadTask {
                        task: blocked_task(t, ast, domain, names),
                        deviations: deviations(missed, &t.task, names),
                    })
                    .collect(),
                first: dead
                    .tasks
                    .first()
                    .map(|t| ancestry(&f.events, &t.task, domain, names)),
            },
        }
    }
}
