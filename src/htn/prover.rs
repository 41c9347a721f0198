//! The theorem prover: lazy, resumable iterators over the bindings that satisfy a logical
//! expression, in exactly JSHOP2's order (`tests/domains/conjunction_order`, `axiom_order`). Every iterator works on the binding of
//! its scope and undoes, on the next request, what it bound for the previous answer; an
//! exhausted iterator leaves the binding as it found it.
//!
//! The iterators read the state through a cursor (an integer position per predicate vector), so
//! an iteration that is suspended while the search goes deeper resumes correctly once the state
//! is restored, and a `forall` effect that modifies what it iterates behaves as in JSHOP2.

use super::builtins::Functions;
use super::domain::{AtomPat, Axiom, Domain, Expr, Order, Precondition};
use super::error::{PlanError, PlanErrorKind};
use super::guard::Guard;
use super::search::{Tracer, Tried};
use super::state::State;
use super::term::{Span, Sym, Term};
use super::unify::{Bindings, BindingsPool, call_holds, instantiate, instantiate_all, matches_all};
use std::cell::Cell;
use std::cmp::Ordering;
use std::rc::Rc;

mod atom;
mod table;
pub use atom::AtomIt;
use atom::{Query, atom_it, fused};
pub use table::{AxiomTable, TabledIt};

/// A user comparator for `:sort-by`: compares the values of the sort variable in two bindings.
pub type Comparator = Rc<dyn Fn(&Term, &Term) -> Ordering>;

/// Axioms may recurse this deep (a left-recursive axiom would recurse forever).
pub const MAX_AXIOM_DEPTH: u32 = 20_000;

/// What the prover needs besides the state and the binding.
pub struct Ctx<'d> {
    pub dom: &'d Domain,
    pub fns: &'d Functions,
    pub cmps: &'d [Comparator],
    /// Told of every axiom whose head matches a query (see [`super::search::SearchOptions::trace`]).
    pub trace: Option<Tracer>,
    /// The limits, checked as the prover enumerates (none unless set).
    pub guard: Guard,
    /// The bindings of scopes done with, reused by the next operator, method or axiom tried.
    pub bindings: BindingsPool,
    /// The answers of static axioms kept across searches (see [`AxiomTable`]), if any.
    pub table: Option<&'d AxiomTable>,
    depth: Cell<u32>,
}

impl<'d> Ctx<'d> {
    pub fn new(dom: &'d Domain, fns: &'d Functions, cmps: &'d [Comparator]) -> Self {
        Ctx {
            dom,
            fns,
            cmps,
            trace: None,
            guard: Guard::default(),
            bindings: BindingsPool::default(),
            table: None,
            depth: Cell::new(0),
        }
    }
}

/// Turns a value such as `(on a b)` into an atom (variable atoms and variable effect lists).
pub fn atom_of_value(t: Option<&Term>, span: Span) -> Result<(Sym, Vec<Term>), PlanError> {
    match t {
        Some(Term::List(l)) if matches!(l.tail, Term::Nil) => match &l.items()[0] {
            Term::Sym(p) => Ok((*p, l.items()[1..].to_vec())),
            _ => Err(not_an_atom(&Term::List(l.clone()), span)),
        },
        None | Some(Term::Var(_)) => Err(unbound_atom(span)),
        Some(t) => Err(not_an_atom(t, span)),
    }
}

/// A variable used as an atom (or a list of atoms) is unbound when it is evaluated.
pub fn unbound_atom(span: Span) -> PlanError {
    PlanError::new(PlanErrorKind::UnboundAtom).at(span)
}

fn not_an_atom(t: &Term, span: Span) -> PlanError {
    PlanError::new(PlanErrorKind::NotAnAtom { got: t.clone() }).at(span)
}

/// An iterator over the satisfiers of a logical expression.
///
/// It is kept small: a search keeps one per conjunct of every operator and method it has
/// applied and not yet backtracked over, so its size is the search's memory. Expressions that
/// yield at most one binding (tests: `not`, `forall`, `assign`, `call`, and conjunctions of
/// them) are evaluated in place by `and` and `or` and leave no iterator behind.
pub enum It<'d> {
    /// Yields one empty binding (`nil`, `()`).
    Once(bool),
    And {
        items: &'d [Expr],
        /// The conjuncts that may yield again, with their index in `items`.
        its: Vec<(u32, It<'d>)>,
        started: bool,
        mark: u32,
    },
    Or {
        items: &'d [Expr],
        i: u32,
        /// The iterator of disjunct `i` unless it is a test.
        cur: Option<Box<It<'d>>>,
        /// Disjunct `i` is a test that held.
        held: bool,
        mark: u32,
    },
    /// `not`, `forall`, `assign`, `call`: at most one binding.
    Test {
        expr: &'d Expr,
        done: bool,
        mark: u32,
    },
    Atom(AtomIt<'d>),
    /// A query of a static axiom whose answers are kept ([`AxiomTable`]).
    Tabled(TabledIt<'d>),
}

// Its size is the search's memory (above): checked when the crate compiles.
const _: () = assert!(std::mem::size_of::<It<'static>>() <= 64);

/// Yields at most one binding: evaluated in place by [`It::And`] and [`It::Or`].
fn is_test(e: &Expr) -> bool {
    match e {
        Expr::True | Expr::Not(_) | Expr::Forall(..) | Expr::Assign { .. } | Expr::Call(_) => true,
        Expr::And(items) => items.iter().all(is_test),
        Expr::Or(_) | Expr::Atom(_) => false,
    }
}

/// Evaluates a test (see [`is_test`]); on `false` the caller undoes what it bound.
fn holds<'d>(
    e: &'d Expr,
    cx: &Ctx<'d>,
    state: &State,
    b: &mut Bindings,
) -> Result<bool, PlanError> {
    match e {
        Expr::True => Ok(true),
        Expr::And(items) => {
            for e in items.iter() {
                if !holds(e, cx, state, b)? {
                    return Ok(false);
                }
            }
            Ok(true)
        }
        _ => {
            let mark = b.mark();
            test(e, cx, state, b, mark)
        }
    }
}

fn mark32(b: &Bindings) -> u32 {
    b.mark() as u32
}

/// The iterator of the conjunction of `items`.
fn conjunction<'d>(items: &'d [Expr], b: &Bindings) -> It<'d> {
    It::And {
        items,
        its: Vec::with_capacity(items.iter().filter(|e| !is_test(e)).count()),
        started: false,
        mark: mark32(b),
    }
}

/// Whether `e` can replace the value of the bound variable `var`: an `assign` to it reached
/// from the top of a precondition (`Expr::Assign`'s `top`).
fn replaces(e: &Expr, var: u32) -> bool {
    match e {
        Expr::Assign { var: v, top, .. } => *top && *v == var,
        Expr::And(items) | Expr::Or(items) => items.iter().any(|e| replaces(e, var)),
        Expr::Not(e) => replaces(e, var),
        Expr::Forall(a, c) => replaces(a, var) || replaces(c, var),
        Expr::True | Expr::Call(_) | Expr::Atom(_) => false,
    }
}

/// Creates the iterator for `e` under the current binding: an atom's index key is chosen now,
/// and an atom with calls is instantiated now (the others are read through the binding).
pub fn make<'d>(
    e: &'d Expr,
    cx: &Ctx<'d>,
    state: &State,
    b: &Bindings,
) -> Result<It<'d>, PlanError> {
    Ok(match e {
        Expr::True => It::Once(false),
        Expr::And(items) => conjunction(items, b),
        Expr::Or(items) => match fused(items, cx) {
            Some(pred) => It::Atom(atom_it(pred, Query::Raw(e), state, b)),
            None => It::Or {
                items,
                i: 0,
                cur: None,
                held: false,
                mark: mark32(b),
            },
        },
        Expr::Not(_) | Expr::Forall(..) | Expr::Assign { .. } | Expr::Call(_) => It::Test {
            expr: e,
            done: false,
            mark: mark32(b),
        },
        Expr::Atom(a) => {
            let (pred, query) = match a {
                AtomPat::Pred {
                    pred, calls: false, ..
                } => {
                    if let Some(t) = cx.table
                        && t.keeps(*pred)
                        && let Some(it) = t.tabled(e, *pred, cx, state, b)
                    {
                        return Ok(It::Tabled(it));
                    }
                    (*pred, Query::Raw(e))
                }
                AtomPat::Pred { pred, args, .. } => {
                    let v = instantiate_all(args, b, cx.fns)?;
                    (*pred, Query::Owned(v.into_boxed_slice()))
                }
                AtomPat::Var { var, span } => {
                    let (p, args) = atom_of_value(b.get(*var), *span)?;
                    (p, Query::Owned(args.into()))
                }
            };
            It::Atom(atom_it(pred, query, state, b))
        }
    })
}

impl<'d> It<'d> {
    /// Advances to the next satisfier; `false` when there is none (the binding is then as it
    /// was when the iterator was made).
    pub fn next(
        &mut self,
        cx: &Ctx<'d>,
        state: &State,
        b: &mut Bindings,
    ) -> Result<bool, PlanError> {
        match self {
            It::Once(done) => Ok(!std::mem::replace(done, true)),
            It::And {
                items,
                its,
                started,
                mark,
            } => {
                // The next conjunct to satisfy, going forward.
                let mut i = if *started {
                    match backtrack(its, cx, state, b)? {
                        Some(i) => i,
                        None => {
                            b.undo(*mark as usize);
                            return Ok(false);
                        }
                    }
                } else {
                    *started = true;
                    0
                };
                while i < items.len() {
                    let e = &items[i];
                    let ok = if is_test(e) {
                        holds(e, cx, state, b)?
                    } else {
                        let mut it = make(e, cx, state, b)?;
                        let ok = it.next(cx, state, b)?;
                        if ok {
                            its.push((i as u32, it));
                        }
                        ok
                    };
                    i = if ok {
                        i + 1
                    } else {
                        match backtrack(its, cx, state, b)? {
                            Some(i) => i,
                            None => {
                                b.undo(*mark as usize);
                                return Ok(false);
                            }
                        }
                    };
                }
                Ok(true)
            }
            It::Or {
                items,
                i,
                cur,
                held,
                mark,
            } => loop {
                // Leave the disjunct that gave the previous satisfier if it has no other.
                if let Some(c) = cur {
                    if c.next(cx, state, b)? {
                        return Ok(true);
                    }
                    *cur = None;
                    *i += 1;
                } else if *held {
                    b.undo(*mark as usize);
                    *held = false;
                    *i += 1;
                }
                let Some(e) = items.get(*i as usize) else {
                    return Ok(false);
                };
                if is_test(e) {
                    if holds(e, cx, state, b)? {
                        *held = true;
                        return Ok(true);
                    }
                    b.undo(*mark as usize);
                    *i += 1;
                } else {
                    *cur = Some(Box::new(make(e, cx, state, b)?));
                }
            },
            It::Test { expr, done, mark } => {
                if *done {
                    b.undo(*mark as usize);
                    return Ok(false);
                }
                *done = true;
                test(expr, cx, state, b, *mark as usize)
            }
            It::Atom(a) => a.next(cx, state, b),
            It::Tabled(t) => t.next(cx, b),
        }
    }
}

/// Asks the conjuncts of an `and`, latest first, for another satisfier: the index of the
/// conjunct after the one that gave it, or `None` when none can.
fn backtrack<'d>(
    its: &mut Vec<(u32, It<'d>)>,
    cx: &Ctx<'d>,
    state: &State,
    b: &mut Bindings,
) -> Result<Option<usize>, PlanError> {
    while let Some((i, it)) = its.last_mut() {
        if it.next(cx, state, b)? {
            return Ok(Some(*i as usize + 1));
        }
        its.pop();
    }
    Ok(None)
}

/// The expressions that yield at most one binding.
fn test<'d>(
    e: &'d Expr,
    cx: &Ctx<'d>,
    state: &State,
    b: &mut Bindings,
    mark: usize,
) -> Result<bool, PlanError> {
    match e {
        Expr::Not(a) => {
            let found = make(a, cx, state, b)?.next(cx, state, b)?;
            b.undo(mark);
            Ok(!found)
        }
        Expr::Forall(premise, consequence) => {
            let mut it = make(premise, cx, state, b)?;
            let mut ok = true;
            while it.next(cx, state, b)? {
                let m = b.mark();
                let holds = make(consequence, cx, state, b)?.next(cx, state, b)?;
                b.undo(m);
                if !holds {
                    ok = false;
                    break;
                }
            }
            b.undo(mark);
            Ok(ok)
        }
        Expr::Assign { var, value, top } => {
            let v = instantiate(value, b, cx.fns)?;
            if *top || b.get(*var).is_none() {
                b.set(*var, v);
            }
            Ok(true)
        }
        Expr::Call(t) => {
            if let Some(holds) = call_holds(t, b) {
                return Ok(holds);
            }
            let r = instantiate(t, b, cx.fns)?;
            // A call that cannot be evaluated yet counts as true (`tests/domains/unbound_call`).
            Ok(matches!(r, Term::Call(_)) || r.is_true())
        }
        Expr::True => Ok(true),
        _ => unreachable!("not a test expression"),
    }
}

/// An iterator over the satisfiers of a whole precondition (`:first`, `:sort-by`).
pub enum PreIt<'d> {
    Plain(It<'d>),
    First {
        it: It<'d>,
        done: bool,
        mark: usize,
    },
    Sorted {
        sols: Vec<Vec<Option<Term>>>,
        i: usize,
        mark: usize,
    },
    /// `:sort-by` of a conjunction whose first conjunct binds the sort variable (see
    /// `PreIt::sort_lazily`).
    Lazy(Box<LazySort<'d>>),
}

/// A `:sort-by` of `(A B...)` whose first conjunct `A` binds the sort variable to a number
/// (not NaN) in every one of its satisfiers, and whose rest `B...` leaves it as it is: every
/// satisfier of the rest of a satisfier of `A` has `A`'s value, so the stable sort of every
/// satisfier of the conjunction is the satisfiers of `A` sorted stably, each followed by
/// those of the rest in their order. Only `A` is proven eagerly; the rest for one satisfier
/// of `A` at a time, when the next satisfier is asked for (`:first`, or a method that finds a
/// plan, asks for one). The satisfiers are the eager sort's, in its order; what is not
/// proven is an error of the rest for a satisfier of `A` never reached (a call on a symbol),
/// which is then not raised, as for the later satisfiers of a plain conjunction.
pub struct LazySort<'d> {
    /// The satisfiers of the first conjunct, sorted, and the next one to prove the rest for.
    firsts: Vec<Vec<Option<Term>>>,
    i: usize,
    rest: &'d [Expr],
    /// The rest's iterator for satisfier `i - 1`.
    cur: Option<It<'d>>,
    mark: usize,
}

impl<'d> PreIt<'d> {
    pub fn new(
        p: &'d Precondition,
        cx: &Ctx<'d>,
        state: &State,
        b: &mut Bindings,
    ) -> Result<Self, PlanError> {
        Ok(match p {
            Precondition::Plain(e) => PreIt::Plain(make(e, cx, state, b)?),
            Precondition::First(e) => PreIt::First {
                it: make(e, cx, state, b)?,
                done: false,
                mark: b.mark(),
            },
            Precondition::SortBy {
                var,
                order,
                expr,
                span,
            } => {
                let mark = b.mark();
                if let Some(lazy) = PreIt::sort_lazily(*var, *order, expr, *span, cx, state, b)? {
                    return Ok(lazy);
                }
                let mut it = make(expr, cx, state, b)?;
                let mut sols = Vec::new();
                while it.next(cx, state, b)? {
                    sols.push(b.snapshot());
                }
                super::sort::sort(&mut sols, *var, *order, *span, cx)?;
                PreIt::Sorted { sols, i: 0, mark }
            }
        })
    }

    /// `:sort-by ?v (A B...)` with `<` or `>` (`LazySort`), unless a trace is told of every
    /// proof in order: the satisfiers of `A`, sorted; `None` (nothing proven) for any other
    /// sort. When a satisfier of `A` leaves `?v` unbound, not a number or NaN (where the
    /// order of the whole list is not the order of `A`'s), every satisfier is collected as
    /// the eager sort collects them, from those of `A` (`Sorted`).
    fn sort_lazily(
        var: u32,
        order: Order,
        expr: &'d Expr,
        span: Span,
        cx: &Ctx<'d>,
        state: &State,
        b: &mut Bindings,
    ) -> Result<Option<Self>, PlanError> {
        let Expr::And(items) = expr else {
            return Ok(None);
        };
        let [first, rest @ ..] = &items[..] else {
            return Ok(None);
        };
        if rest.is_empty()
            || cx.trace.is_some()
            || matches!(order, Order::User(_))
            || rest.iter().any(|e| replaces(e, var))
        {
            return Ok(None);
        }
        let mark = b.mark();
        let mut it = make(first, cx, state, b)?;
        let mut firsts = Vec::new();
        while it.next(cx, state, b)? {
            firsts.push(b.snapshot());
        }
        drop(it);
        let numbers = firsts
            .iter()
            .all(|s| matches!(s[var as usize], Some(Term::Num(n)) if !n.is_nan()));
        if numbers {
            super::sort::sort(&mut firsts, var, order, span, cx)?;
            return Ok(Some(PreIt::Lazy(Box::new(LazySort {
                firsts,
                i: 0,
                rest,
                cur: None,
                mark,
            }))));
        }
        let mut sols = Vec::new();
        for s in &firsts {
            b.restore(s);
            let mut it = conjunction(rest, b);
            while it.next(cx, state, b)? {
                sols.push(b.snapshot());
            }
            b.undo(mark);
        }
        super::sort::sort(&mut sols, var, order, span, cx)?;
        Ok(Some(PreIt::Sorted { sols, i: 0, mark }))
    }

    pub fn next(
        &mut self,
        cx: &Ctx<'d>,
        state: &State,
        b: &mut Bindings,
    ) -> Result<bool, PlanError> {
        match self {
            PreIt::Plain(it) => it.next(cx, state, b),
            PreIt::First { it, done, mark } => {
                if *done {
                    b.undo(*mark);
                    return Ok(false);
                }
                *done = true;
                let found = it.next(cx, state, b)?;
                // Never asked again: free its iterators now, not when the search backtracks
                // over this precondition (the binding keeps the satisfier).
                *it = It::Once(true);
                Ok(found)
            }
            PreIt::Sorted { sols, i, mark } => {
                b.undo(*mark);
                match sols.get(*i) {
                    Some(s) => {
                        b.restore(s);
                        *i += 1;
                        Ok(true)
                    }
                    None => Ok(false),
                }
            }
            PreIt::Lazy(l) => loop {
                if let Some(it) = &mut l.cur {
                    if it.next(cx, state, b)? {
                        return Ok(true);
                    }
                    l.cur = None;
                }
                b.undo(l.mark);
                let Some(s) = l.firsts.get(l.i) else {
                    return Ok(false);
                };
                l.i += 1;
                b.restore(s);
                l.cur = Some(conjunction(l.rest, b));
            },
        }
    }
}
