//! The mission's schedule: the timed plan per UAV, each step with the part it handles and its
//! cooperative task, and per-UAV totals; and its JSON form, `schedule.json`.
//!
//! ```json
//! { "scene": "arcas11", "makespan": 251.6, "total_flight_time": 712.3,
//!   "rows": ["uav1", "uav2", "uav3", "uav4"],
//!   "uavs": [ { "uav": "uav1", "tasks": 4, "parts": ["Box003", "Box004", "Box001", "Box008"],
//!               "busy": 190.2, "flight": 230.1, "idle": 61.4, "battery_used": 190.2 } ],
//!   "steps": [
//!     { "index": 0, "operator": "!take_off", "args": ["uav1", 23, 0.0, 5.0],
//!       "start": 0.0, "duration": 5.0, "end": 5.0, "rows": ["uav1"] },
//!     { "index": 7, "operator": "!pick2", "args": ["uav1", "uav4", "box001", 1, 20.6, 12.0],
//!       "start": 20.6, "duration": 12.0, "end": 32.6, "rows": ["uav1", "uav4"],
//!       "part": "Box001", "group": "Box001" } ] }
//! ```
//!
//! The schema is `aerie plan --format json`'s schedule (rustdoc of `aerie::temporal::schedule`),
//! so `aerie gantt schedule.json` draws it, plus: `scene`; `total_flight_time`; `uavs`, per UAV
//! the number of parts it carries (`tasks`, `parts`), its time in steps (`busy`), in the air
//! (`flight`: from each take-off's start to the next landing's end), not in a step until the
//! makespan (`idle` = makespan - busy) and the charge its steps draw (`battery_used`: every step
//! but waits and battery swaps draws its duration, the domain's rule); per step `part`, the part
//! it handles (its first argument that is a part), `label`, the part over an assembly step
//! (`!assemble`, `!assemble2`), and `group`, the cooperative task: the part, for every step of a
//! part that two UAVs carry. `args` are typed as in `aerie plan --format json` (numbers as
//! numbers, symbols as strings, lists as arrays) and written as JSHOP2 prints them (lower-case,
//! as in plan.txt); `rows`, `part`, `label` and `group` name UAVs and parts as the scene does.
//! Untimed steps (`!!finish_mission`) are not in the schedule; `index` is each step's place in
//! the plan. Times are seconds; no wall-clock time is written, so a seed gives the same file.

use super::planning::Planned;
use crate::htn::{Show, term_json};
use crate::scene::Scene;
use crate::temporal::{Schedule, read::constants_of_type};
use serde::Serialize;
use serde_json::{Value, json};
use std::collections::{HashMap, HashSet};

/// One UAV's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct UavTotals {
    pub uav: String,
    /// The parts it carries (alone or with another UAV).
    pub parts: Vec<String>,
    pub busy: f64,
    pub flight: f64,
    pub idle: f64,
    pub battery_used: f64,
}

/// The schedule of a mission plan.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionSchedule {
    /// Rows are the UAVs as the scene names them; labels over assembly steps, groups on the
    /// steps of two-UAV parts (scene names); arguments as the plan prints them.
    pub schedule: Schedule,
    /// Per step of `schedule`: the part it handles (scene name).
    pub parts: Vec<Option<String>>,
    /// Per step of `schedule`: its arguments typed (the two time arguments included).
    pub args: Vec<Vec<Value>>,
    pub uavs: Vec<UavTotals>,
    pub total_flight: f64,
}

/// The primitives the domain's schema names (`domains/README.md`).
const TAKE_OFF: &str = "!take_off";
const LAND: &str = "!land";
const ASSEMBLY: [&str; 2] = ["!assemble", "!assemble2"];
/// Steps that draw nothing from the battery.
const NO_DRAW: [&str; 3] = ["!synchro_wait", "!synchro_wait_v", "!swap_battery"];

/// The schedule of `planned` for `scene`; `carriers` gives the UAVs of each part (scene
/// names), in the order of the `assigned` facts.
pub fn build(
    scene: &Scene,
    planned: &Planned,
    carriers: &HashMap<String, Vec<String>>,
) -> MissionSchedule {
    let names = planned.problem.names();
    let rows = constants_of_type(&planned.problem, 0, "quadrotor");
    let objects: HashSet<String> = constants_of_type(&planned.problem, 0, "object")
        .into_iter()
        .collect();
    let printed: Vec<(&str, Vec<String>)> = planned
        .plan
        .steps
        .iter()
        .map(|s| {
            let args = s.args.iter().map(|a| Show(a, names).to_string()).collect();
            (names.symbols.name(s.name), args)
        })
        .collect();
    let mut schedule = Schedule::from_plan(
        printed.iter().map(|(n, a)| (*n, a.as_slice())),
        rows,
        &objects,
    );
    // JSHOP2 lower-cases names; the scene's are distinct when lower-cased.
    let scene_name: HashMap<String, &str> = scene
        .parts
        .iter()
        .map(|p| p.name.as_str())
        .chain(scene.uavs.iter().map(|u| u.name.as_str()))
        .map(|n| (n.to_ascii_lowercase(), n))
        .collect();
    let rename = |n: &str| scene_name.get(n).map_or(n.to_string(), |s| s.to_string());
    schedule.rows = schedule.rows.iter().map(|r| rename(r)).collect();
    let mut parts = Vec::with_capacity(schedule.steps.len());
    let mut args = Vec::with_capacity(schedule.steps.len());
    for s in &mut schedule.steps {
        s.rows = s.rows.iter().map(|r| rename(r)).collect();
        let part = s.label.take().map(|p| rename(&p));
        let cooperative = part
            .as_ref()
            .filter(|p| carriers.get(*p).is_some_and(|c| c.len() == 2));
        s.group = cooperative.cloned();
        if ASSEMBLY.contains(&s.operator.as_str()) {
            s.label = part.clone();
        }
        parts.push(part);
        let step = &planned.plan.steps[s.index];
        args.push(step.args.iter().map(|a| term_json(a, names)).collect());
    }
    let uavs = totals(scene, &schedule, carriers);
    let total_flight = uavs.iter().map(|u| u.flight).sum();
    MissionSchedule {
        schedule,
        parts,
        args,
        uavs,
        total_flight,
    }
}

fn totals(
    scene: &Scene,
    schedule: &Schedule,
    carriers: &HashMap<String, Vec<String>>,
) -> Vec<UavTotals> {
    scene
        .uavs
        .iter()
        .map(|u| {
            let mut steps: Vec<_> = schedule
                .steps
                .iter()
                .filter(|s| s.rows.contains(&u.name))
                .collect();
            steps.sort_by(|a, b| a.start.total_cmp(&b.start).then(a.index.cmp(&b.index)));
            // Folded from +0.0: `Sum` for floats starts at -0.0, so a UAV without steps was
            // busy "-0.0 s".
            let busy = steps.iter().fold(0.0, |t, s| t + s.duration);
            let battery_used = steps
                .iter()
                .filter(|s| !NO_DRAW.contains(&s.operator.as_str()))
                .fold(0.0, |t, s| t + s.duration);
            let (mut flight, mut since) = (0.0, None);
            for s in &steps {
                match s.operator.as_str() {
                    TAKE_OFF => since = Some(s.start),
                    LAND => flight += s.end - since.take().unwrap_or(s.start),
                    _ => {}
                }
            }
            let parts = scene
                .parts
                .iter()
                .filter(|p| carriers.get(&p.name).is_some_and(|c| c.contains(&u.name)))
                .map(|p| p.name.clone())
                .collect();
            UavTotals {
                uav: u.name.clone(),
                parts,
                busy,
                flight,
                idle: schedule.makespan - busy,
                battery_used,
            }
        })
        .collect()
}

/// One step of schedule.json, its fields in the schema's order.
#[derive(Serialize)]
struct StepJson<'a> {
    index: usize,
    operator: &'a str,
    args: &'a [Value],
    start: f64,
    duration: f64,
    end: f64,
    rows: &'a [String],
    #[serde(skip_serializing_if = "Option::is_none")]
    part: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    label: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    group: Option<&'a str>,
}

/// One UAV of schedule.json.
#[derive(Serialize)]
struct UavJson<'a> {
    uav: &'a str,
    tasks: usize,
    parts: &'a [String],
    busy: f64,
    flight: f64,
    idle: f64,
    battery_used: f64,
}

impl MissionSchedule {
    /// `schedule.json` (the schema in the module documentation): one UAV or step per line.
    pub fn to_json(&self, scene: &str) -> String {
        let uavs: Vec<String> = self
            .uavs
            .iter()
            .map(|u| {
                line(&UavJson {
                    uav: &u.uav,
                    tasks: u.parts.len(),
                    parts: &u.parts,
                    busy: u.busy,
                    flight: u.flight,
                    idle: u.idle,
                    battery_used: u.battery_used,
                })
            })
            .collect();
        let steps: Vec<String> = self
            .schedule
            .steps
            .iter()
            .zip(&self.parts)
            .zip(&self.args)
            .map(|((s, part), args)| {
                line(&StepJson {
                    index: s.index,
                    operator: &s.operator,
                    args,
                    start: s.start,
                    duration: s.duration,
                    end: s.end,
                    rows: &s.rows,
                    part: part.as_deref(),
                    label: s.label.as_deref(),
                    group: s.group.as_deref(),
                })
            })
            .collect();
        format!(
            "{{\n  \"scene\": {},\n  \"makespan\": {},\n  \"total_flight_time\": {},\n  \"rows\": {},\n  \"uavs\": [\n    {}\n  ],\n  \"steps\": [\n    {}\n  ]\n}}\n",
            json!(scene),
            json!(self.schedule.makespan),
            json!(self.total_flight),
            json!(self.schedule.rows),
            uavs.join(",\n    "),
            steps.join(",\n    ")
        )
    }
}

/// A value as one line of JSON.
fn line<T: Serialize>(v: &T) -> String {
    serde_json::to_string(v).expect("plain data always serialises")
}
