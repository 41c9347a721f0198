//! Why a JSON file is not a schedule, or a timed step's times are no times.

use super::MAX_TIME;
use crate::error::InputError;
use crate::input::BadJson;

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
    #[error(
        "{name}: the file holds {}; plan number {wanted} does not exist",
        crate::output::count(*count, "plan")
    )]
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
        /// `--rows` or `--label` ([`crate::temporal::Layout`]'s field).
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
