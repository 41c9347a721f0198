//! The line-based plan files: `aerie plan`'s text (`--format text`, its default) and JSHOP2's
//! `Plan.toString()` (`--format jshop2`, or a file of step lines). Each reader accepts only the
//! lines its format has, so a corrupted file is refused at its line.

use super::read::{ClaimedCost, PlanFileError, PlanLine, PlanText, TextProblem};

/// Each line of `text` with its number (1-based) and the byte offset where it starts, lines
/// as [`str::lines`] counts them (a CR before the LF is not part of the line).
pub(super) fn numbered(text: &str) -> impl Iterator<Item = (usize, usize, &str)> {
    let mut offset = 0;
    text.lines().enumerate().map(move |(i, raw)| {
        let at = offset;
        offset += raw.len() + 1;
        if text[at + raw.len()..].starts_with("\r\n") {
            offset += 1;
        }
        (i + 1, at, raw)
    })
}

/// A text plan's header: what it says.
pub(super) struct Header<'a> {
    cost: f64,
    /// The cost as written.
    written: &'a str,
    steps: usize,
    /// The problem's part (1-based), for a problem of several.
    part: Option<usize>,
}

/// A text plan's header, `plan NUMBER[ of TOTAL][ (part P)]: cost C, K step[s]`.
pub(super) fn text_header(line: &str) -> Option<Header<'_>> {
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let (number, rest) = line.strip_prefix("plan ")?.split_once(": cost ")?;
    let (number, part) = match number.split_once(" (part ") {
        Some((n, p)) => {
            let p = p.strip_suffix(')').filter(|p| digits(p))?;
            (n, Some(p.parse().ok().filter(|&p| p >= 1)?))
        }
        None => (number, None),
    };
    let numbered = match number.split_once(" of ") {
        Some((n, total)) => digits(n) && digits(total),
        None => digits(number),
    };
    let (cost, steps) = rest.trim_end().rsplit_once(", ")?;
    let steps = steps
        .strip_suffix(" steps")
        .or_else(|| steps.strip_suffix(" step"))?;
    if !numbered || !digits(steps) {
        return None;
    }
    Some(Header {
        cost: cost.parse().ok()?,
        written: cost,
        steps: steps.parse().ok()?,
        part,
    })
}

/// A text plan's step line, `  N. (!op args)`: its number and the step.
fn text_step(raw: &str) -> Option<(usize, &str)> {
    if !raw.starts_with(' ') {
        return None;
    }
    let (number, step) = raw.trim_start().split_once(". ")?;
    let step = step.trim_end();
    let number = number.parse().ok()?;
    (step.starts_with('(') && step.ends_with(')')).then_some((number, step))
}

/// The plans of `aerie plan --format text`: per plan its header (`plan 2: cost 4.0, 3 steps`;
/// `plan 2 (part 2): ...` names the part of a problem of several, as JSON's `part`),
/// its numbered steps and, with `--tree`, `decomposition:` and the tree indented under it (not
/// read: the validation finds its own). The header's cost is the cost the plan claims; its
/// steps must be numbered 1, 2, ... and as many as it says.
pub fn read_text(text: &str) -> Result<Vec<PlanText>, PlanFileError> {
    /// The plan being read, the line and span of its header and the steps it announces.
    struct Open {
        plan: PlanText,
        line: usize,
        span: std::ops::Range<usize>,
        claimed: usize,
        tree: bool,
    }
    fn close(open: Open, plans: &mut Vec<PlanText>) -> Result<(), PlanFileError> {
        let listed = open.plan.steps.len();
        if listed != open.claimed {
            return Err(PlanFileError::NotText {
                line: open.line,
                span: open.span,
                problem: TextProblem::StepCount {
                    claimed: open.claimed,
                    listed,
                },
            });
        }
        plans.push(open.plan);
        Ok(())
    }
    let mut plans = Vec::new();
    let mut open: Option<Open> = None;
    for (line, at, raw) in numbered(text) {
        let span = at..at + raw.len();
        let not_text = |problem| PlanFileError::NotText {
            line,
            span: span.clone(),
            problem,
        };
        if raw.trim().is_empty() {
            continue;
        }
        if let Some(h) = text_header(raw) {
            if let Some(o) = open.take() {
                close(o, &mut plans)?;
            }
            open = Some(Open {
                plan: PlanText {
                    cost: Some(ClaimedCost {
                        value: h.cost,
                        written: h.written.to_string(),
                        said: raw.trim().to_string(),
                        line,
                    }),
                    part: h.part,
                    ..PlanText::default()
                },
                line,
                span: span.clone(),
                claimed: h.steps,
                tree: false,
            });
            continue;
        }
        let Some(o) = open.as_mut() else {
            return Err(not_text(TextProblem::NotALine));
        };
        if o.tree {
            // the decomposition's lines, indented under `decomposition:`
            if !raw.starts_with("  ") {
                return Err(not_text(TextProblem::NotALine));
            }
        } else if raw.trim_end() == "decomposition:" {
            o.tree = true;
        } else if let Some((number, step)) = text_step(raw) {
            let next = o.plan.steps.len() + 1;
            if number != next {
                return Err(not_text(TextProblem::StepNumber { next, number }));
            }
            o.plan.steps.push(PlanLine {
                line,
                text: step.to_string(),
                times: None,
            });
        } else {
            return Err(not_text(TextProblem::NotALine));
        }
    }
    if let Some(o) = open {
        close(o, &mut plans)?;
    }
    Ok(plans)
}

/// The plans of JSHOP2's output (`Plan cost: C`, one `(!op args)` per line, twenty dashes;
/// plans one after the other, possibly inside `[...]` and separated by commas) or of a file of
/// step lines (`;` starts a comment). Any other line is refused.
pub fn read_jshop2(text: &str) -> Result<Vec<PlanText>, PlanFileError> {
    let mut plans = Vec::new();
    let mut cur: Option<PlanText> = None;
    for (i, at, raw) in numbered(text) {
        let line = raw.trim_start_matches(['[', ',', ' ', '\t']).trim_end();
        let line = line.strip_suffix(']').unwrap_or(line).trim_end();
        if line.is_empty() || line.starts_with(';') {
            continue;
        }
        if let Some(written) = line.strip_prefix("Plan cost:").map(str::trim)
            && let Ok(value) = written.parse()
        {
            plans.extend(cur.replace(PlanText {
                cost: Some(ClaimedCost {
                    value,
                    written: written.to_string(),
                    said: line.to_string(),
                    line: i,
                }),
                ..PlanText::default()
            }));
        } else if line.starts_with("----") && line.bytes().all(|b| b == b'-') {
            plans.extend(cur.take());
        } else if line.starts_with('(') && line.ends_with(')') {
            cur.get_or_insert_with(PlanText::default)
                .steps
                .push(PlanLine {
                    line: i,
                    text: line.to_string(),
                    times: None,
                });
        } else {
            return Err(PlanFileError::NotJshop2 {
                line: i,
                span: at..at + raw.len(),
            });
        }
    }
    plans.extend(cur);
    Ok(plans)
}
