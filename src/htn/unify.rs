//! Bindings (one slot per variable of a scope, with an undo trail), JSHOP2's one-sided matching
//! (`tests/domains/raw_matching`) and instantiation, which evaluates every call term whose arguments are ground
//! (`tests/domains/unbound_call`).

use super::builtins::{Functions, eval_call, eval_numeric};
use super::error::PlanError;
use super::term::{Builtin, Fun, List, Term};
use smallvec::SmallVec;
use std::cell::RefCell;
use std::sync::Arc;

/// The binding of one scope: a slot per variable, plus a trail so that a choice point can undo
/// exactly what was bound after it.
#[derive(Clone, Debug, Default)]
pub struct Bindings {
    slots: Vec<Option<Term>>,
    /// The slots set, in order; one marked [`OVERWRITTEN`] had a value, kept on `saved`. (The
    /// search keeps a binding per applied operator and method: a trail entry costs 4 bytes.)
    trail: Vec<u32>,
    saved: Vec<Term>,
}

const OVERWRITTEN: u32 = 1 << 31;

impl Bindings {
    pub fn new(n: usize) -> Self {
        Bindings {
            slots: vec![None; n],
            // Each variable is usually bound once: no reallocation on the common path.
            trail: Vec::with_capacity(n),
            saved: Vec::new(),
        }
    }
    pub fn get(&self, slot: u32) -> Option<&Term> {
        self.slots.get(slot as usize).and_then(Option::as_ref)
    }
    /// Sets a slot (bound or not), recording the old value on the trail.
    #[inline(always)]
    pub fn set(&mut self, slot: u32, value: Term) {
        match self.slots[slot as usize].replace(value) {
            None => self.trail.push(slot),
            Some(old) => {
                self.saved.push(old);
                self.trail.push(slot | OVERWRITTEN);
            }
        }
    }
    pub fn mark(&self) -> usize {
        self.trail.len()
    }
    /// Whether the slot was set after `mark` (and is still).
    pub fn bound_since(&self, slot: u32, mark: usize) -> bool {
        self.trail[mark..].iter().any(|&e| e & !OVERWRITTEN == slot)
    }
    /// Unbinds what was bound since `mark`. (Inlined: most calls have nothing to undo.)
    #[inline]
    pub fn undo(&mut self, mark: usize) {
        if self.trail.len() > mark {
            self.unbind(mark);
        }
    }
    fn unbind(&mut self, mark: usize) {
        while self.trail.len() > mark {
            let e = self.trail.pop().expect("trail entry");
            self.slots[(e & !OVERWRITTEN) as usize] = if e & OVERWRITTEN != 0 {
                self.saved.pop()
            } else {
                None
            };
        }
    }
    pub fn len(&self) -> usize {
        self.slots.len()
    }
    /// The current values of all slots (for `:sort-by`, which collects every binding).
    pub fn snapshot(&self) -> Vec<Option<Term>> {
        self.slots.clone()
    }
    /// Restores a snapshot, on the trail.
    pub fn restore(&mut self, snap: &[Option<Term>]) {
        for (i, v) in snap.iter().enumerate() {
            if let Some(v) = v {
                self.set(i as u32, v.clone());
            }
        }
    }
}

/// Bindings given back once their scope is done (an axiom's head failed or its branches ran
/// out, an operator's or a method's precondition is exhausted), to be reused for the next
/// scope: a search asks for a binding per operator, method and axiom it tries, and reusing one
/// saves its two allocations and frees.
#[derive(Default)]
pub struct BindingsPool(RefCell<Vec<Bindings>>);

/// More bindings than are ever in use at once along one branch of the search are freed.
const POOL_SIZE: usize = 32;

impl BindingsPool {
    /// A binding of `n` unbound slots.
    pub fn take(&self, n: usize) -> Bindings {
        match self.0.borrow_mut().pop() {
            Some(mut b) => {
                b.slots.resize(n, None);
                b.trail.reserve(n);
                b
            }
            None => Bindings::new(n),
        }
    }
    /// Gives a binding back (its values are dropped now).
    pub fn give(&self, mut b: Bindings) {
        let mut pool = self.0.borrow_mut();
        if pool.len() < POOL_SIZE {
            b.slots.clear();
            b.trail.clear();
            b.saved.clear();
            pool.push(b);
        }
    }
}

/// Matches `pattern` (its variables are slots of `b`) against `target`: a variable on
/// the target side matches anything and binds nothing; an unbound pattern variable is bound to
/// the target; a bound one must equal it.
pub fn matches(
    pattern: &Term,
    target: &Term,
    b: &mut Bindings,
    f: &Functions,
) -> Result<bool, PlanError> {
    if let Term::Var(_) = target {
        return Ok(true);
    }
    Ok(match pattern {
        Term::Var(v) => match b.get(*v) {
            None => {
                b.set(*v, target.clone());
                true
            }
            Some(bound) => bound == target,
        },
        Term::Sym(s) => matches!(target, Term::Sym(t) if t == s),
        Term::Num(n) => matches!(target, Term::Num(t) if t == n),
        Term::Nil => matches!(target, Term::Nil),
        Term::List(p) => match target {
            Term::List(t) => match_lists(p, t, b, f)?,
            _ => false,
        },
        Term::Call(_) => {
            let value = instantiate(pattern, b, f)?;
            match value {
                Term::Call(_) => false,
                v => matches(&v, target, b, f)?,
            }
        }
    })
}

fn match_lists(p: &List, t: &List, b: &mut Bindings, f: &Functions) -> Result<bool, PlanError> {
    match_lists_with(p, t, b, &mut |x, y, b| matches(x, y, b, f))
}

/// Matches the items of list `p` against those of `t` with `m`, then `p`'s tail against the
/// rest of `t`.
pub fn match_lists_with(
    p: &List,
    t: &List,
    b: &mut Bindings,
    m: &mut impl FnMut(&Term, &Term, &mut Bindings) -> Result<bool, PlanError>,
) -> Result<bool, PlanError> {
    for (i, pi) in p.items().iter().enumerate() {
        match t.items().get(i) {
            Some(ti) => {
                if !m(pi, ti, b)? {
                    return Ok(false);
                }
            }
            // The target ran out of items: only a variable tail can stand for the rest.
            None => return Ok(matches!(t.tail, Term::Var(_))),
        }
    }
    let n = p.items().len();
    let rest = if n == t.items().len() {
        t.tail.clone()
    } else {
        t.skip(n)
    };
    m(&p.tail, &rest, b)
}

/// Substitutes the bound variables of `t` and evaluates every call whose arguments became
/// ground. A bound variable's value is not substituted again (as JSHOP2).
pub fn instantiate(t: &Term, b: &Bindings, f: &Functions) -> Result<Term, PlanError> {
    Ok(match t {
        Term::Var(v) => match b.get(*v) {
            Some(value) => value.clone(),
            None => t.clone(),
        },
        Term::Sym(_) | Term::Num(_) | Term::Nil => t.clone(),
        Term::List(l) => {
            if !needs_instantiation(t) {
                return Ok(t.clone());
            }
            let items = instantiate_all(l.items(), b, f)?;
            Term::list(items, instantiate(&l.tail, b, f)?)
        }
        Term::Call(c) => {
            if let Fun::Builtin(op) = c.fun
                && let Some(v) = numeric_call(op, &c.args, b)
            {
                return Ok(v);
            }
            // On the stack: most calls are evaluated at once.
            let args = c
                .args
                .iter()
                .map(|x| instantiate(x, b, f))
                .collect::<Result<SmallVec<[Term; 4]>, _>>()?;
            if args.iter().all(Term::is_ground) {
                eval_call(c, &args, f)?
            } else {
                Term::Call(Arc::new(super::term::CallTerm {
                    fun: c.fun,
                    args: args.into_vec().into_boxed_slice(),
                    span: c.span,
                }))
            }
        }
    })
}

/// A built-in call whose arguments are numbers, variables bound to numbers or such calls
/// whose value is a number (`(call / (call ^ (call + ...) 0.5) ?v)`), evaluated without
/// instantiating them: the value [`instantiate`] gives, or `None` when it must be asked (an
/// unbound variable, a symbol, `member`, a comparison's NIL used as a number, which is an error
/// there).
fn numeric_call(op: Builtin, args: &[Term], b: &Bindings) -> Option<Term> {
    let mut x = SmallVec::<[f64; 4]>::new();
    for a in args {
        x.push(match a {
            Term::Num(n) => *n,
            Term::Var(v) => b.get(*v)?.as_num()?,
            Term::Call(c) => match c.fun {
                Fun::Builtin(inner) => numeric_call(inner, &c.args, b)?.as_num()?,
                Fun::User(_) => return None,
            },
            _ => return None,
        });
    }
    eval_numeric(op, &x)
}

/// Whether the condition `(call ...)` holds, as [`instantiate`] and [`Term::is_true`] decide
/// it, read in place: a built-in on numbers as [`numeric_call`] evaluates it, and `=`, `!=`
/// and `member` on ground values compared where they are (no argument copied into an instance
/// of the call, no list's reference count touched). `None` when the call must be instantiated: a user
/// function, an argument that is not ground (the call then counts as true,
/// `tests/domains/unbound_call`) or a call that is an error.
pub fn call_holds(t: &Term, b: &Bindings) -> Option<bool> {
    let Term::Call(c) = t else {
        return None;
    };
    let Fun::Builtin(op) = c.fun else {
        return None;
    };
    if let Some(v) = numeric_call(op, &c.args, b) {
        return Some(v.is_true());
    }
    let mut args = SmallVec::<[&Term; 4]>::new();
    for a in c.args.iter() {
        let v = match a {
            Term::Var(v) => b.get(*v)?,
            t => t,
        };
        if !v.is_ground() {
            return None;
        }
        args.push(v);
    }
    match op {
        Builtin::Equal => Some(args.windows(2).all(|w| w[0] == w[1])),
        Builtin::NotEqual => Some(args.windows(2).all(|w| w[0] != w[1])),
        Builtin::Member => match (args.first(), args.get(1)) {
            (Some(_), Some(Term::Nil)) => Some(false),
            (Some(x), Some(Term::List(l))) => Some(l.items().iter().any(|t| t == *x)),
            _ => None, // an error: not a list, too few arguments
        },
        // Arithmetic and comparisons on something else than numbers: an error.
        _ => None,
    }
}

fn needs_instantiation(t: &Term) -> bool {
    match t {
        Term::Var(_) | Term::Call(_) => true,
        Term::Sym(_) | Term::Num(_) | Term::Nil => false,
        Term::List(l) => l.items().iter().any(needs_instantiation) || needs_instantiation(&l.tail),
    }
}

/// Instantiates every term of a list, into a vector of exactly their number (`collect` of a
/// `Result` iterator cannot know it: it grows the vector, and a boxed slice made of it is one
/// more reallocation).
pub fn instantiate_all(ts: &[Term], b: &Bindings, f: &Functions) -> Result<Vec<Term>, PlanError> {
    let mut out = Vec::with_capacity(ts.len());
    for t in ts {
        out.push(instantiate(t, b, f)?);
    }
    Ok(out)
}

/// Matches argument lists position by position (the arity must agree).
pub fn matches_all(
    patterns: &[Term],
    targets: &[Term],
    b: &mut Bindings,
    f: &Functions,
) -> Result<bool, PlanError> {
    if patterns.len() != targets.len() {
        return Ok(false);
    }
    for (p, t) in patterns.iter().zip(targets) {
        if !matches(p, t, b, f)? {
            return Ok(false);
        }
    }
    Ok(true)
}
