//! The planner's deep-stack thread ([`on_deep_stack`]), which of Aerie's threads it is
//! ([`DeepThread`]), and why it gave no result ([`ThreadError`]).

use std::fmt;

/// Runs `f` on a thread with a 1 GiB stack (reserved, not committed), as `aerie plan`,
/// `aerie validate` and the REPL plan: the prover recurses on axioms, and a deeply recursive
/// axiom needs more than the 8 MB of a main thread. `thread` names the thread (and the error).
pub fn on_deep_stack<T: Send + 'static>(
    thread: DeepThread,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, ThreadError> {
    let handle = std::thread::Builder::new()
        .name(thread.to_string())
        .stack_size(DEEP_STACK)
        .spawn(f)
        .map_err(|error| ThreadError::Spawn { thread, error })?;
    handle.join().map_err(|payload| ThreadError::Panicked {
        thread,
        details: payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned()),
    })
}

/// The stack of [`on_deep_stack`]'s thread, in bytes.
const DEEP_STACK: usize = 1 << 30;

/// Aerie's threads that run on a deep stack ([`on_deep_stack`]); displayed as the thread is
/// named (`planner`, `validation`, `REPL`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeepThread {
    /// `aerie plan`'s search (and any search a caller runs as it does).
    Planner,
    /// `aerie validate`'s verification.
    Validation,
    /// The REPL's session.
    Repl,
}

impl fmt::Display for DeepThread {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DeepThread::Planner => "planner",
            DeepThread::Validation => "validation",
            DeepThread::Repl => "REPL",
        })
    }
}

/// Why [`on_deep_stack`] gave no result.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum ThreadError {
    /// The thread could not start: most often its 1 GiB stack could not be reserved.
    #[error("cannot start the {thread} thread with its 1 GiB stack: {error}")]
    #[diagnostic(
        code(aerie::htn::thread_spawn),
        help(
            "the stack is reserved, not used: allow the process more address space (`ulimit -v`)"
        )
    )]
    Spawn {
        thread: DeepThread,
        #[source]
        error: std::io::Error,
    },
    /// `f` panicked: a bug in Aerie, not in its input. `details`: the panic's message, when it
    /// was text (the panic hook printed it, and where, when it happened).
    #[error(
        "the {thread} thread stopped on a bug in Aerie (it panicked{})",
        details_of(details)
    )]
    #[diagnostic(
        code(aerie::htn::thread_panic),
        help(
            "this is a bug in Aerie, not in the input: please report it, with the command, the input files and the panic's message printed above"
        )
    )]
    Panicked {
        thread: DeepThread,
        details: Option<String>,
    },
}

/// A panic's details, after its sentence.
fn details_of(details: &Option<String>) -> String {
    details.as_ref().map_or(String::new(), |d| format!(": {d}"))
}
