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
use super::unify::{Bindings, instantiate, instantiate_all, matches, matches_all};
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
///
/// It is kept small: a search keeps one per conjunct of every operator and method it has
/// applied and not yet backtracked over, so its size is the search's memory. Expressions that
/// yield at most one binding (tests: `not`, `forall`, `assign`, `call`, and conjunctions of
/// them) are evaluated in place by `and` and `or` and leave no iterator behind.
#[allow(clippy::large_enum_variant)] // see AtomIt: boxing atoms costs an allocation per query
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
}

/// The arguments of a query.
enum Query<'d> {
    /// The atom's own arguments, read through the binding (which is, whenever the iterator
    /// runs, the one it was made under): constants, variables and lists of them. The expression
    /// is the atom, or an `or` of the atom and a test (see [`fused`]).
    Raw(&'d Expr),
    /// Instantiated when it was made: arguments with calls, a variable atom, and every query
    /// that has reached the axioms.
    Owned(Box<[Term]>),
}

/// Where an atom iterator is: stored atoms, then axioms, then (for `(or ATOM TEST)`) the test.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Stage {
    Stored,
    Axioms,
    Otherwise,
    Done,
}

pub struct AtomIt<'d> {
    pred: Sym,
    mark: u32,
    /// The axiom of `pred` being tried (index into `Domain::axioms_for`).
    ai: u32,
    stage: Stage,
    key: QueryKey,
    pos: Cursor,
    query: Query<'d>,
    cur: Option<Box<AxiomIt<'d>>>,
}

/// The arguments of a raw query's atom.
fn raw_args(e: &Expr) -> &[Term] {
    match e {
        Expr::Atom(AtomPat::Pred { args, .. }) => args,
        Expr::Or(items) => raw_args(&items[0]),
        _ => unreachable!("a raw query is an atom or a fused or"),
    }
}

/// `(or ATOM TEST)` with a raw atom of a predicate without axioms, such as MTP's time read
/// `(or (mtp-time-P K ?w ?r) ((not ...) (assign ?w 0) (assign ?r 0)))`: one atom iterator that
/// tries the test once the stored atoms are exhausted, which is what `or` does, without a
/// boxed iterator for the disjunct.
fn fused<'d>(items: &'d [Expr], cx: &Ctx<'d>) -> Option<(Sym, &'d Expr)> {
    match items {
        [atom @ Expr::Atom(AtomPat::Pred { pred, args }), test]
            if raw_query(args) && is_test(test) && cx.dom.axioms_for(*pred).is_empty() =>
        {
            Some((*pred, atom))
        }
        _ => None,
    }
}

struct AxiomIt<'d> {
    ax: &'d Axiom,
    own: Bindings,
    branch: usize,
    found: bool,
    cur: Option<Box<PreIt<'d>>>,
}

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

/// Whether the atom's arguments can be matched as written (see [`Query::Raw`]): anything
/// but a call (a call is evaluated, and may fail, when the query is made).
fn raw_query(args: &[Term]) -> bool {
    fn raw(t: &Term) -> bool {
        match t {
            Term::Call(_) => false,
            Term::List(l) => l.items().iter().all(raw) && raw(&l.tail),
            _ => true,
        }
    }
    args.iter().all(raw)
}

/// The value of a variable if bound.
fn resolve<'a>(t: &'a Term, b: &'a Bindings) -> &'a Term {
    match t {
        Term::Var(v) => b.get(*v).unwrap_or(t),
        _ => t,
    }
}

/// Matches the arguments of a raw query against a stored atom exactly as the query
/// instantiated under the binding at `mark` would match: a variable bound before `mark`
/// stands for its value (matched structurally), one bound by this match is an equality test.
fn matches_raw(
    args: &[Term],
    target: &[Term],
    b: &mut Bindings,
    f: &Functions,
    mark: usize,
) -> Result<bool, PlanError> {
    if args.len() != target.len() {
        return Ok(false);
    }
    for (p, t) in args.iter().zip(target) {
        if !match_raw(p, t, b, f, mark)? {
            return Ok(false);
        }
    }
    Ok(true)
}

fn match_raw(
    p: &Term,
    t: &Term,
    b: &mut Bindings,
    f: &Functions,
    mark: usize,
) -> Result<bool, PlanError> {
    if let Term::Var(_) = t {
        return Ok(true); // a variable of the target matches anything
    }
    match p {
        Term::Var(v) => match b.get(*v) {
            // A constant (the target is not a variable here): equal or not, either way.
            Some(Term::Sym(x)) => Ok(matches!(t, Term::Sym(y) if x == y)),
            Some(Term::Num(x)) => Ok(matches!(t, Term::Num(y) if x == y)),
            Some(Term::Nil) => Ok(matches!(t, Term::Nil)),
            Some(value) if !b.bound_since(*v, mark) => {
                let value = value.clone();
                matches(&value, t, b, f)
            }
            _ => matches(p, t, b, f),
        },
        Term::List(pl) => {
            let Term::List(tl) = t else {
                return Ok(false);
            };
            for (i, pi) in pl.items().iter().enumerate() {
                match tl.items().get(i) {
                    Some(ti) => {
                        if !match_raw(pi, ti, b, f, mark)? {
                            return Ok(false);
                        }
                    }
                    // The target ran out of items: only a variable tail can stand for the rest.
                    None => return Ok(matches!(tl.tail, Term::Var(_))),
                }
            }
            let n = pl.items().len();
            let rest = if n == tl.items().len() {
                tl.tail.clone()
            } else {
                tl.skip(n)
            };
            match_raw(&pl.tail, &rest, b, f, mark)
        }
        _ => matches(p, t, b, f),
    }
}

fn mark32(b: &Bindings) -> u32 {
    b.mark() as u32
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
            its: Vec::with_capacity(items.iter().filter(|e| !is_test(e)).count()),
            started: false,
            mark: mark32(b),
        },
        Expr::Or(items) => match fused(items, cx) {
            Some((pred, _)) => It::Atom(atom_it(pred, Query::Raw(e), state, b)),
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
                AtomPat::Pred { pred, args } if raw_query(args) => (*pred, Query::Raw(e)),
                AtomPat::Pred { pred, args } => {
                    let v: Result<Box<[Term]>, _> =
                        args.iter().map(|t| instantiate(t, b, cx.fns)).collect();
                    (*pred, Query::Owned(v?))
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

fn atom_it<'d>(pred: Sym, query: Query<'d>, state: &State, b: &Bindings) -> AtomIt<'d> {
    let key = match &query {
        Query::Raw(e) => state.query_key(pred, raw_args(e), |t| resolve(t, b)),
        Query::Owned(args) => state.query_key(pred, args, |t| t),
    };
    AtomIt {
        pred,
        mark: mark32(b),
        ai: 0,
        stage: Stage::Stored,
        key,
        pos: Cursor::default(),
        query,
        cur: None,
    }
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
            let r = instantiate(t, b, cx.fns)?;
            // A call that cannot be evaluated yet counts as true (SPEC §5.2).
            Ok(matches!(r, Term::Call(_)) || r.is_true())
        }
        Expr::True => Ok(true),
        _ => unreachable!("not a test expression"),
    }
}

impl<'d> AtomIt<'d> {
    fn next(&mut self, cx: &Ctx<'d>, state: &State, b: &mut Bindings) -> Result<bool, PlanError> {
        let mark = self.mark as usize;
        b.undo(mark);
        if self.stage == Stage::Stored {
            while let Some(args) = state.next_candidate(self.pred, &mut self.pos, self.key) {
                let ok = match &self.query {
                    Query::Raw(e) => matches_raw(raw_args(e), args, b, cx.fns, mark)?,
                    Query::Owned(q) => matches_all(q, args, b, cx.fns)?,
                };
                if ok {
                    return Ok(true);
                }
                b.undo(mark);
            }
            self.stage = Stage::Axioms;
        }
        if self.stage == Stage::Axioms {
            if self.axioms(cx, state, b, mark)? {
                return Ok(true);
            }
            self.stage = Stage::Otherwise;
        }
        if self.stage == Stage::Otherwise {
            self.stage = Stage::Done;
            if let Query::Raw(Expr::Or(items)) = self.query {
                if holds(&items[1], cx, state, b)? {
                    return Ok(true);
                }
                b.undo(mark);
            }
        }
        Ok(false)
    }

    /// The next satisfier from the axioms of the predicate.
    fn axioms(
        &mut self,
        cx: &Ctx<'d>,
        state: &State,
        b: &mut Bindings,
        mark: usize,
    ) -> Result<bool, PlanError> {
        let axioms = cx.dom.axioms_for(self.pred);
        if axioms.is_empty() {
            return Ok(false);
        }
        // (A fused `or` has no axioms: only a plain atom gets here.)
        if let Query::Raw(e) = self.query {
            let v: Result<Box<[Term]>, _> = raw_args(e)
                .iter()
                .map(|t| instantiate(t, b, cx.fns))
                .collect();
            self.query = Query::Owned(v?);
        }
        let Query::Owned(query) = &self.query else {
            unreachable!("instantiated above")
        };
        while (self.ai as usize) < axioms.len() {
            if self.cur.is_none() {
                let ax = &cx.dom.axioms[axioms[self.ai as usize]];
                self.cur = AxiomIt::new(ax, query, cx)?.map(Box::new);
                if self.cur.is_none() {
                    self.ai += 1;
                    continue;
                }
            }
            let cur = self.cur.as_mut().expect("axiom iterator");
            if cur.next(cx, state, b, query, mark)? {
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

#[cfg(test)]
mod tests {
    /// A search keeps one iterator per open conjunct of every operator and method it has
    /// applied: its size is the search's memory (see the note on [`super::It`]).
    #[test]
    fn an_iterator_stays_small() {
        let size = std::mem::size_of::<super::It>();
        assert!(size <= 64, "It is {size} bytes");
    }
}
