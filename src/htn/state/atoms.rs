//! The state's atom sets (which atoms are present, which are protected): hash tables looked up
//! by argument slice.

use super::FxHasher;
use super::index::atomic_key;
use crate::htn::term::{Sym, Term};
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// A set of ground atoms with a value each, looked up by argument slice with the hash
/// computed once per operation (stored, so growing the table rehashes nothing).
#[derive(Clone, Debug, Default)]
pub(super) struct AtomMap<V>(pub(super) hashbrown::HashTable<Slot<V>>);

#[derive(Clone, Debug)]
pub(super) struct Slot<V> {
    pub(super) hash: u64,
    pred: Sym,
    pub(super) args: Arc<[Term]>,
    pub(super) value: V,
}

/// The hash of an atom (also its share of the state's digest).
pub(super) fn atom_hash(pred: Sym, args: &[Term]) -> u64 {
    let mut h = FxHasher::default();
    h.write_u32(pred.0);
    for t in args {
        // Constants by their index key (consistent with `==`: 0.0 and -0.0 alike), the rest
        // (lists) structurally.
        match atomic_key(t) {
            Some(k) => h.write_u64(k),
            None => t.hash(&mut h),
        }
    }
    h.finish()
}

/// The hash of `(pred args)` and the test for its slot.
fn key<V>(pred: Sym, args: &[Term]) -> (u64, impl Fn(&Slot<V>) -> bool + '_) {
    let hash = atom_hash(pred, args);
    (hash, move |s: &Slot<V>| {
        s.hash == hash && s.pred == pred && *s.args == *args
    })
}

impl<V> AtomMap<V> {
    /// The atoms' hashes and values, in no particular order.
    pub(super) fn hashes(&self) -> impl Iterator<Item = (u64, &V)> {
        self.0.iter().map(|s| (s.hash, &s.value))
    }
    pub(super) fn find(&self, pred: Sym, args: &[Term]) -> Option<&Slot<V>> {
        let (hash, same) = key(pred, args);
        self.0.find(hash, same)
    }
    pub(super) fn find_mut(&mut self, pred: Sym, args: &[Term]) -> Option<&mut Slot<V>> {
        let (hash, same) = key(pred, args);
        self.0.find_mut(hash, same)
    }
    /// Removes the atom: its hash and value.
    pub(super) fn remove(&mut self, pred: Sym, args: &[Term]) -> Option<(u64, V)> {
        let (hash, same) = key(pred, args);
        let e = self.0.find_entry(hash, same);
        e.ok().map(|e| (hash, e.remove().0.value))
    }
    /// The slot of the atom, made with `value()` and the arguments `own()` (equal to `args`)
    /// if absent; `true` when it was made.
    pub(super) fn entry(
        &mut self,
        pred: Sym,
        args: &[Term],
        own: impl FnOnce() -> Arc<[Term]>,
        value: impl FnOnce() -> V,
    ) -> (&mut Slot<V>, bool) {
        let (hash, same) = key(pred, args);
        match self.0.entry(hash, same, |s| s.hash) {
            hashbrown::hash_table::Entry::Occupied(e) => (e.into_mut(), false),
            hashbrown::hash_table::Entry::Vacant(e) => {
                let slot = Slot {
                    hash,
                    pred,
                    args: own(),
                    value: value(),
                };
                (e.insert(slot).into_mut(), true)
            }
        }
    }
    /// Inserts an atom known to be absent; returns its hash.
    pub(super) fn insert_new(&mut self, pred: Sym, args: Arc<[Term]>, value: V) -> u64 {
        let hash = atom_hash(pred, &args);
        self.0.insert_unique(
            hash,
            Slot {
                hash,
                pred,
                args,
                value,
            },
            |s| s.hash,
        );
        hash
    }
}
