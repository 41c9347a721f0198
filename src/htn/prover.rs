//! The theorem prover: lazy, resumable iterators over the bindings that satisfy a logical
//! expression, in exactly JSHOP2's order (SPEC §8-9). Every iterator works on the binding of
//! its scope and undoes, on the next request, what it bound for the previous answer; an
//! exhausted iterator leaves the binding as it found it.
//!
//! The iterators read the state through a cursor (an integer position per predicate vector), so
//! an iteration that is suspended while the search goes deeper resumes correctly once the state
//! is restored, and a `forall` effect that modifies what it iterates behaves as in JSHOP2.

use super::builtins::Functions;
use super::domain::{AtomPat, Axiom, Domain, Expr, Precondition};
use super::error::PlanError;
use super::search::{Tracer, Tried};
use super::state::{Cursor, QueryKey, State};
use super::term::{Span, Sym, Term};
use super::unify::{Bindings, instantiate, instantiate_all, matches_all};
use smallvec::SmallVec;
use std::cell::Cell;
use std::cmp::Ordering;
use std::rc::Rc;

/// A user comparator for `:sort-by`: compares the values of the sort variable in two bindings.
pub type Comparator = Rc<dyn Fn(&Term, &Term) -> Ordering>;

/// Axioms may recurse this deep (a left-recursive axiom would recurse forever).
pub const MAX_AXIOM_DEPTH: u32 = 20_000;

/// What the prover needs besides the state and the binding.
pub struct Ctx<'d> {
    pub dom: &'d Domain,
    pub fns: &'d Functions,
    pub cmps: &'d [Option<Comparator>],
    /// Told of every axiom whose head matches a query (see [`super::search::Options::trace`]).
    pub trace: Option<Tracer>,
    depth: Cell<u32>,
}

impl<'d> Ctx<'d> {
    pub fn new(dom: &'d Domain, fns: &'d Functions, cmps: &'d [Option<Comparator>]) -> Self {
        Ctx {
            dom,
            fns,
            cmps,
            trace: None,
            depth: Cell::new(0),
        }
    }
}

/// Turns a value such as `(on a b)` into an atom (variable atoms and variable effect lists).
pub fn atom_of_value(t: Option<&Term>, span: Span) -> Result<(Sym, Vec<Term>), PlanError> {
    match t {
        Some(Term::List(l)) if matches!(l.tail, Term::Nil) => match &l.items()[0] {
            Term::Sym(p) => Ok((*p, l.items()[1..].to_vec())),
            _ => Err(not_an_atom(t, span)),
        },
        None | Some(Term::Var(_)) => Err(PlanError::new(
            "aerie::htn::unbound_variable_atom",
            "this variable must be bound to an atom `(pred args...)` when it is evaluated",
        )
        .at(span)
        .help("bind it in the head of the operator, method or axiom")),
        Some(_) => Err(not_an_atom(t, span)),
    }
}

fn not_an_atom(t: Option<&Term>, span: Span) -> PlanError {
    let e = PlanError::new(
        "aerie::htn::not_an_atom",
        "expected an atom `(pred args...)`, got `{}`",
    )
    .at(span);
    match t {
        Some(t) => e.with_term(t.clone()),
        None => e,
    }
}

/// An iterator over the satisfiers of a logical expression.
// Atom iterators are the common case: boxing them costs an allocation per query (measured:
// about 16% more instructions on blocks).
#[allow(clippy::large_enum_variant)]
pub enum It<'d> {
    /// Yields one empty binding (`nil`, `()`).
    Once(bool),
    And {
        items: &'d [Expr],
        its: Vec<It<'d>>,
        started: bool,
    },
    Or {
        items: &'d [Expr],
        i: usize,
        cur: Option<Box<It<'d>>>,
    },
    /// `not`, `forall`, `assign`, `call`: at most one binding.
    Test {
        expr: &'d Expr,
        done: bool,
        mark: usize,
    },
    Atom(AtomIt<'d>),
}

/// The instantiated arguments of a query (inline up to four).
pub type Args = SmallVec<[Term; 4]>;

pub struct AtomIt<'d> {
    pred: Sym,
    pattern: Args,
    key: QueryKey,
    pos: Cursor,
    mark: usize,
    stored: bool,
    axioms: &'d [usize],
    ai: usize,
    cur: Option<Box<AxiomIt<'d>>>,
}

struct AxiomIt<'d> {
    ax: &'d Axiom,
    own: Bindings,
    branch: usize,
    found: bool,
    cur: Option<Box<PreIt<'d>>>,
}

/// Creates the iterator for `e` under the current binding (atoms are instantiated now).
pub fn make<'d>(
    e: &'d Expr,
    cx: &Ctx<'d>,
    state: &State,
    b: &Bindings,
) -> Result<It<'d>, PlanError> {
    Ok(match e {
        Expr::True => It::Once(false),
        Expr::And(items) => It::And {
            items,
            its: Vec::with_capacity(items.len()),
            started: false,
        },
        Expr::Or(items) => It::Or {
            items,
            i: 0,
            cur: None,
        },
        Expr::Not(_) | Expr::Forall(..) | Expr::Assign { .. } | Expr::Call(_) => It::Test {
            expr: e,
            done: false,
            mark: b.mark(),
        },
        Expr::Atom(a) => {
            let (pred, pattern) = match a {
                AtomPat::Pred { pred, args } => {
                    let mut v = Args::with_capacity(args.len());
                    for t in args.iter() {
                        v.push(instantiate(t, b, cx.fns)?);
                    }
                    (*pred, v)
                }
                AtomPat::Var { var, span } => {
                    let (p, args) = atom_of_value(b.get(*var), *span)?;
                    (p, args.into())
                }
            };
            It::Atom(AtomIt {
                key: state.query_key(pred, &pattern),
                pred,
                pattern,
                pos: Cursor::default(),
                mark: b.mark(),
                stored: true,
                axioms: cx.dom.axioms_for(pred),
                ai: 0,
                cur: None,
            })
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
            } => {
                if !*started {
                    *started = true;
                    its.push(make(&items[0], cx, state, b)?);
                } else if its.is_empty() {
                    return Ok(false);
                }
                loop {
                    let top = its.last_mut().expect("an active conjunct");
                    if top.next(cx, state, b)? {
                        if its.len() == items.len() {
                            return Ok(true);
                        }
                        its.push(make(&items[its.len()], cx, state, b)?);
                    } else {
                        its.pop();
                        if its.is_empty() {
                            return Ok(false);
                        }
                    }
                }
            }
            It::Or { items, i, cur } => loop {
                if cur.is_none() {
                    if *i >= items.len() {
                        return Ok(false);
                    }
                    *cur = Some(Box::new(make(&items[*i], cx, state, b)?));
                }
                if cur.as_mut().expect("disjunct").next(cx, state, b)? {
                    return Ok(true);
                }
                *cur = None;
                *i += 1;
            },
            It::Test { expr, done, mark } => {
                if *done {
                    b.undo(*mark);
                    return Ok(false);
                }
                *done = true;
                test(expr, cx, state, b, *mark)
            }
            It::Atom(a) => a.next(cx, state, b),
        }
    }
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
            let r = instantiate(t, b, cx.fns)?;
            // A call that cannot be evaluated yet counts as true (SPEC §5.2).
            Ok(matches!(r, Term::Call(_)) || r.is_true())
        }
        _ => unreachable!("not a test expression"),
    }
}

impl<'d> AtomIt<'d> {
    fn next(&mut self, cx: &Ctx<'d>, state: &State, b: &mut Bindings) -> Result<bool, PlanError> {
        b.undo(self.mark);
        if self.stored {
            while let Some(args) = state.next_candidate(self.pred, &mut self.pos, self.key) {
                if matches_all(&self.pattern, args, b, cx.fns)? {
                    return Ok(true);
                }
                b.undo(self.mark);
            }
            self.stored = false;
        }
        while self.ai < self.axioms.len() {
            if self.cur.is_none() {
                let ax = &cx.dom.axioms[self.axioms[self.ai]];
                self.cur = AxiomIt::new(ax, &self.pattern, cx)?.map(Box::new);
                if self.cur.is_none() {
                    self.ai += 1;
                    continue;
                }
            }
            let cur = self.cur.as_mut().expect("axiom iterator");
            if cur.next(cx, state, b, &self.pattern, self.mark)? {
                return Ok(true);
            }
            self.cur = None;
            self.ai += 1;
        }
        Ok(false)
    }
}

impl<'d> AxiomIt<'d> {
    fn new(ax: &'d Axiom, query: &[Term], cx: &Ctx<'d>) -> Result<Option<Self>, PlanError> {
        let mut own = Bindings::new(ax.vars.len());
        if !matches_all(&ax.params, query, &mut own, cx.fns)? {
            return Ok(None);
        }
        if let Some(t) = &cx.trace {
            (t.0)(&Tried::Axiom { axiom: ax, query }, false, 0);
        }
        Ok(Some(AxiomIt {
            ax,
            own,
            branch: 0,
            found: false,
            cur: None,
        }))
    }

    fn next(
        &mut self,
        cx: &Ctx<'d>,
        state: &State,
        b: &mut Bindings,
        query: &[Term],
        mark: usize,
    ) -> Result<bool, PlanError> {
        let depth = cx.depth.get() + 1;
        if depth > MAX_AXIOM_DEPTH {
            return Err(PlanError::new(
                "aerie::htn::axiom_depth",
                format!("axioms recursed more than {MAX_AXIOM_DEPTH} levels deep"),
            )
            .at(self.ax.span)
            .help("a left-recursive axiom never terminates"));
        }
        cx.depth.set(depth);
        let r = self.advance(cx, state, b, query, mark);
        cx.depth.set(depth - 1);
        r
    }

    fn advance(
        &mut self,
        cx: &Ctx<'d>,
        state: &State,
        b: &mut Bindings,
        query: &[Term],
        mark: usize,
    ) -> Result<bool, PlanError> {
        loop {
            if self.cur.is_none() {
                if self.branch >= self.ax.branches.len() {
                    return Ok(false);
                }
                let pre = &self.ax.branches[self.branch].1;
                self.cur = Some(Box::new(PreIt::new(pre, cx, state, &mut self.own)?));
            }
            let cur = self.cur.as_mut().expect("branch iterator");
            if cur.next(cx, state, &mut self.own)? {
                let head = instantiate_all(&self.ax.params, &self.own, cx.fns)?;
                if matches_all(query, &head, b, cx.fns)? {
                    self.found = true;
                    return Ok(true);
                }
                b.undo(mark);
            } else {
                self.cur = None;
                // The branches are an if-then-else on "produced a matching satisfier".
                self.branch = if self.found {
                    self.ax.branches.len()
                } else {
                    self.branch + 1
                };
            }
        }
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
                it.next(cx, state, b)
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
        }
    }
}
