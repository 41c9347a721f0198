//! First Fit Decreasing: the tasks, heaviest part first, each put on the UAV where it gives the
//! best score of the tasks placed so far.

use super::state::State;
use std::collections::BTreeSet;
use std::time::Instant;

/// Assigns every task of an empty state. Tasks go in decreasing weight of their part (the two
/// halves of a heavy part one after the other), ties in visit order; each goes to the UAV
/// that can carry it (with its partner half's UAV, once that is placed) and gives the lowest
/// travel + `balance_weight` × balance of the tasks placed so far, ties to the first UAV.
///
/// A UAV's score is what placing the task there adds to the state's (its route's flight time,
/// its partner's route's, and the balance penalty's step), so a task costs one pass over the
/// fleet, not one per UAV. The clock is read before every task (a read is some 25 ns, a task
/// one pass over the fleet: on a fleet of 10,000 a tenth of a millisecond and more; every 64
/// tasks overran a quarter-second limit by a quarter of a second). When `deadline` passes
/// first, the tasks left go each to the UAV with the fewest tasks that can carry it (ties to
/// the first UAV), without scoring, and the result is `false` (the construction was cut).
pub(crate) fn first_fit_decreasing(
    state: &mut State,
    balance_weight: f64,
    deadline: Option<Instant>,
) -> bool {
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
    let mut cut: Option<Loads> = None;
    for t in order {
        if cut.is_none() && deadline.is_some_and(|d| Instant::now() >= d) {
            cut = Some(Loads::of(state));
        }
        let u = match &mut cut {
            None => best_uav(state, t, balance_weight),
            Some(loads) => loads.take(state, t),
        };
        let u = u.expect("Model::new checked that some UAV or pair carries every part");
        state.insert(t, u);
    }
    cut.is_none()
}

/// The UAV where task `t` adds the least travel + `balance_weight` × balance (ties: the first).
fn best_uav(state: &mut State, t: usize, balance_weight: f64) -> Option<usize> {
    let model = state.model;
    let partner = state.partner_uav(t);
    let mut best: Option<(usize, f64)> = None;
    for u in 0..model.uavs.len() {
        if !model.can_carry(t, u, partner) {
            continue;
        }
        // The balance penalty grows by 2k + 1 on a UAV of k tasks; its other terms are the
        // same wherever `t` goes.
        let before = state.times[u] + partner.map_or(0.0, |v| state.times[v]);
        let balance = (2 * state.routes[u].len() + 1) as f64;
        state.insert(t, u);
        let after = state.times[u] + partner.map_or(0.0, |v| state.times[v]);
        state.remove(t);
        let added = (after - before) + balance_weight * balance;
        if best.is_none_or(|(_, b)| added < b) {
            best = Some((u, added));
        }
    }
    best.map(|(u, _)| u)
}

/// The UAVs by their number of tasks, then their index: the construction's tasks left after
/// its deadline go to the first that can carry each. A scan of the fleet per task took
/// tasks x UAVs steps past the deadline (10,000 x 10,000: a third of a second).
struct Loads(BTreeSet<(usize, usize)>);

impl Loads {
    fn of(state: &State) -> Loads {
        Loads(state.routes.iter().map(Vec::len).zip(0..).collect())
    }

    /// The UAV with the fewest tasks that can carry task `t` (ties: the first), counted as
    /// carrying it.
    fn take(&mut self, state: &State, t: usize) -> Option<usize> {
        let partner = state.partner_uav(t);
        let &(load, u) = self
            .0
            .iter()
            .find(|&&(_, u)| state.model.can_carry(t, u, partner))?;
        self.0.remove(&(load, u));
        self.0.insert((load + 1, u));
        Some(u)
    }
}
