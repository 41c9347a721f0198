//! Errors of the assembly stage: one variant per failure, each naming the file, line and column
//! or the offending parts.

use miette::{Diagnostic, NamedSource, SourceSpan};
use thiserror::Error;

/// Everything that can go wrong between a scene file and an assembly plan.
#[derive(Debug, Error, Diagnostic)]
pub enum AssemblyError {
    /// A scene, mesh or plan file could not be read.
    #[error("{path}: {message}")]
    #[diagnostic(code(aerie::assembly::io))]
    Io { path: String, message: String },

    /// A scene or plan file is malformed or inconsistent at a known place.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Input(Box<InputError>),

    /// A scene that parsed but cannot be planned as it stands (a part floating at the start,
    /// a shape that cannot be built, a limit too small).
    #[error("{0}")]
    #[diagnostic(code(aerie::assembly::scene))]
    Scene(String),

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

/// A malformed or inconsistent input, with its file, line and column.
#[derive(Debug, Error, Diagnostic)]
#[error("{file}:{line}:{column}: {message}")]
#[diagnostic(code(aerie::assembly::input))]
pub struct InputError {
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub message: String,
    #[source_code]
    src: NamedSource<String>,
    #[label("here")]
    span: SourceSpan,
}

/// `Box001, Box002 and Box003` style list of part names.
pub(crate) fn names(parts: &[String]) -> String {
    match parts {
        [] => "no parts".to_string(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// Builds an [`AssemblyError::Input`] for a byte range of a source text.
pub(crate) fn input_error(
    file: &str,
    text: &str,
    span: std::ops::Range<usize>,
    message: impl Into<String>,
) -> AssemblyError {
    let boundary = |mut i: usize| {
        i = i.min(text.len());
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let start = boundary(span.start);
    let end = boundary(span.end.max(start + 1)).max(start);
    let before = &text[..start];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    AssemblyError::Input(Box::new(InputError {
        file: file.to_string(),
        line,
        column,
        message: message.into(),
        src: NamedSource::new(file, text.to_string()),
        span: (start, end - start).into(),
    }))
}
