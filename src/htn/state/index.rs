//! The state's indexes: per predicate, for every argument position and every item position of
//! a list argument that some query has had a constant at, the atoms holding each constant there.

use super::{Entry, FxMap, SEED};
use crate::htn::term::Term;
use smallvec::SmallVec;

/// Indexed positions: the first `ARGS` arguments, and the first `ITEMS` items of each list
/// argument (so that `(goal (on ?x ?y))` with only `?y` bound is indexed too).
const ARGS: usize = 8;
const ITEMS: usize = 7;

/// A position in an atom: argument `i` itself (`item == 0`) or item `item - 1` of the list
/// there.
fn position_id(arg: usize, item: usize) -> u8 {
    (arg * (ITEMS + 1) + item) as u8
}

fn mix(a: u64, b: u64) -> u64 {
    (a.rotate_left(5) ^ b).wrapping_mul(SEED)
}

pub(super) fn atomic_key(t: &Term) -> Option<u64> {
    match t {
        Term::Sym(s) => Some(mix(1, s.0 as u64)),
        Term::Num(n) => Some(mix(2, if *n == 0.0 { 0 } else { n.to_bits() })),
        Term::Nil => Some(3),
        _ => None,
    }
}

/// What a stored atom contributes to the index at one position.
enum Feature {
    /// A constant: it matches queries with an equal constant there.
    Keyed(u8, u64),
    /// A variable (or a shorter list with a variable tail): it matches any constant there.
    Wild(u8),
}

/// The features of a stored atom. Positions where it holds a list, a call or nothing can only
/// match a query with a variable there, so they contribute nothing.
fn features(args: &[Term], mut f: impl FnMut(Feature)) {
    for (i, t) in args.iter().enumerate().take(ARGS) {
        match t {
            Term::Var(_) => (0..=ITEMS).for_each(|j| f(Feature::Wild(position_id(i, j)))),
            Term::List(l) => {
                for j in 0..ITEMS {
                    let pos = position_id(i, j + 1);
                    match l.items().get(j) {
                        Some(x) => match atomic_key(x) {
                            Some(h) => f(Feature::Keyed(pos, h)),
                            None if matches!(x, Term::Var(_)) => f(Feature::Wild(pos)),
                            None => {}
                        },
                        None if matches!(l.tail, Term::Var(_)) => f(Feature::Wild(pos)),
                        None => break,
                    }
                }
            }
            _ => {
                if let Some(h) = atomic_key(t) {
                    f(Feature::Keyed(position_id(i, 0), h));
                }
            }
        }
    }
}

/// The constant positions of a query, each a possible index key; `resolve` gives the value of a
/// bound variable (argument or list item), so a query need not be instantiated.
pub(super) fn query_keys<'a>(
    args: &'a [Term],
    resolve: impl Fn(&'a Term) -> &'a Term,
    mut f: impl FnMut(u8, u64),
) {
    for (i, t) in args.iter().enumerate().take(ARGS) {
        match resolve(t) {
            Term::List(l) => {
                for (j, x) in l.items().iter().enumerate().take(ITEMS) {
                    if let Some(h) = atomic_key(resolve(x)) {
                        f(position_id(i, j + 1), h);
                    }
                }
            }
            t => {
                if let Some(h) = atomic_key(t) {
                    f(position_id(i, 0), h);
                }
            }
        }
    }
}

/// The first argument of a query (below the 127th) that is a constant, with its key;
/// `resolve` as for [`query_keys`].
pub(super) fn first_constant<'a>(
    args: &'a [Term],
    resolve: impl Fn(&'a Term) -> &'a Term,
) -> Option<(usize, u64)> {
    args.iter()
        .take(127)
        .enumerate()
        .find_map(|(i, t)| atomic_key(resolve(t)).map(|h| (i, h)))
}

/// Whether a stored atom can match a query whose argument `arg` is the constant of key `h`
/// (see [`first_constant`]): it holds a variable there, a constant of that key (a hash
/// collision only adds a candidate, which fails to match), or has no such argument (and then
/// fails to match).
#[inline]
pub(super) fn may_hold(args: &[Term], arg: usize, h: u64) -> bool {
    match args.get(arg) {
        Some(Term::Var(_)) | None => true,
        Some(t) => atomic_key(t) == Some(h),
    }
}

/// [`first_key`] of an atom whose first argument is a variable or that has none: it can
/// match any constant there.
pub(super) const ANY: u32 = 0;

/// A constant's key (see [`atomic_key`]) in 32 bits, never [`ANY`] (equal keys fold equal).
#[inline]
pub(super) fn fold(h: u64) -> u32 {
    match (h ^ (h >> 32)) as u32 {
        ANY => 1,
        f => f,
    }
}

/// An atom's first argument in 32 bits, for a scan with a constant there: a constant's
/// [`fold`]ed key, [`ANY`] for a variable (or no argument), some other value for a list or a
/// call, which match no constant (equal values that are not the same constant only make a
/// candidate that fails to match).
pub(super) fn first_key(args: &[Term]) -> u32 {
    match args.first() {
        None | Some(Term::Var(_)) => ANY,
        Some(t) => atomic_key(t).map_or(1, fold),
    }
}

pub(super) fn slot(pos: u8, h: u64) -> u64 {
    mix(h, pos as u64)
}

/// Sequence numbers, ascending; up to four inline (most constants of a large state, a
/// package's name, are held by one atom: no allocation for them), in as many bytes as an
/// empty `Vec`.
pub(super) type Postings = SmallVec<[u32; 4]>;

#[derive(Clone, Debug, Default)]
pub(super) struct Index {
    /// The positions indexed, one bit per [`position_id`].
    built: u64,
    /// (position, constant) hashed together: the sequence numbers of the atoms holding that
    /// constant there (a hash collision only adds candidates, which fail to match).
    pub(super) keyed: FxMap<u64, Postings>,
    /// Per position, the atoms that match any constant there (usually none).
    wild: Vec<(u8, Postings)>,
}

fn insert_sorted(v: &mut Postings, seq: u32) {
    // An added atom has the largest number: the common case is an append.
    if v.last().is_none_or(|&l| l < seq) {
        v.push(seq);
    } else {
        let p = v.partition_point(|&s| s < seq);
        v.insert(p, seq);
    }
}

fn remove_sorted(v: &mut Postings, seq: u32) {
    if let Ok(p) = v.binary_search(&seq) {
        v.remove(p);
    }
}

impl Index {
    pub(super) fn has(&self, pos: u8) -> bool {
        self.built & (1 << pos) != 0
    }
    pub(super) fn wild_of(&self, pos: u8) -> &[u32] {
        self.wild
            .iter()
            .find(|w| w.0 == pos)
            .map_or(&[], |w| w.1.as_slice())
    }
    fn wild_mut(&mut self, pos: u8) -> &mut Postings {
        let i = match self.wild.iter().position(|w| w.0 == pos) {
            Some(i) => i,
            None => {
                self.wild.push((pos, Postings::new()));
                self.wild.len() - 1
            }
        };
        &mut self.wild[i].1
    }
    /// Indexes position `pos` of every stored atom.
    pub(super) fn build(&mut self, pos: u8, entries: &[Entry]) {
        self.built |= 1 << pos;
        for e in entries {
            features(&e.args, |f| match f {
                Feature::Keyed(p, h) if p == pos => {
                    self.keyed.entry(slot(p, h)).or_default().push(e.seq)
                }
                Feature::Wild(p) if p == pos => self.wild_mut(p).push(e.seq),
                _ => {}
            });
        }
    }
    pub(super) fn insert(&mut self, seq: u32, args: &[Term]) {
        if self.built == 0 {
            return;
        }
        features(args, |f| match f {
            Feature::Keyed(pos, h) if self.has(pos) => {
                insert_sorted(self.keyed.entry(slot(pos, h)).or_default(), seq)
            }
            Feature::Wild(pos) if self.has(pos) => insert_sorted(self.wild_mut(pos), seq),
            _ => {}
        });
    }
    pub(super) fn remove(&mut self, seq: u32, args: &[Term]) {
        if self.built == 0 {
            return;
        }
        features(args, |f| match f {
            // An emptied list stays: the constant usually comes back (a timeline's key, a
            // package's place), and keeping it saves an allocation and two hash operations.
            Feature::Keyed(pos, h) if self.has(pos) => {
                if let Some(v) = self.keyed.get_mut(&slot(pos, h)) {
                    remove_sorted(v, seq);
                }
            }
            Feature::Wild(pos) if self.has(pos) => remove_sorted(self.wild_mut(pos), seq),
            _ => {}
        });
    }
}

/// The first sequence number `>= from` in a sorted list, starting the search at `*hint` (the
/// answer of the previous call, usually one step away).
pub(super) fn first_from(v: &[u32], from: u32, hint: &mut u32) -> Option<u32> {
    let mut i = *hint as usize;
    if i > v.len() || (i > 0 && v[i - 1] >= from) {
        i = v.partition_point(|&s| s < from);
    } else {
        let mut steps = 0;
        while i < v.len() && v[i] < from {
            i += 1;
            steps += 1;
            if steps == 8 {
                i = v.partition_point(|&s| s < from);
                break;
            }
        }
    }
    *hint = i as u32;
    v.get(i).copied()
}
