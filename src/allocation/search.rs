//! Late Acceptance local search (Burke and Bykov) over change and swap moves, and the
//! evaluator that scores states (with the cost function and its cache, when one is given).

use super::state::State;
use super::{Candidate, Cost, Phase, Progress, Score, Settings, Stop};
use rand_pcg::Pcg64;
use rand_pcg::rand_core::Rng;
use std::collections::HashMap;
use std::time::Instant;

/// Scores states: the travel and balance of the routes, the hard violations the search
/// started with (its moves keep every hard constraint), and the cost function's value,
/// remembered per candidate.
pub(crate) struct Evaluator<'c> {
    cost: Option<&'c dyn Cost>,
    balance_weight: f64,
    hard: u32,
    cache: HashMap<Candidate, Option<f64>>,
    cache_limit: usize,
    pub evaluations: u64,
    pub cache_hits: u64,
}

impl<'c> Evaluator<'c> {
    pub fn new(settings: &Settings, cost: Option<&'c dyn Cost>, start: &State) -> Evaluator<'c> {
        Evaluator {
            cost,
            balance_weight: settings.balance_weight,
            hard: start.hard(),
            cache: HashMap::new(),
            cache_limit: settings.cache_limit,
            evaluations: 0,
            cache_hits: 0,
        }
    }

    pub fn score(&mut self, state: &State) -> Score {
        debug_assert_eq!(state.hard(), self.hard, "moves keep the hard constraints");
        let mut score = Score {
            hard: self.hard,
            cost: None,
            travel: state.travel(),
            balance: state.balance(),
            soft: state.soft(self.balance_weight),
        };
        if let Some(cost) = self.cost {
            let candidate = state.candidate().canonical(state.model);
            let value = match self.cache.get(&candidate) {
                Some(&v) => {
                    self.cache_hits += 1;
                    v
                }
                None => {
                    self.evaluations += 1;
                    let v = cost.cost(state.model, &candidate);
                    if self.cache.len() < self.cache_limit {
                        self.cache.insert(candidate, v);
                    }
                    v
                }
            };
            match value {
                Some(v) => score.cost = Some(v),
                None => score.hard += 1,
            }
        }
        score
    }
}

/// Counters of one local search.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Counters {
    pub steps: u64,
    pub accepted: u64,
    pub improvements: u64,
    pub best_step: u64,
}

#[derive(Debug, Clone, Copy)]
enum Move {
    Change { task: usize, from: usize, to: usize },
    Swap { a: usize, b: usize },
}

/// How many random draws a step makes before it gives up finding a move that keeps the hard
/// constraints (a step without a move still counts).
const DRAWS: usize = 64;

/// Steps between two progress reports (and two looks at the clock).
const REPORT_EVERY: u64 = 1024;

/// Runs Late Acceptance from `state` (scored `start`); returns the best candidate seen, its
/// score, the counters and what stopped the search.
///
/// Each step draws one move (a change of one task's UAV or a swap of two tasks' UAVs, half
/// and half) that keeps the hard constraints, and accepts it if its score is no worse than the
/// current score or than the score `history` steps ago; the history then records the current
/// score. The search stops at the step limit, after `unimproved_limit` steps without a new
/// best, or at the time limit.
pub(crate) fn late_acceptance(
    mut state: State,
    start: Score,
    settings: &Settings,
    eval: &mut Evaluator,
    progress: &mut dyn FnMut(&Progress),
    clock: Instant,
) -> (Candidate, Score, Counters, Stop) {
    let mut rng = Pcg64::new(u128::from(settings.seed), STREAM);
    let mut current = start;
    let mut best = (state.candidate(), start);
    let mut history = vec![start; settings.history];
    let mut c = Counters::default();
    let mut unimproved = 0;
    let report = |c: &Counters, best: &Score, current: &Score| Progress {
        phase: Phase::LocalSearch,
        step: c.steps,
        step_limit: settings.step_limit,
        best: *best,
        current: *current,
        seconds: clock.elapsed().as_secs_f64(),
    };
    let stop = loop {
        if state.model.uavs.len() < 2 {
            break Stop::NoMoves;
        }
        if c.steps >= settings.step_limit {
            break Stop::StepLimit;
        }
        if unimproved >= settings.unimproved_limit {
            break Stop::UnimprovedLimit;
        }
        if c.steps.is_multiple_of(REPORT_EVERY) {
            if clock.elapsed().as_secs_f64() >= settings.time_limit {
                break Stop::TimeLimit;
            }
            progress(&report(&c, &best.1, &current));
        }
        let slot = (c.steps % settings.history as u64) as usize;
        unimproved += 1;
        if let Some(mv) = draw(&mut rng, &state) {
            apply(&mut state, mv);
            let score = eval.score(&state);
            if score.le(&history[slot]) || score.le(&current) {
                c.accepted += 1;
                current = score;
                if score.lt(&best.1) {
                    best = (state.candidate(), score);
                    c.improvements += 1;
                    c.best_step = c.steps;
                    unimproved = 0;
                }
            } else {
                undo(&mut state, mv);
            }
        }
        history[slot] = current;
        c.steps += 1;
    };
    progress(&report(&c, &best.1, &current));
    (best.0, best.1, c, stop)
}

/// The PCG stream of the search (any fixed odd constant; this is PCG's default increment).
const STREAM: u128 = 0x0a02_bdbf_7bb3_c0a7_ac28_fa16_a64a_bf96;

/// Uniform in `0..n` (Lemire's multiply-shift, without the rejection step: the bias is below
/// n / 2^64), from one 64-bit draw, so the stream maps to moves the same way on every platform.
fn below(rng: &mut Pcg64, n: usize) -> usize {
    ((u128::from(rng.next_u64()) * n as u128) >> 64) as usize
}

fn draw(rng: &mut Pcg64, state: &State) -> Option<Move> {
    let model = state.model;
    let (tasks, uavs) = (model.tasks.len(), model.uavs.len());
    for _ in 0..DRAWS {
        let a = below(rng, tasks);
        let ua = state.assignment[a];
        if rng.next_u64() & 1 == 0 {
            let to = (ua + 1 + below(rng, uavs - 1)) % uavs;
            if model.can_carry(a, to, state.partner_uav(a)) {
                return Some(Move::Change {
                    task: a,
                    from: ua,
                    to,
                });
            }
        } else {
            let b = below(rng, tasks);
            let ub = state.assignment[b];
            if ua != ub
                && model.tasks[a].partner != Some(b)
                && model.can_carry(a, ub, state.partner_uav(a))
                && model.can_carry(b, ua, state.partner_uav(b))
            {
                return Some(Move::Swap { a, b });
            }
        }
    }
    None
}

fn apply(state: &mut State, mv: Move) {
    match mv {
        Move::Change { task, to, .. } => {
            state.remove(task);
            state.insert(task, to);
        }
        Move::Swap { a, b } => {
            let ua = state.remove(a);
            let ub = state.remove(b);
            state.insert(a, ub);
            state.insert(b, ua);
        }
    }
}

fn undo(state: &mut State, mv: Move) {
    match mv {
        Move::Change { task, from, .. } => {
            state.remove(task);
            state.insert(task, from);
        }
        Move::Swap { .. } => apply(state, mv),
    }
}
