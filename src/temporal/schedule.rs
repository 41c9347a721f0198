//! Schedules: the timed view of a plan (start, duration and end of every timed step, the rows
//! it belongs to, the makespan), and its JSON form.
//!
//! # The JSON schema
//!
//! `aerie plan --format json --rows TYPE` adds these fields to its plans, and `aerie gantt`
//! reads them back. Either the whole output of `aerie plan` (`{"plans": [PLAN...], ...}`) or one
//! plan object is accepted:
//!
//! ```json
//! { "makespan": 12.0,
//!   "rows": ["t1", "t2"],
//!   "steps": [
//!     { "operator": "!load", "args": ["pk", "t1", "a", 0.0, 2.0],
//!       "start": 0.0, "duration": 2.0, "end": 2.0, "rows": ["t1"], "label": "pk" },
//!     { "operator": "!!cost", "args": [12.0] } ] }
//! ```
//!
//! * `makespan`: the latest `end` of all steps (0 for an empty schedule).
//! * `rows`: the resources, in display order (the constants of the type named with `--rows`).
//! * `steps`: the plan's steps in order (a step's position is its index). A step is timed when
//!   it has `start`, `duration` and `end`; the others (such as `!!` bookkeeping) are skipped.
//!   `operator` keeps its `!`; `args` are the step's arguments, numbers as JSON numbers,
//!   symbols as strings (for a timed step the last two are its start and duration); `rows` lists
//!   the rows whose constant is among the arguments (a two-UAV step is on both rows at the same
//!   time); `label` (optional) is the text written over the step in a Gantt chart, e.g. the part
//!   it carries; `group` (optional) names the task several rows do together (a part carried by
//!   two UAVs), whose steps a Gantt chart draws in one colour of their own.
//!
//! Other fields (`cost`, `stats`, ...) are ignored.

use crate::error::InputError;
use crate::htn::java_double;
use crate::input::BadJson;
use serde_json::{Value, json};
use std::collections::HashSet;
use std::fmt::Write as _;

/// The largest time (in absolute value) a schedule read from JSON may hold: 1e15 s, some 31
/// million years; beyond it an `f64` no longer resolves microseconds, and a chart could not
/// place it.
pub const MAX_TIME: f64 = 1e15;

/// One timed step of a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct TimedStep {
    /// Position of the step in the plan (0-based).
    pub index: usize,
    /// The primitive task name, with its `!`.
    pub operator: String,
    /// The printed arguments, without the start and duration.
    pub args: Vec<String>,
    pub start: f64,
    pub duration: f64,
    pub end: f64,
    /// The rows (resources) this step occupies.
    pub rows: Vec<String>,
    /// The text written over the step in a Gantt chart.
    pub label: Option<String>,
    /// The task the step belongs to when several rows do it together (a part carried by two
    /// UAVs): a Gantt chart draws every step of one group in the group's colour.
    pub group: Option<String>,
}

impl TimedStep {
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
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Schedule {
    pub makespan: f64,
    pub rows: Vec<String>,
    pub steps: Vec<TimedStep>,
}

/// Why a JSON file is not a schedule.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum ScheduleError {
    /// The file is not JSON (or nests deeper than [`crate::input::MAX_JSON_DEPTH`]): where it
    /// stops being JSON, its line drawn (code `aerie::temporal::not_json`).
    #[error(transparent)]
    #[diagnostic(transparent)]
    NotJson(Box<InputError>),
    /// JSON, but the plan object has no `steps` list.
    #[error("{name}: not a schedule: no `steps` array")]
    #[diagnostic(
        code(aerie::temporal::bad_schedule),
        help(
            "expected an object with `steps` (each with `operator`, `start`, `duration`, `end`), or `{{\"plans\": [...]}}` from `aerie plan --format json --rows TYPE`"
        )
    )]
    NoSteps { name: String },
    /// The plan object's `rows` is not a list of strings.
    #[error("{name}: not a schedule: `rows` is not a list of names")]
    #[diagnostic(
        code(aerie::temporal::bad_rows),
        help(
            "`rows` lists the chart's rows by name, as `\"rows\": [\"t1\", \"t2\"]`, or is left out"
        )
    )]
    BadRows { name: String },
    #[error("{name}: the file holds {count} plan(s); plan number {wanted} does not exist")]
    #[diagnostic(code(aerie::temporal::no_such_plan))]
    NoSuchPlan {
        name: String,
        count: usize,
        wanted: usize,
    },
    /// A schedule was asked of a plan without timed steps (a timed step's last two arguments
    /// are its start and duration).
    #[error("{name}: plan {plan} has no timed step, so there is nothing to draw or time")]
    #[diagnostic(
        code(aerie::temporal::untimed),
        help(
            "a timed step has a start and a duration: plan a clean domain with Multi-Timeline Preprocessing (`aerie plan --mtp`, `:mtp` in the REPL) or plan a timed domain; an untimed plan prints with `--format text` or `jshop2`"
        )
    )]
    Untimed { name: String, plan: usize },
    /// A schedule's rows or labels name a type no constant of the problem has.
    #[error(
        "`{option} {ty}`: the initial state{part} of `{problem}` has no fact `({ty} c)`, so no constant of type `{ty}`"
    )]
    #[diagnostic(
        code(aerie::temporal::no_constants),
        help(
            "name a type the initial state gives its constants, as `(truck t1)`; as in JSHOP2, a fact whose predicate the domain never mentions is not in the state"
        )
    )]
    NoConstants {
        /// `--rows` or `--label` ([`super::Layout`]'s field).
        option: &'static str,
        ty: String,
        problem: String,
        /// ` of part K` when the problem has several parts, else empty.
        part: String,
    },
    /// A step of the schedule (0-based `index` in its `steps`) that is not a timed step.
    #[error("{name}: step {index}: {problem}")]
    #[diagnostic(
        code(aerie::temporal::bad_step),
        help(
            "a timed step has an `operator`, `start` and `duration` in seconds (duration from 0, both within ±1e15), an optional `end` = start + duration, `args` and `rows` as lists; a step with neither `start` nor `duration` is untimed and skipped"
        )
    )]
    BadStep {
        name: String,
        index: usize,
        problem: StepProblem,
    },
    /// A plan made a timed step whose times no schedule holds (a negative or infinite
    /// duration: under Multi-Timeline Preprocessing an operator's cost is its duration).
    #[error("{name}: plan {plan}, step {step} {text}: {problem}")]
    #[diagnostic(
        code(aerie::temporal::bad_time),
        help(
            "a timed step's duration (under `--mtp`, its operator's cost) must be a finite number of 0 or more, and its start a finite number: check the operator's cost or time expressions"
        )
    )]
    BadTime {
        /// The problem's file.
        name: String,
        /// The plan (1-based, as printed).
        plan: usize,
        /// The step's position in the plan (1-based, as printed).
        step: usize,
        /// The step, as in the plan.
        text: String,
        problem: StepProblem,
    },
}

/// What is wrong with a timed step's times, if anything: each must be finite, the duration 0
/// or more, and both within ±[`MAX_TIME`].
pub(crate) fn bad_times(
    operator: &str,
    start: f64,
    duration: f64,
    end: f64,
) -> Option<StepProblem> {
    let operator = || operator.to_string();
    if !(start.is_finite() && duration.is_finite() && end.is_finite()) {
        return Some(StepProblem::NotFinite {
            operator: operator(),
        });
    }
    if duration < 0.0 {
        return Some(StepProblem::NegativeDuration {
            operator: operator(),
            duration,
        });
    }
    if start.abs() > MAX_TIME || end.abs() > MAX_TIME {
        return Some(StepProblem::BeyondMaxTime {
            operator: operator(),
            start,
            end,
        });
    }
    None
}

/// What is wrong with one step of a schedule ([`ScheduleError::BadStep`]); `operator` is the
/// step's.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StepProblem {
    #[error("no `operator` name")]
    NoOperator,
    /// `field` is `start`, `duration` or `end`.
    #[error("`{operator}`'s `{field}` is not a number")]
    NotANumber {
        operator: String,
        field: &'static str,
    },
    #[error("`{operator}` needs both `start` and `duration`")]
    HalfTimed { operator: String },
    /// A time that overflowed (`start` + `duration` beyond `f64`).
    #[error("`{operator}` has a time that is not a finite number")]
    NotFinite { operator: String },
    #[error("`{operator}` has a negative duration ({duration})")]
    NegativeDuration { operator: String, duration: f64 },
    #[error("`{operator}` has a time beyond ±{MAX_TIME:e} s (start {start:e}, end {end:e})")]
    BeyondMaxTime {
        operator: String,
        start: f64,
        end: f64,
    },
    #[error(
        "`{operator}` has an end that is not start + duration ({start} + {duration} is not {end})"
    )]
    EndNotSum {
        operator: String,
        start: f64,
        duration: f64,
        end: f64,
    },
    #[error("`{operator}` has `args` that are not a list")]
    ArgsNotList { operator: String },
    #[error("`{operator}` has `rows` that are not names")]
    RowsNotNames { operator: String },
}

impl ScheduleError {
    /// The file `name`, whose text is `text`, is not a JSON document.
    pub(crate) fn not_json(name: &str, text: &str, e: &BadJson) -> ScheduleError {
        ScheduleError::NotJson(Box::new(e.input_error(
            "aerie::temporal::not_json",
            name,
            text,
        )))
    }
}

impl Schedule {
    /// Builds a schedule from steps in plan order; the makespan is the latest end.
    pub fn new(rows: Vec<String>, steps: Vec<TimedStep>) -> Schedule {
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
            let on: Vec<String> = rows.iter().filter(|r| args.contains(r)).cloned().collect();
            out.push(TimedStep {
                index,
                operator: operator.to_string(),
                label: args.iter().find(|a| labels.contains(*a)).cloned(),
                args,
                start: times.0,
                duration: times.1,
                end: times.0 + times.1,
                rows: on,
                group: None,
            });
        }
        Schedule::new(rows, out)
    }

    /// The first step of a schedule made from plan number `plan` (1-based) of the problem file
    /// `name` whose times no schedule holds (not finite, a negative duration, beyond
    /// ±[`MAX_TIME`]), as an error: a plan of `aerie plan --mtp`, or one printed as a
    /// schedule, is checked before it is written.
    pub fn check(&self, name: &str, plan: usize) -> Result<(), ScheduleError> {
        for s in &self.steps {
            if let Some(problem) = bad_times(&s.operator, s.start, s.duration, s.end) {
                let mut text = format!("({}", s.operator);
                for a in &s.args {
                    text.push(' ');
                    text.push_str(a);
                }
                return Err(ScheduleError::BadTime {
                    name: name.into(),
                    plan,
                    step: s.index + 1,
                    text: format!(
                        "{text} {} {})",
                        java_double(s.start),
                        java_double(s.duration)
                    ),
                    problem,
                });
            }
        }
        Ok(())
    }

    /// Reads a schedule from JSON (the schema in the module documentation): the whole output of
    /// `aerie plan --format json`, of which plan number `plan` (1-based) is taken, or one plan
    /// object. `name` names the file in errors. Times must be finite, within ±[`MAX_TIME`], and
    /// `end` = `start` + `duration`.
    pub fn from_json(name: &str, text: &str, plan: usize) -> Result<Schedule, ScheduleError> {
        let value: Value =
            crate::input::json(text).map_err(|e| ScheduleError::not_json(name, text, &e))?;
        let plans: Vec<&Value> = match value.get("plans") {
            Some(Value::Array(plans)) => plans.iter().collect(),
            _ => vec![&value],
        };
        let Some(chosen) = plan.checked_sub(1).and_then(|i| plans.get(i)) else {
            return Err(ScheduleError::NoSuchPlan {
                name: name.into(),
                count: plans.len(),
                wanted: plan,
            });
        };
        let Some(Value::Array(steps)) = chosen.get("steps") else {
            return Err(ScheduleError::NoSteps { name: name.into() });
        };
        let rows = match chosen.get("rows") {
            None => vec![],
            Some(r) => strings(r).ok_or_else(|| ScheduleError::BadRows { name: name.into() })?,
        };
        let mut out = Vec::new();
        for (index, step) in steps.iter().enumerate() {
            if let Some(s) =
                step_from_json(index, step).map_err(|problem| ScheduleError::BadStep {
                    name: name.into(),
                    index,
                    problem,
                })?
            {
                out.push(s);
            }
        }
        if out.is_empty() {
            return Err(ScheduleError::Untimed {
                name: name.into(),
                plan,
            });
        }
        Ok(Schedule::new(rows, out))
    }

    /// Adds the schedule's fields to a plan object of `aerie plan --format json` (whose
    /// `steps` are in plan order): `makespan` and `rows` on the plan, `start`, `duration`,
    /// `end`, `rows` and `label` on every timed step.
    pub fn annotate(&self, plan: &mut Value) {
        plan["makespan"] = json!(self.makespan);
        plan["rows"] = json!(self.rows);
        for s in &self.steps {
            if let Some(step) = plan["steps"].get_mut(s.index) {
                step["start"] = json!(s.start);
                step["duration"] = json!(s.duration);
                step["end"] = json!(s.end);
                step["rows"] = json!(s.rows);
                if let Some(l) = &s.label {
                    step["label"] = json!(l);
                }
                if let Some(g) = &s.group {
                    step["group"] = json!(g);
                }
            }
        }
    }

    /// The schedule as one plan object of the schema (untimed steps are not part of a
    /// schedule, so their places are not kept: `index` says where each step was).
    pub fn to_json(&self) -> String {
        let steps: Vec<Value> = self
            .steps
            .iter()
            .map(|s| {
                let mut args: Vec<Value> = s.args.iter().map(|a| json!(a)).collect();
                args.extend([json!(s.start), json!(s.duration)]);
                let mut v = json!({"index": s.index, "operator": s.operator, "args": args,
                    "start": s.start, "duration": s.duration, "end": s.end, "rows": s.rows});
                if let Some(l) = &s.label {
                    v["label"] = json!(l);
                }
                if let Some(g) = &s.group {
                    v["group"] = json!(g);
                }
                v
            })
            .collect();
        let v = json!({"makespan": self.makespan, "rows": self.rows, "steps": steps});
        serde_json::to_string_pretty(&v).expect("JSON values always serialise")
    }

    /// The PDDL 2.1 timed plan: one `START: (action args) [DURATION]` line per step, sorted by
    /// start (steps starting together keep plan order), times with three decimals.
    pub fn timed_plan(&self) -> String {
        let mut order: Vec<&TimedStep> = self.steps.iter().collect();
        order.sort_by(|a, b| a.start.total_cmp(&b.start));
        let mut out = String::new();
        for s in order {
            writeln!(out, "{:.3}: {} [{:.3}]", s.start, s.action(), s.duration).unwrap();
        }
        out
    }
}

fn strings(v: &Value) -> Option<Vec<String>> {
    v.as_array()?
        .iter()
        .map(|x| x.as_str().map(str::to_string))
        .collect()
}

/// An argument as text: symbols as they are, numbers as JSHOP2 prints them (`2.0`), lists as JSON.
fn arg_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => match n.as_f64() {
            Some(x) if x.fract() == 0.0 && x.abs() < 1e7 => format!("{x:.1}"),
            Some(x) => x.to_string(),
            None => n.to_string(),
        },
        other => other.to_string(),
    }
}

/// A timed step from its JSON object; `None` for an untimed step.
fn step_from_json(index: usize, v: &Value) -> Result<Option<TimedStep>, StepProblem> {
    let operator = v
        .get("operator")
        .and_then(Value::as_str)
        .ok_or(StepProblem::NoOperator)?;
    let op = || operator.to_string();
    let time = |field: &'static str| {
        v.get(field).map(|t| {
            t.as_f64().ok_or_else(|| StepProblem::NotANumber {
                operator: op(),
                field,
            })
        })
    };
    let (start, duration) = match (time("start"), time("duration")) {
        (None, None) => return Ok(None),
        (Some(s), Some(d)) => (s?, d?),
        _ => return Err(StepProblem::HalfTimed { operator: op() }),
    };
    let end = time("end").unwrap_or(Ok(start + duration))?;
    if let Some(problem) = bad_times(operator, start, duration, end) {
        return Err(problem);
    }
    if (start + duration - end).abs() > 1e-9 * end.abs().max(1.0) {
        return Err(StepProblem::EndNotSum {
            operator: op(),
            start,
            duration,
            end,
        });
    }
    let mut args: Vec<&Value> = match v.get("args") {
        None => vec![],
        Some(Value::Array(a)) => a.iter().collect(),
        Some(_) => return Err(StepProblem::ArgsNotList { operator: op() }),
    };
    if let [.., s, d] = args.as_slice()
        && s.as_f64() == Some(start)
        && d.as_f64() == Some(duration)
    {
        args.truncate(args.len() - 2);
    }
    let rows = match v.get("rows") {
        None => vec![],
        Some(r) => strings(r).ok_or_else(|| StepProblem::RowsNotNames { operator: op() })?,
    };
    Ok(Some(TimedStep {
        index: v
            .get("index")
            .and_then(Value::as_u64)
            .map_or(index, |i| i as usize),
        operator: op(),
        args: args.into_iter().map(arg_text).collect(),
        start,
        duration,
        end,
        rows,
        label: v.get("label").and_then(Value::as_str).map(str::to_string),
        group: v.get("group").and_then(Value::as_str).map(str::to_string),
    }))
}

/// A printed JSHOP2 number (`2.0`, `-1.5`, `1.0E-4`, and Java's `Infinity`, `-Infinity`,
/// `NaN`, which a symbol cannot be: JSHOP2 lower-cases symbols); constants never start with a
/// digit.
fn number(s: &str) -> Option<f64> {
    match s {
        "Infinity" => return Some(f64::INFINITY),
        "-Infinity" => return Some(f64::NEG_INFINITY),
        "NaN" => return Some(f64::NAN),
        _ => {}
    }
    let digits = s.strip_prefix(['-', '+']).unwrap_or(s);
    if digits.starts_with(|c: char| c.is_ascii_digit()) {
        s.parse().ok()
    } else {
        None
    }
}

/// `((start, duration), other arguments)` of a timed step (SHOP2's convention).
pub fn timed_args<'a, A: AsRef<str>>(
    operator: &str,
    args: &'a [A],
) -> Option<((f64, f64), &'a [A])> {
    if operator.starts_with("!!") || args.len() < 2 {
        return None;
    }
    let (rest, times) = args.split_at(args.len() - 2);
    Some((
        (number(times[0].as_ref())?, number(times[1].as_ref())?),
        rest,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step(index: usize, op: &str, args: &[&str], start: f64, duration: f64) -> TimedStep {
        TimedStep {
            index,
            operator: op.into(),
            args: args.iter().map(|s| s.to_string()).collect(),
            start,
            duration,
            end: start + duration,
            rows: vec![],
            label: None,
            group: None,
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
        // a plan as `aerie plan --format json` prints it, annotated
        let mut plan = json!({"cost": 2.0, "steps": [
            {"operator": "!!ra", "args": [[], []], "cost": 0.0},
            {"operator": "!load", "args": ["pk", "t1", "a", 0.0, 2.0], "cost": 0.0}]});
        let mut one = s.clone();
        one.steps[0].index = 1;
        one.annotate(&mut plan);
        assert_eq!(Schedule::from_json("x", &plan.to_string(), 1).unwrap(), one);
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
            "s.json: step 0: `!a` has an end that is not start + duration (1 + 2 is not 4)"
        );
        assert!(matches!(
            err,
            ScheduleError::BadStep {
                index: 0,
                problem: StepProblem::EndNotSum { .. },
                ..
            }
        ));
        let err = Schedule::from_json("s.json", "[1, 2]", 1).unwrap_err();
        assert!(err.to_string().starts_with("s.json: not a schedule"));
    }
}
