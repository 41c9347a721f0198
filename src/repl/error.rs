//! The REPL's own failures: a command used wrongly or one the session is not ready for, a
//! script that cannot be read, a terminal that fails; and the warnings of the interactive
//! session ([`ReplWarning`], which its caller shows). Each failure is a variant with a stable
//! code `aerie::repl::WHAT` and help; the session draws it as every other error ([`crate::Error::render`]). The failures of
//! the stages an entry runs (a domain that does not read, the planner's error, a chart that
//! cannot be written) keep their own codes.

use miette::Diagnostic;
use rustyline::error::ReadlineError;
use thiserror::Error;

/// What the REPL refused, why its script could not be read, or that its terminal failed.
#[derive(Debug, Error, Diagnostic)]
pub enum ReplError {
    /// The entry needs a domain and none is loaded.
    #[error("no domain is loaded")]
    #[diagnostic(
        code(aerie::repl::no_domain),
        help("`:load FILE` or type a (defdomain ...)")
    )]
    NoDomain,

    /// The entry needs a problem and none is loaded.
    #[error("no problem is loaded")]
    #[diagnostic(
        code(aerie::repl::no_problem),
        help("`:load FILE` or type a (defproblem ...)")
    )]
    NoProblem,

    /// A problem file given (to `:load` or `aerie repl`) while no domain is loaded.
    #[error("{file} is a problem, and no domain is loaded")]
    #[diagnostic(
        code(aerie::repl::problem_first),
        help("load its domain first (`:load DOMAIN`, or `aerie repl DOMAIN PROBLEM`)")
    )]
    ProblemFirst { file: String },

    /// A `:word` that is no command.
    #[error("unknown command `{command}`")]
    #[diagnostic(code(aerie::repl::unknown_command), help("`:help` lists the commands"))]
    UnknownCommand { command: String },

    /// An entry that starts neither with `:`, `?-` nor `(`.
    #[error("`{entry}` is neither a command nor a form")]
    #[diagnostic(
        code(aerie::repl::not_an_entry),
        help("a command starts with `:` or `?-` (`:help` lists them), a form with `(`")
    )]
    NotAnEntry { entry: String },

    /// A command without the argument it needs.
    #[error("`{command}` needs {what}")]
    #[diagnostic(code(aerie::repl::missing_argument), help("usage: {usage}"))]
    MissingArgument {
        command: &'static str,
        /// What is missing, e.g. `a file name`.
        what: &'static str,
        usage: &'static str,
    },

    /// A command given an argument it does not take.
    #[error("`{given}` is not an argument of `{command}`")]
    #[diagnostic(code(aerie::repl::bad_argument), help("usage: {usage}"))]
    BadArgument {
        command: &'static str,
        given: String,
        usage: &'static str,
    },

    /// `:tree`, `:why`, ... before any `:plan`.
    #[error("no plan yet")]
    #[diagnostic(code(aerie::repl::no_plan_yet), help("`:plan` first"))]
    NoPlanYet,

    /// `:tree K` or `:timed K` for a plan the last `:plan` did not find.
    #[error("there is no plan {asked}: the last :plan found {found}")]
    #[diagnostic(
        code(aerie::repl::no_such_plan),
        help("plans are numbered from 1; `:plan N` or `:plan all` finds more")
    )]
    NoSuchPlan { asked: usize, found: usize },

    /// `:why` after a search it cannot explain.
    #[error("{why}: nothing to explain")]
    #[diagnostic(
        code(aerie::repl::nothing_to_explain),
        help("`:why` explains a `:plan` that searched everything and found no plan")
    )]
    NothingToExplain { why: Unexplained },

    /// `:undo` with no change left to revert.
    #[error("nothing to undo")]
    #[diagnostic(
        code(aerie::repl::nothing_to_undo),
        help("`:undo` reverts typed atoms, `:apply` and `:step`; loading a file starts afresh")
    )]
    NothingToUndo,

    /// `:step stop` while no decomposition is being stepped.
    #[error("not stepping")]
    #[diagnostic(code(aerie::repl::not_stepping), help("`:step` starts stepping"))]
    NotStepping,

    /// `:step K` with fewer than K reductions.
    #[error("there is no reduction {asked}")]
    #[diagnostic(code(aerie::repl::no_such_reduction), help("`:step` lists them"))]
    NoSuchReduction { asked: usize },

    /// `:apply` of an operator the domain does not have.
    #[error("the domain has no operator `{name}`")]
    #[diagnostic(
        code(aerie::repl::unknown_operator),
        help("`:domain` lists the operators")
    )]
    UnknownOperator { name: String },

    /// A variable typed as an atom of the state.
    #[error("`{var}`: an atom of the state cannot be a variable")]
    #[diagnostic(
        code(aerie::repl::variable_atom),
        help("an atom of the state is `(pred args...)` with ground arguments")
    )]
    VariableAtom { var: String },

    /// `:reload` of a domain that was typed.
    #[error("the domain was typed, not loaded from a file: nothing to reload")]
    #[diagnostic(
        code(aerie::repl::not_from_file),
        help("`:save FILE` writes it to a file")
    )]
    NotFromFile,

    /// `:mtp` twice.
    #[error("Multi-Timeline Preprocessing is applied already")]
    #[diagnostic(
        code(aerie::repl::mtp_applied),
        help("`:mtp show` prints the domain it made; `:reload` reads the clean files again")
    )]
    MtpApplied,

    /// The last entry of a script opens lists it never closes: it took in the rest of the
    /// script and was not run.
    #[error(
        "line {line}: {} never closed: lines {line}-{last} (the rest of the script) were read \
         as part of this entry, which was not run",
        if *.open == 1 { "a list opened in this entry is".to_string() }
        else { format!("{} lists opened in this entry are", .open) }
    )]
    #[diagnostic(
        code(aerie::repl::unclosed_list),
        help("close the entry's lists; brackets inside `;` comments do not count")
    )]
    UnclosedList {
        /// The entry's first line.
        line: usize,
        /// The script's last line.
        last: usize,
        /// How many lists are open at the end.
        open: usize,
    },

    /// The terminal failed under the interactive session (reading a key or writing the line);
    /// the session ended there.
    #[error("the terminal failed: {error}")]
    #[diagnostic(
        code(aerie::repl::terminal),
        help(
            "the interactive session needs a terminal it can read and write; a script runs \
              without one: `aerie repl --batch FILE`, or the entries on standard input"
        )
    )]
    Terminal {
        #[source]
        error: ReadlineError,
    },

    /// A script on standard input longer than the input size limit.
    #[error("standard input: over the input size limit of {max} bytes")]
    #[diagnostic(
        code(aerie::repl::stdin_too_large),
        help("raise the limit with `--max-input-size SIZE` or AERIE_MAX_INPUT_SIZE (e.g. 2G)")
    )]
    StdinTooLarge { max: u64 },
}

/// What the interactive session could not do and went on without, for its caller to show
/// (the library prints nothing; `aerie repl` writes each on standard error as it comes).
#[derive(Debug, Error)]
pub enum ReplWarning {
    /// The history file is there but does not read: the session starts with no history.
    #[error("cannot read the history {path}: {error}")]
    HistoryUnreadable {
        path: String,
        #[source]
        error: ReadlineError,
    },

    /// The history file cannot be written: this session's entries are not kept (said once,
    /// at the first entry that could not be written).
    #[error("cannot write the history {path}: {error} (this session's entries are not kept)")]
    HistoryUnwritable {
        path: String,
        #[source]
        error: ReadlineError,
    },

    /// The Ctrl-C handler could not be installed: Ctrl-C at the prompt still cancels the line,
    /// but it does not stop a running search.
    #[error("Ctrl-C will not stop a search: {error}")]
    NoInterrupt {
        #[source]
        error: ctrlc::Error,
    },
}

/// Why `:why` has nothing to explain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unexplained {
    /// The last `:plan` found a plan.
    PlanFound,
    /// A limit (or Ctrl-C) stopped the last search before it was exhausted.
    Stopped,
    /// The last search recorded no dead end.
    NoDeadEnd,
}

impl std::fmt::Display for Unexplained {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Unexplained::PlanFound => "the last :plan found a plan",
            Unexplained::Stopped => "a limit stopped the last search before it was exhausted",
            Unexplained::NoDeadEnd => "the last search left no dead end",
        })
    }
}
