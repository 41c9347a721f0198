//! Atom queries: the stored atoms of a predicate through the state's index (matched through the
//! binding, without instantiating the query, where that is exact), then its axioms in domain
//! order, then, for an `(or ATOM TEST)`, the test.

use super::*;
use crate::htn::state::{Cursor, QueryKey};
use crate::htn::term::List;
use crate::htn::unify::{instantiate_all, match_lists_with, matches};

/// The arguments of a query.
pub(super) enum Query<'d> {
    /// The atom's own arguments, read through the binding (which is, whenever the iterator
    /// runs, the one it was made under), for the stored atoms and the axioms' heads alike:
    /// constants, variables and lists of them. The expression is the atom, or an `or` of the
    /// atom and a test (see [`fused`]).
    Raw(&'d Expr),
    /// Instantiated when it was made: arguments with calls, and a variable atom.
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
pub(super) fn fused(items: &[Expr], cx: &Ctx<'_>) -> Option<Sym> {
    match items {
        [
            Expr::Atom(AtomPat::Pred {
                pred, calls: false, ..
            }),
            test,
        ] if is_test(test) && cx.dom.axioms_for(*pred).is_empty() => Some(*pred),
        _ => None,
    }
}

struct AxiomIt<'d> {
    ax: &'d Axiom,
    own: Bindings,
    branch: usize,
    found: bool,
    /// The iterator of the branch being tried (in the box of the axiom's iterator: no box of
    /// its own).
    cur: Option<PreIt<'d>>,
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
        Term::List(pl) => match t {
            Term::List(tl) => {
                match_lists_with(pl, tl, b, &mut |x, y, b| match_raw(x, y, b, f, mark))
            }
            _ => Ok(false),
        },
        _ => matches(p, t, b, f),
    }
}

pub(super) fn atom_it<'d>(pred: Sym, query: Query<'d>, state: &State, b: &Bindings) -> AtomIt<'d> {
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

impl<'d> AtomIt<'d> {
    /// (Inlined into [`It::next`]: out of line it costs the searches 1-2% more instructions.)
    #[inline(always)]
    pub(super) fn next(
        &mut self,
        cx: &Ctx<'d>,
        state: &State,
        b: &mut Bindings,
    ) -> Result<bool, PlanError> {
        let mark = self.mark as usize;
        b.undo(mark);
        cx.guard.tick()?;
        if self.stage == Stage::Stored {
            while let Some(args) = state.next_candidate(self.pred, &mut self.pos, self.key) {
                cx.guard.tick()?;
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
        let AtomIt { ai, cur, query, .. } = self;
        while (*ai as usize) < axioms.len() {
            if cur.is_none() {
                let ax = &cx.dom.axioms[axioms[*ai as usize]];
                *cur = AxiomIt::new(ax, query, b, cx)?.map(Box::new);
                if cur.is_none() {
                    *ai += 1;
                    continue;
                }
            }
            let it = cur.as_mut().expect("axiom iterator");
            if it.next(cx, state, b, query, mark)? {
                return Ok(true);
            }
            if let Some(done) = cur.take() {
                cx.bindings.give(done.own);
            }
            *ai += 1;
        }
        Ok(false)
    }
}

impl Query<'_> {
    /// The arguments as instantiated under `b` (which for a raw query cannot fail: it has no
    /// calls).
    fn instantiated(&self, b: &Bindings, f: &Functions) -> Result<Box<[Term]>, PlanError> {
        match self {
            Query::Raw(e) => Ok(instantiate_all(raw_args(e), b, f)?.into_boxed_slice()),
            Query::Owned(q) => Ok(q.clone()),
        }
    }
}

/// Matches `pattern` (its variables are slots of `own`) against the raw query argument `q`
/// instantiated under `b`, as [`matches`] against that instance would, without making it
/// unless `q` is a list.
fn match_instance_of(
    pattern: &Term,
    q: &Term,
    b: &Bindings,
    own: &mut Bindings,
    f: &Functions,
) -> Result<bool, PlanError> {
    match q {
        Term::Var(v) => match b.get(*v) {
            Some(value) => matches_open(pattern, value, own, f),
            None => Ok(true), // a variable of the target matches anything
        },
        Term::List(_) => matches_open(pattern, &instantiate(q, b, f)?, own, f),
        _ => matches(pattern, q, own, f),
    }
}

/// [`matches`] of an axiom's head argument against a query argument that may hold unbound
/// variables of the caller inside a list (`(wrap (?y))`): those match anything and bind
/// nothing, as a variable of the target does at the top, so that a head variable matched
/// against such a list stays unbound. Bound to the list, it would carry the caller's
/// variables into the axiom, where their slots name the axiom's own variables (or none:
/// `tests/fixtures/fuzz_plan/axiom_query_list_variable`).
fn matches_open(
    pattern: &Term,
    target: &Term,
    own: &mut Bindings,
    f: &Functions,
) -> Result<bool, PlanError> {
    if target.is_ground() {
        return matches(pattern, target, own, f);
    }
    match (pattern, target) {
        (_, Term::Var(_)) => Ok(true),
        (Term::Var(v), _) => match own.get(*v) {
            None => Ok(true),
            // A value of the axiom's own (ground): matched, binding nothing.
            Some(value) => {
                let value = value.clone();
                matches(&value, target, own, f)
            }
        },
        (Term::List(p), Term::List(t)) => {
            match_lists_with(p, t, own, &mut |x, y, b| matches_open(x, y, b, f))
        }
        _ => matches(pattern, target, own, f),
    }
}

/// The value a raw query argument stands for: itself, or the value of a variable bound before
/// `mark`; `None` for a variable bound since (an equality test) or unbound.
fn value_before<'a>(q: &'a Term, b: &'a Bindings, mark: usize) -> Option<&'a Term> {
    match q {
        Term::Var(v) if b.bound_since(*v, mark) => None,
        Term::Var(v) => b.get(*v),
        _ => Some(q),
    }
}

/// Whether the ground `value` matches the list `template` instantiated under `own`, as
/// [`matches`] of the value against that instance would (a ground pattern binds nothing), without
/// making it: the template's items (a variable's value, or the variable itself, which matches
/// anything), then those of the list its tail is bound to. `None` when an item of the template
/// is a list or a call: then the instance must be made.
fn ground_matches_instance(
    value: &Term,
    template: &List,
    own: &Bindings,
    f: &Functions,
) -> Result<Option<bool>, PlanError> {
    // A ground pattern binds nothing: an empty binding (no allocation) to match it with.
    let b = &mut Bindings::default();
    // The instance is a list (the template has an item): nothing but a list matches it.
    let Term::List(v) = value else {
        return Ok(Some(false));
    };
    let first = template.items();
    // The instance's items after the template's own, and its tail (never a list).
    let (more, last): (&[Term], &Term) = match &template.tail {
        Term::Var(x) => match own.get(*x) {
            Some(Term::List(rest)) => (rest.items(), &rest.tail),
            Some(t) => (&[], t),
            None => (&[], &template.tail),
        },
        t => (&[], t),
    };
    let len = first.len() + more.len();
    for (i, pi) in v.items().iter().enumerate() {
        if i >= len {
            // The instance ran out of items: only a variable tail stands for the rest.
            return Ok(Some(matches!(last, Term::Var(_))));
        }
        let ti = match first.get(i) {
            Some(Term::Var(y)) => own.get(*y).unwrap_or(&first[i]),
            Some(Term::List(_) | Term::Call(_)) => return Ok(None),
            Some(t) => t,
            None => &more[i - first.len()],
        };
        if !matches(pi, ti, b, f)? {
            return Ok(Some(false));
        }
    }
    if v.items().len() < len {
        // The rest of the instance is a list, and the value's tail (NIL or a constant) is not.
        return Ok(Some(false));
    }
    Ok(Some(matches(&v.tail, last, b, f)?))
}

impl<'d> AxiomIt<'d> {
    /// Whether the query matches the head instantiated under the satisfier in `own`, as
    /// [`matches_all`] of the instantiated query and head would: a head variable's value is
    /// matched in place (no copy of the head), and a raw query is read through the binding
    /// (see [`matches_raw`]).
    fn head_matches(
        &self,
        query: &Query<'_>,
        b: &mut Bindings,
        cx: &Ctx<'d>,
        mark: usize,
    ) -> Result<bool, PlanError> {
        let f = cx.fns;
        let params = &self.ax.params;
        let one = |q: &Term, t: &Term, b: &mut Bindings| match query {
            Query::Raw(_) => match_raw(q, t, b, f, mark),
            Query::Owned(_) => matches(q, t, b, f),
        };
        let args = match query {
            Query::Raw(e) => raw_args(e),
            Query::Owned(q) => q,
        };
        // `AxiomIt::new` matched the head with the query: the arities agree.
        debug_assert_eq!(args.len(), params.len());
        if self.ax.head_calls {
            // The whole head first: a call in it that fails is an error whatever matches.
            let head =
                instantiate_all(params, &self.own, f).map_err(|e| e.in_scope(&self.ax.vars))?;
            for (q, t) in args.iter().zip(head.iter()) {
                if !one(q, t, b)? {
                    return Ok(false);
                }
            }
            return Ok(true);
        }
        for (q, p) in args.iter().zip(params.iter()) {
            let ok = match p {
                Term::Var(v) => match self.own.get(*v) {
                    Some(value) => one(q, value, b)?,
                    None => true, // an unbound variable of the head matches anything
                },
                Term::List(template) => {
                    // A ground value asked for (`(all_assembled ?deps)`, ?deps bound before)
                    // is compared with the head's instance in place, which is then not made
                    // (`(?d . ?rest)` would copy the rest of the list at every level).
                    let value = match query {
                        Query::Raw(_) => value_before(q, b, mark),
                        Query::Owned(_) => Some(q),
                    };
                    let fast = match value.filter(|v| v.is_ground()) {
                        Some(v) => ground_matches_instance(v, template, &self.own, f)?,
                        None => None,
                    };
                    match fast {
                        Some(ok) => ok,
                        None => one(q, &instantiate(p, &self.own, f)?, b)?,
                    }
                }
                _ => one(q, p, b)?,
            };
            if !ok {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The iterator of axiom `ax` for the query (made under `b`), if its head matches it.
    fn new(
        ax: &'d Axiom,
        query: &Query<'_>,
        b: &Bindings,
        cx: &Ctx<'d>,
    ) -> Result<Option<Self>, PlanError> {
        let mut own = cx.bindings.take(ax.vars.len());
        let head = match query {
            Query::Owned(q) => {
                let mut ok = q.len() == ax.params.len();
                for (p, q) in ax.params.iter().zip(q.iter()) {
                    if !ok {
                        break;
                    }
                    ok = matches_open(p, q, &mut own, cx.fns)?;
                }
                ok
            }
            Query::Raw(e) => {
                let args = raw_args(e);
                let mut ok = args.len() == ax.params.len();
                for (p, q) in ax.params.iter().zip(args.iter()) {
                    if !ok {
                        break;
                    }
                    ok = match_instance_of(p, q, b, &mut own, cx.fns)?;
                }
                ok
            }
        };
        if !head {
            cx.bindings.give(own);
            return Ok(None);
        }
        if let Some(t) = &cx.trace {
            let query = query.instantiated(b, cx.fns)?;
            (t.0)(
                &Tried::Axiom {
                    axiom: ax,
                    query: &query,
                },
                false,
                0,
            );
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
        query: &Query<'_>,
        mark: usize,
    ) -> Result<bool, PlanError> {
        let depth = cx.depth.get() + 1;
        if depth > MAX_AXIOM_DEPTH {
            return Err(PlanError::new(PlanErrorKind::AxiomDepth {
                axiom: self.ax.pred,
                max: MAX_AXIOM_DEPTH,
            })
            .at(self.ax.span));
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
        query: &Query<'_>,
        mark: usize,
    ) -> Result<bool, PlanError> {
        loop {
            if self.cur.is_none() {
                if self.branch >= self.ax.branches.len() {
                    return Ok(false);
                }
                let pre = &self.ax.branches[self.branch].1;
                let it = PreIt::new(pre, cx, state, &mut self.own);
                self.cur = Some(it.map_err(|e| e.in_scope(&self.ax.vars))?);
            }
            let cur = self.cur.as_mut().expect("branch iterator");
            let found = cur.next(cx, state, &mut self.own);
            if found.map_err(|e| e.in_scope(&self.ax.vars))? {
                if self.head_matches(query, b, cx, mark)? {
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
