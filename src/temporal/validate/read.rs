//! Reading plan files in every format Aerie writes: `aerie plan --format jshop2` (JSHOP2's own
//! `Plan.toString()`; also plain step lines), `--format json`, and `--format timed` (the PDDL 2.1
//! timed plan). The format is recognised from the text.

use crate::htn::java_double;
use serde_json::Value;

/// One step line of a plan file.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanLine {
    /// 1-based line number in the plan file (JSON: the line of the plan's `steps`).
    pub line: usize,
    /// The step as JSHOP2 text, `(!op args...)`; in a timed plan, without its times.
    pub text: String,
    /// A timed plan's start and duration.
    pub times: Option<(f64, f64)>,
}

/// The format of a plan file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Jshop2,
    Json,
    /// Timed steps only, sorted by start: the plan order and the untimed steps are not in it.
    Timed,
}

/// One plan of a plan file: its steps, the cost it claims (`Plan cost: C`, with its line) and,
/// in JSON, the problem part it solves (1-based).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanText {
    pub cost: Option<(f64, usize)>,
    pub steps: Vec<PlanLine>,
    pub part: Option<usize>,
}

/// The plans of a file and its format; `Err` says why the file is not a plan file.
pub fn read_any(text: &str) -> Result<(Format, Vec<PlanText>), String> {
    let start = text.trim_start();
    if start.starts_with('{') {
        return read_json(text).map(|p| (Format::Json, p));
    }
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with(';'));
    if first.is_some_and(|l| timed_line(l).is_some()) {
        return read_timed(text).map(|p| (Format::Timed, p));
    }
    Ok((Format::Jshop2, read_plans(text)))
}

/// The plans of JSHOP2's output (`Plan cost: ...`, one `(!op args)` per line, twenty dashes;
/// plans one after the other, possibly inside `[...]`) or of a file of step lines.
pub fn read_plans(text: &str) -> Vec<PlanText> {
    let mut plans = Vec::new();
    let mut cur: Option<PlanText> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim_start_matches(['[', ',', ' ', '\t']).trim_end();
        let line = line.strip_suffix(']').unwrap_or(line);
        if let Some(c) = line.strip_prefix("Plan cost:") {
            let cost = c.trim().parse().ok().map(|c| (c, i + 1));
            plans.extend(cur.replace(PlanText {
                cost,
                ..PlanText::default()
            }));
        } else if line.starts_with("----") {
            plans.extend(cur.take());
        } else if line.starts_with('(') {
            cur.get_or_insert_with(PlanText::default)
                .steps
                .push(PlanLine {
                    line: i + 1,
                    text: line.to_string(),
                    times: None,
                });
        }
    }
    plans.extend(cur);
    plans
}

/// `START: (action args) [DURATION]`: the start, the action's text and the duration.
fn timed_line(line: &str) -> Option<(f64, &str, f64)> {
    let (start, rest) = line.split_once(':')?;
    let start: f64 = start.trim().parse().ok()?;
    let rest = rest.trim();
    let open = rest.rfind('[')?;
    let action = rest[..open].trim();
    let duration: f64 = rest[open + 1..]
        .trim()
        .strip_suffix(']')?
        .trim()
        .parse()
        .ok()?;
    (action.starts_with('(') && action.ends_with(')')).then_some((start, action, duration))
}

/// The plans of `aerie plan --format timed`: `; plan N` lines separate them.
fn read_timed(text: &str) -> Result<Vec<PlanText>, String> {
    let mut plans: Vec<PlanText> = Vec::new();
    let mut cur = PlanText::default();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if line.starts_with(';') {
            if line.trim_start_matches(';').trim().starts_with("plan") && !cur.steps.is_empty() {
                plans.push(std::mem::take(&mut cur));
            }
            continue;
        }
        let Some((start, action, duration)) = timed_line(line) else {
            return Err(format!(
                "line {}: expected `START: (action args) [DURATION]`",
                i + 1
            ));
        };
        cur.steps.push(PlanLine {
            line: i + 1,
            text: format!("(!{}", &action[1..]),
            times: Some((start, duration)),
        });
    }
    if !cur.steps.is_empty() || plans.is_empty() {
        plans.push(cur);
    }
    Ok(plans)
}

/// A JSON argument as JSHOP2 text (the inverse of [`crate::htn::term_json`]).
fn term_text(v: &Value) -> Result<String, String> {
    Ok(match v {
        Value::Number(n) => java_double(n.as_f64().ok_or("a number out of range")?),
        Value::String(s) => s.clone(),
        Value::Array(items) if items.is_empty() => "nil".into(),
        Value::Array(items) => {
            let items: Result<Vec<String>, String> = items.iter().map(term_text).collect();
            format!("({})", items?.join(" "))
        }
        Value::Object(o) => {
            let (Some(Value::Array(items)), Some(tail)) = (o.get("list"), o.get("tail")) else {
                return Err("an object argument must be `{\"list\": [...], \"tail\": t}`".into());
            };
            let items: Result<Vec<String>, String> = items.iter().map(term_text).collect();
            format!("({} . {})", items?.join(" "), term_text(tail)?)
        }
        Value::Bool(_) | Value::Null => return Err(format!("`{v}` is not a JSHOP2 term")),
    })
}

/// The plans of `aerie plan --format json` (or one plan object).
fn read_json(text: &str) -> Result<Vec<PlanText>, String> {
    let value: Value = crate::input::json(text).map_err(|e| e.to_string())?;
    let plans: Vec<&Value> = match value.get("plans") {
        Some(Value::Array(plans)) => plans.iter().collect(),
        Some(_) => return Err("`plans` is not a list".into()),
        None => vec![&value],
    };
    let mut out = Vec::new();
    for (i, p) in plans.iter().enumerate() {
        let at = |what: &str| format!("plan {}: {what}", i + 1);
        let Some(Value::Array(steps)) = p.get("steps") else {
            return Err(at("no `steps` list"));
        };
        let part = match p.get("part") {
            None => None,
            Some(v) => match v.as_u64() {
                Some(n) if n >= 1 => Some(usize::try_from(n).unwrap_or(usize::MAX)),
                _ => return Err(at("`part` is not a part number (1-based)")),
            },
        };
        let mut plan = PlanText {
            cost: p.get("cost").and_then(Value::as_f64).map(|c| (c, 1)),
            part,
            ..PlanText::default()
        };
        for (k, s) in steps.iter().enumerate() {
            let step_at = |what: &str| at(&format!("step {}: {what}", k + 1));
            let Some(op) = s.get("operator").and_then(Value::as_str) else {
                return Err(step_at("no `operator`"));
            };
            let args = match s.get("args") {
                Some(Value::Array(a)) => a,
                None => &Vec::new(),
                Some(_) => return Err(step_at("`args` is not a list")),
            };
            let mut t = format!("({op}");
            for a in args {
                t.push(' ');
                t.push_str(&term_text(a).map_err(|e| step_at(&e))?);
            }
            t.push(')');
            plan.steps.push(PlanLine {
                line: 1,
                text: t,
                times: None,
            });
        }
        out.push(plan);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plan_files_are_read_in_every_format() {
        let raw = "Plan cost: 2.0\n\n(!a x)\n(!b VAR0)\n--------------------\nPlan cost: 1.0\n\n(!c)\n--------------------\n";
        let (f, plans) = read_any(raw).unwrap();
        assert_eq!((f, plans.len()), (Format::Jshop2, 2));
        assert_eq!(
            plans[0].steps[1],
            PlanLine {
                line: 4,
                text: "(!b VAR0)".into(),
                times: None,
            }
        );
        assert_eq!(plans[1].cost, Some((1.0, 6)));
        assert_eq!(
            read_plans("[Plan cost: 1.0\n\n(!c)\n--------------------\n]").len(),
            1
        );
        assert_eq!(read_plans("(!a)\n(!b)\n")[0].steps.len(), 2);
        assert!(
            read_plans("Plan cost: 0.0\n\n--------------------\n")[0]
                .steps
                .is_empty()
        );
        let (f, timed) = read_any("; plan 1\n0.000: (load p1 t1 a) [2.000]\n2.000: (drive t1 a b) [10.000]\n; plan 2\n0.000: (wait) [1.500]\n").unwrap();
        assert_eq!((f, timed.len()), (Format::Timed, 2));
        assert_eq!(timed[0].steps[1].text, "(!drive t1 a b)");
        assert_eq!(timed[0].steps[1].times, Some((2.0, 10.0)));
        assert_eq!(timed[1].steps[0].line, 5);
        let (f, json) = read_any(r#"{"plans": [{"part": 2, "cost": 3.0, "steps": [{"operator": "!a", "args": ["x", 2.0, [], ["p", 1.5], {"list": ["u"], "tail": "v"}]}]}]}"#).unwrap();
        assert_eq!(
            (f, json[0].part, json[0].cost),
            (Format::Json, Some(2), Some((3.0, 1)))
        );
        assert_eq!(json[0].steps[0].text, "(!a x 2.0 nil (p 1.5) (u . v))");
        assert!(read_any(r#"{"plans": [{"steps": [{"args": []}]}]}"#).is_err());
        assert!(read_any(r#"{"plans": [{"part": 0, "steps": []}]}"#).is_err());
        assert!(read_any("0.000: (a) [1.0]\n1.0 (b)\n").is_err());
    }
}
