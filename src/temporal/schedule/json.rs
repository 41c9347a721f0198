//! The JSON form of a schedule (the schema in the module documentation of
//! [`crate::temporal::schedule`]): added to the plans of `aerie plan --format json`, written
//! alone, and read back.

use super::{Schedule, ScheduleError, StepProblem, TimedStep, bad_times};
use serde_json::{Value, json};

impl Schedule {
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

    /// Reads a schedule from JSON (the schema in the module documentation): the whole output of
    /// `aerie plan --format json`, of which plan number `plan` (1-based) is taken, or one plan
    /// object. `name` names the file in errors. Times must be finite, within ±[`MAX_TIME`](super::MAX_TIME), and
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
