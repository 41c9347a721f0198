//! The mission's planning step: the domain read in clean form and timed by Multi-Timeline
//! Preprocessing, the generated problem read back from its printed text, and the HTN search
//! within limits.

use super::MissionError;
use crate::htn::{self, Domain, Limit, Plan, Planner, Problem, SearchStats};
use crate::syntax::{Diagnostics, Source};
use crate::temporal::mtp::Mtp;
use crate::temporal::read;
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
    pub stats: SearchStats,
}

impl MissionDomain {
    /// Reads a clean domain (JSHOP2 text) and applies MTP to it.
    pub fn read(source: &Source) -> Result<MissionDomain, MissionError> {
        let (domain, mtp) = read::domain(source, true).map_err(MissionError::Jshop2)?;
        let mtp = mtp.expect("read::domain with MTP gives its transformation");
        let warnings = mtp.warnings.iter().map(|w| w.diagnostic()).collect();
        Ok(MissionDomain {
            name: domain.name.clone(),
            warnings: Diagnostics::new(source.clone(), warnings),
            domain,
            mtp,
        })
    }

    /// The embedded `domains/uav_assembly.jshop`.
    pub fn embedded() -> Result<MissionDomain, MissionError> {
        MissionDomain::read(&Source::new(DOMAIN_FILE, DOMAIN))
    }

    /// The domain as planned: the clean domain transformed by MTP and lowered.
    pub fn timed(&self) -> &Domain {
        &self.domain
    }

    /// Reads a problem's text (as written to problem.jshop: diagnostics point into it) for this
    /// domain, timed by MTP.
    pub fn problem(&self, source: &Source) -> Result<Problem, MissionError> {
        read::problem(source, &self.domain, Some(&self.mtp)).map_err(MissionError::Jshop2)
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
            .map_err(|e| MissionError::Jshop2(e.diagnostics(&self.domain, Some(&problem))))?;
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
                    Limit::Memory(_) => "memory",
                },
                nodes: stats.nodes,
                seconds: stats.time.as_secs_f64(),
            }),
            (None, None) => Err(MissionError::NoPlan {
                nodes: stats.nodes,
                dead_end: solution.dead_end.map(|d| {
                    d.tasks
                        .iter()
                        .map(|t| htn::task_text(&t.task, problem.names()))
                        .collect::<Vec<_>>()
                        .join(" ")
                }),
            }),
        }
    }
}
