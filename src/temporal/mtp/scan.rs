//! What MTP reads off the clean domain: the atoms an operator reads and writes, the axioms over
//! timeline predicates, the variables in use (for a prefix of its own).

use super::declare::Timelines;
use crate::syntax::ast::*;
use std::collections::{HashMap, HashSet};

/// Atoms of an effect list that change the state (protections do not).
pub(super) fn effect_atoms(effects: &Effects) -> impl Iterator<Item = (&PredAtom, bool)> {
    let items: &[Effect] = match effects {
        Effects::List { items, .. } => items,
        _ => &[],
    };
    items.iter().flat_map(|e| {
        let (atoms, in_forall): (Vec<&Atom>, bool) = match e {
            Effect::Atom(a) => (vec![a], false),
            Effect::Protection { .. } => (vec![], false),
            Effect::Forall { atoms, .. } => (atoms.iter().collect(), true),
        };
        atoms.into_iter().filter_map(move |a| match a {
            Atom::Pred(p) => Some((p, in_forall)),
            Atom::Var(_) => None,
        })
    })
}

pub(super) fn term_vars<'a>(t: &'a TermAst, out: &mut HashSet<&'a str>) {
    match t {
        TermAst::Var(v) => {
            out.insert(&v.name);
        }
        TermAst::List { items, tail, .. } => {
            items.iter().for_each(|i| term_vars(i, out));
            if let Some(t) = tail {
                term_vars(t, out);
            }
        }
        TermAst::Call(c) => c.args.iter().for_each(|a| term_vars(a, out)),
        TermAst::Const(_) | TermAst::Num { .. } | TermAst::Nil(_) => {}
    }
}

/// Variables a precondition binds for sure-ish: everything outside `not`, `forall` and `imply`.
pub(super) fn bound_vars<'a>(e: &'a ExprAst, out: &mut HashSet<&'a str>) {
    match e {
        ExprAst::And { items, .. } | ExprAst::Or { items, .. } => {
            items.iter().for_each(|i| bound_vars(i, out))
        }
        ExprAst::Assign { var, .. } => {
            out.insert(&var.name);
        }
        ExprAst::Atom(Atom::Pred(p)) => p.args.iter().for_each(|a| term_vars(a, out)),
        ExprAst::Atom(Atom::Var(_))
        | ExprAst::Nil(_)
        | ExprAst::Not { .. }
        | ExprAst::Imply { .. }
        | ExprAst::Forall { .. }
        | ExprAst::Call(_) => {}
    }
}

pub(super) fn expr_of(p: &Precondition) -> &ExprAst {
    match p {
        Precondition::Plain(e) | Precondition::First { expr: e, .. } => e,
        Precondition::SortBy { expr, .. } => expr,
    }
}

/// Positive atoms of the top-level conjunction (`reads`), and every other atom (`hidden`).
pub(super) fn precondition_atoms<'a>(
    e: &'a ExprAst,
    top: bool,
    reads: &mut Vec<&'a PredAtom>,
    hidden: &mut Vec<&'a PredAtom>,
) {
    match e {
        ExprAst::And { items, .. } => items
            .iter()
            .for_each(|i| precondition_atoms(i, top, reads, hidden)),
        ExprAst::Or { items, .. } => items
            .iter()
            .for_each(|i| precondition_atoms(i, false, reads, hidden)),
        ExprAst::Not { expr, .. } => precondition_atoms(expr, false, reads, hidden),
        ExprAst::Imply {
            premise,
            consequence,
            ..
        }
        | ExprAst::Forall {
            premise,
            consequence,
            ..
        } => {
            precondition_atoms(premise, false, reads, hidden);
            precondition_atoms(consequence, false, reads, hidden);
        }
        ExprAst::Atom(Atom::Pred(p)) if top => reads.push(p),
        ExprAst::Atom(Atom::Pred(p)) => hidden.push(p),
        ExprAst::Atom(Atom::Var(_))
        | ExprAst::Nil(_)
        | ExprAst::Assign { .. }
        | ExprAst::Call(_) => {}
    }
}

/// Axiom predicates whose bodies (transitively) mention a timeline predicate.
pub(super) fn timeline_axioms(domain: &DomainAst, timelines: &Timelines) -> HashSet<String> {
    let mut deps: HashMap<&str, Vec<&str>> = HashMap::new();
    for e in &domain.elements {
        let Element::Axiom(ax) = e else { continue };
        let Atom::Pred(head) = &ax.head else { continue };
        for b in &ax.branches {
            let (mut r, mut h) = (vec![], vec![]);
            precondition_atoms(expr_of(&b.precondition), true, &mut r, &mut h);
            let entry = deps.entry(head.pred.name.as_str()).or_default();
            entry.extend(r.iter().chain(&h).map(|a| a.pred.name.as_str()));
        }
    }
    let mut found: HashSet<String> = HashSet::new();
    loop {
        let before = found.len();
        for (head, body) in &deps {
            if !found.contains(*head)
                && body
                    .iter()
                    .any(|p| timelines.keys.contains_key(*p) || found.contains(*p))
            {
                found.insert(head.to_string());
            }
        }
        if found.len() == before {
            return found;
        }
    }
}

/// One timeline an operator touches: the predicate and the key terms (as written in the operator).
#[derive(Clone)]
pub(super) struct Touch<'a> {
    pub(super) pred: &'a str,
    pub(super) key: &'a [TermAst],
}

impl PartialEq for Touch<'_> {
    /// The same predicate and the same key terms, wherever in the operator they are written.
    fn eq(&self, other: &Self) -> bool {
        self.pred == other.pred
            && self.key.len() == other.key.len()
            && self
                .key
                .iter()
                .zip(other.key)
                .all(|(a, b)| a.to_string() == b.to_string())
    }
}

/// A variable prefix used nowhere in the domain: no variable name starts with it.
pub(super) fn fresh_prefix(domain: &DomainAst) -> String {
    let vars = variable_names(domain);
    (0..)
        .map(|i| {
            if i == 0 {
                "?mtp-".to_string()
            } else {
                format!("?mtp{i}-")
            }
        })
        .find(|p| !vars.iter().any(|v| v.starts_with(p.as_str())))
        .expect("some prefix is free")
}

/// The name of every variable the domain writes, in any role (the variable lists of `forall`
/// included, which nothing reads).
pub(super) fn variable_names(domain: &DomainAst) -> HashSet<&str> {
    let mut names = crate::syntax::check::walk::Mentions::default();
    let mut listed = Vec::new();
    for e in &domain.elements {
        names.element(e);
        match e {
            Element::Operator(op) => {
                forall_vars(expr_of(&op.precondition), &mut listed);
                for effects in [&op.delete, &op.add] {
                    let Effects::List { items, .. } = effects else {
                        continue;
                    };
                    for item in items {
                        if let Effect::Forall {
                            vars, condition, ..
                        } = item
                        {
                            listed.extend(vars);
                            forall_vars(condition, &mut listed);
                        }
                    }
                }
            }
            Element::Method(m) => {
                for b in &m.branches {
                    forall_vars(expr_of(&b.precondition), &mut listed);
                }
            }
            Element::Axiom(ax) => {
                for b in &ax.branches {
                    forall_vars(expr_of(&b.precondition), &mut listed);
                }
            }
        }
    }
    names
        .vars
        .iter()
        .copied()
        .chain(listed)
        .map(|v| v.name.as_str())
        .collect()
}

/// The variable lists of the `forall`s in an expression.
pub(super) fn forall_vars<'a>(e: &'a ExprAst, out: &mut Vec<&'a Var>) {
    match e {
        ExprAst::And { items, .. } | ExprAst::Or { items, .. } => {
            items.iter().for_each(|e| forall_vars(e, out));
        }
        ExprAst::Not { expr, .. } => forall_vars(expr, out),
        ExprAst::Imply {
            premise,
            consequence,
            ..
        } => {
            forall_vars(premise, out);
            forall_vars(consequence, out);
        }
        ExprAst::Forall {
            vars,
            premise,
            consequence,
            ..
        } => {
            out.extend(vars);
            forall_vars(premise, out);
            forall_vars(consequence, out);
        }
        ExprAst::Nil(_) | ExprAst::Assign { .. } | ExprAst::Call(_) | ExprAst::Atom(_) => {}
    }
}
