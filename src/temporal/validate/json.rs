//! The verdicts of `aerie validate --format json` ([`Validation::json`]): one object, each
//! flaw as data (its kind, the step, the task and the precondition that fails, the timeline
//! and the times), with its text as `aerie validate` prints it beside.
//!
//! ```text
//! {"plan_file": NAME, "mode": "verify" | "replay", "recognised_mtp": BOOL, "plans": [VERDICT, ...]}
//! VERDICT  = {"plan": K, "verdict": "valid", "steps": N, "cost": C, "makespan": M | null,
//!             "times": "untimed" | "timelines" | "computed", "waiting": N, "tree": [LINE, ...] | null}
//!          | {"plan": K, "verdict": "invalid", "step": N, "line": L | null, "text": STEP | null,
//!             "ended": BOOL, "flaw": FLAW, "message": TEXT}
//!          | {"plan": K, "verdict": "undecided", "limit": "time" | "nodes" | "depth"
//!             | "interrupted" | "memory", "message": TEXT}
//! FLAW     = {"kind": "wrong_arity", "operator": NAME, "takes": [N, ...], "given": N, "timed": BOOL}
//!          | {"kind": "no_times"}
//!          | {"kind": "wrong_cost", "claimed": C, "found": C}
//!          | {"kind": "not_executable", "step": N, "tasks": [TASK, ...], "refused": [REFUSED, ...]}
//!          | {"kind": "refuted", "timed_steps": N | null, "disproof": DISPROOF}
//! DISPROOF = {"kind": "no_start"}
//!          | {"kind": "tasks_left", "steps": N, "first": ORIGIN, "then": [TASK_TEXT, ...], "more": BOOL}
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
//! Steps and plans are counted from 1; `line` is the step's line in the plan file; texts are
//! JSHOP2 text as the plan file and the domain write them. A number JSON cannot carry (an
//! infinite time) is `null`.

use super::{Mode, PlanFlaw, Refused, TimelineOf, Times, TimingFlaw, Validation, Verdict};
use super::{NumberedStep, Overlap};
use crate::htn::{
    Alternative, BlockedTask, DeadTask, Deviation, Disproof, Limit, Reject, TaskOrigin,
};
use serde_json::{Value, json};

impl Validation {
    /// The verdicts as JSON (the schema is this module's documentation); `plan_file` names the
    /// plan file, `mode` is how it was checked.
    pub fn json(&self, plan_file: &str, mode: Mode) -> Value {
        let plans: Vec<Value> = self
            .verdicts
            .iter()
            .enumerate()
            .map(|(i, v)| verdict(i + 1, v))
            .collect();
        json!({
            "plan_file": plan_file,
            "mode": match mode {
                Mode::Verify => "verify",
                Mode::Replay => "replay",
            },
            "recognised_mtp": self.recognised_mtp,
            "plans": plans,
        })
    }
}

fn verdict(plan: usize, v: &Verdict) -> Value {
    match v {
        Verdict::Valid(v) => json!({
            "plan": plan,
            "verdict": "valid",
            "steps": v.steps,
            "cost": v.cost,
            "makespan": v.makespan,
            "times": match v.times {
                Times::Untimed => "untimed",
                Times::Timelines => "timelines",
                Times::Computed => "computed",
            },
            "waiting": v.waiting,
            "tree": v.tree.as_ref().map(|t| t.lines().collect::<Vec<_>>()),
        }),
        Verdict::Invalid(e) => json!({
            "plan": plan,
            "verdict": "invalid",
            "step": e.step,
            "line": (e.line > 0).then_some(e.line),
            "text": (!e.text.is_empty()).then_some(&e.text),
            "ended": e.ended,
            "flaw": flaw(&e.reason),
            "message": e.reason.to_string(),
        }),
        Verdict::Undecided(l) => json!({
            "plan": plan,
            "verdict": "undecided",
            "limit": match l {
                Limit::Time => "time",
                Limit::Nodes => "nodes",
                Limit::Depth => "depth",
                Limit::Interrupted => "interrupted",
                Limit::Memory(_) => "memory",
            },
            "message": l.to_string(),
        }),
    }
}

fn flaw(f: &PlanFlaw) -> Value {
    match f {
        PlanFlaw::WrongArity {
            operator,
            takes,
            given,
            timed,
        } => json!({
            "kind": "wrong_arity",
            "operator": operator,
            "takes": takes,
            "given": given,
            "timed": timed,
        }),
        PlanFlaw::NoTimes => json!({"kind": "no_times"}),
        PlanFlaw::WrongCost { claimed, found } => json!({
            "kind": "wrong_cost",
            "claimed": claimed,
            "found": found,
        }),
        PlanFlaw::NotExecutable {
            step,
            tasks,
            refused,
        } => json!({
            "kind": "not_executable",
            "step": step,
            "tasks": tasks.iter().map(task).collect::<Vec<_>>(),
            "refused": refused.iter().map(refused_json).collect::<Vec<_>>(),
        }),
        PlanFlaw::Refuted {
            disproof: d,
            timed_steps,
        } => json!({
            "kind": "refuted",
            "timed_steps": timed_steps,
            "disproof": disproof(d),
        }),
    }
}

fn disproof(d: &Disproof) -> Value {
    match d {
        Disproof::NoStart => json!({"kind": "no_start"}),
        Disproof::TasksLeft {
            steps,
            first,
            then,
            more,
        } => json!({
            "kind": "tasks_left",
            "steps": steps,
            "first": origin(first),
            "then": then,
            "more": more,
        }),
        Disproof::PlanGoesOn { steps } => json!({"kind": "plan_goes_on", "steps": steps}),
        Disproof::TooLong { steps, needs, left } => json!({
            "kind": "too_long",
            "steps": steps,
            "needs": needs,
            "left": left,
        }),
        Disproof::DeadEnd {
            steps,
            tasks,
            first,
        } => json!({
            "kind": "dead_end",
            "steps": steps,
            "tasks": tasks.iter().map(dead_task).collect::<Vec<_>>(),
            "first": first.as_ref().map(origin),
        }),
    }
}

fn origin(o: &TaskOrigin) -> Value {
    let within: Vec<Value> = o
        .within
        .iter()
        .map(|(task, branch)| json!({"task": task, "branch": branch}))
        .collect();
    json!({"task": o.task, "within": within})
}

fn task(t: &BlockedTask) -> Value {
    let attempts: Vec<Value> = t
        .attempts
        .iter()
        .map(|a| {
            let (by, head, branch) = match &a.by {
                Alternative::Operator { head } => ("operator", head, None),
                Alternative::Branch { method, branch } => ("method", method, Some(branch)),
            };
            let bound: serde_json::Map<String, Value> = a
                .bound
                .iter()
                .map(|(var, value)| (var.clone(), Value::from(value.as_str())))
                .collect();
            json!({
                "by": by,
                "head": head,
                "branch": branch,
                "bound": bound,
                "fails_at": a.fails_at,
                "also_false": a.also_false,
            })
        })
        .collect();
    json!({"task": t.task, "primitive": t.primitive, "attempts": attempts})
}

fn dead_task(t: &DeadTask) -> Value {
    let mut v = task(&t.task);
    let deviations: Vec<Value> = t
        .deviations
        .iter()
        .map(|d| match d {
            Deviation::NotNext => json!({"kind": "not_next"}),
            Deviation::Gives { step, refused } => {
                json!({"kind": "gives", "step": step, "refused": refusal(refused)})
            }
        })
        .collect();
    v["deviations"] = Value::from(deviations);
    v
}

fn refused_json(r: &Refused) -> Value {
    json!({"instance": r.instance, "refused": refusal(&r.why)})
}

fn refusal(r: &Reject) -> Value {
    match r {
        Reject::Differs => json!({"kind": "differs"}),
        Reject::PlanEnded => json!({"kind": "plan_ended"}),
        Reject::Follower(why) => match r.follower::<TimingFlaw>() {
            Some(t) => json!({"kind": "timing", "timing": timing(t)}),
            None => json!({"kind": "other", "message": why.to_string()}),
        },
    }
}

fn timing(t: &TimingFlaw) -> Value {
    match t {
        TimingFlaw::BadTime(p) => json!({"kind": "bad_time", "message": p.to_string()}),
        TimingFlaw::DurationNotCost { cost, duration } => json!({
            "kind": "duration_not_cost",
            "cost": cost,
            "duration": duration,
        }),
        TimingFlaw::Overlaps { overlaps, earliest } => json!({
            "kind": "overlaps",
            "earliest": earliest,
            "overlaps": overlaps.iter().map(overlap).collect::<Vec<_>>(),
        }),
    }
}

fn overlap(o: &Overlap) -> Value {
    let chain: Vec<Value> = o
        .chain
        .iter()
        .map(|w| {
            json!({
                "step": numbered(&w.step),
                "waits_for": numbered(&w.waits_for),
                "timeline": timeline(&w.timeline),
                "until": w.until,
            })
        })
        .collect();
    json!({
        "timeline": timeline(&o.timeline),
        "access": match o.access {
            super::TimelineAccess::Reads => "reads",
            super::TimelineAccess::Writes => "writes",
        },
        "start": o.start,
        "other": numbered(&o.other),
        "until": o.until,
        "chain": chain,
        "more": o.more,
    })
}

fn timeline(t: &TimelineOf) -> Value {
    match t {
        TimelineOf::Predicate { predicate, key } => json!({"predicate": predicate, "key": key}),
        TimelineOf::Resource { constant } => json!({"resource": constant}),
    }
}

fn numbered(s: &NumberedStep) -> Value {
    json!({"step": s.number, "text": s.text})
}
