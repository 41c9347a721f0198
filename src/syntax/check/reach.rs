//! Predicates a precondition reads that nothing can make true: no initial state, no add list
//! (plain or `forall`) and no axiom head holds them, so every precondition that needs one fails.
//! The typical cause is a misspelling (`robot_at` for `robot-at`), which JSHOP2 accepts silently
//! and which shows only as "no plan": a warning with "did you mean". A predicate with no likely
//! original is more often an input these problems do not give (an optional fact that selects a
//! method branch): a note.

use super::closest;
use super::walk::Mentions;
use crate::syntax::ast::*;
use crate::syntax::diagnostic::{Diagnostic, Severity};
use std::collections::HashSet;

/// Warns about every predicate read in a precondition (of an operator, method or axiom, or the
/// condition of a `forall` effect) that nothing asserts. `problems` are the problems checked
/// with the domain: with some, their initial states are all the facts there are; with none, a
/// predicate only an initial state holds is reported only when it looks like a misspelling of
/// one that an effect or axiom asserts.
pub fn unreachable_predicates(d: &DomainAst, problems: &[&ProblemAst], out: &mut Vec<Diagnostic>) {
    let Some(asserted) = asserted(d) else {
        // A variable add list or atom can assert anything.
        return;
    };
    let facts: HashSet<&str> = problems
        .iter()
        .flat_map(|p| p.pairs.iter().flat_map(|pair| &pair.state))
        .filter_map(|a| match a {
            Atom::Pred(a) => Some(a.pred.name.as_str()),
            Atom::Var(_) => None,
        })
        .collect();
    let mut reads = Mentions::default();
    for e in &d.elements {
        match e {
            Element::Operator(op) => {
                reads.precondition(&op.precondition);
                for list in [&op.delete, &op.add] {
                    if let Effects::List { items, .. } = list {
                        for item in items {
                            if let Effect::Forall { condition, .. } = item {
                                reads.expr(condition);
                            }
                        }
                    }
                }
            }
            Element::Method(m) => m
                .branches
                .iter()
                .for_each(|b| reads.precondition(&b.precondition)),
            Element::Axiom(a) => a
                .branches
                .iter()
                .for_each(|b| reads.precondition(&b.precondition)),
        }
    }
    let known: Vec<&str> = {
        let mut seen = HashSet::new();
        let all = asserted.iter().copied().chain(facts.iter().copied());
        let all = all.chain(reads.preds.iter().map(|n| n.name.as_str()));
        all.filter(|n| seen.insert(*n)).collect()
    };
    let mut reported = HashSet::new();
    for read in &reads.preds {
        let name = read.name.as_str();
        if asserted.contains(name) || facts.contains(name) || !reported.insert(name) {
            continue;
        }
        let others = known.iter().copied().filter(|k| *k != name);
        let like = if problems.is_empty() {
            // Without the problems, only a likely misspelling of an asserted predicate.
            match typo_of(name, asserted.iter().copied().filter(|k| *k != name)) {
                Some(s) => s,
                None => continue,
            }
        } else {
            typo_of(name, others).unwrap_or("")
        };
        let places = reads.preds.iter().filter(|p| p.name == read.name).count();
        let mut diag = if problems.is_empty() {
            Diagnostic::warning(
                "aerie::check::unreachable_predicate",
                format!(
                    "no effect or axiom makes `{name}` true, and it looks like a misspelling \
                     of `{like}`"
                ),
            )
            .with_label(read.span, "read here")
            .with_help(format!(
                "did you mean `{like}`? (only an initial state could hold `{name}` facts: give \
                 the problem files too to check them)"
            ))
        } else {
            let problems = crate::output::count(problems.len(), "problem");
            let message = format!(
                "nothing makes `{name}` true: no initial state (of the {problems} checked), \
                 effect or axiom asserts it"
            );
            // Without a likely misspelling, an input some problems give and these do not
            // (an optional `priority` fact, say): a note, not a warning.
            let severity = if like.is_empty() {
                Severity::Advice
            } else {
                Severity::Warning
            };
            Diagnostic::new("aerie::check::unreachable_predicate", severity, message)
                .with_label(read.span, "read here, never true")
        };
        if places > 1 {
            diag.labels[0].message = format!(
                "read here and in {}",
                crate::output::count(places - 1, "more place")
            );
        }
        if !problems.is_empty() {
            let help = if like.is_empty() {
                format!("every precondition that needs a `{name}` fact fails")
            } else {
                format!(
                    "did you mean `{like}`? every precondition that needs a `{name}` fact fails"
                )
            };
            diag = diag.with_help(help);
        }
        out.push(diag);
    }
}

/// The candidate `name` is likely a misspelling of; none for names under four characters,
/// which are one or two edits from too many others (`a`, `at`, `on`, `in`).
fn typo_of<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    if name.chars().count() < 4 {
        return None;
    }
    closest(name, candidates)
}

/// The predicates an add list (plain or `forall`) or an axiom head asserts; `None` when a
/// variable add list or a variable atom in one could assert anything.
fn asserted(d: &DomainAst) -> Option<HashSet<&str>> {
    let mut out = HashSet::new();
    for e in &d.elements {
        match e {
            Element::Operator(op) => match &op.add {
                Effects::Var(_) => return None,
                Effects::Nil(_) => {}
                Effects::List { items, .. } => {
                    for item in items {
                        let atoms = match item {
                            Effect::Atom(a) => std::slice::from_ref(a),
                            // A protection protects; it asserts nothing.
                            Effect::Protection { .. } => &[],
                            Effect::Forall { atoms, .. } => atoms.as_slice(),
                        };
                        for a in atoms {
                            match a {
                                Atom::Pred(p) => out.insert(p.pred.name.as_str()),
                                Atom::Var(_) => return None,
                            };
                        }
                    }
                }
            },
            Element::Axiom(a) => {
                if let Atom::Pred(p) = &a.head {
                    out.insert(p.pred.name.as_str());
                }
            }
            Element::Method(_) => {}
        }
    }
    Some(out)
}
