//! Semantic checks after parsing: mistakes JSHOP2 accepts silently (or only fails on at run time),
//! reported with spans.
//!
//! Errors: a problem task that no operator or method defines, or whose argument count matches
//! none of them (JSHOP2 crashes on both), a non-ground atom in an initial state, `(call f)`
//! without arguments (JSHOP2's compiler crashes).
//! Warnings: the same two task checks inside a domain (legal, but that branch can never
//! succeed), a problem fact whose predicate the domain never mentions and that looks like a
//! misspelling (JSHOP2 drops it), a predicate read that nothing makes true, a user function or
//! comparator that is not registered, `:unordered` where JSHOP2 ignores it, a domain or problem
//! name JSHOP2 cannot compile, a variable in a delete or add list that nothing binds, duplicate
//! branch labels, a `forall` effect that deletes the atoms it iterates over, a problem naming
//! another domain.
//! Notes: the facts of predicates the domain never mentions that look deliberate (type facts of
//! a translated PDDL problem), counted in one note per problem.

mod calls;
mod jshop2;
mod reach;
pub(crate) mod walk;

use super::ast::*;
use super::diagnostic::{Diagnostic, Severity};
use super::source::Source;
use std::collections::{HashMap, HashSet};
use std::sync::Arc;
use walk::Mentions;

pub use calls::Registered;
pub use jshop2::{is_java_class_name, java_name_like};

/// What a domain is checked with: the problems read with it (their initial states are facts
/// a precondition may read) and the user functions the planning program registers.
#[derive(Clone, Copy, Default)]
pub struct DomainContext<'a> {
    pub problems: &'a [&'a ProblemAst],
    pub registered: Option<&'a Registered>,
}

/// A problem's domain, with the source its spans point into (for labels in the domain file).
#[derive(Clone, Copy)]
pub struct ProblemDomain<'a> {
    pub domain: &'a DomainAst,
    pub source: &'a Arc<Source>,
    pub registered: Option<&'a Registered>,
}

/// The operators and methods of a domain, by task name: the arity and head of each.
struct Definitions<'a> {
    by_name: HashMap<&'a str, Vec<&'a Head>>,
}

impl<'a> Definitions<'a> {
    fn of(d: &'a DomainAst) -> Self {
        let mut by_name: HashMap<&str, Vec<&Head>> = HashMap::new();
        for e in &d.elements {
            let head = match e {
                Element::Operator(op) => &op.head,
                Element::Method(m) => &m.head,
                Element::Axiom(_) => continue,
            };
            by_name
                .entry(head.name.name.as_str())
                .or_default()
                .push(head);
        }
        Definitions { by_name }
    }

    /// An undefined task or an arity mismatch, if any, with severity `severity`.
    /// `heads_in` is the domain's source when the task is in another file (a problem's).
    fn check_task(
        &self,
        t: &TaskAtom,
        severity: Severity,
        heads_in: Option<&Arc<Source>>,
    ) -> Option<Diagnostic> {
        let name = t.name.name.as_str();
        let kind = if t.is_primitive() {
            "operator"
        } else {
            "method"
        };
        let Some(heads) = self.by_name.get(name) else {
            let candidates = self
                .by_name
                .keys()
                .filter(|n| n.starts_with('!') == t.is_primitive());
            let mut d = Diagnostic::new(
                "aerie::check::undefined_task",
                severity,
                format!("no {kind} is defined for the task `{name}`"),
            )
            .with_label(t.name.span, "this task can never be done");
            if let Some(s) = closest(name, candidates.copied()) {
                d = d.with_help(format!("did you mean `{s}`?"));
            }
            return Some(d);
        };
        if heads.iter().any(|h| h.args.len() == t.args.len()) {
            return None;
        }
        let mut arities: Vec<usize> = heads.iter().map(|h| h.args.len()).collect();
        arities.sort_unstable();
        arities.dedup();
        let arities: Vec<String> = arities.iter().map(usize::to_string).collect();
        let mut d = Diagnostic::new(
            "aerie::check::arity_mismatch",
            severity,
            format!(
                "the task `{name}` has {}, but every {kind} for it takes {}",
                crate::output::count(t.args.len(), "argument"),
                arities.join(" or ")
            ),
        )
        .with_label(t.span, crate::output::count(t.args.len(), "argument"));
        for h in heads.iter().take(3) {
            let text = format!("takes {}", h.args.len());
            d = match heads_in {
                Some(src) => d.with_label_in(src, h.span, text),
                None => d.with_label(h.span, text),
            };
        }
        Some(d)
    }
}

/// Checks a domain, with the problems read with it and the functions registered, if known.
pub fn check_domain(d: &DomainAst, cx: DomainContext<'_>) -> Vec<Diagnostic> {
    let defs = Definitions::of(d);
    let mut out = Vec::new();
    let none = Registered::default();
    let registered = cx.registered.unwrap_or(&none);
    let mut unregistered = HashSet::new();
    jshop2::java_name(&d.name, "domain", &mut out);
    for e in &d.elements {
        match e {
            Element::Operator(op) => {
                unbound_effect_variables(op, &mut out);
                forall_deletes_iterated(op, &mut out);
            }
            Element::Method(m) => {
                for b in &m.branches {
                    let mut tasks = Vec::new();
                    walk::tasks(&b.tasks, &mut tasks);
                    // Legal JSHOP2 (the branch just never succeeds), so a warning.
                    let found = tasks.into_iter();
                    out.extend(found.filter_map(|t| defs.check_task(t, Severity::Warning, None)));
                }
                duplicate_labels(m.branches.iter().map(|b| b.label.as_ref()), &mut out);
                jshop2::ignored_unordered(m, &mut out);
            }
            Element::Axiom(a) => {
                duplicate_labels(a.branches.iter().map(|b| b.label.as_ref()), &mut out);
            }
        }
        let mut names = Mentions::default();
        names.element(e);
        calls::calls_without_arguments(&names.calls, &mut out);
        let sorts = calls::comparators(e);
        calls::unregistered(
            &names.calls,
            &sorts,
            registered,
            &mut unregistered,
            &mut out,
        );
    }
    reach::unreachable_predicates(d, cx.problems, &mut out);
    out.sort_by_key(|d| d.span().map_or(usize::MAX, |s| s.start));
    out
}

/// Checks a problem, against its domain when given.
pub fn check_problem(p: &ProblemAst, domain: Option<ProblemDomain<'_>>) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    jshop2::java_name(&p.name, "problem", &mut out);
    for pair in &p.pairs {
        for atom in &pair.state {
            let mut names = Mentions::default();
            names.atom(atom);
            if let Some(v) = names.vars.first() {
                out.push(
                    Diagnostic::error(
                        "aerie::check::non_ground_state",
                        "the atoms of an initial state must be ground",
                    )
                    .with_label(atom.span(), "this atom")
                    .with_label(v.span, "a variable"),
                );
            }
        }
    }
    let calls = calls::problem_calls(p);
    calls::calls_without_arguments(&calls, &mut out);
    if let Some(d) = domain {
        check_against(p, d, &mut out);
        let none = Registered::default();
        let registered = d.registered.unwrap_or(&none);
        calls::unregistered(&calls, &[], registered, &mut HashSet::new(), &mut out);
    }
    out.sort_by_key(|d| d.span().map_or(usize::MAX, |s| s.start));
    out
}

fn check_against(p: &ProblemAst, pd: ProblemDomain<'_>, out: &mut Vec<Diagnostic>) {
    let d = pd.domain;
    if p.domain.name != d.name.name {
        out.push(
            Diagnostic::warning(
                "aerie::check::domain_mismatch",
                format!(
                    "the problem is for the domain `{}`, checked against `{}`",
                    p.domain.name, d.name.name
                ),
            )
            .with_label(p.domain.span, "named here")
            .with_label_in(pd.source, d.name.span, "the domain checked against"),
        );
    }
    jshop2::same_name(p, d, out);
    let defs = Definitions::of(d);
    let mut names = Mentions::default();
    d.elements.iter().for_each(|e| names.element(e));
    let preds: HashSet<&str> = names.preds.iter().map(|n| n.name.as_str()).collect();
    let mentioned: HashSet<&str> = preds
        .iter()
        .copied()
        .chain(names.consts.iter().map(|n| n.name.as_str()))
        .collect();
    let mut reported = HashSet::new();
    let mut dropped: Vec<&Name> = Vec::new();
    for pair in &p.pairs {
        for atom in &pair.state {
            let Atom::Pred(a) = atom else { continue };
            let name = a.pred.name.as_str();
            if mentioned.contains(name) || !reported.insert(name) {
                continue;
            }
            match closest(name, preds.iter().copied()) {
                Some(s) => out.push(
                    Diagnostic::warning(
                        "aerie::check::unknown_predicate",
                        format!("the domain never mentions the predicate `{name}`"),
                    )
                    .with_label(a.pred.span, "JSHOP2 drops facts of this predicate")
                    .with_help(format!("did you mean `{s}`?")),
                ),
                None => dropped.push(&a.pred),
            }
        }
        let mut tasks = Vec::new();
        walk::tasks(&pair.tasks, &mut tasks);
        // JSHOP2 crashes on such a problem.
        out.extend(
            tasks
                .into_iter()
                .filter_map(|t| defs.check_task(t, Severity::Error, Some(pd.source))),
        );
    }
    if let Some(first) = dropped.first() {
        let list: Vec<&str> = dropped.iter().take(8).map(|n| n.name.as_str()).collect();
        let more = if dropped.len() > 8 { ", ..." } else { "" };
        out.push(
            Diagnostic::advice(
                "aerie::check::unused_facts",
                format!(
                    "the domain never mentions {} of this problem's facts ({}{more}): they are \
                     dropped, as JSHOP2 drops them",
                    crate::output::count(dropped.len(), "predicate"),
                    list.join(", ")
                ),
            )
            .with_label(first.span, "the first of them")
            .with_help(
                "facts no precondition reads change nothing (type facts of a translated PDDL \
                 problem, for one); a misspelt predicate would be reported as a warning",
            ),
        );
    }
}

/// Variables of a delete or add list that neither the head nor the precondition mentions.
fn unbound_effect_variables(op: &Operator, out: &mut Vec<Diagnostic>) {
    let mut bound = Mentions::default();
    bound.terms(&op.head.args);
    bound.precondition(&op.precondition);
    let bound: HashSet<&str> = bound.vars.iter().map(|v| v.name.as_str()).collect();
    let mut reported = HashSet::new();
    for (list, which) in [(&op.delete, "delete"), (&op.add, "add")] {
        let mut unbound: Vec<&Var> = Vec::new();
        match list {
            Effects::Var(v) => unbound.push(v),
            Effects::Nil(_) => {}
            Effects::List { items, .. } => {
                for item in items {
                    let mut names = Mentions::default();
                    let mut local = HashSet::new();
                    match item {
                        Effect::Atom(a) | Effect::Protection { atom: a, .. } => names.atom(a),
                        Effect::Forall {
                            vars,
                            condition,
                            atoms,
                            ..
                        } => {
                            let mut cond = Mentions::default();
                            cond.expr(condition);
                            local.extend(cond.vars.iter().map(|v| v.name.as_str()));
                            local.extend(vars.iter().map(|v| v.name.as_str()));
                            atoms.iter().for_each(|a| names.atom(a));
                        }
                    }
                    unbound.extend(
                        names
                            .vars
                            .iter()
                            .filter(|v| !local.contains(v.name.as_str())),
                    );
                }
            }
        }
        for v in unbound {
            if bound.contains(v.name.as_str()) || !reported.insert(v.name.as_str()) {
                continue;
            }
            out.push(
                Diagnostic::warning(
                    "aerie::check::unbound_variable",
                    format!(
                        "`{}` in the {which} list of `{}` is bound by neither the head nor the \
                         precondition",
                        v.name, op.head.name.name
                    ),
                )
                .with_label(v.span, "never bound")
                .with_help(
                    "the effect would hold an unbound variable; bind it in the head or \
                            the precondition",
                ),
            );
        }
    }
}

/// A `forall` delete effect over atoms of a predicate its condition iterates: JSHOP2 iterates
/// the live state, so each deletion makes it skip the next match (`tests/domains/forall_effects`).
fn forall_deletes_iterated(op: &Operator, out: &mut Vec<Diagnostic>) {
    let Effects::List { items, .. } = &op.delete else {
        return;
    };
    for item in items {
        let Effect::Forall {
            condition, atoms, ..
        } = item
        else {
            continue;
        };
        let mut cond = Mentions::default();
        cond.expr(condition);
        for atom in atoms {
            let Atom::Pred(a) = atom else { continue };
            let Some(iterated) = cond.preds.iter().find(|p| p.name == a.pred.name) else {
                continue;
            };
            out.push(
                Diagnostic::warning(
                    "aerie::check::forall_deletes_iterated",
                    format!(
                        "this forall deletes `{}` atoms while iterating over them",
                        a.pred.name
                    ),
                )
                .with_label(a.span, "deleted here")
                .with_label(iterated.span, "iterated here")
                .with_help(
                    "JSHOP2 iterates the live state, so this deletes only every other \
                            matching atom; iterate over a copy of the facts to delete them all",
                ),
            );
        }
    }
}

fn duplicate_labels<'a>(labels: impl Iterator<Item = Option<&'a Name>>, out: &mut Vec<Diagnostic>) {
    let mut seen: HashMap<&str, Span> = HashMap::new();
    for l in labels.flatten() {
        if let Some(first) = seen.get(l.name.as_str()) {
            out.push(
                Diagnostic::warning(
                    "aerie::check::duplicate_label",
                    format!("the branch label `{}` is used twice", l.name),
                )
                .with_label(l.span, "again here")
                .with_label(*first, "first here"),
            );
        } else {
            seen.insert(&l.name, l.span);
        }
    }
}

/// The candidate closest to `name` by edit distance, if it is close enough to be a likely typo.
fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    candidates
        .map(|c| (edit_distance(name, c), c))
        .filter(|&(d, _)| d <= limit)
        .min()
        .map(|(_, c)| c)
}

/// Edit distance over characters counting insertions, deletions, substitutions and swaps of
/// two neighbours (optimal string alignment), so `mvoe` is one edit from `move`.
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut before: Vec<usize> = vec![0; b.len() + 1];
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut row = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            row[j] = (prev[j] + 1).min(row[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                row[j] = row[j].min(before[j - 2] + 1);
            }
        }
        before = std::mem::replace(&mut prev, row);
    }
    prev[b.len()]
}
