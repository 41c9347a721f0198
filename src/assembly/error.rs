//! Errors of the assembly stage: one variant per failure, each naming the file, line and column
//! or the offending parts.

use crate::error::InputError;
use crate::scene::SceneError;
use miette::Diagnostic;
use thiserror::Error;

/// Everything that can go wrong between a scene and an assembly plan.
#[derive(Debug, Error, Diagnostic)]
pub enum AssemblyError {
    /// The scene could not be read.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Scene(#[from] SceneError),

    /// A plan file is malformed or inconsistent at a known place.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Input(Box<InputError>),

    /// A part whose shape the physics engine cannot build.
    #[error("part `{part}`: {reason}")]
    #[diagnostic(code(aerie::assembly::shape))]
    Shape { part: String, reason: String },

    /// Two parts overlap: the design is wrong, not unstable.
    #[error(
        "parts `{first}` and `{second}` overlap by {:.1} mm (more than the contact tolerance of {:.1} mm)",
        depth * 1e3,
        tolerance * 1e3
    )]
    #[diagnostic(code(aerie::assembly::overlap))]
    Overlap {
        first: String,
        second: String,
        /// Metres.
        depth: f64,
        tolerance: f64,
    },

    /// A part goes into the ground.
    #[error("part `{part}` goes {:.1} mm into the ground", depth * 1e3)]
    #[diagnostic(code(aerie::assembly::below_ground))]
    BelowGround {
        part: String,
        /// Metres.
        depth: f64,
    },

    /// A plan names a part the scene does not have.
    #[error("the plan assembles `{part}`, which is not in the scene")]
    #[diagnostic(code(aerie::assembly::unknown_part))]
    UnknownPart { part: String },

    /// The complete structure does not stand under gravity.
    #[error("the structure is not stable as designed: {} moved under gravity", names(.moved))]
    #[diagnostic(
        code(aerie::assembly::unstable),
        help("check that every part rests on something (contact tolerance {tolerance} m)")
    )]
    Unstable { moved: Vec<String>, tolerance: f64 },

    /// The disassembly search exhausted every option.
    #[error("no assembly sequence exists: {reason}")]
    #[diagnostic(
        code(aerie::assembly::no_sequence),
        help(
            "a structure that only stands when complete (an arch held by its keystone, parts \
             leaning on each other) needs temporary supports; add them as parts"
        )
    )]
    NoSequence { reason: String },

    /// A plan replayed in the physics engine does not stand at some step.
    #[error("replay: with {} assembled, {} moved", names(.assembled), names(.moved))]
    #[diagnostic(code(aerie::assembly::replay))]
    Replay {
        assembled: Vec<String>,
        moved: Vec<String>,
    },

    /// A part name that the plan's XML cannot carry.
    #[error("part name {name:?} holds a character that XML cannot carry")]
    #[diagnostic(
        code(aerie::assembly::name),
        help("part names must be printable text: no control characters")
    )]
    Name { name: String },

    /// The planner stopped on one of the scene's limits (`max_checks`, `time_limit`).
    #[error("the assembly planner stopped after {checks} stability checks: {limit}")]
    #[diagnostic(code(aerie::assembly::limit))]
    Limit { checks: usize, limit: String },
}

/// `Box001, Box002 and Box003` style list of part names.
pub(crate) fn names(parts: &[String]) -> String {
    match parts {
        [] => "no parts".to_string(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// Builds an [`AssemblyError::Input`] for a byte range of a plan file's text.
pub(crate) fn input_error(
    file: &str,
    text: &str,
    span: std::ops::Range<usize>,
    message: impl Into<String>,
) -> AssemblyError {
    AssemblyError::Input(Box::new(InputError::new(
        "aerie::assembly::plan_input",
        file,
        text,
        span,
        message,
    )))
}
