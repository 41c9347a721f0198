//! Calls: `(call f)` without arguments (JSHOP2's compiler crashes), and user functions and
//! comparators that the planning program does not register (planning would stop on them).

use super::walk::Mentions;
use crate::syntax::ast::*;
use crate::syntax::diagnostic::Diagnostic;
use std::collections::HashSet;

/// The user functions and comparators a planning program registers (`Planner::register_function`,
/// `Planner::register_comparator`); `aerie plan` registers none.
#[derive(Clone, Debug, Default)]
pub struct Registered {
    pub functions: Vec<String>,
    pub comparators: Vec<String>,
}

pub fn calls_without_arguments(calls: &[&Call], out: &mut Vec<Diagnostic>) {
    for c in calls.iter().filter(|c| c.args.is_empty()) {
        out.push(
            Diagnostic::error(
                "aerie::check::call_without_arguments",
                "a call needs at least one argument",
            )
            .with_label(c.span, "no arguments")
            .with_help("JSHOP2 crashes on `(call f)`; pass an argument"),
        );
    }
}

/// Warns once per name about user functions in `calls` and user comparators in `sorts` that are
/// not registered; `reported` carries the names already reported across calls.
pub fn unregistered<'a>(
    calls: &[&'a Call],
    sorts: &[&'a FunName],
    registered: &Registered,
    reported: &mut HashSet<&'a str>,
    out: &mut Vec<Diagnostic>,
) {
    let users = calls.iter().map(|c| (&c.fun, true));
    let users = users.chain(sorts.iter().map(|f| (*f, false)));
    for (fun, is_function) in users {
        let FunName::User { name, span } = fun else {
            continue;
        };
        let known = if is_function {
            &registered.functions
        } else {
            &registered.comparators
        };
        if known.iter().any(|k| k == name) || !reported.insert(name.as_str()) {
            continue;
        }
        let (what, builtins, how) = if is_function {
            (
                "function",
                "+ - * / ^ < <= > >= = != member",
                "Planner::register_function",
            )
        } else {
            ("comparator", "< and >", "Planner::register_comparator")
        };
        out.push(
            Diagnostic::warning(
                "aerie::check::unregistered_function",
                format!("`{name}` is neither a built-in {what} nor a registered one"),
            )
            .with_label(*span, "planning stops here: nothing to call")
            .with_help(format!(
                "the built-in {what}s are {builtins}; a Rust program registers its own with \
                 `{how}` (see examples/jshop2_functions.rs); `aerie plan` registers none"
            )),
        );
    }
}

/// The comparators of every `:sort-by` in a domain element.
pub fn comparators(e: &Element) -> Vec<&FunName> {
    let pres: Vec<&Precondition> = match e {
        Element::Operator(op) => vec![&op.precondition],
        Element::Method(m) => m.branches.iter().map(|b| &b.precondition).collect(),
        Element::Axiom(a) => a.branches.iter().map(|b| &b.precondition).collect(),
    };
    pres.into_iter()
        .filter_map(|p| match p {
            Precondition::SortBy { cmp: Some(f), .. } => Some(f),
            _ => None,
        })
        .collect()
}

/// Every call in a problem (in its initial states and task lists).
pub fn problem_calls(p: &ProblemAst) -> Vec<&Call> {
    let mut names = Mentions::default();
    for pair in &p.pairs {
        pair.state.iter().for_each(|a| names.atom(a));
        names.task_list(&pair.tasks);
    }
    names.calls
}
