//! Reading a domain and problem for planning with time (transformed by Multi-Timeline
//! Preprocessing or not, `grammar/mtp.md`) and the schedule of a plan: what `aerie plan --mtp
//! --rows TYPE`, `aerie validate --mtp` and the REPL's `:mtp` share.

use super::mtp;
use super::{Schedule, ScheduleError};
use crate::htn::{Domain, Minimise, Names, Plan, Problem, Show, Step, StepMeasure, Term};
use crate::syntax::{Diagnostics, Source, parse_problem};
use std::collections::HashSet;
use std::sync::Arc;

/// How the steps of a schedule are laid out.
#[derive(Debug, Clone, Default)]
pub struct Layout {
    /// The schedule's rows: every constant `c` with a fact `(TYPE c)` in the initial state. As
    /// in JSHOP2, facts whose predicate the domain never mentions are not in the state.
    pub rows: Option<String>,
    /// Label each timed step with its first argument that is a constant of this type.
    pub label: Option<String>,
}

impl Layout {
    /// Checks that every part of `problem` has a constant of the rows' type and of the labels'
    /// type: a type without one would lay every step out on no row, or label none.
    pub fn check(&self, problem: &Problem) -> Result<(), ScheduleError> {
        for (option, ty) in [("--rows", &self.rows), ("--label", &self.label)] {
            let Some(ty) = ty else { continue };
            let parts = problem.parts.len();
            if let Some(k) = (0..parts).find(|&k| constants_of_type(problem, k, ty).is_empty()) {
                return Err(ScheduleError::NoConstants {
                    option,
                    ty: ty.clone(),
                    problem: problem.name.clone(),
                    part: if parts > 1 {
                        format!(" of part {}", k + 1)
                    } else {
                        String::new()
                    },
                });
            }
        }
        Ok(())
    }
}

/// Reads a domain for planning, transformed by MTP when `mtp` is true (what it could not
/// stamp is in [`mtp::Mtp::warnings`]). The second value is what [`problem`] needs to transform
/// the problem.
pub fn domain(source: &Source, mtp: bool) -> Result<(Domain, Option<mtp::Mtp>), Diagnostics> {
    if !mtp {
        return Domain::parse(source).map(|d| (d, None));
    }
    let (out, _) = mtp::domain_source(source)?;
    let mut d = Domain::lower(&out.domain)
        .map_err(|e| Diagnostics::new(source.clone(), vec![e.diagnostic(None, "here")]))?;
    d.source = source.clone();
    Ok((d, Some(out)))
}

/// Reads a problem for planning with a domain from [`domain`].
pub fn problem(
    source: &Source,
    domain: &Domain,
    mtp: Option<&mtp::Mtp>,
) -> Result<Problem, Diagnostics> {
    let Some(m) = mtp else {
        return Problem::parse(source, domain);
    };
    let ast = mtp::problem(&parse_problem(source)?, m);
    let mut p = Problem::lower(&ast, domain).map_err(|e| {
        Diagnostics::new(
            source.clone(),
            vec![e.diagnostic(Some(domain.names()), "here")],
        )
    })?;
    p.source = source.clone();
    Ok(p)
}

/// The constants `c` with a fact `(ty c)` in the initial state of one problem part.
pub fn constants_of_type(problem: &Problem, part: usize, ty: &str) -> Vec<String> {
    let names = problem.names();
    let mut out: Vec<String> = Vec::new();
    for (pred, args) in &problem.parts[part].state {
        if names.symbols.name(*pred) == ty
            && let [Term::Sym(c)] = &args[..]
        {
            let c = names.symbols.name(*c).to_string();
            if !out.contains(&c) {
                out.push(c);
            }
        }
    }
    out
}

/// What `--optimal makespan` minimises ([`Minimise::Latest`]): the end of each timed step
/// (SHOP2's convention, as [`Schedule::from_plan`] reads it: a step not named `!!...` whose last
/// two arguments are numbers, its start and duration), so the plan with the shortest schedule.
pub fn makespan(problem: &Problem) -> Minimise {
    let symbols = problem.symbols.clone();
    Minimise::Latest(StepMeasure(Arc::new(move |s: &Step| {
        if symbols.name(s.name).starts_with("!!") {
            return None;
        }
        match s.args[..] {
            [.., Term::Num(start), Term::Num(duration)] => Some(start + duration),
            _ => None,
        }
    })))
}

/// The schedule of a plan of part `part` (SHOP2's convention, see [`Schedule::from_plan`]).
pub fn schedule(plan: &Plan, problem: &Problem, part: usize, layout: &Layout) -> Schedule {
    let names: Names<'_> = problem.names();
    let rows = layout
        .rows
        .as_deref()
        .map_or_else(Vec::new, |ty| constants_of_type(problem, part, ty));
    let labels: HashSet<String> = layout
        .label
        .as_deref()
        .map_or_else(Vec::new, |ty| constants_of_type(problem, part, ty))
        .into_iter()
        .collect();
    let steps: Vec<(&str, Vec<String>)> = plan
        .steps
        .iter()
        .map(|s| {
            let args = s.args.iter().map(|a| Show(a, names).to_string()).collect();
            (names.symbols.name(s.name), args)
        })
        .collect();
    Schedule::from_plan(steps.iter().map(|(n, a)| (*n, a.as_slice())), rows, &labels)
}
