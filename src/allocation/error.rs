//! Errors of the allocation stage: one variant per failure, each with a stable code and help,
//! naming the offending part, UAV or setting (and file, line and column for allocation.json).

use miette::{Diagnostic, NamedSource, SourceSpan};
use thiserror::Error;

/// Everything that can go wrong between a scene, an assembly plan and an allocation.
#[derive(Debug, Error, Diagnostic)]
pub enum AllocationError {
    /// The scene has no UAVs.
    #[error("the scene has no UAVs to allocate the tasks to")]
    #[diagnostic(
        code(aerie::allocation::no_uavs),
        help("add `[[uav]]` entries (name, home, payload, speed, battery) to the scene")
    )]
    NoUavs,

    /// A part to assemble has no stock or no assembly location.
    #[error("part `{part}` has no {what} location")]
    #[diagnostic(
        code(aerie::allocation::no_location),
        help("give the part `stock = ID` and `assembly_location = ID` in the scene")
    )]
    NoLocation { part: String, what: &'static str },

    /// A location id that the scene does not define (a scene built in code, not read).
    #[error("{what} refers to location {id}, which the scene does not define")]
    #[diagnostic(code(aerie::allocation::unknown_location))]
    UnknownLocation { what: String, id: u32 },

    /// A part of the scene that the assembly plan does not assemble.
    #[error("the assembly plan does not assemble part `{part}`")]
    #[diagnostic(
        code(aerie::allocation::part_not_planned),
        help("plan the assembly of this scene again (`aerie assemble SCENE -o plan.xml`)")
    )]
    PartNotPlanned { part: String },

    /// A part of the assembly plan that the scene does not have.
    #[error("the assembly plan assembles part `{part}`, which the scene does not have")]
    #[diagnostic(
        code(aerie::allocation::unknown_part),
        help("plan the assembly of this scene again (`aerie assemble SCENE -o plan.xml`)")
    )]
    UnknownPart { part: String },

    /// A part heavier than the two strongest UAVs can carry together.
    #[error(
        "part `{part}` weighs {} kg, more than the two strongest UAVs can carry together \
         ({first} {} kg + {second} {} kg)",
        crate::output::rounded(*weight),
        crate::output::rounded(*first_payload),
        crate::output::rounded(*second_payload)
    )]
    #[diagnostic(
        code(aerie::allocation::too_heavy),
        help("lighten the part, split it into parts, or give the fleet UAVs of larger payload")
    )]
    TooHeavy {
        part: String,
        weight: f64,
        first: String,
        first_payload: f64,
        second: String,
        second_payload: f64,
    },

    /// A part heavier than one UAV's payload, in a fleet of one UAV.
    #[error(
        "part `{part}` weighs {} kg, more than {uav}'s payload of {} kg, and the \
         fleet has no second UAV to carry it with",
        crate::output::rounded(*weight),
        crate::output::rounded(*payload)
    )]
    #[diagnostic(
        code(aerie::allocation::needs_pair),
        help("add a UAV to the fleet: a part heavier than one payload is carried by two UAVs")
    )]
    NeedsPair {
        part: String,
        weight: f64,
        uav: String,
        payload: f64,
    },

    /// A search setting out of its range.
    #[error("setting `{name}` = {value} is out of range: {expected}")]
    #[diagnostic(code(aerie::allocation::setting))]
    Setting {
        name: &'static str,
        value: String,
        expected: &'static str,
    },

    /// A file the allocation reads (allocation.json, an assembly plan) could not be read
    /// (`error` says why).
    #[error("{path}: {}", error.reason())]
    #[diagnostic(code(aerie::allocation::io))]
    Io {
        path: String,
        #[source]
        error: crate::input::ReadError,
    },

    /// An allocation.json that is not valid JSON of the documented schema.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Json(Box<JsonError>),

    /// An allocation (allocation.json, or one given as a list of assignments: `file`) names
    /// a part the scene's assembly plan does not assemble, in `list` (allocation.json's
    /// `` `parts` `` or `` `order` ``, or an assignment).
    #[error("{file}: {list} names part `{part}`, which is not in the scene's assembly plan")]
    #[diagnostic(
        code(aerie::allocation::allocated_unknown_part),
        help(
            "an allocation is read against the scene and assembly plan it was made for: give \
              that scene, or allocate this one again (`aerie allocate SCENE`)"
        )
    )]
    AllocatedUnknownPart {
        file: String,
        list: &'static str,
        part: String,
    },

    /// An allocation gives a part a UAV the scene's fleet does not have.
    #[error("{file}: part `{part}`: UAV `{uav}` is not in the scene")]
    #[diagnostic(
        code(aerie::allocation::allocated_unknown_uav),
        help(
            "an allocation is read against the scene it was made for, whose fleet has the UAVs \
              it names: give that scene, or allocate this one again (`aerie allocate SCENE`)"
        )
    )]
    AllocatedUnknownUav {
        file: String,
        part: String,
        uav: String,
    },

    /// An allocation lists a part twice.
    #[error("{file}: part `{part}` is allocated twice")]
    #[diagnostic(
        code(aerie::allocation::allocated_twice),
        help("an allocation lists each part of the scene once, with the UAVs that carry it")
    )]
    AllocatedTwice { file: String, part: String },

    /// An allocation gives a part fewer or more UAVs than it needs: one, or two for a part
    /// heavier than one payload.
    #[error(
        "{file}: part `{part}` needs {} ({} kg), the allocation gives {given}",
        crate::output::count(*needs, "UAV"),
        crate::output::rounded(*weight)
    )]
    #[diagnostic(
        code(aerie::allocation::uav_count),
        help(
            "a part is carried by one UAV, or by two when it is heavier than one payload (the \
              scene's UAVs and masses decide which)"
        )
    )]
    UavCount {
        file: String,
        part: String,
        weight: f64,
        needs: usize,
        given: usize,
    },

    /// An allocation leaves a part of the scene's assembly plan out.
    #[error("{file}: part `{part}` has no UAV")]
    #[diagnostic(
        code(aerie::allocation::not_allocated),
        help("an allocation lists every part of the scene, with the UAVs that carry it")
    )]
    NotAllocated { file: String, part: String },

    /// The makespan objective, bounds and exact mode need the scene's durations.
    #[error("the scene has no `[durations]`: the mission's makespan cannot be computed")]
    #[diagnostic(
        code(aerie::allocation::no_durations),
        help(
            "add a `[durations]` table (take_off, landing, pick, assembly, cooperative_pick, \
              cooperative_assembly, battery_swap) to the scene"
        )
    )]
    NoDurations,

    /// A mission too big for the exact mode's part sets.
    #[error("the exact mode searches missions of up to {max} parts; this one has {parts}")]
    #[diagnostic(
        code(aerie::allocation::too_big_for_exact),
        help("use the planner-in-the-loop local search (without --exact) for larger missions")
    )]
    TooBigForExact { parts: usize, max: usize },

    /// A fleet with more ways to carry the parts (a UAV, or a pair, for each) than the exact
    /// mode's tables keep.
    #[error(
        "the exact mode keeps at most {max} ways to carry the parts (a UAV, or a pair of UAVs, \
         for each part); this mission of {uavs} UAVs has more"
    )]
    #[diagnostic(
        code(aerie::allocation::too_many_ways_for_exact),
        help(
            "fly fewer UAVs with --exact, or use the planner-in-the-loop local search (without \
             --exact)"
        )
    )]
    TooManyWaysForExact { uavs: usize, max: usize },

    /// The planner's makespan of a mission differs from the one the allocation's timing model
    /// (`domains/uav_assembly.jshop`'s) gives: the domain is not the one the model mirrors.
    #[error(
        "the {objective} objective gives {planned} for a mission whose timing model gives \
         {model} s: the exact mode's model does not describe this domain",
        planned = planned.map_or("no plan".to_string(), |m| format!("{m} s"))
    )]
    #[diagnostic(
        code(aerie::allocation::model_mismatch),
        help(
            "the exact mode and the bounds model `domains/uav_assembly.jshop`; plan other \
              domains with the planner-in-the-loop local search"
        )
    )]
    ModelMismatch {
        objective: String,
        model: f64,
        planned: Option<f64>,
    },

    /// An assembly plan given to the allocation (`aerie allocate --assembly`) that does not
    /// stand when replayed in the scene's physics (as `aerie assemble --check` replays one): a
    /// plan whose preconditions were edited by hand, or one of another scene.
    #[error(
        "{path}: not an assembly plan of this scene: replayed, with {} assembled, {} moved",
        crate::assembly::error::names(.assembled),
        crate::assembly::error::names(.moved)
    )]
    #[diagnostic(
        code(aerie::allocation::plan_does_not_stand),
        help(
            "each operation needs the parts its partial structure stands on: \
             `aerie assemble SCENE -o PLAN --check` writes a plan of the scene, checked"
        )
    )]
    PlanDoesNotStand {
        path: String,
        assembled: Vec<String>,
        moved: Vec<String>,
    },

    /// A positive time limit ([`super::Settings::time_limit`], counted from
    /// [`super::Settings::since`]) that ran out in the work before the allocation: there is
    /// no allocation to keep.
    #[error(
        "the time limit of {} s ran out {phase}, before any allocation existed ({} s had \
         passed)",
        crate::output::rounded(*limit),
        passed(*seconds)
    )]
    #[diagnostic(
        code(aerie::allocation::time_limit_in_setup),
        help(
            "the limit counts from the start of the command (for `aerie mission`, of its \
             allocation stage), the work before the search included: give it more time"
        )
    )]
    TimeLimitInSetup {
        limit: f64,
        phase: SetupPhase,
        seconds: f64,
    },

    /// The exact mode found no mission.
    #[error(
        "the exact mode found no mission: {}",
        if *proven { "no allocation can be flown (a battery too small for a trip)" }
        else { "a limit stopped it first" }
    )]
    #[diagnostic(
        code(aerie::allocation::no_mission),
        help("give the search more time, or a fleet with larger batteries")
    )]
    NoMission { proven: bool },
}

/// allocation.json that does not parse, with its file, line and column.
#[derive(Debug, Error, Diagnostic)]
#[error("{file}:{line}:{column}: {message}")]
#[diagnostic(
    code(aerie::allocation::json),
    help("the schema of allocation.json is documented in `aerie::allocation::json`")
)]
pub struct JsonError {
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub message: String,
    #[source_code]
    pub(crate) src: NamedSource<String>,
    #[label("here")]
    pub(crate) span: SourceSpan,
}

/// Seconds for a message: to the millisecond, or the microsecond below one.
fn passed(seconds: f64) -> String {
    match seconds >= 1e-3 {
        true => format!("{seconds:.3}"),
        false => format!("{seconds:.6}"),
    }
}

/// The work before an allocation that its time limit counts and can stop
/// ([`AllocationError::TimeLimitInSetup`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetupPhase {
    /// The assembly planner (`aerie allocate` without `--assembly`).
    Assembly,
    /// The replay of an assembly plan read from a file (`aerie allocate --assembly`).
    Replay,
    /// The allocation's model ([`super::Model::new`]): its tables of flight times.
    Model,
    /// The planner's problem of the makespan objective and the exact mode
    /// (`mission::optimise::PlannerCost`): generated, printed and read.
    PlannerCost,
}

/// What follows `ran out`: `while planning the assembly`, ...
impl std::fmt::Display for SetupPhase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SetupPhase::Assembly => "while planning the assembly",
            SetupPhase::Replay => "while replaying the assembly plan",
            SetupPhase::Model => "while building the allocation's model",
            SetupPhase::PlannerCost => "while building the planner's problem",
        })
    }
}
