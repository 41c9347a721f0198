//! What validation knows about the domain before it reads a plan ([`Setup`]), and whether a
//! plan file is what `aerie plan --mtp` writes for a clean domain.

use super::{Files, Format, PlanText, mtp, plan_steps};
use crate::htn::{Domain, Problem, Sym};
use crate::syntax::{Diagnostics, ast, parse_problem};
use std::collections::{HashMap, HashSet};

/// What [`super::run`] knows about the domain.
pub(super) struct Setup<'s> {
    pub(super) ast: ast::DomainAst,
    pub(super) domain: Domain,
    pub(super) problem: Problem,
    pub(super) problem_ast: ast::ProblemAst,
    /// `mtp`: the timed operators of the clean domain (their plan steps carry two times more).
    pub(super) mtp_timed: Option<HashSet<Sym>>,
    /// The plans are checked as `aerie plan --mtp` makes them (asked, or recognised).
    pub(super) mtp: bool,
    /// The timelines are checked (`mtp`, or a domain that declares them).
    pub(super) timelines: bool,
    pub(super) internal: HashSet<Sym>,
    pub(super) files: &'s Files<'s>,
}

pub(super) fn setup<'s>(files: &'s Files<'s>) -> Result<Setup<'s>, Diagnostics> {
    let ast = crate::syntax::parse_domain(files.domain)?;
    let declared = mtp::declares(&ast);
    let domain = Domain::parse(files.domain)?;
    let problem_ast = parse_problem(files.problem)?;
    let problem = Problem::parse(files.problem, &domain)?;
    let symbols = &problem.symbols;
    let internal = domain
        .operators
        .iter()
        .map(|o| o.name)
        .filter(|n| symbols.name(*n).starts_with("!!"))
        .collect();
    let mut s = Setup {
        mtp: false,
        timelines: declared,
        ast,
        domain,
        problem,
        problem_ast,
        mtp_timed: None,
        internal,
        files,
    };
    if files.mtp {
        s.use_mtp()
            .map_err(|e| Diagnostics::new(files.domain.clone(), vec![e.diagnostic()]))?;
    }
    Ok(s)
}

impl Setup<'_> {
    /// Checks the plans as `aerie plan --mtp` makes them: fails when Multi-Timeline
    /// Preprocessing does not accept the domain.
    fn use_mtp(&mut self) -> Result<(), mtp::MtpError> {
        let m = mtp::domain(&self.ast)?;
        let symbols = &self.problem.symbols;
        self.mtp_timed = Some(m.timed.iter().filter_map(|n| symbols.get(n)).collect());
        self.mtp = true;
        self.timelines = true;
        Ok(())
    }

    /// Whether `plan` (the first of its file) is what `aerie plan --mtp` writes for this
    /// clean domain: every step of a timed operator carries the operator's arguments and, but in
    /// a timed plan file (which has the times beside the step), two numbers more (start and
    /// duration), and Multi-Timeline Preprocessing accepts the domain. Then [`Setup::use_mtp`].
    pub(super) fn recognise_mtp(&mut self, format: Format, plan: &PlanText) -> bool {
        let symbols = &self.problem.symbols;
        let arity: HashMap<Sym, usize> = self
            .ast
            .elements
            .iter()
            .filter_map(|e| match e {
                ast::Element::Operator(op) if !op.head.name.name.starts_with("!!") => {
                    Some((symbols.get(&op.head.name.name)?, op.head.args.len()))
                }
                _ => None,
            })
            .collect();
        let Ok((_, steps)) = plan_steps(
            self.files.plan,
            &plan.steps,
            &self.problem_ast,
            &self.domain,
        ) else {
            return false;
        };
        let mut timed = 0;
        for (name, args) in &steps {
            let Some(&n) = arity.get(name) else { continue };
            let fits = match format {
                Format::Timed => args.len() == n,
                // two arguments more, whatever they hold: a start that is not a number is an
                // error at its step, not a reason to read the plan as untimed
                Format::Text | Format::Jshop2 | Format::Json => args.len() == n + 2,
            };
            if !fits {
                return false;
            }
            timed += 1;
        }
        timed > 0 && self.use_mtp().is_ok()
    }
}
