//! The verdicts of `aerie validate --format json` ([`Validation::json`]): one object, each
//! flaw as data (its kind, the step, the task and the precondition that fails, the timeline
//! and the times), with its text as `aerie validate` prints it beside.
//!
//! ```text
//! {"plan_file": NAME, "mode": "verify" | "replay", "recognised_mtp": BOOL, "plans": [VERDICT, ...]}
//! VERDICT  = {"plan": K, "part": P | null, "verdict": "valid", "steps": N, "cost": C, "makespan": M | null,
//!             "times": "untimed" | "timelines" | "computed", "waiting": N, "tree": [LINE, ...] | null}
//!          | {"plan": K, "part": P | null, "verdict": "invalid", "step": N, "line": L | null, "text": STEP | null,
//!             "ended": BOOL, "flaw": FLAW, "message": TEXT}
//!          | {"plan": K, "part": P | null, "verdict": "undecided", "limit": "time" | "nodes" | "depth"
//!             | "interrupted" | "memory", "message": TEXT}
//! FLAW     = {"kind": "wrong_arity", "operator": NAME, "takes": [N, ...], "given": N, "timed": BOOL}
//!          | {"kind": "no_times"}
//!          | {"kind": "wrong_cost", "claimed": C, "found": C}
//!          | {"kind": "not_executable", "step": N, "tasks": [TASK, ...], "refused": [REFUSED, ...]}
//!          | {"kind": "refuted", "timed_steps": N | null, "disproof": DISPROOF}
//! DISPROOF = {"kind": "tasks_left", "steps": N, "first": ORIGIN, "then": [TASK_TEXT, ...], "more": BOOL}
//!          | {"kind": "plan_goes_on", "steps": N}
//!          | {"kind": "too_long", "steps": N, "needs": N, "left": N}
//!          | {"kind": "dead_end", "steps": N, "tasks": [DEAD, ...], "first": ORIGIN | null}
//! TASK     = {"task": TASK_TEXT, "primitive": BOOL, "attempts": [{"by": "operator" | "method",
//!             "head": TEXT, "branch": LABEL | null, "bound": {VAR: VALUE, ...},
//!             "fails_at": CONJUNCT | null, "also_false": [CONJUNCT, ...]}, ...]}
//! DEAD     = TASK + {"deviations": [DEVIATION, ...]}
//! DEVIATION = {"kind": "not_next"}                  (it cannot be the plan's next step)
//!          | {"kind": "gives", "step": STEP, "refused": REFUSAL}   (an instance, refused)
//! REFUSED  = {"instance": STEP, "refused": REFUSAL}
//! REFUSAL  = {"kind": "differs" | "plan_ended"} | {"kind": "timing", "timing": TIMING}
//!          | {"kind": "other", "message": TEXT}
//! TIMING   = {"kind": "bad_time", "message": TEXT}
//!          | {"kind": "duration_not_cost", "cost": C, "duration": D}
//!          | {"kind": "overlaps", "earliest": T, "overlaps": [OVERLAP, ...]}
//! OVERLAP  = {"timeline": TIMELINE, "access": "reads" | "writes", "start": T, "other": NUMBERED,
//!             "until": T, "chain": [{"step": NUMBERED, "waits_for": NUMBERED,
//!             "timeline": TIMELINE, "until": T}, ...], "more": BOOL}
//! TIMELINE = {"predicate": NAME, "key": [CONSTANT, ...]} | {"resource": CONSTANT}
//! NUMBERED = {"step": N, "text": STEP}
//! ORIGIN   = {"task": TASK_TEXT, "within": [{"task": TASK_TEXT, "branch": LABEL}, ...]}
//! ```
//!
//! `valid` is what the mode checked: a decomposition of the problem's tasks (`verify`), or steps
//! each executable in turn (`replay`, which `aerie validate --replay` prints as `executable`).
//! Steps, plans and parts are counted from 1 (`part`: the problem's part the plan was checked
//! against, `null` for a problem of one part; a plan checked against each part, of a plan file
//! that names none, has a verdict per part unless one is valid, [`Validation`]); `line` is the
//! step's line in the plan file; texts are JSHOP2 text as the plan file and the domain write
//! them. A number JSON cannot carry (an
//! infinite time) is `null`. Keys come in the order shown (typed structs, not a map), and an
//! object has only the fields of its kind.

use super::{Mode, PlanFlaw, Refused, TimelineOf, Times, TimingFlaw, Validation, Verdict};
use super::{NumberedStep, Overlap, TimelineAccess};
use crate::htn::{
    Alternative, BlockedTask, DeadTask, Deviation, Disproof, Limit, Reject, TaskOrigin,
};
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

impl Validation {
    /// The verdicts as JSON, one line (the schema is this module's documentation); `plan_file`
    /// names the plan file, `mode` is how it was checked.
    pub fn json(&self, plan_file: &str, mode: Mode) -> String {
        let doc = Document {
            plan_file,
            mode: match mode {
                Mode::Verify => "verify",
                Mode::Replay => "replay",
            },
            recognised_mtp: self.recognised_mtp,
            plans: self
                .verdicts
                .iter()
                .map(|v| PlanJson {
                    plan: v.plan,
                    part: v.part,
                    verdict: verdict(&v.verdict),
                })
                .collect(),
        };
        serde_json::to_string(&doc).expect("the verdicts serialise: string keys, no maps of maps")
    }
}

#[derive(Serialize)]
struct Document<'a> {
    plan_file: &'a str,
    mode: &'static str,
    recognised_mtp: bool,
    plans: Vec<PlanJson<'a>>,
}

#[derive(Serialize)]
struct PlanJson<'a> {
    plan: usize,
    part: Option<usize>,
    #[serde(flatten)]
    verdict: VerdictJson<'a>,
}

#[derive(Serialize)]
#[serde(tag = "verdict", rename_all = "snake_case")]
enum VerdictJson<'a> {
    Valid {
        steps: usize,
        cost: f64,
        makespan: Option<f64>,
        times: &'static str,
        waiting: usize,
        tree: Option<Vec<&'a str>>,
    },
    Invalid {
        step: usize,
        line: Option<usize>,
        text: Option<&'a str>,
        ended: bool,
        flaw: FlawJson<'a>,
        message: String,
    },
    Undecided {
        limit: &'static str,
        message: String,
    },
}

fn verdict(v: &Verdict) -> VerdictJson<'_> {
    match v {
        Verdict::Valid(v) => VerdictJson::Valid {
            steps: v.steps,
            cost: v.cost,
            makespan: v.makespan,
            times: match v.times {
                Times::Untimed => "untimed",
                Times::Timelines => "timelines",
                Times::Computed => "computed",
            },
            waiting: v.waiting,
            tree: v.tree.as_ref().map(|t| t.lines().collect()),
        },
        Verdict::Invalid(e) => VerdictJson::Invalid {
            step: e.step,
            line: (e.line > 0).then_some(e.line),
            text: (!e.text.is_empty()).then_some(e.text.as_str()),
            ended: e.ended,
            flaw: flaw(&e.reason),
            message: e.reason.to_string(),
        },
        Verdict::Undecided(l) => VerdictJson::Undecided {
            limit: match l {
                Limit::Time => "time",
                Limit::Nodes => "nodes",
                Limit::Depth => "depth",
                Limit::Interrupted => "interrupted",
                Limit::Memory(_) => "memory",
            },
            message: l.to_string(),
        },
    }
}

#[derive(Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum FlawJson<'a> {
    WrongArity {
        operator: &'a str,
        takes: &'a [usize],
        given: usize,
        timed: bool,
    },
    NoTimes,
    WrongCost {
        claimed: f64,
        found: f64,
    },
    NotExecutable {
        step: usize,
        tasks: Vec<TaskJson<'a>>,
        refused: Vec<RefusedJson<'a>>,
    },
    Refuted {
        timed_steps: Option<usize>,
        disproof: DisproofJson<'a>,
    },
}

fn flaw(f: &PlanFlaw) -> FlawJson<'_> {
    match f {
        PlanFlaw::WrongArity {
            operator,
            takes,
            given,
            timed,
        } => FlawJson::WrongArity {
            operator,
            takes,
            given: *given,
            timed: *timed,
        },
        PlanFlaw::NoTimes => FlawJson::NoTimes,
        PlanFlaw::WrongCost { claimed, found, .. } => FlawJson::WrongCost {
            claimed: *claimed,
            found: *found,
        },
        PlanFlaw::NotExecutable {
            step,
            tasks,
            refused,
        } => FlawJson::NotExecutable {
            step: *step,
            tasks: tasks.iter().map(task).collect(),
            refused: refused.iter().map(refused_json).collect(),
        },
        PlanFlaw::Refuted {
            disproof: d,
            timed_steps,
        } => FlawJson::Refuted {
            timed_steps: *timed_steps,
            disproof: disproof(d),
        },
    }
}

#[derive(Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum DisproofJson<'a> {
    TasksLeft {
        steps: usize,
        first: OriginJson<'a>,
        then: &'a [String],
        more: bool,
    },
    PlanGoesOn {
        steps: usize,
    },
    TooLong {
        steps: usize,
        needs: usize,
        left: usize,
    },
    DeadEnd {
        steps: usize,
        tasks: Vec<DeadJson<'a>>,
        first: Option<OriginJson<'a>>,
    },
}

fn disproof(d: &Disproof) -> DisproofJson<'_> {
    match d {
        Disproof::TasksLeft {
            steps,
            first,
            then,
            more,
        } => DisproofJson::TasksLeft {
            steps: *steps,
            first: origin(first),
            then,
            more: *more,
        },
        Disproof::PlanGoesOn { steps } => DisproofJson::PlanGoesOn { steps: *steps },
        Disproof::TooLong { steps, needs, left } => DisproofJson::TooLong {
            steps: *steps,
            needs: *needs,
            left: *left,
        },
        Disproof::DeadEnd {
            steps,
            tasks,
            first,
        } => DisproofJson::DeadEnd {
            steps: *steps,
            tasks: tasks.iter().map(dead_task).collect(),
            first: first.as_ref().map(origin),
        },
    }
}

#[derive(Serialize)]
struct OriginJson<'a> {
    task: &'a str,
    within: Vec<Within<'a>>,
}

#[derive(Serialize)]
struct Within<'a> {
    task: &'a str,
    branch: &'a str,
}

fn origin(o: &TaskOrigin) -> OriginJson<'_> {
    OriginJson {
        task: &o.task,
        within: o
            .within
            .iter()
            .map(|(task, branch)| Within { task, branch })
            .collect(),
    }
}

#[derive(Serialize)]
struct TaskJson<'a> {
    task: &'a str,
    primitive: bool,
    attempts: Vec<AttemptJson<'a>>,
}

#[derive(Serialize)]
struct AttemptJson<'a> {
    by: &'static str,
    head: &'a str,
    branch: Option<&'a str>,
    bound: Bound<'a>,
    fails_at: Option<&'a str>,
    also_false: &'a [String],
}

/// A variable's bindings, `{VAR: VALUE, ...}`, in the order they were made.
struct Bound<'a>(&'a [(String, String)]);

impl Serialize for Bound<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (var, value) in self.0 {
            map.serialize_entry(var, value)?;
        }
        map.end()
    }
}

fn task(t: &BlockedTask) -> TaskJson<'_> {
    TaskJson {
        task: &t.task,
        primitive: t.primitive,
        attempts: t
            .attempts
            .iter()
            .map(|a| {
                let (by, head, branch) = match &a.by {
                    Alternative::Operator { head } => ("operator", head, None),
                    Alternative::Branch { method, branch } => {
                        ("method", method, Some(branch.as_str()))
                    }
                };
                AttemptJson {
                    by,
                    head,
                    branch,
                    bound: Bound(&a.bound),
                    fails_at: a.fails_at.as_deref(),
                    also_false: &a.also_false,
                }
            })
            .collect(),
    }
}

#[derive(Serialize)]
struct DeadJson<'a> {
    #[serde(flatten)]
    task: TaskJson<'a>,
    deviations: Vec<DeviationJson<'a>>,
}

#[derive(Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum DeviationJson<'a> {
    NotNext,
    Gives {
        step: &'a str,
        refused: RefusalJson<'a>,
    },
}

fn dead_task(t: &DeadTask) -> DeadJson<'_> {
    DeadJson {
        task: task(&t.task),
        deviations: t
            .deviations
            .iter()
            .map(|d| match d {
                Deviation::NotNext => DeviationJson::NotNext,
                Deviation::Gives { step, refused } => DeviationJson::Gives {
                    step,
                    refused: refusal(refused),
                },
            })
            .collect(),
    }
}

#[derive(Serialize)]
struct RefusedJson<'a> {
    instance: &'a str,
    refused: RefusalJson<'a>,
}

fn refused_json(r: &Refused) -> RefusedJson<'_> {
    RefusedJson {
        instance: &r.instance,
        refused: refusal(&r.why),
    }
}

#[derive(Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum RefusalJson<'a> {
    Differs,
    PlanEnded,
    Timing { timing: TimingJson<'a> },
    Other { message: String },
}

fn refusal(r: &Reject) -> RefusalJson<'_> {
    match r {
        Reject::Differs => RefusalJson::Differs,
        Reject::PlanEnded => RefusalJson::PlanEnded,
        Reject::Follower(why) => match r.follower::<TimingFlaw>() {
            Some(t) => RefusalJson::Timing { timing: timing(t) },
            None => RefusalJson::Other {
                message: why.to_string(),
            },
        },
    }
}

#[derive(Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum TimingJson<'a> {
    BadTime {
        message: String,
    },
    DurationNotCost {
        cost: f64,
        duration: f64,
    },
    Overlaps {
        earliest: f64,
        overlaps: Vec<OverlapJson<'a>>,
    },
}

fn timing(t: &TimingFlaw) -> TimingJson<'_> {
    match t {
        TimingFlaw::BadTime(p) => TimingJson::BadTime {
            message: p.to_string(),
        },
        TimingFlaw::DurationNotCost { cost, duration } => TimingJson::DurationNotCost {
            cost: *cost,
            duration: *duration,
        },
        TimingFlaw::Overlaps { overlaps, earliest } => TimingJson::Overlaps {
            earliest: *earliest,
            overlaps: overlaps.iter().map(overlap).collect(),
        },
    }
}

#[derive(Serialize)]
struct OverlapJson<'a> {
    timeline: TimelineJson<'a>,
    access: &'static str,
    start: f64,
    other: NumberedJson<'a>,
    until: f64,
    chain: Vec<WaitJson<'a>>,
    more: bool,
}

#[derive(Serialize)]
struct WaitJson<'a> {
    step: NumberedJson<'a>,
    waits_for: NumberedJson<'a>,
    timeline: TimelineJson<'a>,
    until: f64,
}

fn overlap(o: &Overlap) -> OverlapJson<'_> {
    OverlapJson {
        timeline: timeline(&o.timeline),
        access: match o.access {
            TimelineAccess::Reads => "reads",
            TimelineAccess::Writes => "writes",
        },
        start: o.start,
        other: numbered(&o.other),
        until: o.until,
        chain: o
            .chain
            .iter()
            .map(|w| WaitJson {
                step: numbered(&w.step),
                waits_for: numbered(&w.waits_for),
                timeline: timeline(&w.timeline),
                until: w.until,
            })
            .collect(),
        more: o.more,
    }
}

#[derive(Serialize)]
#[serde(untagged)]
enum TimelineJson<'a> {
    Predicate {
        predicate: &'a str,
        key: &'a [String],
    },
    Resource {
        resource: &'a str,
    },
}

fn timeline(t: &TimelineOf) -> TimelineJson<'_> {
    match t {
        TimelineOf::Predicate { predicate, key } => TimelineJson::Predicate { predicate, key },
        TimelineOf::Resource { constant } => TimelineJson::Resource { resource: constant },
    }
}

#[derive(Serialize)]
struct NumberedJson<'a> {
    step: usize,
    text: &'a str,
}

fn numbered(s: &NumberedStep) -> NumberedJson<'_> {
    NumberedJson {
        step: s.number,
        text: &s.text,
    }
}
