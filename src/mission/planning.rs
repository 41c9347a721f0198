//! The mission's planning step: the domain read in clean form and timed by Multi-Timeline
//! Preprocessing, the generated problem read back from its printed text, and the HTN search
//! within limits.

use super::MissionError;
use crate::htn::{self, Domain, Limit, Plan, Planner, Problem, Stats, lower};
use crate::syntax::{self, Diagnostic, Diagnostics, Source};
use crate::temporal::mtp::{self, Mtp};
use std::time::Duration;

/// The domain `aerie mission` plans with: `domains/uav_assembly.jshop`, embedded.
pub const DOMAIN: &str = include_str!("../../domains/uav_assembly.jshop");

/// The name the embedded domain's diagnostics give it.
pub const DOMAIN_FILE: &str = "domains/uav_assembly.jshop";

/// A clean domain made ready to plan missions: transformed by MTP and lowered.
pub struct MissionDomain {
    /// Its name (the generated problem names it).
    pub name: String,
    /// MTP's warnings about the domain (reads it cannot stamp); none for the embedded domain.
    pub warnings: Diagnostics,
    domain: Domain,
    mtp: Mtp,
}

/// Limits of the HTN search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    pub time: Duration,
    pub nodes: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            time: Duration::from_secs(300),
            nodes: 50_000_000,
        }
    }
}

/// A plan of the mission, with what is needed to print it and read its schedule.
pub struct Planned {
    pub problem: Problem,
    pub plan: Plan,
    pub stats: Stats,
}

impl MissionDomain {
    /// Reads a clean domain (JSHOP2 text) and applies MTP to it.
    pub fn read(source: &Source) -> Result<MissionDomain, MissionError> {
        let (out, warnings) = mtp::domain_source(source).map_err(MissionError::Domain)?;
        let mut domain = lower::domain(&out.domain)
            .map_err(|e| MissionError::Domain(plan_error(source, &e, e.message.clone())))?;
        domain.source = source.clone();
        Ok(MissionDomain {
            name: domain.name.clone(),
            warnings,
            domain,
            mtp: out,
        })
    }

    /// The embedded `domains/uav_assembly.jshop`.
    pub fn embedded() -> Result<MissionDomain, MissionError> {
        MissionDomain::read(&Source::new(DOMAIN_FILE, DOMAIN))
    }

    /// Reads a problem's text (as written to problem.jshop: diagnostics point into it) for this
    /// domain, timed by MTP.
    pub fn problem(&self, source: &Source) -> Result<Problem, MissionError> {
        let ast = syntax::parse_problem(source).map_err(MissionError::Problem)?;
        let timed = mtp::problem(&ast, &self.mtp);
        let mut p = lower::problem(&timed, &self.domain).map_err(|e| {
            let message = e.render(self.domain.names());
            MissionError::Problem(plan_error(source, &e, message))
        })?;
        p.source = source.clone();
        Ok(p)
    }

    /// Plans a problem of [`MissionDomain::problem`]: its first plan, or why there is none.
    pub fn plan(&self, problem: Problem, limits: Limits) -> Result<Planned, MissionError> {
        let mut planner = Planner::new(&self.domain);
        planner
            .time_limit(limits.time)
            .max_nodes(limits.nodes)
            .why(true);
        let solution = planner
            .solve(&problem)
            .map_err(|e| MissionError::Planner(e.diagnostics(&self.domain, Some(&problem))))?;
        let stats = solution.stats.clone();
        match (solution.plans.into_iter().next(), solution.limit) {
            (Some(plan), _) => Ok(Planned {
                problem,
                plan,
                stats,
            }),
            (None, Some(limit)) => Err(MissionError::PlanLimit {
                limit: match limit {
                    Limit::Time => "time",
                    Limit::Nodes => "node",
                    Limit::Depth => "depth",
                    Limit::Interrupted => "interruption",
                },
                nodes: stats.nodes,
                seconds: stats.time.as_secs_f64(),
            }),
            (None, None) => Err(MissionError::NoPlan {
                nodes: stats.nodes,
                dead_end: solution.dead_end.map(|d| {
                    d.tasks
                        .iter()
                        .map(|t| htn::plan::task_text(&t.task, problem.names()))
                        .collect::<Vec<_>>()
                        .join(" ")
                }),
            }),
        }
    }
}

fn plan_error(source: &Source, e: &htn::PlanError, message: String) -> Diagnostics {
    let mut d = Diagnostic::error(e.code, message);
    if let Some(s) = e.span {
        d = d.with_label(s, "here");
    }
    if let Some(h) = &e.help {
        d = d.with_help(h.clone());
    }
    Diagnostics::new(source.clone(), vec![d])
}
