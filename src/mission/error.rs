//! Errors of the mission stage: one variant per failure, each with a stable code; the errors
//! of the stages it runs pass through unchanged.
//!
//! The JSHOP2 diagnostics of the domain, the generated problem and the planner are carried as
//! [`MissionError::Jshop2`] and drawn with their own renderer ([`crate::Error::render`], which
//! uses [`crate::syntax::render`]): through miette's `Report` such a variant shows only its one-line
//! summary (miette's own drawing of a JSHOP2 file panics past column 65,535 and repeats whole
//! lines).

use crate::allocation::AllocationError;
use crate::assembly::AssemblyError;
use crate::scene::SceneError;
use crate::syntax::Diagnostics;
use miette::Diagnostic;
use thiserror::Error;

#[derive(Debug, Error, Diagnostic)]
pub enum MissionError {
    #[error(transparent)]
    #[diagnostic(transparent)]
    Scene(#[from] SceneError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Assembly(#[from] AssemblyError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Allocation(#[from] AllocationError),

    /// A JSHOP2 text failed, drawn against its file: the domain does not read or Multi-Timeline
    /// Preprocessing rejects it; the generated problem does not read back against the domain
    /// (the diagnostics point into problem.jshop: a bug of the generator, or a domain that needs
    /// other facts); or the planner failed on the problem (an error in a call, an unregistered
    /// function). Converted into [`crate::Error`], it becomes [`crate::Error::Jshop2`].
    #[error(transparent)]
    Jshop2(Diagnostics),

    /// The assembly plan does not plan exactly the scene's parts.
    #[error("the assembly plan does not fit the scene: {message}")]
    #[diagnostic(code(aerie::mission::plan_mismatch))]
    PlanMismatch { message: String },

    /// The allocation does not fit the scene's fleet and parts.
    #[error("the allocation does not fit the scene: {message}")]
    #[diagnostic(code(aerie::mission::allocation_mismatch))]
    AllocationMismatch { message: String },

    /// A UAV cannot fly the trip of one of its parts even on a full battery.
    #[error(
        "{uav}'s battery ({capacity} s of flight) is too small for the trip of {part}: it needs \
         {needed:.1} s (take-off, flight to the stock, pick, carry, placing, flight home, landing)"
    )]
    #[diagnostic(
        code(aerie::mission::battery_too_small),
        help("give the UAV a larger battery, or move the stock and assembly locations closer")
    )]
    BatteryTooSmall {
        uav: String,
        part: String,
        capacity: f64,
        needed: f64,
    },

    /// The planner searched the whole space and found no plan.
    #[error(
        "no plan: the domain finds no mission for this allocation ({nodes} nodes searched){}",
        .dead_end.as_deref().map(|d| format!("; the search got no further than {d}")).unwrap_or_default()
    )]
    #[diagnostic(code(aerie::mission::no_plan))]
    NoPlan {
        nodes: u64,
        dead_end: Option<String>,
    },

    /// A limit of the planner stopped the search before a plan was found.
    #[error("no plan within the planner's {limit} limit ({nodes} nodes, {seconds:.1} s)")]
    #[diagnostic(
        code(aerie::mission::plan_limit),
        help("raise the limit (--plan-time-limit, --max-nodes) or plan a smaller mission")
    )]
    PlanLimit {
        limit: &'static str,
        nodes: u64,
        seconds: f64,
    },
}
