//! What each axiom's proofs may read, and what the operators may change, found when the domain
//! is lowered: from these [`crate::htn::AxiomTable`] knows which axioms are static (every
//! answer fixed by the facts that no search changes) and which are keyed (fixed by those and
//! the facts of the changed predicates they read), whose answers it keeps across searches.

use crate::htn::domain::{AtomPat, Axiom, Effect, Effects, Expr, Operator, Order, Precondition};
use crate::htn::state::FxMap;
use crate::htn::term::{Fun, Sym, Term};
use std::collections::HashSet;

/// The predicates an axiom's proofs may read, per axiom predicate, and those an operator may
/// change.
#[derive(Clone, Debug, Default)]
pub(crate) struct Reads {
    /// Per predicate with axioms: every predicate a proof of it may read (itself, the atoms of
    /// its axioms' preconditions, and theirs for those with axioms, transitively), sorted;
    /// `None` when a proof may read what the domain does not name (a variable atom) or calls
    /// a user function or comparator (which need not give the same answer twice).
    pub axioms: FxMap<Sym, Option<Box<[Sym]>>>,
    /// The predicates of the operators' add and delete lists (`forall` effects included);
    /// `None` when an effect is a variable (it may change any predicate).
    pub changed: Option<HashSet<Sym>>,
    /// The predicates with axioms that the condition of an operator's `forall` effect may
    /// read (directly or through axioms): their proofs may be asked for answers while the
    /// effect changes the state.
    pub live: HashSet<Sym>,
}

/// The predicates one axiom reads directly, and whether it is opaque (see [`Reads::axioms`]).
#[derive(Default)]
struct Direct {
    preds: Vec<Sym>,
    opaque: bool,
}

impl Direct {
    fn term(&mut self, t: &Term) {
        match t {
            Term::Call(c) => {
                self.opaque |= matches!(c.fun, Fun::User(_));
                c.args.iter().for_each(|a| self.term(a));
            }
            Term::List(l) => {
                l.items().iter().for_each(|a| self.term(a));
                self.term(&l.tail);
            }
            Term::Sym(_) | Term::Num(_) | Term::Nil | Term::Var(_) => {}
        }
    }

    fn atom(&mut self, a: &AtomPat) {
        match a {
            AtomPat::Pred { pred, args, .. } => {
                self.preds.push(*pred);
                args.iter().for_each(|t| self.term(t));
            }
            AtomPat::Var { .. } => self.opaque = true,
        }
    }

    fn expr(&mut self, e: &Expr) {
        match e {
            Expr::True => {}
            Expr::And(items) | Expr::Or(items) => items.iter().for_each(|e| self.expr(e)),
            Expr::Not(e) => self.expr(e),
            Expr::Forall(premise, consequence) => {
                self.expr(premise);
                self.expr(consequence);
            }
            Expr::Assign { value, .. } => self.term(value),
            Expr::Call(t) => self.term(t),
            Expr::Atom(a) => self.atom(a),
        }
    }

    fn precondition(&mut self, p: &Precondition) {
        match p {
            Precondition::Plain(e) | Precondition::First(e) => self.expr(e),
            Precondition::SortBy { order, expr, .. } => {
                self.opaque |= matches!(order, Order::User(_));
                self.expr(expr);
            }
        }
    }
}

/// [`Reads`] of a domain's operators and axioms.
pub(crate) fn reads(operators: &[Operator], axioms: &[Axiom]) -> Reads {
    let mut direct: FxMap<Sym, Direct> = FxMap::default();
    for a in axioms {
        let d = direct.entry(a.pred).or_default();
        a.params.iter().for_each(|t| d.term(t));
        a.branches.iter().for_each(|(_, p)| d.precondition(p));
    }
    let mut out = FxMap::default();
    for &pred in direct.keys() {
        // Depth first over the predicates with axioms that a proof of `pred` reaches.
        let (mut seen, mut todo, mut opaque) = (HashSet::from([pred]), vec![pred], false);
        while let Some(p) = todo.pop() {
            let Some(d) = direct.get(&p) else { continue };
            opaque |= d.opaque;
            for &q in &d.preds {
                if seen.insert(q) {
                    todo.push(q);
                }
            }
        }
        let reached = (!opaque).then(|| {
            let mut v: Vec<Sym> = seen.into_iter().collect();
            v.sort();
            v.into_boxed_slice()
        });
        out.insert(pred, reached);
    }
    let mut live = HashSet::new();
    for o in operators {
        for effects in [&o.del, &o.add] {
            let Effects::List(list) = effects else {
                continue;
            };
            for e in list.iter() {
                if let Effect::Forall { condition, .. } = e {
                    let mut d = Direct::default();
                    d.expr(condition);
                    for q in d.preds {
                        match out.get(&q) {
                            Some(Some(reads)) => live.extend(reads.iter().copied()),
                            Some(None) => {
                                live.insert(q);
                            }
                            None => {}
                        }
                    }
                }
            }
        }
    }
    Reads {
        axioms: out,
        changed: changed(operators),
        live,
    }
}

fn changed(operators: &[Operator]) -> Option<HashSet<Sym>> {
    let mut out = HashSet::new();
    let mut atom = |a: &AtomPat| match a {
        AtomPat::Pred { pred, .. } => {
            out.insert(*pred);
            true
        }
        AtomPat::Var { .. } => false,
    };
    for o in operators {
        for effects in [&o.del, &o.add] {
            let Effects::List(list) = effects else {
                return None;
            };
            for e in list.iter() {
                let known = match e {
                    Effect::Atom(a) => atom(a),
                    // A protection is not an atom of the state.
                    Effect::Protection(_) => true,
                    Effect::Forall { atoms, .. } => atoms.iter().all(&mut atom),
                };
                if !known {
                    return None;
                }
            }
        }
    }
    Some(out)
}
