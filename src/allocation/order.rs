//! The order in which the mission assembles the parts ([`Model::ranks`]), computed into buffers
//! kept between calls: the local search recomputes it after every move of the priority order
//! and passes it to the cost, so it allocates nothing and uses no heap (and the search keeps
//! the order before the last move, which undoing the move gives back). The ready parts are a
//! bit set over their places in the precedence rule's order of keys, and the next part is its
//! lowest set bit.

use super::model::Model;

/// The assembly order of one priority order, and the buffers it is computed in.
#[derive(Debug, Clone, Default)]
pub(crate) struct AssemblyOrder {
    /// The priority order it was computed for.
    of: Option<Vec<usize>>,
    /// Each part's position in the assembly order.
    rank: Vec<usize>,
    /// The parts in assembly order (the inverse of `rank`).
    sequence: Vec<usize>,
    /// Each part's place in the order of the rule's keys (the priority's position first).
    slot: Vec<usize>,
    /// The part of each place.
    part_at: Vec<usize>,
    /// Per part, its preconditions not yet assembled.
    missing: Vec<usize>,
    /// The places of the assemblable parts not yet ranked, 64 per word.
    ready: Vec<u64>,
}

impl AssemblyOrder {
    /// The order of `priority` (see [`Model::ranks`]).
    pub fn new(model: &Model, priority: Option<&[usize]>) -> AssemblyOrder {
        let mut order = AssemblyOrder::default();
        order.compute(model, priority);
        order
    }

    /// Each part's position in the assembly order.
    pub fn rank(&self) -> &[usize] {
        &self.rank
    }

    /// The parts in assembly order.
    pub fn sequence(&self) -> &[usize] {
        &self.sequence
    }

    pub fn into_rank(self) -> Vec<usize> {
        self.rank
    }

    pub fn into_sequence(self) -> Vec<usize> {
        self.sequence
    }

    /// Whether this is the order of `priority` for `model`.
    pub fn is_of(&self, model: &Model, priority: Option<&[usize]>) -> bool {
        self.rank.len() == model.parts.len() && self.of.as_deref() == priority
    }

    /// Recomputes the order for `priority`, in the buffers of the last one.
    pub fn compute(&mut self, model: &Model, priority: Option<&[usize]>) {
        match (&mut self.of, priority) {
            (Some(of), Some(priority)) => {
                of.clear();
                of.extend_from_slice(priority);
            }
            (of, priority) => *of = priority.map(<[usize]>::to_vec),
        }
        let n = model.parts.len();
        self.place(model, priority.unwrap_or(&[]));
        self.missing.clear();
        self.missing
            .extend(model.parts.iter().map(|p| p.needs.len()));
        self.ready.clear();
        self.ready.resize(n.div_ceil(64), 0);
        // No ready place is in a word below `low`.
        let mut low = self.ready.len();
        for p in (0..n).filter(|&p| self.missing[p] == 0) {
            set(&mut self.ready, &mut low, self.slot[p]);
        }
        self.rank.clear();
        self.rank.resize(n, usize::MAX);
        self.sequence.clear();
        for next in 0..n {
            while low < self.ready.len() && self.ready[low] == 0 {
                low += 1;
            }
            let p = match self.ready.get(low) {
                Some(&word) => {
                    let bit = word.trailing_zeros() as usize;
                    self.ready[low] &= !(1 << bit);
                    self.part_at[low * 64 + bit]
                }
                // A cycle of preconditions (not in a plan the assembly stage read or made):
                // the rest in the scene's order.
                None => (0..n)
                    .find(|&p| self.rank[p] == usize::MAX)
                    .expect("a part is left"),
            };
            self.rank[p] = next;
            self.sequence.push(p);
            for &q in &model.parts[p].needed_by {
                self.missing[q] = self.missing[q].saturating_sub(1);
                if self.missing[q] == 0 && self.rank[q] == usize::MAX {
                    set(&mut self.ready, &mut low, self.slot[q]);
                }
            }
        }
    }

    /// Places the parts in the order of the rule's keys: first those with a priority, by its
    /// (first) position, then the others by the rule (without preconditions first, then a
    /// part another needs, then the scene's order).
    fn place(&mut self, model: &Model, priority: &[usize]) {
        let n = model.parts.len();
        let slot = &mut self.slot;
        slot.clear();
        slot.resize(n, usize::MAX);
        let mut prioritised = 0;
        for (k, &p) in priority.iter().enumerate() {
            if slot[p] == usize::MAX {
                slot[p] = k;
                prioritised += 1;
            }
        }
        self.part_at.clear();
        if prioritised == n && priority.len() == n {
            // A permutation (the search's orders): its positions are the places.
            self.part_at.extend_from_slice(priority);
            return;
        }
        self.part_at.extend(0..n);
        self.part_at.sort_unstable_by_key(|&p| {
            let part = &model.parts[p];
            let rule = if slot[p] == usize::MAX {
                (!part.needs.is_empty(), part.needed_by.is_empty())
            } else {
                (false, false)
            };
            (slot[p], rule, p)
        });
        for (s, &p) in self.part_at.iter().enumerate() {
            slot[p] = s;
        }
    }
}

/// Marks place `s` ready.
fn set(ready: &mut [u64], low: &mut usize, s: usize) {
    ready[s / 64] |= 1 << (s % 64);
    *low = (*low).min(s / 64);
}
