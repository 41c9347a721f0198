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

    /// The assembly plan assembles a part the scene does not have. `aerie mission` plans the
    /// assembly of its own scene: only a library caller giving [`super::problem::generate`] a
    /// plan of another structure meets this.
    #[error("the assembly plan assembles `{part}`, which is not a part of the scene")]
    #[diagnostic(
        code(aerie::mission::plan_unknown_part),
        help("give the assembly plan of this scene (`assembly::plan(&scene)`)")
    )]
    PlanUnknownPart { part: String },

    /// The assembly plan assembles a part twice (a library caller's plan, as
    /// [`MissionError::PlanUnknownPart`]).
    #[error("the assembly plan assembles `{part}` twice")]
    #[diagnostic(
        code(aerie::mission::plan_part_twice),
        help("give the assembly plan of this scene (`assembly::plan(&scene)`)")
    )]
    PlanPartTwice { part: String },

    /// A part of the assembly plan depends on a part the scene does not have (a library
    /// caller's plan, as [`MissionError::PlanUnknownPart`]).
    #[error("`{part}` depends on `{needs}`, which is not a part of the scene")]
    #[diagnostic(
        code(aerie::mission::plan_unknown_dependency),
        help("give the assembly plan of this scene (`assembly::plan(&scene)`)")
    )]
    PlanUnknownDependency { part: String, needs: String },

    /// The assembly plan leaves a part of the scene out (a library caller's plan, as
    /// [`MissionError::PlanUnknownPart`]).
    #[error("the assembly plan does not assemble `{part}`, a part of the scene")]
    #[diagnostic(
        code(aerie::mission::plan_missing_part),
        help("give the assembly plan of this scene (`assembly::plan(&scene)`)")
    )]
    PlanMissingPart { part: String },

    /// The allocation names a UAV the fleet does not have. `aerie mission` allocates its own
    /// fleet: only a library caller giving [`super::problem::generate`] the allocation of
    /// another fleet meets this.
    #[error("the allocation gives parts to UAV `{uav}`, which is not in the fleet")]
    #[diagnostic(
        code(aerie::mission::allocation_unknown_uav),
        help("allocate this scene's fleet (`allocation::solve`)")
    )]
    AllocationUnknownUav { uav: String },

    /// The allocation gives a UAV a part the scene does not have (a library caller's
    /// allocation, as [`MissionError::AllocationUnknownUav`]).
    #[error("the allocation gives `{part}` to {uav}, and it is not a part of the scene")]
    #[diagnostic(
        code(aerie::mission::allocation_unknown_part),
        help("allocate this scene's parts (`allocation::solve`)")
    )]
    AllocationUnknownPart { part: String, uav: String },

    /// The allocation lists one UAV twice (a library caller's allocation, as
    /// [`MissionError::AllocationUnknownUav`]).
    #[error("the allocation lists UAV `{uav}` twice")]
    #[diagnostic(
        code(aerie::mission::allocation_uav_twice),
        help("list each UAV once, with all its parts in the order it carries them")
    )]
    AllocationUavTwice { uav: String },

    /// The allocation leaves a part of the scene to no UAV (a library caller's allocation, as
    /// [`MissionError::AllocationUnknownUav`]).
    #[error("the allocation gives `{part}` to no UAV")]
    #[diagnostic(
        code(aerie::mission::allocation_unassigned_part),
        help("allocate every part of the scene (`allocation::solve`)")
    )]
    AllocationUnassignedPart { part: String },

    /// The allocation model was built for another scene or assembly plan than the mission's
    /// problem (`optimise::PlannerCost::new` with a model of another scene or fleet: a library
    /// caller's mistake; `aerie mission` builds both from one scene). Also if the problem's
    /// `assigned` facts were not together, which [`super::problem::generate`] never writes.
    #[error(
        "the allocation model has {model_parts} parts, {model_uavs} UAVs and {model_tasks} \
         tasks; the mission's problem {problem_parts} parts, {problem_uavs} UAVs and \
         {problem_tasks} `assigned` facts"
    )]
    #[diagnostic(
        code(aerie::mission::model_mismatch),
        help(
            "build the model from the mission's scene and assembly plan (`allocation::Model::new`)"
        )
    )]
    ModelMismatch {
        model_parts: usize,
        model_uavs: usize,
        model_tasks: usize,
        problem_parts: usize,
        problem_uavs: usize,
        problem_tasks: usize,
    },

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
