//! A (partial) assignment of tasks to UAVs with its routes, kept up to date move by move: the
//! working representation of the construction and the local search.

use super::model::Model;
use super::order::AssemblyOrder;
use super::{Candidate, Score};

/// Marks a task that has no UAV yet (during the construction).
pub(crate) const NONE: usize = usize::MAX;

#[derive(Debug, Clone)]
pub(crate) struct State<'m> {
    pub model: &'m Model,
    /// The priority order of parts, if the candidate has one.
    pub order: Option<Vec<usize>>,
    /// The order in which the mission assembles the parts under `order`: the visit order.
    assembly: AssemblyOrder,
    /// The assembly order before the last change of `order`: a move of the priority order
    /// undone (then made again, when the search accepts it) swaps it back, not computed again.
    previous: AssemblyOrder,
    /// UAV of each task, or [`NONE`].
    pub assignment: Vec<usize>,
    /// Each UAV's tasks in visit order.
    pub routes: Vec<Vec<usize>>,
    /// Each UAV's route flight time.
    pub times: Vec<f64>,
    assigned: usize,
    /// Sum over UAVs of the square of their task counts.
    squares: u64,
}

impl<'m> State<'m> {
    /// Nothing assigned; visits follow `order` (see [`Model::ranks`]).
    pub fn empty(model: &'m Model, order: Option<Vec<usize>>) -> State<'m> {
        let assembly = AssemblyOrder::new(model, order.as_deref());
        State {
            model,
            previous: assembly.clone(),
            assembly,
            order,
            assignment: vec![NONE; model.tasks.len()],
            routes: vec![Vec::new(); model.uavs.len()],
            times: vec![0.0; model.uavs.len()],
            assigned: 0,
            squares: 0,
        }
    }

    /// The state of a complete candidate.
    pub fn of(model: &'m Model, candidate: &Candidate) -> State<'m> {
        let mut s = State::empty(model, candidate.order.clone());
        for (t, &u) in candidate.assignment.iter().enumerate() {
            s.place(t, u);
        }
        for u in 0..model.uavs.len() {
            s.refresh(u);
        }
        s
    }

    pub fn candidate(&self) -> Candidate {
        Candidate {
            assignment: self.assignment.clone(),
            order: self.order.clone(),
        }
    }

    /// The UAV of a task's other half, if it has one and that half is assigned.
    pub fn partner_uav(&self, t: usize) -> Option<usize> {
        let q = self.model.tasks[t].partner?;
        Some(self.assignment[q]).filter(|&u| u != NONE)
    }

    /// Follows another priority order of parts: the routes' visits re-sorted.
    pub fn set_order(&mut self, order: Vec<usize>) {
        self.order = Some(order);
        self.reorder();
    }

    /// Moves the part at position `from` of the priority order to position `to`.
    pub fn shift_order(&mut self, from: usize, to: usize) {
        let order = self.order.as_mut().expect("a shift moves a priority order");
        if from < to {
            order[from..=to].rotate_left(1);
        } else {
            order[to..=from].rotate_right(1);
        }
        self.reorder();
    }

    /// The parts in the order the mission assembles them ([`Model::plan_order`]).
    pub fn plan_order(&self) -> &[usize] {
        self.assembly.sequence()
    }

    /// Each part's position in [`State::plan_order`] ([`Model::ranks`]).
    pub fn ranks(&self) -> &[usize] {
        self.assembly.rank()
    }

    /// After a change of the priority order: the assembly order again, and the routes whose
    /// visit order it changes re-sorted and timed (the others keep their order and time).
    fn reorder(&mut self) {
        std::mem::swap(&mut self.assembly, &mut self.previous);
        if !self.assembly.is_of(self.model, self.order.as_deref()) {
            self.assembly.compute(self.model, self.order.as_deref());
        }
        for u in 0..self.routes.len() {
            let (rank, tasks) = (self.assembly.rank(), &self.model.tasks);
            let key = |&t: &usize| (rank[tasks[t].part], t);
            let route = &mut self.routes[u];
            if !route.is_sorted_by_key(key) {
                route.sort_unstable_by_key(key);
                self.refresh(u);
            }
        }
    }

    /// Puts task `t` on UAV `u` and updates the routes it changes.
    pub fn insert(&mut self, t: usize, u: usize) {
        self.place(t, u);
        self.refresh(u);
        if let Some(v) = self.partner_uav(t) {
            self.refresh(v);
        }
    }

    /// Takes task `t` off its UAV and updates the routes it changes; returns that UAV.
    pub fn remove(&mut self, t: usize) -> usize {
        let u = self.assignment[t];
        let key = self.key(t);
        let at = self.routes[u]
            .binary_search_by_key(&key, |&x| self.key(x))
            .expect("a task is in its UAV's route");
        self.routes[u].remove(at);
        self.squares -= 2 * self.routes[u].len() as u64 + 1;
        self.assigned -= 1;
        self.assignment[t] = NONE;
        self.refresh(u);
        if let Some(v) = self.partner_uav(t) {
            self.refresh(v);
        }
        u
    }

    fn key(&self, t: usize) -> (usize, usize) {
        (self.assembly.rank()[self.model.tasks[t].part], t)
    }

    /// Adds `t` to `u`'s route without recomputing any route time.
    fn place(&mut self, t: usize, u: usize) {
        let key = self.key(t);
        let at = self.routes[u]
            .binary_search_by_key(&key, |&x| self.key(x))
            .unwrap_or_else(|i| i);
        self.squares += 2 * self.routes[u].len() as u64 + 1;
        self.routes[u].insert(at, t);
        self.assigned += 1;
        self.assignment[t] = u;
    }

    fn refresh(&mut self, u: usize) {
        self.times[u] = self
            .model
            .route_time(u, &self.routes[u], |t| self.partner_uav(t));
    }

    /// Total flight time of all routes.
    pub fn travel(&self) -> f64 {
        self.times.iter().sum()
    }

    /// How far the task counts are from the most equal split of the assigned tasks: the sum
    /// of their squares minus that sum for the most equal split (0 when no two UAVs' counts
    /// differ by more than one).
    pub fn balance(&self) -> u64 {
        let n = self.routes.len() as u64;
        let (q, r) = (self.assigned as u64 / n, self.assigned as u64 % n);
        self.squares - (r * (q + 1) * (q + 1) + (n - r) * q * q)
    }

    /// The paper's soft score: travel time plus the weighted balance penalty.
    pub fn soft(&self, balance_weight: f64) -> f64 {
        self.travel() + balance_weight * self.balance() as f64
    }

    /// Hard-constraint violations: tasks on a UAV that cannot lift them, and two-UAV parts
    /// whose halves share a UAV or whose UAVs cannot lift them together (each counted once).
    pub fn hard(&self) -> u32 {
        let model = self.model;
        let mut violations = 0;
        for (t, task) in model.tasks.iter().enumerate() {
            let u = self.assignment[t];
            if u == NONE || task.partner.is_some_and(|q| q < t) {
                continue;
            }
            if !model.can_carry(t, u, self.partner_uav(t)) {
                violations += 1;
            }
        }
        violations
    }

    /// The score without a cost function.
    pub fn score(&self, balance_weight: f64) -> Score {
        Score {
            hard: self.hard(),
            cost: None,
            travel: self.travel(),
            balance: self.balance(),
            soft: self.soft(balance_weight),
        }
    }
}
