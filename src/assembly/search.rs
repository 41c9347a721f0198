//! Assembly by disassembly: remove one part at a time, depth first with backtracking.
//!
//! A part may go when nothing that remains blocks its way out (up, or the first free one of
//! the scene's removal directions) and what remains stands.
//! Candidates are tried in the order that keeps options open ([`Ranking`]): first the part
//! whose removal frees the most blocked parts, then the highest, then by name order in the
//! scene. The first candidate of a state is checked alone (usually it stands); when it fails,
//! all the others are checked at once in parallel. Dead states are remembered, so backtracking
//! never repeats a simulation, and the search stops before a simulation beyond `max_checks` or
//! after `time_limit` seconds (the checker enforces both).
//!
//! A step costs what the removed part's neighbourhood does, not what the structure does: the
//! candidates are kept in order as parts go and come back, a state is listed in full only when
//! its first candidate fails, a state that stands is checked again only in the groups of parts
//! a removal changes ([`Checker::check_removal`]), and dead states are found by a hash of the
//! parts removed.

use super::analysis::Relations;
use super::checker::Checker;
use super::error::{AssemblyError, StuckPart, StuckState};
use super::ranking::Ranking;
use super::structure::Structure;
use std::collections::HashMap;
use std::hash::{BuildHasher, BuildHasherDefault, DefaultHasher};

struct Frame {
    /// (part, index of the removal direction it leaves by): the best only, until it fails,
    /// then all of them (`listed`).
    candidates: Vec<(usize, usize)>,
    listed: bool,
    next: usize,
}

impl Frame {
    fn new(ranking: &Ranking) -> Frame {
        Frame {
            candidates: ranking.best().into_iter().collect(),
            listed: false,
            next: 0,
        }
    }
}

/// The states found dead, by the parts removed: a hash that follows each removal and
/// restoration, and for each hash the states (as bit sets of the parts remaining) that have it.
struct DeadStates {
    hash: u64,
    dead: HashMap<u64, Vec<Vec<u64>>>,
}

impl DeadStates {
    /// A part's share of the hash (the same in every run).
    fn key(p: usize) -> u64 {
        BuildHasherDefault::<DefaultHasher>::default().hash_one(p)
    }

    /// Part `p` removed or put back.
    fn flip(&mut self, p: usize) {
        self.hash ^= DeadStates::key(p);
    }

    fn bits(ranking: &Ranking, n: usize) -> Vec<u64> {
        let mut set = vec![0u64; n.div_ceil(64)];
        (0..n)
            .filter(|&p| ranking.remains(p))
            .for_each(|p| set[p / 64] |= 1 << (p % 64));
        set
    }

    fn is_dead(&self, ranking: &Ranking, n: usize) -> bool {
        self.dead
            .get(&self.hash)
            .is_some_and(|states| states.contains(&DeadStates::bits(ranking, n)))
    }

    fn insert(&mut self, ranking: &Ranking, n: usize) {
        let bits = DeadStates::bits(ranking, n);
        self.dead.entry(self.hash).or_default().push(bits);
    }
}

/// Finds a removal order of all parts (first removed first), each with the index of the
/// direction it leaves by; reverse it to assemble.
pub fn disassemble(
    structure: &Structure,
    rel: &Relations,
    checker: &mut Checker,
) -> Result<Vec<(usize, usize)>, AssemblyError> {
    let n = structure.len();
    let all: Vec<usize> = (0..n).collect();
    if let Err(moved) = checker.learn(&all)? {
        return Err(AssemblyError::Unstable {
            moved: structure.names(moved),
            tolerance: structure.settings.contact_tolerance,
        });
    }
    let mut ranking = Ranking::new(structure, rel);
    let mut dead = DeadStates {
        hash: 0,
        dead: HashMap::new(),
    };
    let set = |ranking: &mut Ranking, dead: &mut DeadStates, p: usize, remains: bool| {
        ranking.set(p, remains);
        dead.flip(p);
    };
    let left = |ranking: &Ranking| (0..n).filter(|&i| ranking.remains(i)).collect::<Vec<_>>();
    let mut removed: Vec<(usize, usize)> = Vec::with_capacity(n);
    let mut first_dead_end: Option<StuckState> = None;
    let mut frames = vec![Frame::new(&ranking)];
    while removed.len() < n {
        checker.in_limits()?;
        let Some(frame) = frames.last_mut() else {
            break;
        };
        if frame.next == 1 && !frame.listed {
            // The best candidate failed: all of them, in this (the frame's) state.
            frame.candidates = ranking.all();
            frame.listed = true;
        }
        let Some(&(p, direction)) = frame.candidates.get(frame.next) else {
            // Dead end: no candidate of this state leads to a full disassembly.
            if first_dead_end.is_none() {
                let tried: Vec<usize> = frame.candidates.iter().map(|c| c.0).collect();
                first_dead_end = Some(explain(structure, rel, &left(&ranking), &tried, checker)?);
            }
            dead.insert(&ranking, n);
            frames.pop();
            match removed.pop() {
                Some((last, _)) => set(&mut ranking, &mut dead, last, true),
                None => break,
            }
            continue;
        };
        let first = frame.next == 0;
        frame.next += 1;
        set(&mut ranking, &mut dead, p, false);
        if dead.is_dead(&ranking, n) {
            set(&mut ranking, &mut dead, p, true);
            continue;
        }
        // The state `p` leaves stands. Below the complete structure its groups have all been
        // checked with the bonds `Checker::learn` set, so only the groups a removal changes
        // need a look; the complete structure was checked with contacts as bonds, so its
        // removals are checked whole.
        let whole = removed.is_empty();
        let standing = |i: usize| ranking.remains(i) || i == p;
        if !first && frame.next == 2 {
            // The preferred candidate failed: check all the others together, in parallel.
            let others: Vec<usize> = frame.candidates[1..].iter().map(|c| c.0).collect();
            if whole {
                let without = |q: usize| (0..n).filter(|&i| standing(i) && i != q).collect();
                let sets: Vec<Vec<usize>> = others.iter().map(|&q| without(q)).collect();
                checker.check_all(&sets)?;
            } else {
                checker.check_removals(standing, &others)?;
            }
        }
        let verdict = if whole {
            checker.check(&left(&ranking))?
        } else {
            checker.check_removal(standing, p)?
        };
        if verdict.is_ok() {
            removed.push((p, direction));
            frames.push(Frame::new(&ranking));
        } else {
            set(&mut ranking, &mut dead, p, true);
        }
    }
    if removed.len() < n {
        return Err(AssemblyError::NoSequence {
            dead_end: first_dead_end,
        });
    }
    Ok(removed)
}

/// Why no part can leave the state `left`: what each candidate's removal makes move, and
/// which parts are blocked by which.
fn explain(
    structure: &Structure,
    rel: &Relations,
    left: &[usize],
    tried: &[usize],
    checker: &mut Checker,
) -> Result<StuckState, AssemblyError> {
    let name = |i: usize| structure.bodies[i].name.clone();
    let mut parts = Vec::new();
    for &p in tried {
        let rest: Vec<usize> = left.iter().copied().filter(|&i| i != p).collect();
        parts.push(match checker.check(&rest)? {
            Err(moved) => StuckPart::Moves {
                part: name(p),
                moved: structure.names(moved),
            },
            Ok(()) => StuckPart::DeadEnds { part: name(p) },
        });
    }
    for &p in left.iter().filter(|p| !tried.contains(p)) {
        let ways = structure
            .settings
            .directions
            .iter()
            .zip(&rel.blocked_by)
            .map(|(d, by)| {
                let by = by[p].iter().copied().filter(|b| left.contains(b));
                (*d, structure.names(by))
            })
            .collect();
        parts.push(StuckPart::Blocked {
            part: name(p),
            ways,
        });
    }
    Ok(StuckState {
        left: structure.names(left.iter().copied()),
        complete: left.len() == structure.len(),
        parts,
    })
}
