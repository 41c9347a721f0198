//! Reading plan files in every format Aerie writes: `aerie plan --format jshop2` (JSHOP2's own
//! `Plan.toString()`; also plain step lines), `--format json`, and `--format timed` (the PDDL 2.1
//! timed plan). The format is recognised from the text.

use crate::htn::java_double;
use crate::input::BadJson;
use crate::syntax::ast::Span;
use crate::syntax::{Diagnostic, Diagnostics, Source};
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

/// Why a file is not a plan file, or not one that can be checked as asked: what is wrong and
/// where (`plan` and `step` are 1-based places in a JSON file's plans and their steps).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanFileError {
    /// The file holds no plan (no step line, no plan object).
    #[error("no plan in the file")]
    NoPlan,
    /// A timed plan file ([`Format::Timed`]) asked to be replayed ([`super::Mode::Replay`]).
    #[error(
        "a timed plan file has neither the plan order nor the untimed steps, so it cannot be replayed; verify it (without --replay)"
    )]
    CannotReplay,
    /// A plan of part `part` (1-based: `--part` or the plan's own `part`) of a problem of
    /// `parts` parts.
    #[error("the problem has {}; part {part} does not exist", crate::output::count(*parts, "part"))]
    NoPart { part: usize, parts: usize },
    /// It starts as JSON (`{`) and is not.
    #[error(transparent)]
    NotJson(BadJson),
    #[error("`plans` is not a list")]
    PlansNotList,
    #[error("plan {plan}: no `steps` list")]
    NoSteps { plan: usize },
    #[error("plan {plan}: `part` is not a part number (1-based)")]
    BadPart { plan: usize },
    #[error("plan {plan}: step {step}: no `operator`")]
    NoOperator { plan: usize, step: usize },
    #[error("plan {plan}: step {step}: `args` is not a list")]
    ArgsNotList { plan: usize, step: usize },
    /// Argument `arg` (1-based) of a step is not a JSHOP2 term.
    #[error("plan {plan}: step {step}: argument {arg}: {problem}")]
    BadArgument {
        plan: usize,
        step: usize,
        arg: usize,
        problem: ArgumentProblem,
    },
    /// A line of a timed plan (its first step line decided the format) that is not a timed
    /// step; `line` is 1-based, `span` its bytes in the file.
    #[error("line {line}: expected `START: (action args) [DURATION]`")]
    NotTimed {
        line: usize,
        span: std::ops::Range<usize>,
    },
}

/// Why a JSON argument is not a JSHOP2 term ([`PlanFileError::BadArgument`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ArgumentProblem {
    /// A number beyond `f64` (serde_json keeps such a literal only as text).
    #[error("a number out of range")]
    OutOfRange,
    #[error("an object argument must be `{{\"list\": [...], \"tail\": t}}`")]
    NotADottedList,
    /// `true`, `false` or `null`.
    #[error("`{0}` is not a JSHOP2 term")]
    NotATerm(&'static str),
}

impl PlanFileError {
    /// The bytes of the file the error is at, when it has a place there (JSON's own errors and
    /// a timed plan's lines; a JSON plan's fields have none: serde_json keeps no positions).
    pub fn span(&self) -> Option<std::ops::Range<usize>> {
        match self {
            PlanFileError::NotJson(e) => Some(e.offset()..e.offset() + 1),
            PlanFileError::NotTimed { span, .. } => Some(span.clone()),
            _ => None,
        }
    }
}

/// The plans of a file and its format; `Err` says why the file is not a plan file.
pub fn read_any(text: &str) -> Result<(Format, Vec<PlanText>), PlanFileError> {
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
fn read_timed(text: &str) -> Result<Vec<PlanText>, PlanFileError> {
    let mut plans: Vec<PlanText> = Vec::new();
    let mut cur = PlanText::default();
    let mut offset = 0;
    for (i, raw) in text.lines().enumerate() {
        let at = offset;
        offset += raw.len() + 1;
        // `lines` drops a CR before the LF: the next line starts one byte later.
        if text[at + raw.len()..].starts_with("\r\n") {
            offset += 1;
        }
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
            return Err(PlanFileError::NotTimed {
                line: i + 1,
                span: at..at + raw.len(),
            });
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
fn term_text(v: &Value) -> Result<String, ArgumentProblem> {
    Ok(match v {
        Value::Number(n) => java_double(n.as_f64().ok_or(ArgumentProblem::OutOfRange)?),
        Value::String(s) => s.clone(),
        Value::Array(items) if items.is_empty() => "nil".into(),
        Value::Array(items) => {
            let items: Result<Vec<String>, _> = items.iter().map(term_text).collect();
            format!("({})", items?.join(" "))
        }
        Value::Object(o) => {
            let (Some(Value::Array(items)), Some(tail)) = (o.get("list"), o.get("tail")) else {
                return Err(ArgumentProblem::NotADottedList);
            };
            let items: Result<Vec<String>, _> = items.iter().map(term_text).collect();
            format!("({} . {})", items?.join(" "), term_text(tail)?)
        }
        Value::Bool(true) => return Err(ArgumentProblem::NotATerm("true")),
        Value::Bool(false) => return Err(ArgumentProblem::NotATerm("false")),
        Value::Null => return Err(ArgumentProblem::NotATerm("null")),
    })
}

/// The plans of `aerie plan --format json` (or one plan object).
fn read_json(text: &str) -> Result<Vec<PlanText>, PlanFileError> {
    let value: Value = crate::input::json(text).map_err(PlanFileError::NotJson)?;
    let plans: Vec<&Value> = match value.get("plans") {
        Some(Value::Array(plans)) => plans.iter().collect(),
        Some(_) => return Err(PlanFileError::PlansNotList),
        None => vec![&value],
    };
    let mut out = Vec::new();
    for (i, p) in plans.iter().enumerate() {
        let plan = i + 1;
        let Some(Value::Array(steps)) = p.get("steps") else {
            return Err(PlanFileError::NoSteps { plan });
        };
        let part = match p.get("part") {
            None => None,
            Some(v) => match v.as_u64() {
                Some(n) if n >= 1 => Some(usize::try_from(n).unwrap_or(usize::MAX)),
                _ => return Err(PlanFileError::BadPart { plan }),
            },
        };
        let mut read = PlanText {
            cost: p.get("cost").and_then(Value::as_f64).map(|c| (c, 1)),
            part,
            ..PlanText::default()
        };
        for (k, s) in steps.iter().enumerate() {
            let step = k + 1;
            let Some(op) = s.get("operator").and_then(Value::as_str) else {
                return Err(PlanFileError::NoOperator { plan, step });
            };
            let args = match s.get("args") {
                Some(Value::Array(a)) => a,
                None => &Vec::new(),
                Some(_) => return Err(PlanFileError::ArgsNotList { plan, step }),
            };
            let mut t = format!("({op}");
            for (a, arg) in args.iter().enumerate() {
                let term = term_text(arg).map_err(|problem| PlanFileError::BadArgument {
                    plan,
                    step,
                    arg: a + 1,
                    problem,
                })?;
                t.push(' ');
                t.push_str(&term);
            }
            t.push(')');
            read.steps.push(PlanLine {
                line: 1,
                text: t,
                times: None,
            });
        }
        out.push(read);
    }
    Ok(out)
}

impl PlanFileError {
    /// Why `file` is not a plan file, at its place in the file when it has one.
    pub(super) fn diagnostics(&self, file: &Source) -> Diagnostics {
        let e = self;
        let (code, help) = match e {
            PlanFileError::NoPlan => ("aerie::validate::no_plan", None),
            PlanFileError::CannotReplay => ("aerie::validate::cannot_replay", None),
            PlanFileError::NoPart { .. } => ("aerie::validate::no_part", None),
            PlanFileError::NotJson(_) => (
                "aerie::validate::not_json",
                Some("a plan file that starts with `{` is the JSON of `aerie plan --format json`"),
            ),
            PlanFileError::PlansNotList => (
                "aerie::validate::bad_plan",
                Some("`plans` lists plan objects: `{\"plans\": [{\"steps\": [...]}]}`"),
            ),
            PlanFileError::NoSteps { .. } => (
                "aerie::validate::no_steps",
                Some(
                    "a plan object lists its steps: `{\"steps\": [{\"operator\": \"!op\", \"args\": [...]}]}`",
                ),
            ),
            PlanFileError::BadPart { .. } => (
                "aerie::validate::bad_part",
                Some(
                    "`part` is the problem part the plan solves, from 1 (or leave it out: --part)",
                ),
            ),
            PlanFileError::NoOperator { .. } => (
                "aerie::validate::no_operator",
                Some("each step names its primitive task: `\"operator\": \"!op\"`"),
            ),
            PlanFileError::ArgsNotList { .. } => (
                "aerie::validate::bad_args",
                Some("a step's `args` is a list of its arguments: `\"args\": [\"t1\", 2.0]`"),
            ),
            PlanFileError::BadArgument { .. } => (
                "aerie::validate::bad_argument",
                Some(
                    "an argument is a JSHOP2 term as `aerie plan --format json` writes it: a number, a symbol as a string, a list as an array, a dotted list as `{\"list\": [...], \"tail\": t}`",
                ),
            ),
            PlanFileError::NotTimed { .. } => (
                "aerie::validate::not_timed",
                Some(
                    "a file whose first step line is timed is a timed plan (`aerie plan --format timed`): every step line is `START: (action args) [DURATION]`, `;` starts a comment",
                ),
            ),
        };
        let mut d = Diagnostic::error(code, format!("{}: {e}", file.name));
        if let Some(help) = help {
            d = d.with_help(help);
        }
        if let Some(at) = e.span() {
            let len = file.text.len();
            let start = at.start.min(len);
            d = d.with_label(Span::new(start, at.end.clamp(start, len)), "here");
        }
        Diagnostics::new(file.clone(), vec![d])
    }
}
