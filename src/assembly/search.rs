//! Assembly by disassembly: remove one part at a time, depth first with backtracking.
//!
//! A part may go when nothing that remains blocks its way out (up, or the first free one of
//! the scene's removal directions) and what remains stands.
//! Candidates are tried in the order that keeps options open: first the part whose removal
//! frees the most blocked parts, then the highest, then by name order in the scene. The first
//! candidate of a state is checked alone (usually it stands); when it fails, all the others are
//! checked at once in parallel. Dead states are remembered, so backtracking never repeats a
//! simulation, and the search stops before a simulation beyond `max_checks` or after
//! `time_limit` seconds (the checker enforces both).

use super::analysis::Relations;
use super::checker::{Checker, PartSet, part_set};
use super::error::{AssemblyError, names};
use super::structure::Structure;
use crate::scene::Direction;
use std::collections::HashSet;

struct Frame {
    /// (part, index of the removal direction it leaves by)
    candidates: Vec<(usize, usize)>,
    next: usize,
}

/// Finds a removal order of all parts (first removed first), each with the index of the
/// direction it leaves by; reverse it to assemble.
pub fn disassemble(
    structure: &Structure,
    rel: &Relations,
    checker: &mut Checker,
) -> Result<Vec<(usize, usize)>, AssemblyError> {
    let n = structure.len();
    let mut remaining = vec![true; n];
    let all: Vec<usize> = (0..n).collect();
    if let Err(moved) = checker.learn(&all)? {
        return Err(AssemblyError::Unstable {
            moved: structure.names(moved),
            tolerance: structure.settings.contact_tolerance,
        });
    }
    let mut removed: Vec<(usize, usize)> = Vec::with_capacity(n);
    let mut dead: HashSet<PartSet> = HashSet::new();
    let mut first_dead_end: Option<String> = None;
    let mut frames = vec![Frame {
        candidates: candidates(structure, rel, &remaining),
        next: 0,
    }];
    while removed.len() < n {
        checker.in_limits()?;
        let Some(frame) = frames.last_mut() else {
            break;
        };
        let Some(&(p, direction)) = frame.candidates.get(frame.next) else {
            // Dead end: no candidate of this state leads to a full disassembly.
            let left: Vec<usize> = (0..n).filter(|&i| remaining[i]).collect();
            if first_dead_end.is_none() {
                let tried: Vec<usize> = frame.candidates.iter().map(|c| c.0).collect();
                first_dead_end = Some(explain(structure, rel, &left, &tried, checker)?);
            }
            dead.insert(part_set(&left, n));
            frames.pop();
            match removed.pop() {
                Some((last, _)) => remaining[last] = true,
                None => break,
            }
            continue;
        };
        let first = frame.next == 0;
        frame.next += 1;
        remaining[p] = false;
        let left: Vec<usize> = (0..n).filter(|&i| remaining[i]).collect();
        if dead.contains(&part_set(&left, n)) {
            remaining[p] = true;
            continue;
        }
        if !first && frame.next == 2 {
            // The preferred candidate failed: check all the others together, in parallel.
            let without = |q: usize| {
                (0..n)
                    .filter(|&i| (remaining[i] || i == p) && i != q)
                    .collect()
            };
            let sets: Vec<Vec<usize>> = frame.candidates[1..]
                .iter()
                .map(|&(q, _)| without(q))
                .collect();
            checker.check_all(&sets)?;
        }
        if checker.check(&left)?.is_ok() {
            removed.push((p, direction));
            let next = candidates(structure, rel, &remaining);
            frames.push(Frame {
                candidates: next,
                next: 0,
            });
        } else {
            remaining[p] = true;
        }
    }
    if removed.len() < n {
        let reason = first_dead_end.unwrap_or_else(|| "the search found no removable part".into());
        return Err(AssemblyError::NoSequence { reason });
    }
    Ok(removed)
}

/// Parts that can leave `remaining` now, each with the first direction nothing remaining
/// blocks, best first.
fn candidates(structure: &Structure, rel: &Relations, remaining: &[bool]) -> Vec<(usize, usize)> {
    let way_out = |q: usize, without: Option<usize>| {
        rel.blocked_by
            .iter()
            .position(|by| by[q].iter().all(|&b| !remaining[b] || Some(b) == without))
    };
    let mut c: Vec<(usize, usize, usize)> = (0..remaining.len())
        .filter(|&p| remaining[p])
        .filter_map(|p| way_out(p, None).map(|d| (p, d)))
        .map(|(p, d)| {
            let unlocked = rel.blocks[p]
                .iter()
                .filter(|&&q| {
                    remaining[q] && way_out(q, None).is_none() && way_out(q, Some(p)).is_some()
                })
                .count();
            (p, d, unlocked)
        })
        .collect();
    let top = |p: usize| structure.bodies[p].aabb.maxs.z;
    c.sort_by(|a, b| {
        b.2.cmp(&a.2)
            .then(top(b.0).total_cmp(&top(a.0)))
            .then(a.0.cmp(&b.0))
    });
    c.into_iter().map(|(p, d, _)| (p, d)).collect()
}

/// Why no part can leave the state `left`: what each candidate's removal makes move, and
/// which parts are blocked by which.
fn explain(
    structure: &Structure,
    rel: &Relations,
    left: &[usize],
    tried: &[usize],
    checker: &mut Checker,
) -> Result<String, AssemblyError> {
    let name = |i: usize| structure.bodies[i].name.clone();
    let mut parts = Vec::new();
    for &p in tried {
        let rest: Vec<usize> = left.iter().copied().filter(|&i| i != p).collect();
        match checker.check(&rest)? {
            Err(moved) => parts.push(format!(
                "removing {} makes {} move",
                name(p),
                names(&structure.names(moved))
            )),
            Ok(()) => parts.push(format!("removing {} leads only to dead ends", name(p))),
        }
    }
    for &p in left.iter().filter(|p| !tried.contains(p)) {
        let ways: Vec<String> = structure
            .settings
            .directions
            .iter()
            .zip(&rel.blocked_by)
            .map(|(d, by)| {
                let by: Vec<usize> = by[p].iter().copied().filter(|b| left.contains(b)).collect();
                let way = if *d == Direction::Up {
                    "from above".to_string()
                } else {
                    format!("along {}", d.name())
                };
                format!("{way} by {}", names(&structure.names(by)))
            })
            .collect();
        parts.push(format!("{} is blocked {}", name(p), ways.join(", ")));
    }
    let all = names(&structure.names(left.iter().copied()));
    Ok(if left.len() == structure.len() {
        format!(
            "from the complete structure ({all}), no part can be removed: {}",
            parts.join("; ")
        )
    } else {
        format!(
            "with {all} left, no part can be removed: {}",
            parts.join("; ")
        )
    })
}
