//! Assembly by disassembly: remove one part at a time, depth first with backtracking.
//!
//! A part may go when nothing that remains blocks its upward path and what remains stands.
//! Candidates are tried in the order that keeps options open: first the part whose removal
//! frees the most blocked parts, then the highest, then by name order in the scene. The first
//! candidate of a state is checked alone (usually it stands); when it fails, all the others are
//! checked at once in parallel. Dead states are remembered, so backtracking never repeats a
//! simulation, and the search stops after `max_checks` simulations or `time_limit` seconds.

use super::analysis::Relations;
use super::checker::{Checker, PartSet, part_set};
use super::error::{AssemblyError, names};
use super::structure::Structure;
use std::collections::HashSet;
use std::time::Instant;

struct Frame {
    candidates: Vec<usize>,
    next: usize,
}

/// Finds a removal order of all parts (first removed first); reverse it to assemble.
pub fn disassemble(
    structure: &Structure,
    rel: &Relations,
    checker: &mut Checker,
) -> Result<Vec<usize>, AssemblyError> {
    let started = Instant::now();
    let n = structure.len();
    let mut remaining = vec![true; n];
    let all: Vec<usize> = (0..n).collect();
    if let Err(moved) = checker.check(&all) {
        return Err(AssemblyError::Unstable {
            moved: structure.names(moved),
            tolerance: structure.settings.contact_tolerance,
        });
    }
    let mut removed: Vec<usize> = Vec::with_capacity(n);
    let mut dead: HashSet<PartSet> = HashSet::new();
    let mut first_dead_end: Option<String> = None;
    let mut frames = vec![Frame {
        candidates: candidates(structure, rel, &remaining),
        next: 0,
    }];
    while removed.len() < n {
        let settings = &structure.settings;
        if checker.checks() > settings.max_checks {
            return Err(AssemblyError::Limit {
                checks: checker.checks(),
                limit: format!("max_checks = {} reached", settings.max_checks),
            });
        }
        if started.elapsed().as_secs_f64() > settings.time_limit {
            return Err(AssemblyError::Limit {
                checks: checker.checks(),
                limit: format!("time_limit = {} s reached", settings.time_limit),
            });
        }
        let Some(frame) = frames.last_mut() else {
            break;
        };
        let Some(&p) = frame.candidates.get(frame.next) else {
            // Dead end: no candidate of this state leads to a full disassembly.
            let left: Vec<usize> = (0..n).filter(|&i| remaining[i]).collect();
            if first_dead_end.is_none() {
                first_dead_end = Some(explain(structure, rel, &left, &frame.candidates, checker));
            }
            dead.insert(part_set(&left, n));
            frames.pop();
            match removed.pop() {
                Some(last) => remaining[last] = true,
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
            let sets: Vec<Vec<usize>> = frame.candidates[1..].iter().map(|&q| without(q)).collect();
            checker.check_all(&sets);
        }
        if checker.check(&left).is_ok() {
            removed.push(p);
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

/// Parts that can leave `remaining` now (nothing remaining blocks them), best first.
fn candidates(structure: &Structure, rel: &Relations, remaining: &[bool]) -> Vec<usize> {
    let free = |q: usize, without: Option<usize>| {
        rel.blocked_by[q]
            .iter()
            .all(|&b| !remaining[b] || Some(b) == without)
    };
    let mut c: Vec<(usize, usize)> = (0..remaining.len())
        .filter(|&p| remaining[p] && free(p, None))
        .map(|p| {
            let unlocked = (0..remaining.len())
                .filter(|&q| remaining[q] && q != p && !free(q, None) && free(q, Some(p)))
                .count();
            (p, unlocked)
        })
        .collect();
    c.sort_by(|a, b| {
        b.1.cmp(&a.1)
            .then(
                structure.bodies[b.0]
                    .aabb
                    .maxs
                    .z
                    .total_cmp(&structure.bodies[a.0].aabb.maxs.z),
            )
            .then(a.0.cmp(&b.0))
    });
    c.into_iter().map(|(p, _)| p).collect()
}

/// Why no part can leave the state `left`: what each candidate's removal makes move, and
/// which parts are blocked by which.
fn explain(
    structure: &Structure,
    rel: &Relations,
    left: &[usize],
    tried: &[usize],
    checker: &mut Checker,
) -> String {
    let name = |i: usize| structure.bodies[i].name.clone();
    let mut parts = Vec::new();
    for &p in tried {
        let rest: Vec<usize> = left.iter().copied().filter(|&i| i != p).collect();
        match checker.check(&rest) {
            Err(moved) => parts.push(format!(
                "removing {} makes {} move",
                name(p),
                names(&structure.names(moved))
            )),
            Ok(()) => parts.push(format!("removing {} leads only to dead ends", name(p))),
        }
    }
    for &p in left.iter().filter(|p| !tried.contains(p)) {
        let by: Vec<usize> = rel.blocked_by[p]
            .iter()
            .copied()
            .filter(|b| left.contains(b))
            .collect();
        parts.push(format!(
            "{} is blocked from above by {}",
            name(p),
            names(&structure.names(by))
        ));
    }
    let all = names(&structure.names(left.iter().copied()));
    if left.len() == structure.len() {
        format!(
            "from the complete structure ({all}), no part can be removed: {}",
            parts.join("; ")
        )
    } else {
        format!(
            "with {all} left, no part can be removed: {}",
            parts.join("; ")
        )
    }
}
