//! The order in which the mission assembles the parts (`Model::ranks`, `Model::plan_order`), the
//! precedence rule of the paper's HTN domain, against a reference written from its definition
//! (a heap of the rule's keys), on random preconditions: acyclic, or with cycles, self-loops and
//! repeats; no priority, a permutation, or any list of parts.

use super::*;
use aerie::allocation::PartInfo;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// `Model::ranks` from its definition.
fn heap_ranks(parts: &[PartInfo], priority: Option<&[usize]>) -> Vec<usize> {
    let n = parts.len();
    let mut prio = vec![usize::MAX; n];
    for (k, &p) in priority.unwrap_or(&[]).iter().enumerate() {
        prio[p] = prio[p].min(k);
    }
    let key = |p: usize| {
        let part = &parts[p];
        let rule = (!part.needs.is_empty(), part.needed_by.is_empty());
        Reverse((
            prio[p],
            if prio[p] == usize::MAX {
                rule
            } else {
                (false, false)
            },
            p,
        ))
    };
    let mut ready = BinaryHeap::new();
    let mut missing: Vec<usize> = parts.iter().map(|p| p.needs.len()).collect();
    ready.extend((0..n).filter(|&p| missing[p] == 0).map(key));
    let mut rank = vec![usize::MAX; n];
    for next in 0..n {
        let pick = ready.pop().map(|Reverse((_, _, p))| p);
        let p = pick.unwrap_or_else(|| (0..n).find(|&p| rank[p] == usize::MAX).unwrap());
        rank[p] = next;
        for &q in &parts[p].needed_by {
            missing[q] = missing[q].saturating_sub(1);
            if missing[q] == 0 && rank[q] == usize::MAX {
                ready.push(key(q));
            }
        }
    }
    rank
}

/// Parts with the given preconditions (`needed_by` derived as `Model::new` does).
fn parts(needs: Vec<Vec<usize>>) -> Vec<PartInfo> {
    let mut parts: Vec<PartInfo> = needs
        .into_iter()
        .enumerate()
        .map(|(p, needs)| PartInfo {
            name: format!("p{p}"),
            weight: 1.0,
            stock: 0,
            assembly: 0,
            needs,
            needed_by: Vec::new(),
            tasks: vec![p],
        })
        .collect();
    for p in 0..parts.len() {
        for q in parts[p].needs.clone() {
            parts[q].needed_by.push(p);
        }
    }
    parts
}

/// A random mission's parts: acyclic preconditions (on earlier parts) or any (cycles,
/// self-loops, repeats), up to 150 parts.
fn needs() -> impl Strategy<Value = Vec<Vec<usize>>> {
    (1usize..150, any::<bool>()).prop_flat_map(|(n, acyclic)| {
        proptest::collection::vec(proptest::collection::vec(0..n, 0..4), n).prop_map(
            move |mut needs| {
                if acyclic {
                    for (p, needs) in needs.iter_mut().enumerate() {
                        needs.retain(|&q| q < p);
                    }
                }
                needs
            },
        )
    })
}

/// No priority, a permutation, or any list of parts (some missing, some repeated).
fn priority(n: usize) -> impl Strategy<Value = Option<Vec<usize>>> {
    let permutation = Just((0..n).collect::<Vec<_>>()).prop_shuffle().boxed();
    let any_list = proptest::collection::vec(0..n, 0..2 * n).boxed();
    prop_oneof![
        Just(None),
        permutation.prop_map(Some),
        any_list.prop_map(Some)
    ]
}

/// A model of one UAV and one part, whose parts the test replaces.
fn model() -> Model {
    let s = site(
        &[("A", [0.0, 0.0], 1.0, 1.0)],
        &[("P", 0.5, [1.0, 0.0], [2.0, 0.0])],
    );
    Model::new(&s, &in_order(&s)).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn the_assembly_order_follows_the_precedence_rule(
        (needs, priorities) in needs().prop_flat_map(|needs| {
            let n = needs.len();
            (Just(needs), proptest::collection::vec(priority(n), 1..4))
        })
    ) {
        let mut model = model();
        model.parts = parts(needs);
        for priority in &priorities {
            let expected = heap_ranks(&model.parts, priority.as_deref());
            prop_assert_eq!(model.ranks(priority.as_deref()), expected.clone());
            let sequence = model.plan_order(priority.as_deref());
            prop_assert_eq!(sequence.len(), expected.len());
            for (k, &p) in sequence.iter().enumerate() {
                prop_assert_eq!(expected[p], k);
            }
        }
    }
}
