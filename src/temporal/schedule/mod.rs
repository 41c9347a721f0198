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

use crate::htn::java_double;
use std::collections::HashSet;
use std::fmt::Write as _;

mod error;
mod json;

pub(crate) use error::bad_times;
pub use error::{ScheduleError, StepProblem};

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
