//! The world state, ordered exactly as JSHOP2 orders it (`tests/domains/state_order`): one vector per predicate,
//! `add` appends when absent, `del` removes in place, and undo restores exact positions.
//!
//! Every stored atom gets a sequence number when it is added; the vector order is always the
//! sequence order (appends get the largest number, an undone deletion goes back with its own),
//! so positions can be restored by binary search. Every constant argument, and every constant
//! item of a list argument, is indexed: a query visits only the atoms that hold its most
//! selective constant (or a variable) there (of a predicate with a few atoms, those that hold
//! its first constant argument, compared in place), in vector order, with the same
//! integer-position cursor semantics as JSHOP2 (which matter for `forall` effects that modify
//! what they iterate).

use super::term::{Sym, Term};
use std::cell::RefCell;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::Arc;

mod atoms;
mod index;
use atoms::AtomMap;
use index::{ANY, Index, first_constant, first_from, first_key, fold, may_hold, query_keys, slot};

/// A small multiplicative hasher (the FxHash mixing step) for interned and pre-hashed keys.
#[derive(Default, Clone, Copy)]
pub struct FxHasher(u64);

pub(crate) const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl Hasher for FxHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u8(&mut self, i: u8) {
        self.write_u64(i as u64)
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(i as u64)
    }
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64)
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(SEED);
    }
    fn finish(&self) -> u64 {
        // Fold the high bits down: doubles and multiples of the seed leave the low bits zero,
        // and the table indexes buckets by the low bits.
        let h = self.0;
        (h ^ (h >> 32) ^ (h >> 47)).rotate_left(26)
    }
}

pub type FxMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// A stored atom: its sequence number and its arguments (shared with the state's set of present
/// atoms, and with the problem it was read from).
#[derive(Clone, Debug)]
struct Entry {
    seq: u32,
    /// Its first argument in 32 bits (`index::first_key`, in what would be padding): a scan
    /// compares it without reading the arguments.
    first: u32,
    args: Arc<[Term]>,
}

// The summary of the first argument takes what was padding: a stored atom costs the state no
// more memory ("Memory per fact" in BENCHMARKS.md).
const _: () = assert!(std::mem::size_of::<Entry>() == 24);

#[derive(Clone, Debug, Default)]
struct Table {
    entries: Vec<Entry>,
    /// Built on the first query with a constant at a position (a query only reads it, hence
    /// the cell), then kept up to date: positions never queried that way (a time stamp, a
    /// counter) cost nothing on every change.
    index: RefCell<Index>,
    /// [`State::digest`] of this predicate's atoms alone.
    digest: u64,
}

impl Table {
    fn position(&self, seq: u32) -> Option<usize> {
        self.entries.binary_search_by_key(&seq, |e| e.seq).ok()
    }
    fn insert(&mut self, seq: u32, args: Arc<[Term]>) {
        self.index.get_mut().insert(seq, &args);
        let first = first_key(&args);
        if self.entries.last().is_none_or(|e| e.seq < seq) {
            self.entries.push(Entry { seq, first, args });
        } else {
            let p = self.entries.partition_point(|e| e.seq < seq);
            self.entries.insert(p, Entry { seq, first, args });
        }
    }
    fn remove_at(&mut self, p: usize) -> Entry {
        let e = self.entries.remove(p);
        self.index.get_mut().remove(e.seq, &e.args);
        e
    }
}

/// An iteration position over one predicate's vector (see [`State::next_candidate`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Cursor {
    pub pos: u32,
    hints: [u32; 2],
}

/// A predicate with at most this many atoms is scanned by a query with a constant argument:
/// the atoms with that constant there (or a variable) are the candidates, compared in place
/// (a few comparisons cost less than hashing the query's constants and keeping an index up to
/// date on every change). `tests/htn/queries.rs` checks that scanning, comparing and indexing
/// give the same answers in the same order.
const COMPARED: usize = 16;

/// A predicate with at most this many atoms is scanned by any query (one with constants only
/// as list items too: `(goal (on ?x c))`, which an index answers from `c`).
const SCANNED: usize = 8;

/// A key into the indexes chosen for one query: a position and the hashed (position, constant)
/// slot; or a scan, of every atom or of those that can hold a constant at an argument.
///
/// Packed to 12 bytes (an `Option<(u8, u64)>` takes 24): every atom iterator of a search
/// holds one.
#[derive(Clone, Copy, Debug)]
#[repr(C, packed(4))]
pub struct QueryKey {
    slot: u64,
    /// The position, or [`QueryKey::SCAN`].
    at: u8,
}

impl QueryKey {
    const SCAN_AT: u8 = u8::MAX;
    /// Marks `at` as an argument compared in place ([`QueryKey::filter`]); an index position
    /// is below 64.
    const FILTER: u8 = 0x80;
    /// No index: every atom of the predicate is a candidate.
    pub const SCAN: QueryKey = QueryKey {
        slot: 0,
        at: Self::SCAN_AT,
    };
    /// No index, but only the atoms whose argument `arg` can equal the query's constant there
    /// (`key`, as `index::atomic_key` gives it) are candidates: a variable, or a constant with
    /// that key.
    fn filter(arg: usize, key: u64) -> QueryKey {
        QueryKey {
            slot: key,
            at: Self::FILTER | arg as u8,
        }
    }
    pub fn indexed(&self) -> bool {
        self.at & Self::FILTER == 0
    }
}

#[derive(Clone, Debug)]
enum Change {
    Added {
        pred: Sym,
        seq: u32,
    },
    Deleted {
        pred: Sym,
        seq: u32,
        args: Arc<[Term]>,
    },
    ProtectionAdded(Sym, Arc<[Term]>),
    ProtectionRemoved(Sym, Arc<[Term]>),
}

/// One atom's share of [`State::digest`], from its hash ([`atoms::atom_hash`], which the set of
/// present atoms computes anyway).
fn digest_share(hash: u64) -> u64 {
    // spread the bits: the digest is a sum of these
    hash.wrapping_mul(SEED) ^ 0x9e37_79b9_7f4a_7c15
}

/// The world state with its undo log.
///
/// Sequence numbers are 32 bits: undoing an addition gives its number back (every atom added
/// after it has been undone before it), so they count the atoms of the state and of its undo
/// log, never the additions of a whole search.
#[derive(Clone, Debug, Default)]
pub struct State {
    tables: Vec<Table>,
    present: AtomMap<u32>,
    protections: AtomMap<u32>,
    next_seq: u32,
    log: Vec<Change>,
    size: usize,
    /// [`State::digest`], kept as atoms come and go.
    digest: u64,
}

impl State {
    pub fn new() -> Self {
        State::default()
    }

    fn table_mut(&mut self, pred: Sym) -> &mut Table {
        let i = pred.0 as usize;
        if self.tables.len() <= i {
            self.tables.resize_with(i + 1, Table::default);
        }
        &mut self.tables[i]
    }

    /// Counts an atom of `pred` whose hash is `hash` into the digests (the state's and its
    /// predicate's); its predicate's table, to store it in.
    fn count_in(&mut self, pred: Sym, hash: u64) -> &mut Table {
        let share = digest_share(hash);
        self.digest = self.digest.wrapping_add(share);
        let table = self.table_mut(pred);
        table.digest = table.digest.wrapping_add(share);
        table
    }

    /// Counts an atom of `pred` whose hash is `hash` out of the digests.
    fn count_out(&mut self, pred: Sym, hash: u64) {
        let share = digest_share(hash);
        self.digest = self.digest.wrapping_sub(share);
        let table = self.table_mut(pred);
        table.digest = table.digest.wrapping_sub(share);
    }

    /// Number of atoms stored.
    pub fn len(&self) -> usize {
        self.size
    }
    pub fn is_empty(&self) -> bool {
        self.size == 0
    }

    /// Adds an atom at the end of its predicate's vector unless an equal atom is present.
    /// Returns whether it was added.
    pub fn add(&mut self, pred: Sym, args: &[Term]) -> bool {
        self.add_with(pred, args, || args.into())
    }

    /// [`State::add`] of arguments already shared (an initial state's, kept by its problem):
    /// the state keeps them without a copy.
    pub fn add_shared(&mut self, pred: Sym, args: &Arc<[Term]>) -> bool {
        self.add_with(pred, args, || args.clone())
    }

    fn add_with(&mut self, pred: Sym, args: &[Term], own: impl FnOnce() -> Arc<[Term]>) -> bool {
        let seq = self.next_seq;
        let (hash, args) = if args.iter().all(Term::is_ground) {
            let (slot, made) = self.present.entry(pred, args, own, || seq);
            if !made {
                return false;
            }
            (slot.hash, slot.args.clone())
        } else {
            (atoms::atom_hash(pred, args), own())
        };
        self.next_seq = seq
            .checked_add(1)
            .expect("fewer than 2^32 atoms in a state and its log");
        self.count_in(pred, hash).insert(seq, args);
        self.log.push(Change::Added { pred, seq });
        self.size += 1;
        true
    }

    /// Deletes the atom equal to `(pred args)` if present. Returns whether it was present.
    pub fn del(&mut self, pred: Sym, args: &[Term]) -> bool {
        let Some((hash, seq)) = self.present.remove(pred, args) else {
            return false;
        };
        let table = self.table_mut(pred);
        let p = table.position(seq).expect("present atom is stored");
        let e = table.remove_at(p);
        self.count_out(pred, hash);
        self.log.push(Change::Deleted {
            pred,
            seq,
            args: e.args,
        });
        self.size -= 1;
        true
    }

    pub fn is_protected(&self, pred: Sym, args: &[Term]) -> bool {
        // Most domains protect nothing: no hashing then.
        !self.protections.0.is_empty() && self.protections.find(pred, args).is_some()
    }

    /// Increments the protection counter of an atom.
    pub fn add_protection(&mut self, pred: Sym, args: &[Term]) {
        if !args.iter().all(Term::is_ground) {
            return;
        }
        let (slot, _) = self.protections.entry(pred, args, || args.into(), || 0);
        slot.value += 1;
        let args = slot.args.clone();
        self.log.push(Change::ProtectionAdded(pred, args));
    }

    /// Decrements the protection counter of an atom; returns whether it was protected.
    pub fn del_protection(&mut self, pred: Sym, args: &[Term]) -> bool {
        let Some(slot) = self.protections.find_mut(pred, args) else {
            return false;
        };
        slot.value -= 1;
        let stored = slot.args.clone();
        if slot.value == 0 {
            self.protections.remove(pred, args);
        }
        self.log.push(Change::ProtectionRemoved(pred, stored));
        true
    }

    /// The position in the undo log; pass it to [`State::undo`].
    pub fn mark(&self) -> usize {
        self.log.len()
    }

    /// Makes room in the undo log for `changes` more changes (an addition, a deletion or a
    /// protection each). A copy of a state has an empty log with no room: a search from it
    /// would grow the log a doubling at a time, copying it each time.
    pub fn reserve_changes(&mut self, changes: usize) {
        self.log.reserve(changes);
    }

    /// Undoes every change made since `mark`, restoring exact positions.
    pub fn undo(&mut self, mark: usize) {
        while self.log.len() > mark {
            match self.log.pop().expect("log entry") {
                Change::Added { pred, seq } => {
                    let table = self.table_mut(pred);
                    let p = table.position(seq).expect("added atom is stored");
                    let e = table.remove_at(p);
                    let hash = match self.present.remove(pred, &e.args) {
                        Some((hash, _)) => hash,
                        None => atoms::atom_hash(pred, &e.args), // not ground
                    };
                    self.count_out(pred, hash);
                    self.size -= 1;
                    self.next_seq = seq;
                }
                Change::Deleted { pred, seq, args } => {
                    let hash = if args.iter().all(Term::is_ground) {
                        self.present.insert_new(pred, args.clone(), seq)
                    } else {
                        atoms::atom_hash(pred, &args)
                    };
                    self.count_in(pred, hash).insert(seq, args);
                    self.size += 1;
                }
                Change::ProtectionAdded(pred, args) => {
                    let slot = self.protections.find_mut(pred, &args).expect("protection");
                    slot.value -= 1;
                    if slot.value == 0 {
                        self.protections.remove(pred, &args);
                    }
                }
                Change::ProtectionRemoved(pred, args) => {
                    self.protections
                        .entry(pred, &args, || args.clone(), || 0)
                        .0
                        .value += 1;
                }
            }
        }
    }

    /// Forgets the undo log (the current state becomes the base) and frees the memory of a
    /// long one (after an initial state of millions of atoms it held millions of entries).
    pub fn commit(&mut self) {
        self.log.clear();
        self.log.shrink_to(1 << 10);
    }

    /// Chooses the index for a query `(pred args...)` (instantiated): the constant position
    /// with the fewest candidates; for a predicate of a few atoms, its first constant argument,
    /// compared in place, or `QueryKey::SCAN` to scan. (Inlined into the prover's atom iterators: out of line it costs the searches about 1%
    /// more instructions.)
    #[inline(always)]
    pub fn query_key<'a>(
        &self,
        pred: Sym,
        args: &'a [Term],
        resolve: impl Fn(&'a Term) -> &'a Term,
    ) -> QueryKey {
        let Some(table) = self.tables.get(pred.0 as usize) else {
            return QueryKey::SCAN;
        };
        let n = table.entries.len();
        if n <= COMPARED {
            match first_constant(args, &resolve) {
                Some((arg, key)) => return QueryKey::filter(arg, key),
                None if n <= SCANNED => return QueryKey::SCAN,
                None => {}
            }
        }
        let mut index = table.index.borrow_mut();
        let mut best: Option<(u8, u64, usize)> = None;
        query_keys(args, resolve, |pos, h| {
            if !index.has(pos) {
                index.build(pos, &table.entries);
            }
            let k = slot(pos, h);
            let n = index.keyed.get(&k).map_or(0, |v| v.len()) + index.wild_of(pos).len();
            if best.is_none_or(|b| n < b.2) {
                best = Some((pos, k, n));
            }
        });
        best.map_or(QueryKey::SCAN, |(at, slot, _)| QueryKey { slot, at })
    }

    /// The next stored atom of `pred` at position `>= cursor.pos` that can match `key`,
    /// advancing the cursor past it. The position is an integer into the live vector, as in
    /// JSHOP2; the hints only speed up finding the place in the index lists.
    pub fn next_candidate(&self, pred: Sym, c: &mut Cursor, key: QueryKey) -> Option<&[Term]> {
        let table = self.tables.get(pred.0 as usize)?;
        let at_pos = c.pos as usize;
        let entry = table.entries.get(at_pos)?;
        if !key.indexed() {
            if key.at == QueryKey::SCAN_AT {
                c.pos += 1;
                return Some(&entry.args);
            }
            let arg = usize::from(key.at & !QueryKey::FILTER);
            let slot = key.slot;
            let rest = &table.entries[at_pos..];
            let p = if arg == 0 {
                let first = fold(slot);
                rest.iter()
                    .position(|e| e.first == first || e.first == ANY)?
            } else {
                rest.iter().position(|e| may_hold(&e.args, arg, slot))?
            };
            c.pos = (at_pos + p) as u32 + 1;
            return Some(&rest[p].args);
        }
        let (at, k) = (key.at, key.slot);
        let from = entry.seq;
        let index = table.index.borrow();
        let keyed = index
            .keyed
            .get(&k)
            .and_then(|v| first_from(v, from, &mut c.hints[0]));
        let wild = first_from(index.wild_of(at), from, &mut c.hints[1]);
        let seq = match (keyed, wild) {
            (Some(a), Some(b)) => a.min(b),
            (a, b) => a.or(b)?,
        };
        let p = at_pos + table.entries[at_pos..].partition_point(|e| e.seq < seq);
        debug_assert_eq!(table.entries[p].seq, seq);
        c.pos = p as u32 + 1;
        Some(&table.entries[p].args)
    }

    /// Every stored atom, by predicate (in symbol order), each predicate in vector order.
    pub fn atoms(&self) -> impl Iterator<Item = (Sym, &[Term])> {
        self.tables
            .iter()
            .enumerate()
            .flat_map(|(i, t)| t.entries.iter().map(move |e| (Sym(i as u32), &e.args[..])))
    }

    /// A hash of the set of atoms, whatever their order, kept up to date as they change (O(1)):
    /// equal states give equal digests. The verifier's memo tries it before
    /// [`State::fingerprint`], which reads the whole state.
    pub fn digest(&self) -> u64 {
        self.digest
    }

    /// A hash of the atoms in their order and of the protections (the verifier's memo of
    /// refuted search nodes: equal states give equal fingerprints).
    pub fn fingerprint(&self) -> u64 {
        use std::hash::Hash;
        let mut h = FxHasher::default();
        for (i, t) in self.tables.iter().enumerate() {
            if t.entries.is_empty() {
                continue;
            }
            h.write_usize(i);
            h.write_usize(t.entries.len());
            for e in &t.entries {
                e.args.hash(&mut h);
            }
        }
        let protected = self
            .protections
            .hashes()
            .map(|(a, n)| (a ^ u64::from(*n)).wrapping_mul(SEED))
            .fold(0u64, u64::wrapping_add);
        h.write_u64(protected);
        h.finish()
    }

    /// [`State::digest`] of the atoms of `pred` alone, and how many there are (O(1)).
    pub(crate) fn digest_of(&self, pred: Sym) -> (u64, usize) {
        self.tables
            .get(pred.0 as usize)
            .map_or((0, 0), |t| (t.digest, t.entries.len()))
    }

    /// The atoms of `pred` in vector order, as the state shares them.
    pub(crate) fn shared_atoms_of(&self, pred: Sym) -> impl Iterator<Item = &Arc<[Term]>> {
        self.tables
            .get(pred.0 as usize)
            .into_iter()
            .flat_map(|t| t.entries.iter().map(|e| &e.args))
    }

    /// The atoms of one predicate, in vector order.
    pub fn atoms_of(&self, pred: Sym) -> impl Iterator<Item = &[Term]> {
        self.tables
            .get(pred.0 as usize)
            .into_iter()
            .flat_map(|t| t.entries.iter().map(|e| &e.args[..]))
    }
}
