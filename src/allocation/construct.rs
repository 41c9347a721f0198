//! First Fit Decreasing: the tasks, heaviest part first, each put on the UAV where it gives the
//! best score of the tasks placed so far.

use super::state::State;

/// Assigns every task of an empty state. Tasks go in decreasing weight of their part (the two
/// halves of a heavy part one after the other), ties in visit order; each goes to the UAV
/// that can carry it (with its partner half's UAV, once that is placed) and gives the lowest
/// travel + `balance_weight` × balance of the tasks placed so far, ties to the first UAV.
pub(crate) fn first_fit_decreasing(state: &mut State, balance_weight: f64) {
    let model = state.model;
    let ranks = state.ranks().to_vec();
    let mut order: Vec<usize> = (0..model.tasks.len()).collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (model.tasks[a].part, model.tasks[b].part);
        model.parts[pb]
            .weight
            .total_cmp(&model.parts[pa].weight)
            .then(ranks[pa].cmp(&ranks[pb]))
            .then(a.cmp(&b))
    });
    for t in order {
        let partner = state.partner_uav(t);
        let mut best: Option<(usize, f64)> = None;
        for u in 0..model.uavs.len() {
            if !model.can_carry(t, u, partner) {
                continue;
            }
            state.insert(t, u);
            let soft = state.soft(balance_weight);
            state.remove(t);
            if best.is_none_or(|(_, b)| soft < b) {
                best = Some((u, soft));
            }
        }
        let (u, _) = best.expect("Model::new checked that some UAV or pair carries every part");
        state.insert(t, u);
    }
}
