//! The answers of static and keyed axioms, kept across searches ([`AxiomTable`]).

use super::atom::{Query, atom_it};
use super::*;
use crate::htn::state::FxHasher;
use smallvec::SmallVec;
use std::cell::{Cell, RefCell};
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// The answers of a problem's static and keyed axioms, kept across the searches of one
/// thread: planning many variants of one problem (the same facts but for a few predicates, as
/// [`Planner::solve_in`](crate::htn::Planner::solve_in) does), each search asks the same
/// static axioms the same questions and gets the same answers, and the keyed ones too when
/// the facts they read that operators change are the same.
///
/// An axiom predicate is static when no proof of it can read a predicate that an operator adds
/// or deletes or that the variants differ in (the `varying` predicates of [`AxiomTable::new`]),
/// transitively through the axioms it uses, and it calls no user function or comparator.
/// A query of such a predicate whose arguments are each ground or a variable that is unbound
/// (and appears once) has the same answers, in the same order, in every state that agrees
/// on the facts of the predicates that do not vary: the first time it is asked, all its
/// answers (at most 1,024) are found the ordinary way and kept, keyed by its ground
/// arguments; every later time they are read back in order, binding what the proof would have
/// bound. A query that does not fit (a variable bound to a term with variables, a variable
/// asked twice, an answer that leaves a variable inside a term, more than 1,024 answers, an
/// error while finding them, a full table: about a million values, 16 MiB) is proved the
/// ordinary way, as is every query when a trace is on (it reports the axioms tried).
///
/// An axiom predicate is keyed when its proofs read no `varying` predicate and no user
/// function or comparator, but read predicates that operators add or delete (and no
/// operator's `forall` effect reads it in its condition, where the state changes while the
/// answers are asked for): its answers are kept as a static one's, per query and per the
/// atoms of those predicates in their order (at most 64 of them; a query in a state with
/// more is proved the ordinary way). A search that comes back to the same atoms of those
/// predicates (as the searches of variants of a problem do, step for step, while they take
/// the same steps) reads its answers back instead of proving them again. A keyed predicate
/// whose first 256 queries were more than half of them new (its atoms seldom come back) is
/// proved the ordinary way from then on.
///
/// Only for searches on states of one problem: a state whose facts of a predicate that does
/// not vary differ from those the answers were found in gets the answers of the other state.
/// Not shared between threads (it is `Send`, not `Sync`): a program that plans on several
/// threads keeps one per thread, beside that thread's initial state.
///
/// ```
/// use aerie::htn::{AxiomTable, Domain, Planner, Problem, Term};
/// use aerie::syntax::Source;
/// use std::ops::ControlFlow;
///
/// let domain = Domain::parse(&Source::new("d", "(defdomain d (
///   (:- (near ?x ?y) ((road ?x ?y)))
///   (:method (travel) ((at ?x) (near ?x ?y) (open ?y)) ((!go ?x ?y)))
///   (:operator (!go ?x ?y) () ((at ?x)) ((at ?y)))))")).unwrap();
/// let problem = Problem::parse(
///     &Source::new("p", "(defproblem p d ((at a) (road a b) (road a c)) ((travel)))"),
///     &domain,
/// ).unwrap();
/// let (part, sym) = (&problem.parts[0], |n| problem.symbols.get(n).unwrap());
/// // `open` varies between the searches; `near` reads only `road`, which nothing changes.
/// let table = AxiomTable::new(&domain, &[sym("open")]);
/// assert!(table.is_static(sym("near")));
/// let mut planner = Planner::new(&domain);
/// planner.axiom_table(&table);
/// for open in ["c", "b"] {
///     let mut state = Planner::initial_state(part);
///     state.add(sym("open"), &[Term::Sym(sym(open))]);
///     let mut step = None;
///     planner.solve_in(part, &mut state, |plan| {
///         step = Some(plan.step(0, problem.names()));
///         ControlFlow::Break(())
///     }).unwrap();
///     assert_eq!(step.unwrap(), format!("(!go a {open})"));
/// }
/// assert_eq!(table.len(), 1); // `(near a ?y)`, asked in both searches, proved once
/// ```
pub struct AxiomTable {
    /// By predicate number: whether (and how) its answers are kept.
    kinds: Vec<Kind>,
    /// Every query asked (looked up by its arguments as the binding resolves them: no key
    /// is made to find one).
    queries: RefCell<hashbrown::HashTable<Asked>>,
    /// The answers (only ever added to: an iterator reads them by index).
    kept: RefCell<Vec<Answers>>,
    /// What `queries` and `kept` hold, counted as [`MAX_KEPT`] counts.
    size: Cell<usize>,
}

/// Answers kept for one query at most (a query with more is proved the ordinary way).
pub(crate) const MAX_ANSWERS: usize = 1024;
/// The atoms of the changed predicates that a keyed axiom's answers are kept for at most
/// (each query compares them).
const MAX_FACTS: usize = 64;

/// How a predicate's answers are kept.
#[derive(Clone, Debug)]
enum Kind {
    /// Proved the ordinary way.
    Proved,
    /// Static: fixed by the facts no search changes.
    Static,
    /// Keyed: fixed by those and the atoms of these predicates, which operators change;
    /// with how often it was asked, and asked something not kept yet.
    Keyed {
        keys: Box<[Sym]>,
        asked: Cell<u32>,
        new: Cell<u32>,
    },
}

/// What a table keeps at most, counted as one per query plus one per value of an answer and
/// one per atom a keyed query was asked with (about 16 MiB); once full, a query not yet kept
/// is proved the ordinary way.
pub(crate) const MAX_KEPT: usize = 1 << 20;

/// A keyed predicate asked this often, more than half the time something not kept yet (its
/// atoms seldom come back), is proved the ordinary way from then on: finding and keeping all
/// the answers of each query costs more than proving what the search asks for.
const TRIAL: u32 = 256;

/// A query asked: its predicate and its arguments (`None` for an unbound variable), for a
/// keyed predicate the atoms of the changed predicates it reads when it was asked (`facts`,
/// `counts` of them per predicate), their hash, and its answers' index in `kept` (`None`:
/// proved the ordinary way).
struct Asked {
    hash: u64,
    pred: Sym,
    args: Box<[Option<Term>]>,
    facts: Box<[Arc<[Term]>]>,
    counts: Box<[u32]>,
    at: Option<u32>,
}

/// A query's arguments as the binding resolves them: a ground value, or `None` for an unbound
/// variable.
type Resolved<'a> = SmallVec<[Option<&'a Term>; 8]>;

/// The answers of one query: per answer, the values of its unbound variables in the order of
/// the arguments (`None`: left unbound), `width` of them.
struct Answers {
    width: usize,
    count: usize,
    values: Box<[Option<Term>]>,
}

impl AxiomTable {
    /// A table for the searches of `domain` on states of one problem, which differ in the
    /// facts of the `varying` predicates only.
    pub fn new(domain: &Domain, varying: &[Sym]) -> AxiomTable {
        let mut kinds = Vec::new();
        if let Some(changed) = &domain.reads.changed {
            for (&pred, reads) in &domain.reads.axioms {
                let Some(reads) = reads else { continue };
                if reads.iter().any(|q| varying.contains(q)) {
                    continue;
                }
                let keys: Box<[Sym]> = reads
                    .iter()
                    .filter(|q| changed.contains(q))
                    .copied()
                    .collect();
                let kind = if keys.is_empty() {
                    Kind::Static
                } else if domain.reads.live.contains(&pred) {
                    continue;
                } else {
                    Kind::Keyed {
                        keys,
                        asked: Cell::new(0),
                        new: Cell::new(0),
                    }
                };
                let i = pred.0 as usize;
                if kinds.len() <= i {
                    kinds.resize(i + 1, Kind::Proved);
                }
                kinds[i] = kind;
            }
        }
        AxiomTable {
            kinds,
            queries: RefCell::default(),
            kept: RefCell::default(),
            size: Cell::new(0),
        }
    }

    /// Whether the axioms of `pred` are static.
    pub fn is_static(&self, pred: Sym) -> bool {
        matches!(self.kinds.get(pred.0 as usize), Some(Kind::Static))
    }

    /// Whether the axioms of `pred` are keyed.
    pub fn is_keyed(&self, pred: Sym) -> bool {
        matches!(self.kinds.get(pred.0 as usize), Some(Kind::Keyed { .. }))
    }

    /// Whether the answers of the axioms of `pred` are kept (static or keyed).
    #[inline]
    pub(crate) fn keeps(&self, pred: Sym) -> bool {
        !matches!(self.kinds.get(pred.0 as usize), None | Some(Kind::Proved))
    }

    /// How many queries have their answers kept.
    pub fn len(&self) -> usize {
        self.kept.borrow().len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The iterator over the kept answers of the raw query `e` of the kept `pred` under
    /// `b`, found now if they are not kept yet; `None` when the query is proved the ordinary
    /// way. (Not inlined: a search pays only for looking whether it has a table and the
    /// predicate is static.)
    #[inline(never)]
    pub(super) fn tabled<'d>(
        &'d self,
        e: &'d Expr,
        pred: Sym,
        cx: &Ctx<'d>,
        state: &State,
        b: &Bindings,
    ) -> Option<TabledIt<'d>> {
        let Expr::Atom(AtomPat::Pred { args, .. }) = e else {
            return None;
        };
        let at = self.answers(pred, args, cx, state, b)?;
        Some(TabledIt {
            args,
            table: self,
            at,
            next: 0,
            mark: mark32(b),
        })
    }

    /// The index in `kept` of the answers of the raw query `args` of the kept `pred` under
    /// `b` in `state` (see [`AxiomTable::tabled`]).
    fn answers(
        &self,
        pred: Sym,
        args: &[Term],
        cx: &Ctx<'_>,
        state: &State,
        b: &Bindings,
    ) -> Option<u32> {
        let (keys, stats) = match &self.kinds[pred.0 as usize] {
            Kind::Keyed { keys, asked, new } => {
                if asked.get() >= TRIAL && new.get() > asked.get() / 2 {
                    return None;
                }
                (&keys[..], Some((asked, new)))
            }
            _ => (&[][..], None),
        };
        let resolved = resolve(args, b)?;
        let mut h = FxHasher::default();
        pred.hash(&mut h);
        resolved.hash(&mut h);
        let mut facts = 0;
        for &p in keys {
            let (digest, n) = state.digest_of(p);
            h.write_u64(digest);
            facts += n;
        }
        if facts > MAX_FACTS {
            return None;
        }
        let hash = h.finish();
        let same = |q: &Asked| {
            q.hash == hash
                && q.pred == pred
                && q.args.len() == resolved.len()
                && q.args.iter().zip(&resolved).all(|(k, r)| match (k, r) {
                    (Some(k), Some(r)) => k == *r,
                    (None, None) => true,
                    _ => false,
                })
                && same_facts(q, keys, state)
        };
        if let Some((asked, _)) = stats {
            asked.set(asked.get().saturating_add(1));
        }
        if let Some(q) = self.queries.borrow().find(hash, same) {
            return q.at;
        }
        if let Some((_, new)) = stats {
            new.set(new.get().saturating_add(1));
        }
        if self.size.get() >= MAX_KEPT {
            return None;
        }
        let args: Box<[Option<Term>]> = resolved.iter().map(|r| r.cloned()).collect();
        let mut kept_facts = Vec::with_capacity(facts);
        let mut counts = Vec::with_capacity(keys.len());
        for &p in keys {
            let before = kept_facts.len();
            kept_facts.extend(state.shared_atoms_of(p).cloned());
            counts.push((kept_facts.len() - before) as u32);
        }
        // An atom unequal to itself (a NaN) would never be found again.
        if !kept_facts.iter().all(|a| a.iter().all(reflexive)) {
            return None;
        }
        // (Nothing borrowed while proving: the proof asks the table too.)
        let found = match prove(pred, &args, cx, state) {
            Ok(found) => found,
            // A limit stops the ordinary proof too; any other error is left to it to report.
            Err(e) if e.limit().is_some() => return None,
            Err(_) => None,
        };
        let size = 1 + facts + found.as_ref().map_or(0, |a| a.values.len());
        self.size.set(self.size.get() + size);
        let at = found.map(|a| {
            let mut kept = self.kept.borrow_mut();
            kept.push(a);
            kept.len() as u32 - 1
        });
        let asked = Asked {
            hash,
            pred,
            args,
            facts: kept_facts.into(),
            counts: counts.into(),
            at,
        };
        self.queries
            .borrow_mut()
            .insert_unique(hash, asked, |q| q.hash);
        at
    }
}

/// The arguments of a raw query under `b`: `None` when the query does not fit the table.
fn resolve<'a>(args: &'a [Term], b: &'a Bindings) -> Option<Resolved<'a>> {
    let mut out = Resolved::new();
    for a in args {
        let value = match a {
            Term::Var(v) => match b.get(*v) {
                None => {
                    // Each unbound variable once.
                    let asked_before = args
                        .iter()
                        .zip(&out)
                        .any(|(x, r)| r.is_none() && matches!(x, Term::Var(w) if w == v));
                    if asked_before {
                        return None;
                    }
                    out.push(None);
                    continue;
                }
                Some(t) => t,
            },
            t => t,
        };
        // Ground (a list with variables is not looked up), and equal to itself (a NaN is
        // not: it would never be found again).
        if !value.is_ground() || !reflexive(value) {
            return None;
        }
        out.push(Some(value));
    }
    Some(out)
}

/// Whether the atoms of the changed predicates `keys` in `state` are those the query `q` was
/// asked with, in the same order.
fn same_facts(q: &Asked, keys: &[Sym], state: &State) -> bool {
    let mut at = 0;
    for (&p, &n) in keys.iter().zip(&q.counts) {
        let n = n as usize;
        if state.digest_of(p).1 != n {
            return false;
        }
        let kept = &q.facts[at..at + n];
        let same = state
            .shared_atoms_of(p)
            .zip(kept)
            .all(|(a, k)| Arc::ptr_eq(a, k) || a[..] == k[..]);
        if !same {
            return false;
        }
        at += n;
    }
    true
}

/// Whether `t == t` (no NaN inside).
fn reflexive(t: &Term) -> bool {
    match t {
        Term::Num(n) => !n.is_nan(),
        Term::List(l) => l.items().iter().all(reflexive) && reflexive(&l.tail),
        _ => true,
    }
}

/// Every answer of the query, found the ordinary way in a scope of its own (a slot per unbound
/// variable); `None` when they do not fit the table.
fn prove(
    pred: Sym,
    key: &[Option<Term>],
    cx: &Ctx<'_>,
    state: &State,
) -> Result<Option<Answers>, PlanError> {
    let mut width = 0;
    let args: Box<[Term]> = key
        .iter()
        .map(|a| match a {
            Some(t) => t.clone(),
            None => {
                width += 1;
                Term::Var(width - 1)
            }
        })
        .collect();
    let mut own = Bindings::new(width as usize);
    let mut it = atom_it(pred, Query::Owned(args), state, &own);
    let (mut values, mut count) = (Vec::new(), 0);
    while it.next(cx, state, &mut own)? {
        count += 1;
        if count > MAX_ANSWERS {
            return Ok(None);
        }
        for slot in 0..width {
            let v = own.get(slot).cloned();
            if v.as_ref().is_some_and(|t| !t.is_ground()) {
                return Ok(None);
            }
            values.push(v);
        }
    }
    Ok(Some(Answers {
        width: width as usize,
        count,
        values: values.into_boxed_slice(),
    }))
}

/// An iterator over kept answers: binds the query's unbound variables to each in turn.
pub struct TabledIt<'d> {
    args: &'d [Term],
    table: &'d AxiomTable,
    /// The answers' index in the table.
    at: u32,
    next: u32,
    mark: u32,
}

impl<'d> TabledIt<'d> {
    /// (Not inlined into [`It::next`], which then inlines the atom iterator's.)
    #[inline(never)]
    pub(super) fn next(&mut self, cx: &Ctx<'d>, b: &mut Bindings) -> Result<bool, PlanError> {
        b.undo(self.mark as usize);
        cx.guard.tick()?;
        let kept = self.table.kept.borrow();
        let (i, a) = (self.next as usize, &kept[self.at as usize]);
        if i >= a.count {
            return Ok(false);
        }
        self.next += 1;
        let mut values = a.values[i * a.width..(i + 1) * a.width].iter();
        for t in self.args {
            if let Term::Var(v) = t
                && b.get(*v).is_none()
                && let Some(Some(value)) = values.next()
            {
                b.set(*v, value.clone());
            }
        }
        Ok(true)
    }
}
