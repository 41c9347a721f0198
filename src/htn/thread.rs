//! The planner's deep-stack thread ([`on_deep_stack`]) and why it gave no result
//! ([`ThreadError`]).

/// Runs `f` on a thread with a 1 GiB stack (reserved, not committed), as `aerie plan` and the
/// REPL plan: the prover recurses on axioms, and a deeply recursive axiom needs more than the
/// 8 MB of a main thread. `name` names the thread (and the error).
pub fn on_deep_stack<T: Send + 'static>(
    name: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, ThreadError> {
    let handle = std::thread::Builder::new()
        .name(name.into())
        .stack_size(DEEP_STACK)
        .spawn(f)
        .map_err(|error| ThreadError::Spawn {
            name: name.into(),
            error,
        })?;
    handle.join().map_err(|payload| ThreadError::Panicked {
        name: name.into(),
        message: payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "no message".into()),
    })
}

/// The stack of [`on_deep_stack`]'s thread, in bytes.
const DEEP_STACK: usize = 1 << 30;

/// Why [`on_deep_stack`] gave no result.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum ThreadError {
    /// The thread could not start: most often its 1 GiB stack could not be reserved.
    #[error("cannot start the {name} thread with its 1 GiB stack: {error}")]
    #[diagnostic(
        code(aerie::htn::thread_spawn),
        help(
            "the stack is reserved, not used: allow the process more address space (`ulimit -v`)"
        )
    )]
    Spawn {
        name: String,
        #[source]
        error: std::io::Error,
    },
    /// `f` panicked (its message, the panic's own text, was printed when it did): a bug.
    #[error("the {name} thread panicked: {message}")]
    #[diagnostic(
        code(aerie::htn::thread_panic),
        help("this is a bug in Aerie: please report it with the input that caused it")
    )]
    Panicked { name: String, message: String },
}
