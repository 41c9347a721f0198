//! Plan validation (`aerie validate DOMAIN PROBLEM PLAN`): replays a plan from the initial state
//! with the operators' semantics, independently of the search, and reports the first step that
//! no operator instance can execute. For timed plans (SHOP2's convention) it also checks the
//! timelines (grammar/mtp.md): a step that writes a timeline must start after every earlier step
//! that read or wrote it has ended, and a step that reads one after every earlier writer has
//! ended. (A step shared by several rows is one step with one start, so shared steps start
//! together by construction.)
//!
//! The replay reuses the interpreter's state, prover and operator application: for each step,
//! the operators of that name in domain order, each precondition satisfier in order, the first
//! instance whose effects apply. It does not search: a plan that is only executable with a later
//! satisfier of an earlier step is reported at the step that fails.

use super::{mtp, timed_args};
use crate::htn::builtins::Functions;
use crate::htn::domain::{AtomPat, Effect, Effects, Expr, Operator, Precondition, TaskTree};
use crate::htn::operator::{apply, cost};
use crate::htn::prover::{Ctx, PreIt, atom_of_value};
use crate::htn::term::Show;
use crate::htn::unify::{Bindings, instantiate_all, matches_all};
use crate::htn::{Domain, PlanError, Planner, Problem, Sym, Term, lower};
use crate::syntax::ast::Span;
use crate::syntax::{Diagnostic, Diagnostics, Source, ast, parse_problem};
use std::collections::HashMap;

/// One step line of a plan file.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanLine {
    /// 1-based line number in the plan file.
    pub line: usize,
    pub text: String,
}

/// One plan of a plan file: its steps and the cost it claims (`Plan cost: C`, with its line).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanText {
    pub cost: Option<(f64, usize)>,
    pub steps: Vec<PlanLine>,
}

/// The plans of a plan file: JSHOP2's output (`Plan cost: ...`, one `(!op args)` per line,
/// twenty dashes; plans one after the other, possibly inside `[...]`) or just step lines.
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
                steps: Vec::new(),
            }));
        } else if line.starts_with("----") {
            plans.extend(cur.take());
        } else if line.starts_with('(') {
            cur.get_or_insert_with(PlanText::default)
                .steps
                .push(PlanLine {
                    line: i + 1,
                    text: line.to_string(),
                });
        }
    }
    plans.extend(cur);
    plans
}

/// Why a plan is not valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Invalid {
    /// 1-based step number and its line in the plan file.
    pub step: usize,
    pub line: usize,
    pub text: String,
    pub reason: String,
}

/// A valid plan's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct Valid {
    pub steps: usize,
    pub cost: f64,
    /// The latest end of a timed step, when the plan has any.
    pub makespan: Option<f64>,
}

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

/// The plan's steps as tasks of the problem's part `part`, read with the syntax module from a
/// problem text made of them; every diagnostic is moved back onto the plan file (`plan`), so it
/// shows the user's line and column.
pub fn plan_tasks(
    plan: &Source,
    steps: &[PlanLine],
    problem: &ast::Problem,
    part: usize,
    domain: &Domain,
) -> Result<Problem, Diagnostics> {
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
        for r in replaced {
            // `VAR` became `?var`: what follows is one byte further in the text.
            origins.push((text.len() + r + 4, at + r + 3));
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
    p.pairs = vec![p.pairs[part].clone()];
    p.pairs[0].tasks = parsed.pairs[0].tasks.clone();
    lower::problem(&p, domain).map_err(|e| {
        let mut d = Diagnostic::error(e.code, e.render(domain.names()));
        if let Some(s) = e.span {
            d = d.with_label(s, "this step");
        }
        Diagnostics::new(plan.clone(), vec![onto_plan(d)])
    })
}

/// The offset where each line of `text` starts, lines as [`str::lines`] counts them.
fn line_starts(text: &str) -> Vec<usize> {
    let mut starts = vec![0];
    starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
    starts
}

fn flat(t: &TaskTree, out: &mut Vec<(Sym, Box<[Term]>)>) {
    match t {
        TaskTree::Task(p) => out.push((p.name, p.args.clone())),
        TaskTree::List { items, .. } => items.iter().for_each(|i| flat(i, out)),
    }
}

/// A timeline: predicate and ground key.
type Timeline = (Sym, Vec<Term>);

struct Touches {
    reads: Vec<Timeline>,
    writes: Vec<Timeline>,
}

fn expr_reads(e: &Expr, b: &Bindings, f: &Functions, out: &mut Vec<(Sym, Vec<Term>)>) {
    match e {
        Expr::And(items) => items.iter().for_each(|i| expr_reads(i, b, f, out)),
        Expr::Atom(AtomPat::Pred { pred, args }) => {
            if let Ok(a) = instantiate_all(args, b, f) {
                out.push((*pred, a));
            }
        }
        _ => {}
    }
}

fn effect_writes(
    e: &Effects,
    b: &Bindings,
    f: &Functions,
    out: &mut Vec<(Sym, Vec<Term>)>,
) -> Result<(), PlanError> {
    match e {
        Effects::List(items) => {
            for i in items.iter() {
                if let Effect::Atom(AtomPat::Pred { pred, args }) = i {
                    out.push((*pred, instantiate_all(args, b, f)?));
                }
            }
        }
        Effects::Var { var, span } => {
            if let Some(Term::List(l)) = b.get(*var) {
                for a in l.items().iter() {
                    out.push(atom_of_value(Some(a), *span)?);
                }
            }
        }
    }
    Ok(())
}

/// The timelines an executed instance read and wrote.
fn touches(
    op: &Operator,
    b: &Bindings,
    f: &Functions,
    keys: &HashMap<Sym, usize>,
) -> Result<Touches, PlanError> {
    let (mut r, mut w) = (Vec::new(), Vec::new());
    let e = match &op.pre {
        Precondition::Plain(e) | Precondition::First(e) => e,
        Precondition::SortBy { expr, .. } => expr,
    };
    expr_reads(e, b, f, &mut r);
    effect_writes(&op.del, b, f, &mut w)?;
    effect_writes(&op.add, b, f, &mut w)?;
    let key = |(p, args): (Sym, Vec<Term>)| {
        let k = *keys.get(&p)?;
        Some((p, args[..k.min(args.len())].to_vec()))
    };
    let writes: Vec<Timeline> = w.into_iter().filter_map(key).collect();
    let reads = r
        .into_iter()
        .filter_map(key)
        .filter(|t| !writes.contains(t))
        .collect();
    Ok(Touches { reads, writes })
}

/// Latest end (and step) per timeline: of its writers, and of all steps that touched it.
#[derive(Default)]
struct Clock {
    write: HashMap<Timeline, (f64, usize)>,
    any: HashMap<Timeline, (f64, usize)>,
}

fn later(slot: &mut (f64, usize), end: f64, step: usize) {
    if end > slot.0 {
        *slot = (end, step);
    }
}

/// Replays `plan` (from [`plan_tasks`]: the problem part's initial state, the plan's steps as
/// its tasks) and checks its timelines (`ast` is the domain the timelines are read from) and
/// the cost it claims.
pub fn replay(
    planner: &Planner<'_>,
    domain: &Domain,
    ast: &ast::Domain,
    plan: &Problem,
    lines: &[PlanLine],
    claimed: Option<(f64, usize)>,
) -> Result<Result<Valid, Invalid>, PlanError> {
    let (fns, cmps) = planner.tables()?;
    let cx = Ctx::new(domain, &fns, &cmps);
    let names = plan.names();
    let keys: HashMap<Sym, usize> = mtp::timelines(ast)
        .unwrap_or_default()
        .into_iter()
        .filter_map(|(p, k)| Some((names.symbols.get(&p)?, k)))
        .collect();
    let mut state = Planner::initial_state(&plan.parts[0]);
    let mut steps = Vec::new();
    flat(&plan.parts[0].tasks, &mut steps);
    let (mut total, mut makespan) = (0.0, None::<f64>);
    let mut clock = Clock::default();
    for (i, (name, args)) in steps.iter().enumerate() {
        let invalid = |reason: String| Invalid {
            step: i + 1,
            line: lines.get(i).map_or(0, |l| l.line),
            text: lines.get(i).map_or_else(String::new, |l| l.text.clone()),
            reason,
        };
        let mut done = None;
        'ops: for &oi in domain.operators_for(*name) {
            let op = &domain.operators[oi];
            let mut b = Bindings::new(op.vars.len());
            if !matches_all(&op.params, args, &mut b, cx.fns)? {
                continue;
            }
            let mut it = PreIt::new(&op.pre, &cx, &state, &mut b)?;
            while it.next(&cx, &state, &mut b)? {
                let mark = state.mark();
                if apply(op, &mut b, &cx, &mut state, planner.options().forall)? {
                    done = Some((op, cost(op, &b, &cx)?, touches(op, &b, cx.fns, &keys)?));
                    break 'ops;
                }
                state.undo(mark);
            }
        }
        state.commit();
        let Some((op, c, t)) = done else {
            let n = domain.operators_for(*name).len();
            let reason = if n == 0 {
                format!("the domain has no operator `{}`", names.symbols.name(*name))
            } else {
                "no operator instance applies in the state reached: its precondition fails (or a protected atom blocks a deletion)".to_string()
            };
            return Ok(Err(invalid(reason)));
        };
        total += c;
        let printed: Vec<String> = args.iter().map(|a| Show(a, names).to_string()).collect();
        let Some(((start, duration), _)) = timed_args(names.symbols.name(op.name), &printed) else {
            continue;
        };
        let end = start + duration;
        makespan = Some(makespan.map_or(end, |m| m.max(end)));
        let eps = 1e-9 * start.abs().max(1.0);
        let show = |tl: &Timeline| {
            let mut s = format!("({}", names.symbols.name(tl.0));
            for a in &tl.1 {
                s.push_str(&format!(" {}", Show(a, names)));
            }
            s + " …)"
        };
        for (tl, writes) in t
            .writes
            .iter()
            .map(|x| (x, true))
            .chain(t.reads.iter().map(|x| (x, false)))
        {
            let table = if writes { &clock.any } else { &clock.write };
            if let Some(&(e, j)) = table.get(tl)
                && start + eps < e
            {
                let what = if writes { "writes" } else { "reads" };
                return Ok(Err(invalid(format!(
                    "it {what} the timeline {} from {start} while step {} ({}) uses it until {e}",
                    show(tl),
                    j + 1,
                    lines.get(j).map_or("", |l| l.text.as_str())
                ))));
            }
        }
        for tl in &t.writes {
            later(
                clock.write.entry(tl.clone()).or_insert((f64::MIN, i)),
                end,
                i,
            );
            later(clock.any.entry(tl.clone()).or_insert((f64::MIN, i)), end, i);
        }
        for tl in &t.reads {
            later(clock.any.entry(tl.clone()).or_insert((f64::MIN, i)), end, i);
        }
    }
    if let Some((claimed, line)) = claimed
        && (claimed - total).abs() > 1e-9 * claimed.abs().max(1.0)
    {
        return Ok(Err(Invalid {
            step: steps.len(),
            line,
            text: format!("Plan cost: {claimed}"),
            reason: format!("the plan claims cost {claimed}, its steps cost {total}"),
        }));
    }
    Ok(Ok(Valid {
        steps: steps.len(),
        cost: total,
        makespan,
    }))
}

/// What to validate: the domain (clean, with `mtp` to transform it as `aerie plan --mtp` does),
/// the problem and which of its parts (0-based), and the plan file's text.
pub struct Files<'a> {
    pub domain: &'a Source,
    pub problem: &'a Source,
    pub plan: &'a Source,
    pub mtp: bool,
    pub part: usize,
}

/// Validates every plan of a plan file (see the module documentation); `setup` registers the
/// user functions the domain calls. Errors are unreadable or inconsistent input.
pub fn run(
    files: &Files<'_>,
    setup: impl FnOnce(&mut Planner<'_>),
) -> Result<Vec<Result<Valid, Invalid>>, Diagnostics> {
    let clean = crate::syntax::parse_domain(files.domain)?;
    let (domain, transformed) = super::read::domain(files.domain, files.mtp)?;
    let mut problem = parse_problem(files.problem)?;
    if let Some(m) = &transformed {
        problem = mtp::problem(&problem, m);
    }
    let no_part = |message: String| {
        let d = Diagnostic::error("aerie::validate::no_plan", message);
        Diagnostics::new(files.plan.clone(), vec![d])
    };
    if files.part >= problem.pairs.len() {
        return Err(no_part(format!(
            "the problem has {} part(s); part {} does not exist",
            problem.pairs.len(),
            files.part + 1
        )));
    }
    let plans = read_plans(&files.plan.text);
    if plans.is_empty() {
        return Err(no_part(format!("{}: no plan in the file", files.plan.name)));
    }
    let mut planner = Planner::new(&domain);
    setup(&mut planner);
    let mut out = Vec::new();
    for plan in &plans {
        let lines = &plan.steps;
        let p = plan_tasks(files.plan, lines, &problem, files.part, &domain)?;
        let r = replay(&planner, &domain, &clean, &p, lines, plan.cost)
            .map_err(|e| e.diagnostics(&domain, Some(&p)))?;
        out.push(r);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plan_files_are_read_in_both_forms() {
        let raw = "Plan cost: 2.0\n\n(!a x)\n(!b VAR0)\n--------------------\nPlan cost: 1.0\n\n(!c)\n--------------------\n";
        let plans = read_plans(raw);
        assert_eq!(plans.len(), 2);
        assert_eq!(
            plans[0].steps[1],
            PlanLine {
                line: 4,
                text: "(!b VAR0)".into()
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
        assert_eq!(
            unprint_vars("(!b VAR0 (VAR12) VARx xVAR1)"),
            ("(!b ?var0 (?var12) VARx xVAR1)".to_string(), vec![4, 10])
        );
    }
}
