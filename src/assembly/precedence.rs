//! Preconditions of each operation, from an assembly order found by the search.
//!
//! A part needs, before it, the parts it rests on and the parts whose insertion path it would
//! block (it would stand in their way in, the reverse of the way the search took them out). Then every part's own partial structure (the part
//! plus everything it needs, transitively) is simulated; when it does not stand alone (an
//! overhang waiting for its counterweight), the earlier parts touching that partial structure
//! are added as preconditions, earliest first, until it stands. Finally the lists are reduced
//! to direct needs: a part needed by another precondition is not repeated.

use super::analysis::Relations;
use super::checker::Checker;
use super::error::AssemblyError;
use std::collections::HashSet;

/// Preconditions of every part (indices), given the assembly `order` and the index of the
/// removal direction of each part (it goes in the opposite way).
pub fn preconditions(
    rel: &Relations,
    order: &[usize],
    direction: &[usize],
    checker: &mut Checker,
) -> Result<Vec<Vec<usize>>, AssemblyError> {
    let n = order.len();
    let mut pos = vec![0; n];
    for (k, &p) in order.iter().enumerate() {
        pos[p] = k;
    }
    let mut pre: Vec<Vec<usize>> = vec![Vec::new(); n];
    for p in 0..n {
        let below = rel.rests_on[p].iter().copied();
        let in_the_way_of = rel.blocks[p]
            .iter()
            .copied()
            .filter(|&q| rel.blocked_by[direction[q]][q].contains(&p));
        let mut needs: Vec<usize> = below
            .chain(in_the_way_of)
            .filter(|&q| pos[q] < pos[p])
            .collect();
        needs.sort_by_key(|&q| pos[q]);
        needs.dedup();
        pre[p] = needs;
    }
    // Every part's partial structure, checked in parallel first (the usual case: all stand).
    let closures: Vec<Vec<usize>> = (0..n).map(|p| closure(&pre, p)).collect();
    checker.check_all(&closures)?;
    for &p in order {
        loop {
            let partial = closure(&pre, p);
            if checker.check(&partial)?.is_ok() {
                break;
            }
            let earlier = order[..pos[p]]
                .iter()
                .copied()
                .filter(|q| partial.binary_search(q).is_err());
            let touching = earlier.clone().find(|q| {
                rel.touching[*q]
                    .iter()
                    .any(|t| partial.binary_search(t).is_ok())
            });
            // The whole prefix stands (the search checked it), so this ends.
            match touching.or_else(|| earlier.clone().next()) {
                Some(q) => pre[p].push(q),
                None => break,
            }
        }
        pre[p].sort_by_key(|&q| pos[q]);
    }
    Ok(reduce(&pre, &pos))
}

/// The part and everything it needs, transitively, in ascending order.
pub(crate) fn closure(pre: &[Vec<usize>], p: usize) -> Vec<usize> {
    let mut seen = HashSet::from([p]);
    let mut stack = vec![p];
    while let Some(q) = stack.pop() {
        for &r in &pre[q] {
            if seen.insert(r) {
                stack.push(r);
            }
        }
    }
    let mut all: Vec<usize> = seen.into_iter().collect();
    all.sort_unstable();
    all
}

/// Drops every precondition already implied by another one.
fn reduce(pre: &[Vec<usize>], pos: &[usize]) -> Vec<Vec<usize>> {
    let n = pre.len();
    let closures: Vec<Vec<usize>> = (0..n).map(|p| closure(pre, p)).collect();
    (0..n)
        .map(|p| {
            let mut direct: Vec<usize> = pre[p]
                .iter()
                .copied()
                .filter(|&q| {
                    !pre[p]
                        .iter()
                        .any(|&r| r != q && closures[r].binary_search(&q).is_ok())
                })
                .collect();
            direct.sort_by_key(|&q| pos[q]);
            direct
        })
        .collect()
}
