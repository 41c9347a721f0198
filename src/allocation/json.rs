//! `allocation.json`: what `aerie allocate` writes and the mission stage reads back.
//!
//! ```json
//! {
//!   "version": 1,
//!   "scene": "arcas11",
//!   "objective": { "name": "travel+balance", "balance_weight": 10.0 },
//!   "score": { "hard": 0, "cost": null, "travel": 301.2, "balance": 0, "soft": 301.2 },
//!   "parts": [
//!     { "part": "Box001", "weight": 0.9, "uavs": ["uav1", "uav4"] },
//!     { "part": "Box002", "weight": 0.9, "uavs": ["uav2", "uav3"] }
//!   ],
//!   "routes": [
//!     { "uav": "uav1", "visits": ["Box001", "Box008"], "travel": 70.4 }
//!   ],
//!   "order": null,
//!   "search": {
//!     "settings": { "seed": 0, "balance_weight": 10.0, "history": 400, "step_limit": 200000,
//!                   "unimproved_limit": 20000, "time_limit": 60.0, "cache_limit": 1048576,
//!                   "batch": 8, "orders": false, "restart": 0 },
//!     "construction": { "hard": 0, "cost": null, "travel": 320.5, "balance": 0, "soft": 320.5 },
//!     "steps": 21034, "accepted": 9120, "improvements": 4, "best_step": 1033, "restarts": 0,
//!     "runs": 1, "stopped_by": "unimproved_limit", "evaluations": 0, "cache_hits": 0
//!   }
//! }
//! ```
//!
//! - `version`: 1.
//! - `scene`: the scene's name.
//! - `objective`: which objective produced the allocation: `name` is `travel+balance` (the
//!   paper's: total flight time plus `balance_weight` times the balance penalty) or the name of
//!   the cost function that came first (e.g. `makespan`); see [`Score`].
//! - `score`: the allocation's score ([`Score`]); times in seconds.
//! - `parts`: every part, in the scene's order, with its weight (kg) and the UAVs that carry it:
//!   one, or two for a part heavier than one payload. This list is the allocation.
//! - `routes`: every UAV, in the scene's order, with the parts it visits in order (home, then
//!   each part's stock and assembly location, then home), in the order the mission assembles
//!   them (`aerie::allocation::Model::ranks`), and the route's flight time.
//! - `order`: the priority order of parts (the problem's `priority` facts), or `null`.
//! - `search`: how the allocation was found, or `null` for one that was only scored: the
//!   settings, the construction's score, the steps tried, accepted and improving, the step of
//!   the best, what stopped the search (`step_limit`, `unimproved_limit`, `time_limit`,
//!   `time_limit_in_construction`, `no_moves`, or `time_limit_in_planner`: the makespan
//!   objective's HTN planner did not finish planning the result), and the cost function's
//!   evaluations and cache hits. No wall times: a seed gives a byte-identical file on every
//!   machine (unless the time limit stopped the search).
//! - `bound` (only when the time limit cut the makespan's lower bound short: it has a quarter
//!   of the allocation's limit): the bound proven by then (`value`, the largest of `chain`,
//!   `work` and `pairs`; valid, maybe below the whole bound) and `stopped_by`: `time_limit`.
//! - `exact` (only from `--exact`): the exact mode's limits, whether it proved the makespan
//!   optimal, what stopped it if not (`stopped_by`: `time_limit_in_start`, `time_limit` or
//!   `node_limit`), the makespan and the bound it proved (equal when proven), the bound before
//!   the search, and its nodes, cuts (by the bound, by dominance) and improvements.

use super::bounds::{BoundStop, LimitedBound};
use super::error::JsonError;
use super::state::State;
use super::{AllocationError, Candidate, Model, Score, Settings, Stop};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// The contents of allocation.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Allocation {
    pub version: u32,
    pub scene: String,
    pub objective: Objective,
    pub score: Score,
    pub parts: Vec<PartAllocation>,
    pub routes: Vec<Route>,
    pub order: Option<Vec<String>>,
    pub search: Option<Search>,
    /// The makespan's lower bound when its time limit cut it short; absent when it was
    /// complete (the summary gives it) or not computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound: Option<CutBound>,
    /// What the exact mode proved ([`super::exact::Record`]); absent for the local search.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exact: Option<super::exact::Record>,
}

/// A lower bound on the makespan that a limit cut short ([`super::bounds::lower_bound_by`]):
/// the largest proven by then, valid but maybe below the whole bound, and the bounds it is the
/// largest of, in seconds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CutBound {
    pub value: f64,
    pub chain: f64,
    pub work: f64,
    pub pairs: f64,
    pub stopped_by: BoundStop,
}

impl CutBound {
    /// The record of a bound, if a limit cut it.
    pub fn of(limited: &LimitedBound) -> Option<CutBound> {
        let b = limited.bound;
        limited.stopped_by.map(|stopped_by| CutBound {
            value: b.value,
            chain: b.chain,
            work: b.work,
            pairs: b.pairs,
            stopped_by,
        })
    }
}

/// Which objective produced an allocation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Objective {
    pub name: String,
    pub balance_weight: f64,
}

/// The UAVs carrying one part.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartAllocation {
    pub part: String,
    /// Kilograms.
    pub weight: f64,
    /// One UAV, or two for a two-UAV carry.
    pub uavs: Vec<String>,
}

/// One UAV's route.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Route {
    pub uav: String,
    /// Parts in visit order.
    pub visits: Vec<String>,
    /// Flight time, seconds.
    pub travel: f64,
}

/// How an allocation was found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Search {
    pub settings: Settings,
    pub construction: Score,
    pub steps: u64,
    pub accepted: u64,
    pub improvements: u64,
    pub best_step: u64,
    /// Restarts from the best candidate ([`Settings::restart`]).
    #[serde(default)]
    pub restarts: u64,
    /// Independent runs of the search made ([`super::solve_runs`]: a run that would start after
    /// the time limit is not made); this record is the best run's, whose seed its settings give.
    #[serde(default = "one")]
    pub runs: u64,
    pub stopped_by: Stop,
    pub evaluations: u64,
    pub cache_hits: u64,
}

fn one() -> u64 {
    1
}

/// The allocation.json form of a candidate.
pub(crate) fn allocation(
    model: &Model,
    candidate: &Candidate,
    score: Score,
    objective: Objective,
    search: Option<Search>,
) -> Allocation {
    let state = State::of(model, candidate);
    let uav = |u: usize| model.uavs[u].name.clone();
    let parts = model
        .parts
        .iter()
        .zip(candidate.carriers(model))
        .map(|(p, uavs)| PartAllocation {
            part: p.name.clone(),
            weight: p.weight,
            uavs: uavs.into_iter().map(uav).collect(),
        })
        .collect();
    let routes = (0..model.uavs.len())
        .map(|u| Route {
            uav: uav(u),
            visits: state.routes[u]
                .iter()
                .map(|&t| model.parts[model.tasks[t].part].name.clone())
                .collect(),
            travel: state.times[u],
        })
        .collect();
    Allocation {
        version: 1,
        scene: model.scene.clone(),
        objective,
        score,
        parts,
        routes,
        order: candidate
            .order
            .as_ref()
            .map(|o| o.iter().map(|&p| model.parts[p].name.clone()).collect()),
        search,
        bound: None,
        exact: None,
    }
}

/// Pretty-printed JSON with a final newline.
pub fn to_json(allocation: &Allocation) -> String {
    let mut s = serde_json::to_string_pretty(allocation).expect("an allocation serialises");
    s.push('\n');
    s
}

/// Reads allocation.json and checks it against the model it was made for: every part once,
/// with as many known UAVs as it has tasks; a known part for every name of `order`.
pub fn from_json(text: &str, file: &str, model: &Model) -> Result<Allocation, AllocationError> {
    let allocation: Allocation = serde_json::from_str(text).map_err(|e| {
        let (offset, message) = crate::input::serde_error(text, &e);
        let (src, span) = crate::error::shown_source(file, text, offset..offset);
        AllocationError::Json(Box::new(JsonError {
            file: file.to_string(),
            line: e.line(),
            column: e.column(),
            message,
            src,
            span,
        }))
    })?;
    candidate(model, &allocation, file)?;
    Ok(allocation)
}

/// Reads allocation.json from a file (see [`from_json`]).
pub fn load(path: &std::path::Path, model: &Model) -> Result<Allocation, AllocationError> {
    let text = crate::input::read_to_string(path).map_err(|error| AllocationError::Io {
        path: path.display().to_string(),
        error,
    })?;
    from_json(&text, &path.display().to_string(), model)
}

/// The candidate of an allocation read from a file, in the model's indices.
pub fn to_candidate(model: &Model, allocation: &Allocation) -> Result<Candidate, AllocationError> {
    let file = format!("allocation of `{}`", allocation.scene);
    candidate(model, allocation, &file)
}

/// The candidate of `allocation`, read from `file`, checked against the model.
fn candidate(
    model: &Model,
    allocation: &Allocation,
    file: &str,
) -> Result<Candidate, AllocationError> {
    let parts: HashMap<&str, usize> = model
        .parts
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i))
        .collect();
    let uavs: HashMap<&str, usize> = model
        .uavs
        .iter()
        .enumerate()
        .map(|(i, u)| (u.name.as_str(), i))
        .collect();
    let part_index = |list: &'static str, name: &str| {
        parts
            .get(name)
            .copied()
            .ok_or_else(|| AllocationError::AllocatedUnknownPart {
                file: file.to_string(),
                list,
                part: name.to_string(),
            })
    };
    let mut assignment = vec![usize::MAX; model.tasks.len()];
    let mut seen = vec![false; model.parts.len()];
    for pa in &allocation.parts {
        let p = part_index("`parts`", &pa.part)?;
        if std::mem::replace(&mut seen[p], true) {
            return Err(AllocationError::AllocatedTwice {
                file: file.to_string(),
                part: pa.part.clone(),
            });
        }
        let tasks = &model.parts[p].tasks;
        if pa.uavs.len() != tasks.len() {
            return Err(AllocationError::UavCount {
                file: file.to_string(),
                part: pa.part.clone(),
                weight: model.parts[p].weight,
                needs: tasks.len(),
                given: pa.uavs.len(),
            });
        }
        for (&t, name) in tasks.iter().zip(&pa.uavs) {
            assignment[t] =
                *uavs
                    .get(name.as_str())
                    .ok_or_else(|| AllocationError::AllocatedUnknownUav {
                        file: file.to_string(),
                        part: pa.part.clone(),
                        uav: name.clone(),
                    })?;
        }
    }
    if let Some(p) = seen.iter().position(|s| !s) {
        return Err(AllocationError::NotAllocated {
            file: file.to_string(),
            part: model.parts[p].name.clone(),
        });
    }
    let order = match &allocation.order {
        None => None,
        Some(names) => Some(
            names
                .iter()
                .map(|n| part_index("`order`", n))
                .collect::<Result<Vec<_>, _>>()?,
        ),
    };
    Ok(Candidate { assignment, order })
}
