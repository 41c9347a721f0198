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
) -> (String, &'a ast::Precondition, &'a [String]) {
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
                format!("operator {}", head_text(&o.head)),
                &o.precondition,
                vars,
            )
        }
        FailedAt::Method { method, branch } => {
            let m = methods.nth(method).expect("method index");
            let label = &domain.methods[method].branches[branch].label;
            let vars = &domain.methods[method].vars;
            (
                format!("method {} branch {label}", head_text(&m.head)),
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

/// One next task of a dead end: the task (indented two spaces), then why each operator or
/// method branch failed (four spaces).
pub fn task_failure(
    t: &TaskFailure,
    ast: &ast::DomainAst,
    domain: &Domain,
    names: Names<'_>,
) -> Vec<String> {
    let mut out = vec![format!("  {}", task_text(&t.task, names))];
    if t.tries.is_empty() {
        out.push(format!(
            "    no {} has a head that matches it",
            if t.task.primitive {
                "operator"
            } else {
                "method"
            }
        ));
    }
    for f in &t.tries {
        let (what, pre, vars) = element(ast, domain, f.how);
        let conj = conjuncts(pre);
        let bound: Vec<String> = vars
            .iter()
            .zip(&f.head)
            .filter_map(|(v, t)| t.as_ref().map(|t| format!("{v} = {}", Show(t, names))))
            .collect();
        let what = if bound.is_empty() {
            what
        } else {
            format!("{what} (with {})", bound.join(", "))
        };
        match f.first_failing {
            Some(k) => out.push(format!("    {what}: fails at {}", conj[k])),
            None => out.push(format!(
                "    {what}: its precondition holds (its effects or the tasks after it fail)"
            )),
        }
        for &k in f
            .failing_alone
            .iter()
            .filter(|&&k| Some(k) != f.first_failing)
        {
            out.push(format!("      also false on its own: {}", conj[k]));
        }
    }
    out
}

/// Every next task of a dead end, explained ([`task_failure`]).
pub fn dead_end(
    dead: &DeadEnd,
    ast: &ast::DomainAst,
    domain: &Domain,
    names: Names<'_>,
) -> Vec<String> {
    dead.tasks
        .iter()
        .flat_map(|t| task_failure(t, ast, domain, names))
        .collect()
}
