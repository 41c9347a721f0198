//! The timeline rule of `grammar/mtp.md`, written once: Multi-Timeline Preprocessing stamps
//! operators by it (on their atoms as written) and `aerie validate` checks timed plans by it (on
//! each step's ground atoms, `temporal::validate`).

/// The key of an atom's timeline: its first `k` arguments (all of them when it has fewer).
pub fn key<T>(k: usize, args: &[T]) -> &[T] {
    &args[..k.min(args.len())]
}

/// The timelines a step touches, `(reads, writes)`, from the timelines of the atoms it reads
/// (its precondition's top-level positive atoms) and of those it writes (its delete and add
/// lists, and the exclusive resources it names): each counted once, in the order given, and a
/// timeline both read and written is written. A writer starts after every earlier step that
/// touched its timeline has ended; a reader after every earlier writer.
pub fn touches<T: PartialEq>(
    reads: impl IntoIterator<Item = T>,
    writes: impl IntoIterator<Item = T>,
) -> (Vec<T>, Vec<T>) {
    let mut w: Vec<T> = Vec::new();
    for t in writes {
        if !w.contains(&t) {
            w.push(t);
        }
    }
    let mut r: Vec<T> = Vec::new();
    for t in reads {
        if !w.contains(&t) && !r.contains(&t) {
            r.push(t);
        }
    }
    (r, w)
}
