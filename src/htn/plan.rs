//! Plans, plan trees, and their output formats: JSHOP2's `Plan.toString()` (`tests/domains/empty_plans`), a
//! readable text form and JSON.

use super::Solution;
use super::domain::{Domain, Problem};
use super::network::{Item, Net, Task};
use super::term::{Names, Show, Sym, Term, java_double};
use std::collections::HashMap;
use std::fmt::{self, Write};
use std::rc::Rc;

/// One step of a plan: an operator instance, printed with the operator's own binding.
#[derive(Clone, Debug)]
pub struct Step {
    pub name: Sym,
    pub args: Box<[Term]>,
    pub cost: f64,
}

impl Step {
    /// The step as `(name args...)`.
    pub fn text(&self, names: Names<'_>) -> String {
        let mut out = String::new();
        step_text(self, names, &mut out);
        out
    }
}

/// How a task of the plan was accomplished, in the order the search did it (recorded during
/// the search; a found plan keeps them as a [`PlanTree`]).
#[derive(Clone, Debug)]
pub(crate) enum TreeEvent {
    Reduction {
        task: Rc<Task>,
        method: usize,
        branch: usize,
        subtasks: Vec<Item>,
    },
    Operator {
        task: Rc<Task>,
        step: usize,
    },
}

/// A plan: its steps and its cost (an f64 running sum, as JSHOP2 keeps it).
#[derive(Clone, Debug, Default)]
pub struct Plan {
    pub steps: Vec<Step>,
    pub cost: f64,
    /// The decomposition, when the planner was asked to keep it.
    pub tree: Option<PlanTree>,
}

/// The decomposition of a plan: each task of the problem's task list, the method branch that
/// reduced it (its subtasks are its children) or the plan step that did it. Nodes are kept in
/// one vector (the tree of a plan of a million steps is no deeper for the stack).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanTree {
    pub nodes: Vec<TreeNode>,
    /// The nodes of the problem's tasks, in order.
    pub roots: Vec<usize>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct TreeNode {
    pub name: Sym,
    pub args: Box<[Term]>,
    pub done_by: DoneBy,
    /// Indices into [`PlanTree::nodes`]: the subtasks, in order.
    pub children: Vec<usize>,
}

/// How a task of a plan tree was accomplished.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DoneBy {
    /// Reduced by branch `branch` of method `method` (domain order; [`Domain::branch_label`] names it).
    Method { method: usize, branch: usize },
    /// Done by plan step `step` (0-based).
    Step(usize),
    /// Not accomplished (the search stopped before it).
    Open,
}

impl PlanTree {
    /// The tree of the events the search recorded, from the task network it started from.
    pub(crate) fn build(root: &Net, events: &[TreeEvent]) -> PlanTree {
        let by_task: HashMap<*const Task, &TreeEvent> = events
            .iter()
            .map(|e| match e {
                TreeEvent::Reduction { task, .. } | TreeEvent::Operator { task, .. } => {
                    (Rc::as_ptr(task), e)
                }
            })
            .collect();
        let mut tree = PlanTree::default();
        // (task, parent node) in depth-first order.
        let mut stack: Vec<(Rc<Task>, Option<usize>)> =
            root.tasks().into_iter().rev().map(|t| (t, None)).collect();
        while let Some((t, parent)) = stack.pop() {
            let id = tree.nodes.len();
            let done_by = match by_task.get(&Rc::as_ptr(&t)) {
                Some(TreeEvent::Reduction {
                    method,
                    branch,
                    subtasks,
                    ..
                }) => {
                    let subs = Net::prepend(subtasks.clone(), Net::default()).tasks();
                    stack.extend(subs.into_iter().rev().map(|s| (s, Some(id))));
                    DoneBy::Method {
                        method: *method,
                        branch: *branch,
                    }
                }
                Some(TreeEvent::Operator { step, .. }) => DoneBy::Step(*step),
                None => DoneBy::Open,
            };
            tree.nodes.push(TreeNode {
                name: t.name,
                args: t.args.clone(),
                done_by,
                children: Vec::new(),
            });
            match parent {
                Some(p) => tree.nodes[p].children.push(id),
                None => tree.roots.push(id),
            }
        }
        tree
    }
}

fn step_text(s: &Step, names: Names<'_>, out: &mut String) {
    out.push('(');
    out.push_str(names.symbols.name(s.name));
    for a in s.args.iter() {
        let _ = write!(out, " {}", Show(a, names));
    }
    out.push(')');
}

/// The depth down to which [`Plan::tree_text`] indents (two spaces a level).
pub const TREE_INDENT_LEVELS: usize = 32;

/// The bytes of a task's arguments that a line of [`Plan::tree_text`] shows; longer arguments
/// are cut short there with `…`.
pub const TREE_ARGS_BYTES: usize = 240;

/// A writer that takes at most `left` more bytes (cut at a character boundary), then fails, so
/// that formatting a long term stops there instead of writing it all.
struct Capped<'a> {
    out: &'a mut String,
    left: usize,
}

impl fmt::Write for Capped<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        if s.len() <= self.left {
            self.out.push_str(s);
            self.left -= s.len();
            return Ok(());
        }
        let mut end = self.left;
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        self.out.push_str(&s[..end]);
        self.left = 0;
        Err(fmt::Error)
    }
}

impl Plan {
    /// Exactly JSHOP2's `Plan.toString()`.
    pub fn jshop2(&self, names: Names<'_>) -> String {
        let mut out = format!("Plan cost: {}\n\n", java_double(self.cost));
        for s in &self.steps {
            step_text(s, names, &mut out);
            out.push('\n');
        }
        out.push_str("--------------------\n");
        out
    }

    /// A step as text, `(!name arg...)`.
    pub fn step(&self, i: usize, names: Names<'_>) -> String {
        let mut out = String::new();
        step_text(&self.steps[i], names, &mut out);
        out
    }

    /// The decomposition tree as indented text (each task, the method and branch that reduced
    /// it, or the plan step that executed it), two spaces per level. Below
    /// [`TREE_INDENT_LEVELS`] levels the indentation stays put and the line starts with its depth
    /// instead (`[40] (task ...)`, the problem's tasks being depth 0), and a task's arguments
    /// show at most [`TREE_ARGS_BYTES`] bytes (cut short with `…`, and a last line says so): the
    /// text grows linearly with the tree, however deep and however its arguments grow (a
    /// 10,000-deep recursion would otherwise indent its last lines by 20,000 columns, and one
    /// that adds an item to a list at each level would write 50 million items).
    pub fn tree_text(&self, dom: &Domain, names: Names<'_>) -> Option<String> {
        let tree = self.tree.as_ref()?;
        let mut out = String::new();
        let mut stack: Vec<(usize, usize)> = tree.roots.iter().rev().map(|&n| (n, 0)).collect();
        let mut cut = 0usize;
        while let Some((n, depth)) = stack.pop() {
            let node = &tree.nodes[n];
            if depth <= TREE_INDENT_LEVELS {
                let _ = write!(out, "{:width$}(", "", width = depth * 2);
            } else {
                let width = TREE_INDENT_LEVELS * 2;
                let _ = write!(out, "{:width$}[{depth}] (", "");
            }
            out.push_str(names.symbols.name(node.name));
            let mut args = Capped {
                out: &mut out,
                left: TREE_ARGS_BYTES,
            };
            if node
                .args
                .iter()
                .any(|a| write!(args, " {}", Show(a, names)).is_err())
            {
                out.push_str(" …");
                cut += 1;
            }
            out.push(')');
            match node.done_by {
                DoneBy::Method { method, branch } => {
                    let _ = writeln!(out, "  by {}", dom.branch_label(method, branch));
                    stack.extend(node.children.iter().rev().map(|&c| (c, depth + 1)));
                }
                DoneBy::Step(step) => {
                    let _ = writeln!(out, "  = step {}", step + 1);
                }
                DoneBy::Open => out.push('\n'),
            }
        }
        if cut > 0 {
            let _ = writeln!(
                out,
                "({} with arguments longer than {TREE_ARGS_BYTES} bytes shown cut short with …)",
                crate::output::count(cut, "task")
            );
        }
        Some(out)
    }
}

/// A task as text, `(name arg...)`.
pub fn task_text(t: &Task, names: Names<'_>) -> String {
    let mut s = format!("({}", names.symbols.name(t.name));
    for a in t.args.iter() {
        let _ = write!(s, " {}", Show(a, names));
    }
    s.push(')');
    s
}

/// JSON for a term: numbers as numbers, symbols as strings, lists as arrays (a dotted tail as
/// `{"list": [...], "tail": t}`), `NIL` as `[]`, variables as `"VAR<n>"`.
pub fn term_json(t: &Term, names: Names<'_>) -> serde_json::Value {
    use serde_json::{Value, json};
    match t {
        Term::Sym(s) => Value::String(names.symbols.name(*s).to_string()),
        Term::Num(n) => json!(n),
        Term::Nil => json!([]),
        Term::List(l) => {
            let items: Vec<Value> = l.items().iter().map(|x| term_json(x, names)).collect();
            match &l.tail {
                Term::Nil => Value::Array(items),
                tail => json!({"list": items, "tail": term_json(tail, names)}),
            }
        }
        Term::Var(_) | Term::Call(_) => Value::String(Show(t, names).to_string()),
    }
}

/// A plan as JSON: `{"cost": c, "steps": [{"operator": "!name", "args": [...], "cost": c}]}`.
pub fn plan_json(p: &Plan, names: Names<'_>) -> serde_json::Value {
    serde_json::json!({
        "cost": p.cost,
        "steps": p.steps.iter().map(|s| serde_json::json!({
            "operator": names.symbols.name(s.name),
            "args": s.args.iter().map(|a| term_json(a, names)).collect::<Vec<_>>(),
            "cost": s.cost,
        })).collect::<Vec<_>>(),
    })
}

impl Solution {
    /// The plans in the readable text form of `aerie plan` and the REPL: numbered steps, costs,
    /// and the decomposition when the planner kept it.
    pub fn text(&self, domain: &Domain, problem: &Problem) -> String {
        let n = self.plans.len();
        let mut out = String::new();
        let several = problem.parts.len() > 1;
        for (i, p) in self.plans.iter().enumerate() {
            let part = self.part_of.get(i).filter(|_| several).map(|p| p + 1);
            out.push_str(&p.text(i + 1, Some(n), part, domain, problem.names()));
        }
        out
    }
}

impl Plan {
    /// The plan in the readable text form, headed `plan NUMBER of TOTAL: cost C, K steps` (or
    /// `plan NUMBER: ...` while the total is not known, as when plans are printed as they are
    /// found; `plan NUMBER (part P): ...` names the problem's part it solves, 1-based, for a
    /// problem of several parts).
    pub fn text(
        &self,
        number: usize,
        of: Option<usize>,
        part: Option<usize>,
        domain: &Domain,
        names: Names<'_>,
    ) -> String {
        let mut out = format!("plan {number}");
        if let Some(n) = of {
            let _ = write!(out, " of {n}");
        }
        if let Some(p) = part {
            let _ = write!(out, " (part {p})");
        }
        // Writing into a String cannot fail.
        let _ = writeln!(
            out,
            ": cost {}, {}",
            java_double(self.cost),
            crate::output::count(self.steps.len(), "step")
        );
        for k in 0..self.steps.len() {
            let _ = writeln!(out, "  {:>4}. {}", k + 1, self.step(k, names));
        }
        if let Some(t) = self.tree_text(domain, names) {
            out.push_str("decomposition:\n");
            for line in t.lines() {
                let _ = writeln!(out, "  {line}");
            }
        }
        out
    }
}
