//! The declarations of `grammar/mtp.md` ("Declarations"): which predicates carry timelines and
//! with how many key arguments, which are bookkeeping, which types are exclusive resources.

use super::scan::effect_atoms;
use super::{DeclaredAs, Malformation, MtpError, MtpProblem, key, timed};
use crate::syntax::ast::*;
use std::collections::{BTreeMap, HashMap, HashSet};

pub(super) const DECL_TIMELINE: &str = "mtp-timeline";
pub(super) const DECL_BOOKKEEPING: &str = "mtp-bookkeeping";
pub(super) const DECL_EXCLUSIVE: &str = "mtp-exclusive";

/// Which predicates carry timelines, and with how many key arguments.
pub(super) struct Timelines {
    pub(super) keys: HashMap<String, usize>,
}

impl Timelines {
    pub(super) fn key<'a>(&self, a: &'a PredAtom) -> Option<&'a [TermAst]> {
        Some(key(*self.keys.get(&a.pred.name)?, &a.args))
    }
}

pub(super) fn is_decl(axiom: &Axiom) -> bool {
    matches!(&axiom.head, Atom::Pred(p) if [DECL_TIMELINE, DECL_BOOKKEEPING, DECL_EXCLUSIVE].contains(&p.pred.name.as_str()))
}

/// The declarations of a domain.
#[derive(Default)]
pub(super) struct Declared {
    /// Timeline predicates: key length, where.
    timelines: BTreeMap<String, (usize, Span)>,
    /// Bookkeeping predicates: where.
    bookkeeping: HashMap<String, Span>,
    /// Exclusive resource types, in order: where.
    exclusive: Vec<(String, Span)>,
}

/// Reads the declarations; `Err` for a malformed one.
pub(super) fn declarations(domain: &DomainAst) -> Result<Declared, MtpError> {
    let mut d = Declared::default();
    for e in &domain.elements {
        let Element::Axiom(ax) = e else { continue };
        let Atom::Pred(head) = &ax.head else { continue };
        if !is_decl(ax) {
            continue;
        }
        let bad = |malformation| MtpError {
            problem: MtpProblem::Malformed {
                declaration: head.pred.name.clone(),
                malformation,
            },
            span: head.span,
        };
        let empty = ax.branches.len() == 1
            && matches!(
                &ax.branches[0].precondition,
                Precondition::Plain(ExprAst::Nil(_))
            )
            || matches!(&ax.branches[0].precondition, Precondition::Plain(ExprAst::And { items, .. }) if items.is_empty());
        if !empty {
            return Err(bad(Malformation::NotNil));
        }
        if head.pred.name == DECL_TIMELINE {
            let (pred, k) = match head.args.as_slice() {
                [TermAst::Const(p)] => (p, 1.0),
                [TermAst::Const(p), TermAst::Num { value, .. }] => (p, *value),
                _ => return Err(bad(Malformation::TimelineShape)),
            };
            if !(0.0..=64.0).contains(&k) || k.fract() != 0.0 {
                return Err(bad(Malformation::KeyCount));
            }
            d.timelines
                .insert(pred.name.clone(), (k as usize, head.span));
        } else {
            let exclusive = head.pred.name == DECL_EXCLUSIVE;
            if head.args.is_empty() {
                return Err(bad(if exclusive {
                    Malformation::NoTypes
                } else {
                    Malformation::NoPredicates
                }));
            }
            for a in &head.args {
                let TermAst::Const(p) = a else {
                    return Err(bad(if exclusive {
                        Malformation::NotTypeNames
                    } else {
                        Malformation::NotPredicateNames
                    }));
                };
                if exclusive {
                    d.exclusive.push((p.name.clone(), head.span));
                } else {
                    d.bookkeeping.insert(p.name.clone(), head.span);
                }
            }
        }
    }
    Ok(d)
}

/// Whether the domain declares its timelines or exclusive resources (then `aerie validate`
/// checks a timed domain's plans against them, grammar/mtp.md).
pub fn declares(domain: &DomainAst) -> bool {
    declarations(domain).is_ok_and(|d| !d.timelines.is_empty() || !d.exclusive.is_empty())
}

/// The exclusive resource types `(:- (mtp-exclusive TYPE...) nil)` declares, in order.
pub fn exclusive(domain: &DomainAst) -> Result<Vec<String>, MtpError> {
    Ok(declarations(domain)?
        .exclusive
        .into_iter()
        .map(|(t, _)| t)
        .collect())
}

/// The exclusive resource types, each once; `Err` for one that an operator changes or an axiom
/// defines: MTP tests a step's arguments against the type when the step is applied, `aerie
/// validate` against the initial state, and both must name the same resources.
pub(super) fn exclusive_types(domain: &DomainAst) -> Result<Vec<String>, MtpError> {
    let mut types: Vec<(String, Span)> = Vec::new();
    for (t, span) in declarations(domain)?.exclusive {
        if !types.iter().any(|(u, _)| *u == t) {
            types.push((t, span));
        }
    }
    for e in &domain.elements {
        let (operator, atoms): (Option<&String>, Vec<&PredAtom>) = match e {
            Element::Operator(op) => (
                Some(&op.head.name.name),
                effect_atoms(&op.delete)
                    .chain(effect_atoms(&op.add))
                    .map(|(a, _)| a)
                    .collect(),
            ),
            Element::Axiom(ax) if !is_decl(ax) => match &ax.head {
                Atom::Pred(h) => (None, vec![h]),
                Atom::Var(_) => continue,
            },
            _ => continue,
        };
        if let Some(a) = atoms
            .iter()
            .find(|a| types.iter().any(|(t, _)| a.pred.name == *t))
        {
            return Err(MtpError {
                problem: MtpProblem::ExclusiveChanges {
                    type_name: a.pred.name.clone(),
                    operator: operator.cloned(),
                },
                span: a.span,
            });
        }
    }
    Ok(types.into_iter().map(|(t, _)| t).collect())
}

/// A declaration naming a predicate the domain never mentions (a misspelt name would otherwise
/// leave every real predicate without a timeline, and every step starting at 0).
pub(super) fn undeclarable(domain: &DomainAst, declared: &Declared) -> Option<MtpError> {
    let mut names = crate::syntax::check::walk::Mentions::default();
    for e in &domain.elements {
        match e {
            Element::Axiom(ax) if is_decl(ax) => {}
            e => names.element(e),
        }
    }
    let used: HashSet<&str> = names.preds.iter().map(|n| n.name.as_str()).collect();
    let mut unknown: Vec<(&String, Span, DeclaredAs)> = declared
        .timelines
        .iter()
        .map(|(p, (_, span))| (p, *span, DeclaredAs::Timeline))
        .chain(
            declared
                .bookkeeping
                .iter()
                .map(|(p, span)| (p, *span, DeclaredAs::Bookkeeping)),
        )
        .filter(|(p, ..)| !used.contains(p.as_str()))
        .collect();
    unknown.sort_by_key(|(_, span, _)| span.start);
    let (p, span, declared) = unknown.first()?;
    Some(MtpError {
        problem: MtpProblem::Unmentioned {
            predicate: p.to_string(),
            declared: *declared,
        },
        span: *span,
    })
}

/// The timeline predicates of a domain and the length of their keys: the declared ones, or
/// every predicate a timed operator changes except bookkeeping and MTP's own `mtp-` atoms.
pub fn timelines(domain: &DomainAst) -> Result<HashMap<String, usize>, MtpError> {
    let all = declarations(domain)?;
    let (declared, bookkeeping) = (&all.timelines, &all.bookkeeping);
    let mut keys: HashMap<String, usize> = HashMap::new();
    if declared.is_empty() {
        for e in &domain.elements {
            let Element::Operator(op) = e else { continue };
            if !timed(op) {
                continue;
            }
            for (a, _) in effect_atoms(&op.delete).chain(effect_atoms(&op.add)) {
                let p = &a.pred.name;
                if !bookkeeping.contains_key(p) && !p.starts_with("mtp-") {
                    keys.insert(p.clone(), 1);
                }
            }
        }
    }
    for (p, (k, span)) in declared {
        if let Some(b) = bookkeeping.get(p) {
            return Err(MtpError {
                problem: MtpProblem::TimelineAndBookkeeping {
                    predicate: p.clone(),
                },
                span: if b.start < span.start { *b } else { *span },
            });
        }
        keys.insert(p.clone(), *k);
    }
    match undeclarable(domain, &all) {
        Some(e) => Err(e),
        None => Ok(keys),
    }
}
