//! A plan's steps as ground tasks of the domain ([`plan_steps`]).

use super::PlanLine;
use crate::htn::{Domain, Problem, Sym, TaskTree, Term};
use crate::syntax::ast::{self, Span};
use crate::syntax::{Diagnostic, Diagnostics, Source, parse_problem};

/// A plan step read: its operator and arguments.
pub type GroundStep = (Sym, Box<[Term]>);

/// JSHOP2 prints an unbound operator argument as `VAR<n>`; read it back as a variable. Also
/// returns where, in `step`, each `VAR` that became `?var` was.
fn unprint_vars(step: &str) -> (String, Vec<usize>) {
    let mut out = String::with_capacity(step.len());
    let mut replaced = Vec::new();
    let mut rest = step;
    while let Some(i) = rest.find("VAR") {
        let boundary = i == 0 || rest[..i].ends_with([' ', '(']);
        let digits = rest[i + 3..]
            .chars()
            .take_while(char::is_ascii_digit)
            .count();
        let after = rest[i + 3 + digits..].chars().next();
        out.push_str(&rest[..i]);
        if boundary && digits > 0 && matches!(after, None | Some(' ' | ')')) {
            replaced.push(step.len() - rest.len() + i);
            out.push_str("?var");
        } else {
            out.push_str("VAR");
        }
        rest = &rest[i + 3..];
    }
    out.push_str(rest);
    (out, replaced)
}

/// The offset where each line of `text` starts, lines as [`str::lines`] counts them.
fn line_starts(text: &str) -> Vec<usize> {
    let mut starts = vec![0];
    starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
    starts
}

/// The plan's steps as ground tasks of `domain`, read with the syntax module from a problem
/// text made of them (every diagnostic is moved back onto the plan file, `plan`, so it shows the
/// user's line and column), and the problem lowered with them: its symbols name the plan's
/// constants too (the problem's own parts first, numbered as in `Problem::parse`, then a last
/// part holding the plan's steps).
pub fn plan_steps(
    plan: &Source,
    steps: &[PlanLine],
    problem: &ast::ProblemAst,
    domain: &Domain,
) -> Result<(Problem, Vec<GroundStep>), Diagnostics> {
    let mut text = format!("(defproblem validate {} nil (", problem.domain.name);
    let starts = line_starts(&plan.text);
    // (offset in `text`, offset in the plan file) where each piece of a step starts.
    let mut origins: Vec<(usize, usize)> = Vec::new();
    for s in steps {
        let line_start = starts.get(s.line - 1).copied().unwrap_or(plan.text.len());
        let raw = plan.text[line_start..].lines().next().unwrap_or("");
        let at = line_start + raw.find(s.text.as_str()).unwrap_or(0);
        text.push('\n');
        origins.push((text.len(), at));
        let (step, replaced) = unprint_vars(&s.text);
        for (i, r) in replaced.into_iter().enumerate() {
            // `VAR` became `?var`: what follows is one byte further in the text, after the
            // byte each earlier one added.
            origins.push((text.len() + r + i + 4, at + r + 3));
        }
        text.push_str(&step);
    }
    text.push_str("))");
    let header = text.find('\n').unwrap_or(text.len());
    let to_plan = |span: Span| {
        let one = |off: usize| match origins.iter().rev().find(|&&(t, _)| t <= off) {
            Some(&(t, p)) => p + (off - t),
            None => origins.first().map_or(0, |&(_, p)| p),
        };
        Span::new(one(span.start), one(span.end.max(span.start)))
    };
    let onto_plan = |mut d: Diagnostic| {
        for l in &mut d.labels {
            l.span = if l.span.start < header {
                Span::new(0, 0)
            } else {
                to_plan(l.span)
            };
        }
        d
    };
    let src = Source::new(plan.name.clone(), text);
    let parsed = parse_problem(&src).map_err(|d| {
        Diagnostics::new(plan.clone(), d.items.into_iter().map(onto_plan).collect())
    })?;
    let mut p = problem.clone();
    let mut steps = parsed.pairs[0].clone();
    steps.state.clear();
    p.pairs.push(steps);
    let mut lowered = Problem::lower(&p, domain).map_err(|e| {
        let d = e.diagnostic(Some(domain.names()), "this step");
        Diagnostics::new(plan.clone(), vec![onto_plan(d)])
    })?;
    let mut out = Vec::new();
    let last = lowered.parts.pop().expect("the plan's part");
    flat(&last.tasks, &mut out);
    Ok((lowered, out))
}

fn flat(t: &TaskTree, out: &mut Vec<GroundStep>) {
    match t {
        TaskTree::Task(p) => out.push((p.name, p.args.clone())),
        TaskTree::List { items, .. } => items.iter().for_each(|i| flat(i, out)),
    }
}
