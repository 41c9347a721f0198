//! Errors of the assembly stage: one variant per failure, each naming the file, line and column
//! or the offending parts.

use crate::error::InputError;
use crate::memory::Budget;
use crate::scene::{Direction, SceneError};
use miette::Diagnostic;
use std::fmt;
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
    #[error("part `{part}`: {problem}")]
    #[diagnostic(code(aerie::assembly::shape))]
    Shape { part: String, problem: ShapeProblem },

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

    /// The disassembly search exhausted every option: the first state it could not leave
    /// (`None`: it found no removable part at all).
    #[error(
        "no assembly sequence exists: {}",
        .dead_end.as_ref().map_or("the search found no removable part".to_string(), StuckState::to_string)
    )]
    #[diagnostic(
        code(aerie::assembly::no_sequence),
        help(
            "a structure that only stands when complete (an arch held by its keystone, parts \
             leaning on each other) needs temporary supports; add them as parts"
        )
    )]
    NoSequence { dead_end: Option<StuckState> },

    /// A plan replayed in the physics engine does not stand at some step.
    #[error("replay: with {} assembled, {} moved", names(.assembled), names(.moved))]
    #[diagnostic(code(aerie::assembly::replay))]
    Replay {
        assembled: Vec<String>,
        moved: Vec<String>,
    },

    /// A plan replayed whose step brings a part in through a part that the plan may place
    /// before it: one that does not need it, directly or through others (a precondition
    /// deleted by hand). Some order the plan allows places the blocking part first.
    #[error(
        "replay: step {step} brings {part} in {}, through {blocking}, which the plan may \
         place before it",
        approach_words(*approach)
    )]
    #[diagnostic(
        code(aerie::assembly::replay_blocked),
        help(
            "a part in another's way in must come after it: give {blocking} the precondition \
             {part}, or plan again (`aerie assemble SCENE -o PLAN --check`)"
        )
    )]
    ReplayBlocked {
        step: usize,
        part: String,
        approach: Direction,
        blocking: String,
    },

    /// A part name that the plan's XML cannot carry.
    #[error("part name {name:?} holds a character that XML cannot carry")]
    #[diagnostic(
        code(aerie::assembly::name),
        help("part names must be printable text: no control characters")
    )]
    Name { name: String },

    /// The planner stopped on one of the scene's limits (`max_checks`, `time_limit`,
    /// `max_memory`) after `checks` stability checks.
    #[error(
        "the assembly planner stopped after {}: {limit}",
        crate::output::count(*checks, "stability check")
    )]
    #[diagnostic(code(aerie::assembly::limit))]
    Limit { checks: usize, limit: AssemblyLimit },
}

/// Which of the scene's `[planner]` limits stopped the assembly planner
/// ([`AssemblyError::Limit`]), with its value.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum AssemblyLimit {
    /// `time_limit` (seconds) passed, in `phase`.
    #[error("time_limit = {seconds} s reached{phase}")]
    Time { seconds: f64, phase: AssemblyPhase },
    /// `max_checks` stability checks are made.
    #[error("max_checks = {max} reached")]
    Checks { max: usize },
    /// The process is over its memory budget (`max_memory`, or the machine's).
    #[error(
        "the memory limit ({budget}) was reached (raise `max_memory` in the scene's [planner], in MiB)"
    )]
    Memory { budget: Budget },
}

/// What the assembly planner was doing when its time ran out ([`AssemblyLimit::Time`]).
#[derive(Clone, Debug, PartialEq)]
pub enum AssemblyPhase {
    /// Building the parts' collision shapes.
    Shapes,
    /// Splitting part `part`'s mesh (read from `file`) of `triangles` triangles into convex
    /// pieces (`decompose = true`).
    Decompose {
        part: String,
        file: Option<String>,
        triangles: usize,
    },
    /// Finding the contacts and blockers of the structure's `parts` parts.
    Relations { parts: usize },
    /// Searching for the sequence (the stability checks).
    Search,
}

/// What follows `time_limit = T s reached`: ` while ...`, nothing for the search.
impl fmt::Display for AssemblyPhase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AssemblyPhase::Shapes => f.write_str(" while building the parts' shapes"),
            AssemblyPhase::Decompose {
                part,
                file,
                triangles,
            } => {
                let file = file.as_ref().map_or(String::new(), |f| format!("{f}, "));
                write!(
                    f,
                    " while splitting part `{part}`'s mesh ({file}{triangles} triangles) into convex pieces"
                )
            }
            AssemblyPhase::Relations { parts } => write!(
                f,
                " while finding the contacts and blockers of {parts} parts"
            ),
            AssemblyPhase::Search => Ok(()),
        }
    }
}

/// Why the physics engine cannot build a part's shape ([`AssemblyError::Shape`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
pub enum ShapeProblem {
    /// A `hull` part's points.
    #[error("its points are degenerate (flat or repeated): no convex hull")]
    DegeneratePoints,
    /// A mesh split into convex pieces (`decompose = true`).
    #[error("its mesh gives no convex piece (flat, open or empty)")]
    NoConvexPiece,
    /// A mesh taken as its convex hull.
    #[error("its mesh is degenerate (flat or repeated points): no convex hull")]
    DegenerateMesh,
    #[error("its shape has no volume (flat or empty)")]
    NoVolume,
}

/// A state of the disassembly that no removal leaves ([`AssemblyError::NoSequence`]): the
/// parts still standing, and for each why it cannot go.
#[derive(Clone, Debug, PartialEq)]
pub struct StuckState {
    /// The parts standing, in the scene's order.
    pub left: Vec<String>,
    /// Whether that is the complete structure.
    pub complete: bool,
    /// The candidates tried first, then the parts blocked in every direction.
    pub parts: Vec<StuckPart>,
}

/// Why one part of a [`StuckState`] cannot be removed.
#[derive(Clone, Debug, PartialEq)]
pub enum StuckPart {
    /// Removing it makes these parts move.
    Moves { part: String, moved: Vec<String> },
    /// Removing it leaves a stable structure, from which every way on is a dead end.
    DeadEnds { part: String },
    /// It cannot leave: per direction of the scene's, the parts in its way.
    Blocked {
        part: String,
        ways: Vec<(Direction, Vec<String>)>,
    },
}

impl fmt::Display for StuckState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let all = names(&self.left);
        if self.complete {
            write!(
                f,
                "from the complete structure ({all}), no part can be removed: "
            )?;
        } else {
            write!(f, "with {all} left, no part can be removed: ")?;
        }
        for (i, p) in self.parts.iter().enumerate() {
            if i > 0 {
                f.write_str("; ")?;
            }
            write!(f, "{p}")?;
        }
        Ok(())
    }
}

impl fmt::Display for StuckPart {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StuckPart::Moves { part, moved } => {
                write!(f, "removing {part} makes {} move", names(moved))
            }
            StuckPart::DeadEnds { part } => write!(f, "removing {part} leads only to dead ends"),
            StuckPart::Blocked { part, ways } => {
                write!(f, "{part} is blocked ")?;
                for (i, (d, by)) in ways.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    match d {
                        Direction::Up => f.write_str("from above")?,
                        d => write!(f, "along {}", d.name())?,
                    }
                    write!(f, " by {}", names(by))?;
                }
                Ok(())
            }
        }
    }
}

/// How a part comes in along a removal direction, for a message: "from above", "from the +x
/// side".
fn approach_words(d: Direction) -> String {
    match d {
        Direction::Up => "from above".to_string(),
        d => format!("from the {} side", d.name()),
    }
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
