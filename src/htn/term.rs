//! Interned symbols and terms: constants, doubles, NIL, variables (slots of a scope), lists with
//! an optional dotted tail, and call terms not yet evaluated.

use super::state::SEED;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

pub use crate::syntax::ast::{Builtin, Span};

/// An interned name: a constant, a predicate, a task name (compound or primitive).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Sym(pub u32);

/// The symbol table. Constants and predicates share it, as in JSHOP2; task names live in it too
/// (they never clash: primitive names start with `!`, and compound tasks are looked up by name
/// in their own method table).
///
/// Compact, as a problem can name millions of constants: the names one after the other in one
/// string, and a hash table of symbol numbers looked up through it (about 14 bytes per symbol
/// beyond its name, where a map of owned strings beside a vector of them took about 100).
#[derive(Clone, Default)]
pub struct Symbols {
    /// Every name, in symbol order, one after the other.
    text: String,
    /// Where each name ends in `text`.
    ends: Vec<usize>,
    /// The symbols, by the hash of their name.
    table: hashbrown::HashTable<Sym>,
}

/// The hash of a name: the FxHash mixing step eight bytes at a time, then MurmurHash3's
/// finaliser (names differ in a few bytes, `package1` .. `package999999`; without it they share
/// buckets and tag bytes, and every probe compares names).
fn name_hash(name: &str) -> u64 {
    let mix = |h: u64, w: u64| (h.rotate_left(5) ^ w).wrapping_mul(SEED);
    let mut chunks = name.as_bytes().chunks_exact(8);
    let mut h = 0;
    for c in &mut chunks {
        h = mix(h, u64::from_le_bytes(c.try_into().expect("8 bytes")));
    }
    let mut last = [0u8; 8];
    last[..chunks.remainder().len()].copy_from_slice(chunks.remainder());
    h = mix(h, u64::from_le_bytes(last) ^ name.len() as u64);
    h ^= h >> 33;
    h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
    h ^= h >> 33;
    h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    h ^ (h >> 33)
}

impl Symbols {
    pub fn intern(&mut self, name: &str) -> Sym {
        let Symbols { text, ends, table } = self;
        let hash = name_hash(name);
        let entry = table.entry(
            hash,
            |s| nth(text, ends, *s) == name,
            |s| name_hash(nth(text, ends, *s)),
        );
        match entry {
            hashbrown::hash_table::Entry::Occupied(e) => *e.get(),
            hashbrown::hash_table::Entry::Vacant(e) => {
                let s = Sym(ends.len() as u32);
                text.push_str(name);
                ends.push(text.len());
                e.insert(s);
                s
            }
        }
    }
    pub fn get(&self, name: &str) -> Option<Sym> {
        self.table
            .find(name_hash(name), |s| self.name(*s) == name)
            .copied()
    }
    pub fn name(&self, s: Sym) -> &str {
        nth(&self.text, &self.ends, s)
    }
    pub fn len(&self) -> usize {
        self.ends.len()
    }
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }
}

fn nth<'a>(text: &'a str, ends: &[usize], s: Sym) -> &'a str {
    let i = s.0 as usize;
    let start = if i == 0 { 0 } else { ends[i - 1] };
    &text[start..ends[i]]
}

impl fmt::Debug for Symbols {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list()
            .entries((0..self.len()).map(|i| self.name(Sym(i as u32))))
            .finish()
    }
}

/// The function of a call term: a built-in of JSHOP2's `StdLib` or a user function (index into
/// the domain's table of user function names).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fun {
    Builtin(Builtin),
    User(u32),
}

/// A term. Lists are kept normalised: the tail of a [`List`] is never a list and never empty, so
/// that structurally equal lists have one representation (`(a . (b c))` is `(a b c)`).
#[derive(Clone, Debug)]
pub enum Term {
    Sym(Sym),
    Num(f64),
    Nil,
    /// A variable: the slot of the scope (operator, method, axiom, problem) that owns it.
    Var(u32),
    List(Arc<List>),
    Call(Arc<CallTerm>),
}

/// A list: `items` (a suffix of a shared array, so that matching `(?x . ?rest)` shares the
/// rest instead of copying it) and a tail.
#[derive(Debug)]
pub struct List {
    all: Arc<[Term]>,
    start: usize,
    /// `Nil` for a proper list, else an atom, a variable or a call (never a list).
    pub tail: Term,
}

impl List {
    pub fn items(&self) -> &[Term] {
        &self.all[self.start..]
    }

    /// [`Term::is_ground`] of the list.
    fn is_ground(&self) -> bool {
        self.items().iter().all(Term::is_ground) && self.tail.is_ground()
    }

    /// The list without its first `n` items (`n` < the number of items), sharing storage.
    pub fn skip(&self, n: usize) -> Term {
        debug_assert!(n < self.items().len());
        Term::List(Arc::new(List {
            all: self.all.clone(),
            start: self.start + n,
            tail: self.tail.clone(),
        }))
    }
}

#[derive(Debug)]
pub struct CallTerm {
    pub fun: Fun,
    pub args: Box<[Term]>,
    /// Where the call was written (for error messages).
    pub span: Span,
}

impl Term {
    /// Builds `(items... . tail)`, normalised.
    pub fn list(mut items: Vec<Term>, tail: Term) -> Term {
        let tail = match tail {
            Term::List(l) => {
                items.extend(l.items().iter().cloned());
                l.tail.clone()
            }
            t => t,
        };
        if items.is_empty() {
            return tail;
        }
        Term::List(Arc::new(List {
            all: items.into(),
            start: 0,
            tail,
        }))
    }

    /// No variables and no unevaluated calls anywhere inside. (Inlined: most terms asked are
    /// constants, which a call would cost more than the test; a list is looked into out of
    /// line.)
    #[inline]
    pub fn is_ground(&self) -> bool {
        match self {
            Term::Sym(_) | Term::Num(_) | Term::Nil => true,
            Term::Var(_) | Term::Call(_) => false,
            Term::List(l) => l.is_ground(),
        }
    }

    /// Whether the term is or holds a call (evaluated, and possibly failing, when it is
    /// instantiated).
    pub fn has_call(&self) -> bool {
        match self {
            Term::Call(_) => true,
            Term::List(l) => l.items().iter().any(Term::has_call) || l.tail.has_call(),
            Term::Sym(_) | Term::Num(_) | Term::Nil | Term::Var(_) => false,
        }
    }

    /// Whether the term nests lists (and calls) more than `max` deep, as its text does: `a` is
    /// 0 deep, `(a (b))` 2. Looks no deeper than `max + 1` levels.
    pub fn deeper_than(&self, max: usize) -> bool {
        let inner = |items: &[Term]| max == 0 || items.iter().any(|t| t.deeper_than(max - 1));
        match self {
            Term::Sym(_) | Term::Num(_) | Term::Nil | Term::Var(_) => false,
            Term::List(l) => inner(l.items()) || (max > 0 && l.tail.deeper_than(max - 1)),
            Term::Call(c) => inner(&c.args),
        }
    }

    /// A copy that shares no storage with `self`: its lists and calls copied, not shared by
    /// reference count. Cloning a term shares its lists, and every clone and drop of a shared
    /// list writes its count: threads that clone the same lists (the atoms of one problem's
    /// state, copied for every search) pass that cache line back and forth. A thread that
    /// copies such terms many times works on a copy of its own.
    pub fn unshared(&self) -> Term {
        match self {
            Term::Sym(_) | Term::Num(_) | Term::Nil | Term::Var(_) => self.clone(),
            Term::List(l) => Term::List(Arc::new(List {
                all: l.items().iter().map(Term::unshared).collect(),
                start: 0,
                tail: l.tail.unshared(),
            })),
            Term::Call(c) => Term::Call(Arc::new(CallTerm {
                fun: c.fun,
                args: c.args.iter().map(Term::unshared).collect(),
                span: c.span,
            })),
        }
    }

    /// JSHOP2's truth: NIL is false, every other value is true.
    pub fn is_true(&self) -> bool {
        !matches!(self, Term::Nil)
    }

    pub fn as_num(&self) -> Option<f64> {
        match self {
            Term::Num(n) => Some(*n),
            _ => None,
        }
    }
}

/// JSHOP2's `equals`: numbers by `==`, symbols by identity, lists structurally, and a variable
/// (or an unevaluated call) equals nothing, not even itself.
impl PartialEq for Term {
    fn eq(&self, other: &Term) -> bool {
        match (self, other) {
            (Term::Sym(a), Term::Sym(b)) => a == b,
            (Term::Num(a), Term::Num(b)) => a == b,
            (Term::Nil, Term::Nil) => true,
            (Term::List(a), Term::List(b)) => {
                a.items().len() == b.items().len()
                    && a.items().iter().zip(b.items().iter()).all(|(x, y)| x == y)
                    && a.tail == b.tail
            }
            _ => false,
        }
    }
}

impl Eq for Term {}

/// Consistent with `==`: `-0.0` hashes as `0.0`; variables and calls never compare equal, so
/// their hash is irrelevant.
impl Hash for Term {
    fn hash<H: Hasher>(&self, h: &mut H) {
        match self {
            Term::Sym(s) => {
                0u8.hash(h);
                s.hash(h)
            }
            Term::Num(n) => {
                1u8.hash(h);
                let n = if *n == 0.0 { 0.0 } else { *n };
                n.to_bits().hash(h)
            }
            Term::Nil => 2u8.hash(h),
            Term::Var(_) => 3u8.hash(h),
            Term::List(l) => {
                4u8.hash(h);
                l.items().len().hash(h);
                for t in l.items().iter() {
                    t.hash(h);
                }
                l.tail.hash(h)
            }
            Term::Call(_) => 5u8.hash(h),
        }
    }
}

/// Java's `Double.toString`: `2.0`, `0.001`, `67.5`, `1.0E-4`, `1.0E7`, `Infinity`, `NaN`.
pub fn java_double(d: f64) -> String {
    if d.is_nan() {
        return "NaN".into();
    }
    if d.is_infinite() {
        return if d > 0.0 { "Infinity" } else { "-Infinity" }.into();
    }
    let a = d.abs();
    if d == 0.0 || (1e-3..1e7).contains(&a) {
        let s = format!("{d}");
        if s.contains('.') { s } else { s + ".0" }
    } else {
        let s = format!("{d:e}");
        let (mant, exp) = s.split_once('e').expect("exponent form");
        let mant = if mant.contains('.') {
            mant.to_string()
        } else {
            format!("{mant}.0")
        };
        format!("{mant}E{exp}")
    }
}

/// The context needed to print terms: the symbol table and the user function names.
#[derive(Clone, Copy)]
pub struct Names<'a> {
    pub symbols: &'a Symbols,
    pub functions: &'a [String],
    /// The domain's name, used in JSHOP2's rendering of unevaluated user calls.
    pub domain: &'a str,
}

/// A term printed as JSHOP2 prints it (`NIL`, `(a b . c)`, `VAR3`, Java doubles).
pub struct Show<'a>(pub &'a Term, pub Names<'a>);

impl fmt::Display for Show<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_term(f, self.0, self.1, None)
    }
}

/// A term of a message: as [`Show`], but a variable of the scope (operator, method, axiom)
/// the term belongs to is shown by the name the user wrote (`?x`), not as `VAR0`.
pub(crate) struct ShowIn<'a>(pub &'a Term, pub Names<'a>, pub &'a [String]);

impl fmt::Display for ShowIn<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_term(f, self.0, self.1, Some(self.2))
    }
}

fn write_term(
    f: &mut fmt::Formatter<'_>,
    t: &Term,
    names: Names<'_>,
    vars: Option<&[String]>,
) -> fmt::Result {
    match t {
        Term::Sym(s) => f.write_str(names.symbols.name(*s)),
        Term::Num(n) => f.write_str(&java_double(*n)),
        Term::Nil => f.write_str("NIL"),
        Term::Var(v) => match vars.and_then(|vs| vs.get(*v as usize)) {
            Some(name) => f.write_str(name),
            None => write!(f, "VAR{v}"),
        },
        Term::List(l) => {
            f.write_str("(")?;
            for (i, t) in l.items().iter().enumerate() {
                if i > 0 {
                    f.write_str(" ")?;
                }
                write_term(f, t, names, vars)?;
            }
            if !matches!(l.tail, Term::Nil) {
                f.write_str(" . ")?;
                write_term(f, &l.tail, names, vars)?;
            }
            f.write_str(")")
        }
        Term::Call(c) => {
            match c.fun {
                Fun::Builtin(b) => write!(f, "(CALL StdLib.{}", java_builtin(b))?,
                Fun::User(u) => write!(
                    f,
                    "(CALL {}.calculate{}",
                    names.domain, names.functions[u as usize]
                )?,
            }
            for t in c.args.iter() {
                f.write_str(" ")?;
                write_term(f, t, names, vars)?;
            }
            f.write_str(")")
        }
    }
}

/// The name of the field of JSHOP2's `StdLib` that implements a built-in.
fn java_builtin(b: Builtin) -> &'static str {
    match b {
        Builtin::Plus => "plus",
        Builtin::Minus => "minus",
        Builtin::Mul => "mult",
        Builtin::Div => "div",
        Builtin::Pow => "power",
        Builtin::Less => "less",
        Builtin::LessEq => "lessEq",
        Builtin::More => "more",
        Builtin::MoreEq => "moreEq",
        Builtin::Equal => "equal",
        Builtin::NotEqual => "notEq",
        Builtin::Member => "member",
    }
}
