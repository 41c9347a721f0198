//! Explaining a dead end in words: for each next task, the operators and method branches whose
//! heads match it and the first precondition conjunct that fails (what the REPL's `:why` and
//! `aerie validate` print). Conjuncts are printed from the domain's syntax tree, as written.

use super::Domain;
use super::plan::task_text;
use super::search::by_hand::{DeadEnd, FailedAt, TaskFailure};
use super::term::{Names, Show};
use crate::syntax::{ast, print};

/// `(name args...)` of an operator's or method's head, as written.
pub fn head_text(h: &ast::Head) -> String {
    let mut s = format!("({}", h.name.name);
    for a in &h.args {
        s.push(' ');
        s.push_str(&print::term(a));
    }
    s.push(')');
    s
}

/// The operator or method branch of a failure, described, its precondition, and the names of
/// its variables by slot. `ast` is the syntax tree `domain` was lowered from.
fn element<'a>(
    ast: &'a ast::DomainAst,
    domain: &'a Domain,
    at: FailedAt,
) -> (Alternative, &'a ast::Precondition, &'a [String]) {
    let ops = ast.elements.iter().filter_map(|e| match e {
        ast::Element::Operator(o) => Some(o),
        _ => None,
    });
    let mut methods = ast.elements.iter().filter_map(|e| match e {
        ast::Element::Method(m) => Some(m),
        _ => None,
    });
    match at {
        FailedAt::Operator { op } => {
            let o = ops.into_iter().nth(op).expect("operator index");
            let vars = &domain.operators[op].vars;
            (
                Alternative::Operator {
                    head: head_text(&o.head),
                },
                &o.precondition,
                vars,
            )
        }
        FailedAt::Method { method, branch } => {
            let m = methods.nth(method).expect("method index");
            let label = &domain.methods[method].branches[branch].label;
            let vars = &domain.methods[method].vars;
            (
                Alternative::Branch {
                    method: head_text(&m.head),
                    branch: label.clone(),
                },
                &m.branches[branch].precondition,
                vars,
            )
        }
    }
}

/// The top-level conjuncts of a precondition as text (as the interpreter counts them).
fn conjuncts(p: &ast::Precondition) -> Vec<String> {
    let e = match p {
        ast::Precondition::Plain(e) => e,
        ast::Precondition::First { expr, .. } | ast::Precondition::SortBy { expr, .. } => expr,
    };
    match e {
        ast::ExprAst::And { items, .. } if items.len() > 1 => {
            items.iter().map(print::expr).collect()
        }
        ast::ExprAst::And { items, .. } if items.len() == 1 => vec![print::expr(&items[0])],
        e => vec![print::expr(e)],
    }
}

/// A next task of a dead end, and why each operator or method branch whose head matches it
/// leads nowhere (what the REPL's `:why` and `aerie validate` say). Displayed as the task, then
/// one line per attempt indented two spaces (its other false conjuncts four).
#[derive(Clone, Debug, PartialEq)]
pub struct BlockedTask {
    /// The task, `(name args...)`.
    pub task: String,
    /// Whether it is a primitive task (operators match it) or a compound one (methods do).
    pub primitive: bool,
    /// Each operator, or method branch, whose head matches the task, in domain order; none:
    /// nothing of the task's name and arity does.
    pub attempts: Vec<Attempt>,
}

/// One operator or method branch tried on a [`BlockedTask`].
#[derive(Clone, Debug, PartialEq)]
pub struct Attempt {
    pub by: Alternative,
    /// The variables the head bound, `("?x", "value")`, in the order of the element's variables.
    pub bound: Vec<(String, String)>,
    /// The first top-level conjunct of its precondition that fails once those before it hold,
    /// as written in the domain; `None`: the whole precondition holds (its effects, or the tasks
    /// after it, fail).
    pub fails_at: Option<String>,
    /// The other conjuncts that are false even on their own.
    pub also_false: Vec<String>,
}

/// The operator or method branch of an [`Attempt`], by its head as written.
#[derive(Clone, Debug, PartialEq)]
pub enum Alternative {
    Operator { head: String },
    Branch { method: String, branch: String },
}

impl std::fmt::Display for Alternative {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Alternative::Operator { head } => write!(f, "operator {head}"),
            Alternative::Branch { method, branch } => write!(f, "method {method} branch {branch}"),
        }
    }
}

impl std::fmt::Display for Attempt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.by)?;
        if !self.bound.is_empty() {
            let bound: Vec<String> = self
                .bound
                .iter()
                .map(|(v, t)| format!("{v} = {t}"))
                .collect();
            write!(f, " (with {})", bound.join(", "))?;
        }
        match &self.fails_at {
            Some(c) => write!(f, ": fails at {c}")?,
            None => write!(
                f,
                ": its precondition holds (its effects or the tasks after it fail)"
            )?,
        }
        for c in &self.also_false {
            write!(f, "\n  also false on its own: {c}")?;
        }
        Ok(())
    }
}

impl BlockedTask {
    /// The task's line, then the lines of the attempts that `shown` keeps (indented two spaces).
    pub(crate) fn write(
        &self,
        f: &mut std::fmt::Formatter<'_>,
        shown: impl Fn(&Attempt) -> bool,
    ) -> std::fmt::Result {
        f.write_str(&self.task)?;
        if self.attempts.is_empty() {
            let what = if self.primitive { "operator" } else { "method" };
            write!(f, "\n  no {what} has a head that matches it")?;
        }
        for a in self.attempts.iter().filter(|a| shown(a)) {
            for line in a.to_string().lines() {
                write!(f, "\n  {line}")?;
            }
        }
        Ok(())
    }
}

impl std::fmt::Display for BlockedTask {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.write(f, |_| true)
    }
}

/// One next task of a dead end, explained.
pub(crate) fn blocked_task(
    t: &TaskFailure,
    ast: &ast::DomainAst,
    domain: &Domain,
    names: Names<'_>,
) -> BlockedTask {
    let attempts = t
        .tries
        .iter()
        .map(|f| {
            let (by, pre, vars) = element(ast, domain, f.how);
            let conj = conjuncts(pre);
            let bound = vars
                .iter()
                .zip(&f.head)
                .filter_map(|(v, t)| Some((v.clone(), Show(t.as_ref()?, names).to_string())))
                .collect();
            Attempt {
                by,
                bound,
                fails_at: f.first_failing.map(|k| conj[k].clone()),
                also_false: f
                    .failing_alone
                    .iter()
                    .filter(|&&k| Some(k) != f.first_failing)
                    .map(|&k| conj[k].clone())
                    .collect(),
            }
        })
        .collect();
    BlockedTask {
        task: task_text(&t.task, names),
        primitive: t.task.primitive,
        attempts,
    }
}

/// Every next task of a dead end, explained ([`BlockedTask`]).
pub(crate) fn dead_end(
    dead: &DeadEnd,
    ast: &ast::DomainAst,
    domain: &Domain,
    names: Names<'_>,
) -> Vec<BlockedTask> {
    dead.tasks
        .iter()
        .map(|t| blocked_task(t, ast, domain, names))
        .collect()
}
