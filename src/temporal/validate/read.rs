//! Reading plan files in every format Aerie writes: `aerie plan`'s text (`--format text`, the
//! default), `--format jshop2` (JSHOP2's own `Plan.toString()`; also plain step lines),
//! `--format json`, and `--format timed` (the PDDL 2.1 timed plan). The format is recognised
//! from the file's first line ([`read_any`]); each format has its own reader, which refuses any
//! line that format does not have.

use super::lines::{numbered, read_jshop2, read_text, text_header};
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
    /// `aerie plan`'s readable text: `plan 1 of 1: cost C, K steps`, numbered steps, and the
    /// decomposition with `--tree`.
    Text,
    Jshop2,
    Json,
    /// Timed steps only, sorted by start: the plan order and the untimed steps are not in it.
    Timed,
}

/// One plan of a plan file: its steps, the cost it claims and the problem part it solves
/// (1-based), when the file says.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanText {
    pub cost: Option<ClaimedCost>,
    pub steps: Vec<PlanLine>,
    pub part: Option<usize>,
}

/// The cost a plan file claims for a plan (`Plan cost: C`, a text header's `cost C`, JSON's
/// `"cost": C`): its value, the number as the file writes it, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimedCost {
    pub value: f64,
    /// The number as written (`43.0`, `43`, `4.3e1`; in JSON as serde_json writes it back).
    pub written: String,
    /// The claim as the file writes it: the line (`Plan cost: 43.0`, `plan 1: cost 43.0, 2
    /// steps`), or JSON's `"cost":43.0` (as `aerie plan` writes it).
    pub said: String,
    /// 1-based (JSON: 1).
    pub line: usize,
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
    /// The first line that is not blank or a `;` comment starts no format [`read_any`] reads.
    #[error(
        "line {line} starts none of the plan files read: text, jshop2, json or timed (the formats of `aerie plan`)"
    )]
    UnknownFormat {
        line: usize,
        span: std::ops::Range<usize>,
    },
    /// A line of a text plan ([`Format::Text`]) that it cannot have.
    #[error("line {line}: {problem}")]
    NotText {
        line: usize,
        span: std::ops::Range<usize>,
        problem: TextProblem,
    },
    /// A line of a JSHOP2 plan file ([`Format::Jshop2`]) that is not one.
    #[error(
        "line {line}: expected a step `(!op args)`, `Plan cost: C` or the dashes that end a plan"
    )]
    NotJshop2 {
        line: usize,
        span: std::ops::Range<usize>,
    },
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

/// What is wrong with a line of a text plan ([`PlanFileError::NotText`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TextProblem {
    #[error(
        "expected a numbered step `N. (!op args)`, `decomposition:` (then the tree, indented) or the next plan's `plan N: cost C, K steps`"
    )]
    NotALine,
    /// A step numbered `number` where step `next` comes.
    #[error("step {number} where step {next} comes next")]
    StepNumber { next: usize, number: usize },
    /// A plan whose header (this line) announces `claimed` steps, followed by `listed`.
    #[error("the plan says it has {}, and lists {listed}", crate::output::count(*claimed, "step"))]
    StepCount { claimed: usize, listed: usize },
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
            PlanFileError::NotTimed { span, .. }
            | PlanFileError::UnknownFormat { span, .. }
            | PlanFileError::NotText { span, .. }
            | PlanFileError::NotJshop2 { span, .. } => Some(span.clone()),
            _ => None,
        }
    }
}

/// The plans of a file and its format, recognised from its first line that is not blank or a
/// `;` comment: `{` is JSON, `plan 1: cost C, K steps` text, `START: (action args) [DURATION]`
/// timed, `Plan cost: C`, a step `(!op args)` or JSHOP2's `[` jshop2. `Err` says why the file is
/// not a plan file (another first line: [`PlanFileError::UnknownFormat`], at it).
pub fn read_any(text: &str) -> Result<(Format, Vec<PlanText>), PlanFileError> {
    let first = numbered(text).find(|(_, _, l)| {
        let l = l.trim();
        !l.is_empty() && !l.starts_with(';')
    });
    let Some((line, at, raw)) = first else {
        return Ok((Format::Jshop2, Vec::new()));
    };
    let l = raw.trim();
    if l.starts_with('{') {
        read_json(text).map(|p| (Format::Json, p))
    } else if text_header(l).is_some() {
        read_text(text).map(|p| (Format::Text, p))
    } else if timed_line(l).is_some() {
        read_timed(text).map(|p| (Format::Timed, p))
    } else if l.starts_with(['(', '[']) || l.starts_with("Plan cost:") {
        read_jshop2(text).map(|p| (Format::Jshop2, p))
    } else {
        Err(PlanFileError::UnknownFormat {
            line,
            span: at..at + raw.len(),
        })
    }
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

/// The plans of `aerie plan --format timed`: `; plan N` lines separate them (`; plan N (part
/// P)` names the part of a problem of several, as the text does).
fn read_timed(text: &str) -> Result<Vec<PlanText>, PlanFileError> {
    let mut plans: Vec<PlanText> = Vec::new();
    let mut cur = PlanText::default();
    for (line_no, at, raw) in numbered(text) {
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if line.starts_with(';') {
            if let Some(header) = line.trim_start_matches(';').trim().strip_prefix("plan") {
                if !cur.steps.is_empty() {
                    plans.push(std::mem::take(&mut cur));
                }
                // a comment: a part that does not read is no part
                cur.part = header
                    .split_once("(part ")
                    .and_then(|(_, p)| p.strip_suffix(')')?.parse().ok())
                    .filter(|&p| p >= 1);
            }
            continue;
        }
        let Some((start, action, duration)) = timed_line(line) else {
            return Err(PlanFileError::NotTimed {
                line: line_no,
                span: at..at + raw.len(),
            });
        };
        cur.steps.push(PlanLine {
            line: line_no,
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
            cost: p.get("cost").and_then(|c| {
                Some(ClaimedCost {
                    value: c.as_f64()?,
                    written: c.to_string(),
                    said: format!("\"cost\":{c}"),
                    line: 1,
                })
            }),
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
            PlanFileError::UnknownFormat { .. } => (
                "aerie::validate::unknown_format",
                Some(
                    "a plan file starts with `plan 1: cost C, K steps` (`aerie plan`'s text), `Plan cost: C` or a step `(!op args)` (jshop2, or one step per line), `{` (json) or `START: (action args) [DURATION]` (timed); blank lines and `;` comments before it are skipped",
                ),
            ),
            PlanFileError::NotText { .. } => (
                "aerie::validate::not_text",
                Some(
                    "a file whose first line is `plan N: cost C, K steps` is the text of `aerie plan`: each plan is that header, its K steps numbered from 1 (`   1. (!op args)`) and, with --tree, `decomposition:` and the tree indented under it",
                ),
            ),
            PlanFileError::NotJshop2 { .. } => (
                "aerie::validate::not_jshop2",
                Some(
                    "a file whose first line is `Plan cost: C` or a step is JSHOP2's plan output (`aerie plan --format jshop2`) or one step `(!op args)` per line; `;` starts a comment",
                ),
            ),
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
