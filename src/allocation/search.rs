//! Late Acceptance local search (Burke and Bykov) over change and swap moves, and the
//! evaluator that scores states (with the cost function and its cache, when one is given).

use super::state::State;
use super::{AllocationProgress, Candidate, Cost, Late, Model, Phase, Score, Settings, Stop};
use rand_pcg::Pcg64;
use rand_pcg::rand_core::Rng;
use rayon::prelude::*;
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
    /// The time limit's deadline, which the cost function is given in the search's rounds
    /// ([`Cost::cost_by`]); the start is scored whatever the time.
    deadline: Option<Instant>,
    /// Without a cache, what the cost function is asked, in buffers kept from one state to
    /// the next (the timing model's candidates cost microseconds: copying a state's candidate
    /// into new vectors would be a tenth of that).
    asked: Asked,
    pub evaluations: u64,
    pub cache_hits: u64,
}

impl<'c> Evaluator<'c> {
    pub fn new(
        settings: &Settings,
        cost: Option<&'c dyn Cost>,
        start: &State,
        deadline: Option<Instant>,
    ) -> Evaluator<'c> {
        Evaluator {
            deadline,
            cost,
            balance_weight: settings.balance_weight,
            hard: start.hard(),
            cache: HashMap::new(),
            cache_limit: settings.cache_limit,
            asked: Asked {
                candidate: start.candidate(),
                plan_order: start.plan_order().to_vec(),
            },
            evaluations: 0,
            cache_hits: 0,
        }
    }

    /// The score of a state; with a cost function, its value is looked up or computed,
    /// whatever the time.
    pub fn score(&mut self, state: &State) -> Score {
        self.score_by(state, None)
            .expect("a value is never late without a deadline")
    }

    /// [`Evaluator::score`], the cost function given up at `deadline`.
    fn score_by(&mut self, state: &State, deadline: Option<Instant>) -> Result<Score, Late> {
        let mut score = self.base(state);
        let Some(cost) = self.cost else {
            return Ok(score);
        };
        if self.cache_limit == 0 {
            let asked = &mut self.asked;
            asked.candidate.assignment.clone_from(&state.assignment);
            asked.candidate.order.clone_from(&state.order);
            asked.plan_order.clear();
            asked.plan_order.extend_from_slice(state.plan_order());
            score.add_cost(asked.value(cost, state.model, deadline)?);
            self.evaluations += 1;
            return Ok(score);
        }
        let mut round = [(score, self.key(state))];
        self.add_costs(state.model, &mut round, deadline)?;
        Ok(round[0].0)
    }

    /// What the cost function is asked about a state: its candidate, made canonical when the
    /// cache remembers candidates (the same mission is then one entry), and its plan order.
    fn key(&self, state: &State) -> Option<Asked> {
        self.cost?;
        let candidate = state.candidate();
        let plan_order = state.plan_order();
        Some(Asked {
            candidate: match self.cache_limit {
                0 => candidate,
                _ => candidate.canonical_in(state.model, plan_order),
            },
            plan_order: plan_order.to_vec(),
        })
    }

    fn base(&self, state: &State) -> Score {
        debug_assert_eq!(state.hard(), self.hard, "moves keep the hard constraints");
        Score {
            hard: self.hard,
            cost: None,
            travel: state.travel(),
            balance: state.balance(),
            soft: state.soft(self.balance_weight),
        }
    }

    /// Draws `batch` moves from the state (one without a cost function) into `round` and
    /// scores each on a copy of its effect (applied, scored, undone); the cost function's new
    /// candidates are evaluated together on rayon's threads. `None` for a draw that found no
    /// move. The moves go into `round` in reverse draw order (the next move last). `Late`
    /// when the cost function's deadline passed before a value was known (the round is then
    /// unusable).
    fn round(
        &mut self,
        rng: &mut Pcg64,
        state: &mut State,
        batch: usize,
        round: &mut Round,
    ) -> Result<(), Late> {
        let batch = if self.cost.is_some() { batch } else { 1 };
        round.clear();
        // With a batch: the scores without the cost, and what the cost function is asked.
        let mut scored = Vec::new();
        for _ in 0..batch {
            let Some(mv) = draw(rng, state) else {
                round.push(None);
                continue;
            };
            apply(state, mv);
            let score = match batch {
                1 => self.score_by(state, self.deadline),
                _ => {
                    let base = self.base(state);
                    scored.push((base, self.key(state)));
                    Ok(base)
                }
            };
            undo(state, mv);
            round.push(Some((mv, score?)));
        }
        if batch > 1 {
            self.add_costs(state.model, &mut scored, self.deadline)?;
            let mut scores = scored.into_iter().map(|(score, _)| score);
            for (_, score) in round.iter_mut().flatten() {
                *score = scores.next().expect("a score per move");
            }
        }
        round.reverse();
        Ok(())
    }

    /// Completes scores with the cost function's values: from the cache, else computed (each
    /// distinct candidate once, in parallel) and remembered while the cache has room. With a
    /// `cache_limit` of 0 every candidate is computed, with no lookup. `Late` (and nothing
    /// remembered) when a value was not known by `deadline`.
    fn add_costs(
        &mut self,
        model: &Model,
        scored: &mut [(Score, Option<Asked>)],
        deadline: Option<Instant>,
    ) -> Result<(), Late> {
        let Some(cost) = self.cost else {
            return Ok(());
        };
        let asked = scored.iter_mut().map(|(score, k)| {
            let k = k.take();
            (
                score,
                k.expect("a candidate per score with a cost function"),
            )
        });
        // Per score: its cached value, or the index of its candidate in `todo`.
        let mut found: Vec<(&mut Score, Result<Option<f64>, usize>)> =
            Vec::with_capacity(asked.len());
        let mut todo: Vec<Asked> = Vec::new();
        for (score, a) in asked {
            match self.cache.get(&a.candidate) {
                Some(&v) => {
                    self.cache_hits += 1;
                    found.push((score, Ok(v)));
                }
                None => match todo.iter().position(|c| c.candidate == a.candidate) {
                    Some(at) => found.push((score, Err(at))),
                    None => {
                        found.push((score, Err(todo.len())));
                        todo.push(a);
                    }
                },
            }
        }
        let computed: Vec<Result<Option<f64>, Late>> = todo
            .par_iter()
            .map(|a| a.value(cost, model, deadline))
            .collect();
        let computed = computed.into_iter().collect::<Result<Vec<_>, Late>>()?;
        self.evaluations += todo.len() as u64;
        for (score, value) in found {
            score.add_cost(value.unwrap_or_else(|at| computed[at]));
        }
        for (a, value) in todo.into_iter().zip(computed) {
            if self.cache.len() >= self.cache_limit {
                break;
            }
            self.cache.insert(a.candidate, value);
        }
        Ok(())
    }
}

/// What the cost function is asked about a state: its candidate, and the order in which the
/// mission assembles its parts (the state's, not computed again).
struct Asked {
    candidate: Candidate,
    plan_order: Vec<usize>,
}

impl Asked {
    fn value(
        &self,
        cost: &dyn Cost,
        model: &Model,
        deadline: Option<Instant>,
    ) -> Result<Option<f64>, Late> {
        match deadline {
            Some(d) => cost.cost_by(model, &self.candidate, &self.plan_order, d),
            None => Ok(cost.cost_in_order(model, &self.candidate, &self.plan_order)),
        }
    }
}

/// The moves of one round and their scores, next move last.
type Round = Vec<Option<(Move, Score)>>;

/// Counters of one local search.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Counters {
    pub steps: u64,
    pub accepted: u64,
    pub improvements: u64,
    pub best_step: u64,
    pub restarts: u64,
}

#[derive(Debug, Clone, Copy)]
enum Move {
    Change {
        task: usize,
        from: usize,
        to: usize,
    },
    Swap {
        a: usize,
        b: usize,
    },
    /// Move the part at position `from` of the priority order to position `to`.
    Shift {
        from: usize,
        to: usize,
    },
}

/// How many random draws a step makes before it gives up finding a move that keeps the hard
/// constraints (a step without a move still counts).
const DRAWS: usize = 64;

/// Random moves a restart makes from the best candidate.
const KICK: usize = 3;

/// Steps between two progress reports.
const REPORT_EVERY: u64 = 1024;
/// Steps between two looks at the clock: a step of a large mission's timing model takes about
/// a millisecond (3,000 parts), and 1,024 of them overran a one-second limit by 0.7 s.
const CLOCK_EVERY: u64 = 16;

/// Runs Late Acceptance from `state` (scored `start`); returns the best candidate seen, its
/// score, the counters and what stopped the search. `clock` is the caller's start (for the
/// progress reports), `since` where the time limit counts from ([`Settings::since`]).
///
/// Each step takes one move (a change of one task's UAV or a swap of two tasks' UAVs, half
/// and half) that keeps the hard constraints, and accepts it if its score is no worse than the
/// current score or than the score `history` steps ago; the history then records the current
/// score. With a cost function the moves are drawn and scored `batch` at a time (in
/// parallel); a move accepted ends its round, and the round's later moves are dropped unused,
/// so that the search is the same on any number of threads. The search stops at the step limit, after `unimproved_limit` steps without a new
/// best, or at the time limit: read every [`CLOCK_EVERY`] steps, and given to the cost
/// function, whose late answer ([`Late`]) ends the search at once (its round unused).
pub(crate) fn late_acceptance(
    mut state: State,
    start: Score,
    settings: &Settings,
    eval: &mut Evaluator,
    progress: &mut dyn FnMut(&AllocationProgress),
    (clock, since): (Instant, Instant),
) -> (Candidate, Score, Counters, Stop) {
    let mut rng = Pcg64::new(u128::from(settings.seed), STREAM);
    let mut current = start;
    let mut best = (state.candidate(), start);
    let mut history = vec![start; settings.history];
    let mut c = Counters::default();
    let mut unimproved = 0;
    let mut idle = 0;
    let mut round = Round::new();
    let report = |c: &Counters, best: &Score, current: &Score| AllocationProgress {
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
        if c.steps.is_multiple_of(CLOCK_EVERY)
            && since.elapsed().as_secs_f64() >= settings.time_limit
        {
            break Stop::TimeLimit;
        }
        if c.steps.is_multiple_of(REPORT_EVERY) {
            progress(&report(&c, &best.1, &current));
        }
        let slot = (c.steps % settings.history as u64) as usize;
        unimproved += 1;
        idle += 1;
        if settings.restart > 0 && idle >= settings.restart {
            state = State::of(state.model, &best.0);
            for _ in 0..KICK {
                if let Some(mv) = draw(&mut rng, &state) {
                    apply(&mut state, mv);
                }
            }
            let Ok(score) = eval.score_by(&state, eval.deadline) else {
                break Stop::TimeLimit;
            };
            current = score;
            history.fill(current);
            round.clear();
            c.restarts += 1;
            idle = 0;
        }
        if round.is_empty()
            && eval
                .round(&mut rng, &mut state, settings.batch, &mut round)
                .is_err()
        {
            // The time limit passed inside the cost function: nothing of this round is known.
            break Stop::TimeLimit;
        }
        if let Some((mv, score)) = round.pop().expect("a round has a move")
            && (score.le(&history[slot]) || score.le(&current))
        {
            apply(&mut state, mv);
            // The rest of the round was scored from the state before this move.
            round.clear();
            c.accepted += 1;
            idle = 0;
            current = score;
            if score.lt(&best.1) {
                best = (state.candidate(), score);
                c.improvements += 1;
                c.best_step = c.steps;
                unimproved = 0;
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
        if let Some(order) = &state.order
            && order.len() > 1
            && below(rng, 3) == 0
        {
            let from = below(rng, order.len());
            let to = (from + 1 + below(rng, order.len() - 1)) % order.len();
            return Some(Move::Shift { from, to });
        }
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
        Move::Shift { from, to } => state.shift_order(from, to),
    }
}

fn undo(state: &mut State, mv: Move) {
    match mv {
        Move::Change { task, from, .. } => {
            state.remove(task);
            state.insert(task, from);
        }
        Move::Swap { .. } => apply(state, mv),
        Move::Shift { from, to } => state.shift_order(to, from),
    }
}
