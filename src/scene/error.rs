//! Errors of reading a scene: one variant per failure, each naming the file, and the line and
//! column where the file has them.

use crate::error::InputError;
use miette::Diagnostic;
use thiserror::Error;

#[derive(Debug, Error, Diagnostic)]
pub enum SceneError {
    /// The scene file could not be read.
    #[error("{path}: {message}")]
    #[diagnostic(code(aerie::scene::io))]
    Io { path: String, message: String },

    /// A key is malformed, out of range or inconsistent (or a mesh it names cannot be read).
    #[error(transparent)]
    #[diagnostic(transparent)]
    Input(Box<InputError>),

    /// The scene's `[planner] time_limit` passed while reading it (a mesh too large for it):
    /// a limit, not a fault of the file.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Limit(Box<InputError>),

    /// A scene built in code that cannot run as a mission (`Scene::check_mission`); a scene
    /// read from a file reports the same failures as `Input`, at their keys.
    #[error("{message}")]
    #[diagnostic(code(aerie::scene::mission))]
    Mission { code: &'static str, message: String },

    /// A fleet cannot be made as asked (`Scene::with_fleet`).
    #[error("{message}")]
    #[diagnostic(code(aerie::scene::fleet))]
    Fleet { message: String },

    /// The scene parsed but lists no part.
    #[error("{file}: the scene has no parts")]
    #[diagnostic(
        code(aerie::scene::no_parts),
        help("add `[[part]]` tables or a `[structure]` OBJ file")
    )]
    NoParts { file: String },
}

/// Builds a [`SceneError::Input`] for a byte range of the scene's text.
pub(crate) fn input_error(
    file: &str,
    text: &str,
    span: std::ops::Range<usize>,
    message: impl Into<String>,
) -> SceneError {
    SceneError::Input(Box::new(InputError::new(
        "aerie::scene::input",
        file,
        text,
        span,
        message,
    )))
}

/// Builds a [`SceneError::Limit`] for the mesh key at `span` of the scene's text.
pub(crate) fn limit_error(
    file: &str,
    text: &str,
    span: std::ops::Range<usize>,
    message: impl Into<String>,
) -> SceneError {
    SceneError::Limit(Box::new(InputError::new(
        "aerie::scene::time_limit",
        file,
        text,
        span,
        message,
    )))
}
