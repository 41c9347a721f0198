//! Schedules: the timed view of a plan (start, duration and end of every timed step, the rows
//! it belongs to, the makespan), and its JSON form.
//!
//! # The JSON schema
//!
//! `aerie plan --format json` carries these fields for timed plans, and `aerie gantt` reads them
//! back. A schedule is one JSON object:
//!
//! ```json
//! {
//!   "makespan": 12.0,
//!   "rows": ["t1", "t2"],
//!   "steps": [
//!     { "index": 0, "operator": "!load", "args": ["pk", "t1", "a"],
//!       "start": 0.0, "duration": 2.0, "end": 2.0, "rows": ["t1"], "label": "pk" }
//!   ]
//! }
//! ```
//!
//! * `makespan`: the latest `end` of all steps (0 for an empty schedule).
//! * `rows`: the resources, in display order (the constants of the type named with `--rows`).
//! * `steps`: the timed steps in plan order. `index` is the step's position in the whole plan
//!   (untimed steps such as `!!` bookkeeping operators are not listed, so indices may skip);
//!   `operator` keeps its `!`; `args` are the printed JSHOP2 terms *without* the two time
//!   arguments; `rows` lists the rows whose constant is among the arguments (a two-UAV step is
//!   on both rows at the same time); `label` (optional) is the text written over the step in a
//!   Gantt chart, e.g. the part it carries.
//!
//! Unknown fields are ignored, so a whole `aerie plan --format json` plan object whose steps
//! carry these fields reads as a schedule too (see [`Schedule::from_json`]).

use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::fmt::Write as _;

/// One timed step of a plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// Position of the step in the plan (0-based).
    #[serde(default)]
    pub index: usize,
    /// The primitive task name, with its `!`.
    pub operator: String,
    /// The printed arguments, without the start and duration.
    #[serde(default)]
    pub args: Vec<String>,
    pub start: f64,
    pub duration: f64,
    pub end: f64,
    /// The rows (resources) this step occupies.
    #[serde(default)]
    pub rows: Vec<String>,
    /// The text written over the step in a Gantt chart.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
}

impl Step {
    /// The step as a PDDL 2.1 action: `(load pk t1 a)` (the leading `!`s dropped).
    pub fn action(&self) -> String {
        let mut s = String::from("(");
        s.push_str(self.operator.trim_start_matches('!'));
        for a in &self.args {
            s.push(' ');
            s.push_str(a);
        }
        s.push(')');
        s
    }
}

/// The timed view of one plan.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Schedule {
    #[serde(default)]
    pub makespan: f64,
    #[serde(default)]
    pub rows: Vec<String>,
    pub steps: Vec<Step>,
}

/// Why a JSON file is not a schedule.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum ScheduleError {
    #[error("{name}: not a schedule: {source}")]
    #[diagnostic(
        code(aerie::temporal::bad_schedule),
        help(
            "expected an object with `steps` (each with `operator`, `start`, `duration`, `end`), or `{{\"plans\": [...]}}` from `aerie plan --format json --rows TYPE`"
        )
    )]
    Json {
        name: String,
        #[source]
        source: serde_json::Error,
    },
    #[error("{name}: the file holds {count} plan(s); plan number {wanted} does not exist")]
    #[diagnostic(code(aerie::temporal::no_such_plan))]
    NoSuchPlan {
        name: String,
        count: usize,
        wanted: usize,
    },
    #[error("{name}: step {index} ({operator}) has {problem}")]
    #[diagnostic(code(aerie::temporal::bad_step))]
    BadStep {
        name: String,
        index: usize,
        operator: String,
        problem: &'static str,
    },
}

#[derive(Deserialize)]
#[serde(untagged)]
enum ScheduleFile {
    Plans { plans: Vec<Schedule> },
    One(Schedule),
}

impl Schedule {
    /// Builds a schedule from steps in plan order; the makespan is the latest end.
    pub fn new(rows: Vec<String>, steps: Vec<Step>) -> Schedule {
        let makespan = steps.iter().map(|s| s.end).fold(0.0, f64::max);
        Schedule {
            makespan,
            rows,
            steps,
        }
    }

    /// The schedule of a plan in SHOP2's convention: a step is timed when its operator is not
    /// internal (`!!`) and its last two arguments are numbers, the start and the duration.
    /// `steps` gives each step's operator and printed arguments in plan order; untimed steps are
    /// left out. A step is on every row whose constant is among its arguments; its label is its
    /// first argument in `labels` (e.g. the constants of type `object`: the part it carries).
    pub fn from_plan<'a, A: AsRef<str> + 'a>(
        steps: impl IntoIterator<Item = (&'a str, &'a [A])>,
        rows: Vec<String>,
        labels: &HashSet<String>,
    ) -> Schedule {
        let mut out = Vec::new();
        for (index, (operator, args)) in steps.into_iter().enumerate() {
            let Some((times, args)) = timed_args(operator, args) else {
                continue;
            };
            let args: Vec<String> = args.iter().map(|a| a.as_ref().to_string()).collect();
            let on: Vec<String> = rows
                .iter()
                .filter(|r| args.contains(r))
                .cloned()
                .collect();
            out.push(Step {
                index,
                operator: operator.to_string(),
                label: args.iter().find(|a| labels.contains(*a)).cloned(),
                args,
                start: times.0,
                duration: times.1,
                end: times.0 + times.1,
                rows: on,
            });
        }
        Schedule::new(rows, out)
    }

    /// Reads a schedule from JSON: either one schedule object, or `{"plans": [...]}` as printed
    /// by `aerie plan --format json`, of which plan number `plan` (1-based) is taken. `name`
    /// names the file in errors. Times must be finite and `end` = `start` + `duration`.
    pub fn from_json(name: &str, text: &str, plan: usize) -> Result<Schedule, ScheduleError> {
        let file: ScheduleFile =
            serde_json::from_str(text).map_err(|source| ScheduleError::Json {
                name: name.to_string(),
                source,
            })?;
        let schedule = match file {
            ScheduleFile::One(s) if plan == 1 => s,
            ScheduleFile::One(_) => {
                return Err(ScheduleError::NoSuchPlan {
                    name: name.into(),
                    count: 1,
                    wanted: plan,
                });
            }
            ScheduleFile::Plans { mut plans } => {
                if plan == 0 || plan > plans.len() {
                    return Err(ScheduleError::NoSuchPlan {
                        name: name.into(),
                        count: plans.len(),
                        wanted: plan,
                    });
                }
                plans.swap_remove(plan - 1)
            }
        };
        for s in &schedule.steps {
            let bad = |problem| ScheduleError::BadStep {
                name: name.into(),
                index: s.index,
                operator: s.operator.clone(),
                problem,
            };
            if !(s.start.is_finite() && s.duration.is_finite() && s.end.is_finite()) {
                return Err(bad("a time that is not a finite number"));
            }
            if s.duration < 0.0 {
                return Err(bad("a negative duration"));
            }
            if (s.start + s.duration - s.end).abs() > 1e-9 * s.end.abs().max(1.0) {
                return Err(bad("an end that is not start + duration"));
            }
        }
        Ok(Schedule::new(schedule.rows, schedule.steps))
    }

    /// The schedule as pretty-printed JSON (the schema in the module documentation).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a schedule always serialises")
    }

    /// The PDDL 2.1 timed plan: one `START: (action args) [DURATION]` line per step, sorted by
    /// start (steps starting together keep plan order), times with three decimals.
    pub fn timed_plan(&self) -> String {
        let mut order: Vec<&Step> = self.steps.iter().collect();
        order.sort_by(|a, b| a.start.total_cmp(&b.start));
        let mut out = String::new();
        for s in order {
            writeln!(out, "{:.3}: {} [{:.3}]", s.start, s.action(), s.duration).unwrap();
        }
        out
    }
}

/// A printed JSHOP2 number (`2.0`, `-1.5`, `1.0E-4`); constants never start with a digit.
fn number(s: &str) -> Option<f64> {
    let digits = s.strip_prefix(['-', '+']).unwrap_or(s);
    if digits.starts_with(|c: char| c.is_ascii_digit()) {
        s.parse().ok()
    } else {
        None
    }
}

/// `((start, duration), other arguments)` of a timed step (SHOP2's convention).
pub fn timed_args<'a, A: AsRef<str>>(operator: &str, args: &'a [A]) -> Option<((f64, f64), &'a [A])> {
    if operator.starts_with("!!") || args.len() < 2 {
        return None;
    }
    let (rest, times) = args.split_at(args.len() - 2);
    Some(((number(times[0].as_ref())?, number(times[1].as_ref())?), rest))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step(index: usize, op: &str, args: &[&str], start: f64, duration: f64) -> Step {
        Step {
            index,
            operator: op.into(),
            args: args.iter().map(|s| s.to_string()).collect(),
            start,
            duration,
            end: start + duration,
            rows: vec![],
            label: None,
        }
    }

    #[test]
    fn timed_plan_is_sorted_by_start_and_stable() {
        let s = Schedule::new(
            vec![],
            vec![
                step(0, "!load", &["pk", "t1", "a"], 0.0, 2.0),
                step(1, "!drive", &["t1", "a", "b"], 2.0, 10.0),
                step(2, "!drive", &["t2", "c", "d"], 0.0, 5.0),
            ],
        );
        assert_eq!(s.makespan, 12.0);
        assert_eq!(
            s.timed_plan(),
            "0.000: (load pk t1 a) [2.000]\n0.000: (drive t2 c d) [5.000]\n2.000: (drive t1 a b) [10.000]\n"
        );
    }

    #[test]
    fn plans_in_shop2_convention() {
        let plan: Vec<(&str, Vec<&str>)> = vec![
            ("!load", vec!["pk", "t1", "a", "0.0", "2.0"]),
            ("!!cost", vec!["12.0", "0.0"]),
            ("!swap", vec!["t2", "t1", "pk", "2.0", "1.0E-1"]),
            ("!note", vec!["t2", "x"]),
        ];
        let labels = HashSet::from(["pk".to_string()]);
        let s = Schedule::from_plan(
            plan.iter().map(|(o, a)| (*o, a.as_slice())),
            vec!["t1".into(), "t2".into()],
            &labels,
        );
        assert_eq!(s.steps.len(), 2, "!! and untimed steps are left out");
        assert_eq!(s.steps[1].index, 2);
        assert_eq!(s.steps[1].rows, ["t1", "t2"]);
        assert_eq!(s.steps[1].args, ["t2", "t1", "pk"]);
        assert_eq!(s.steps[1].label.as_deref(), Some("pk"));
        assert!((s.makespan - 2.1).abs() < 1e-12);
        assert_eq!(number("infinity"), None);
        assert_eq!(number("-3"), Some(-3.0));
    }

    #[test]
    fn json_round_trip_and_plans_wrapper() {
        let s = Schedule::new(
            vec!["t1".into()],
            vec![step(0, "!load", &["pk", "t1", "a"], 0.0, 2.0)],
        );
        let json = s.to_json();
        assert_eq!(Schedule::from_json("x", &json, 1).unwrap(), s);
        let wrapped = format!("{{\"plans\": [{json}, {json}], \"stats\": {{}}}}");
        assert_eq!(Schedule::from_json("x", &wrapped, 2).unwrap(), s);
        let err = Schedule::from_json("x.json", &wrapped, 3).unwrap_err();
        assert_eq!(
            err.to_string(),
            "x.json: the file holds 2 plan(s); plan number 3 does not exist"
        );
    }

    #[test]
    fn inconsistent_steps_are_rejected() {
        let text = r#"{"steps": [{"operator": "!a", "start": 1, "duration": 2, "end": 4}]}"#;
        let err = Schedule::from_json("s.json", text, 1).unwrap_err();
        assert_eq!(
            err.to_string(),
            "s.json: step 0 (!a) has an end that is not start + duration"
        );
        let err = Schedule::from_json("s.json", "[1, 2]", 1).unwrap_err();
        assert!(err.to_string().starts_with("s.json: not a schedule"));
    }
}
