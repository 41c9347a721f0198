//! Command-line interface: clap subcommands, argument handling, printing and exit codes; every
//! subcommand calls one entry point of a library module. Each area's handlers live in a
//! submodule of `cli/`.

use aerie::syntax::{Diagnostics, Source};
use clap::{Parser, Subcommand, ValueEnum};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod allocation;
mod allocator;
mod assembly;
mod json;
mod mission;
mod numbers;
mod plan;
mod progress;
mod read;
mod report;
mod summary;
mod temporal;

/// The exit codes of every subcommand: the table "Exit codes" of the README, one test per row
/// in `tests/cli/exit_codes.rs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// Done.
    Ok = 0,
    /// Unreadable or invalid input, an output that cannot be written, an error while planning,
    /// a REPL entry that failed.
    Error = 1,
    /// A bad command line: clap exits with it, and `cli::fail` for options that contradict
    /// each other (`aerie::error::UsageError`).
    Usage = 2,
    /// The input is valid but has no answer: no plan, an invalid plan, no assembly sequence.
    NoResult = 3,
    /// A search limit stopped the search (what it found before is printed).
    Limit = 4,
}

impl From<Exit> for ExitCode {
    fn from(e: Exit) -> ExitCode {
        ExitCode::from(e as u8)
    }
}

impl From<aerie::ErrorKind> for Exit {
    fn from(k: aerie::ErrorKind) -> Exit {
        match k {
            aerie::ErrorKind::Failed => Exit::Error,
            aerie::ErrorKind::NoResult => Exit::NoResult,
            aerie::ErrorKind::Limit => Exit::Limit,
            aerie::ErrorKind::Usage => Exit::Usage,
        }
    }
}

/// Draws an error on standard error: every failure of every subcommand is printed here,
/// through [`aerie::Error::render`] (JSHOP2 diagnostics with their renderer, the rest with
/// miette's; colours on a terminal).
fn print_error(err: &aerie::Error) {
    eprint!("{}", err.render(std::io::stderr().is_terminal()));
}

/// Prints a failure and gives its exit code ([`aerie::Error::kind`] -> [`Exit`]).
fn fail(err: impl Into<aerie::Error>) -> Exit {
    let err = err.into();
    print_error(&err);
    Exit::from(err.kind())
}

/// Prints JSHOP2 warnings (diagnostics that are not errors) as errors are printed.
fn warn(d: &Diagnostics) {
    if !d.items.is_empty() {
        let color = std::io::stderr().is_terminal();
        eprint!("{}", aerie::syntax::render(&d.source, &d.items, color));
    }
}

/// Reads a JSHOP2 file; one that cannot be read is printed as its diagnostic (exit 1).
fn read_source(path: &Path) -> Result<Source, Exit> {
    Source::read(path).map_err(|d| {
        let empty = Source::new(path.display().to_string(), "");
        fail(Diagnostics::new(empty, vec![d]))
    })
}

/// Runs a subcommand whose work returns an error: printed with [`fail`].
fn finish(result: Result<(), aerie::Error>) -> Exit {
    result.map_or_else(fail, |()| Exit::Ok)
}

/// `--forall live|snapshot`, for the library's `ForallMode`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForallArg {
    Live,
    Snapshot,
}

impl From<ForallArg> for aerie::htn::ForallMode {
    fn from(f: ForallArg) -> Self {
        match f {
            ForallArg::Live => aerie::htn::ForallMode::Live,
            ForallArg::Snapshot => aerie::htn::ForallMode::Snapshot,
        }
    }
}

/// Aerie: HTN planning (SHOP2/JSHOP2 language) for teams of aerial robots that build structures.
#[derive(Parser, Debug)]
#[command(name = "aerie", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// The largest input file read, in bytes or with K, M, G, T: 1 byte to 1T (default 256M);
    /// inputs must be regular files.
    #[arg(
        long,
        global = true,
        value_name = "SIZE",
        env = "AERIE_MAX_INPUT_SIZE",
        value_parser = aerie::input::parse_size
    )]
    max_input_size: Option<u64>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Read JSHOP2 domains and problems and report errors and warnings (exit 1 on errors).
    ///
    /// A problem is checked against its domain when the domain file is also given.
    Check {
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Format JSHOP2 domains and problems: the canonical layout, with comments and blank lines
    /// kept. Without --check or --write, the formatted files go to standard output.
    Fmt {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Change no file: list the files that are not formatted and exit 1 if there are any.
        #[arg(long, conflicts_with = "write")]
        check: bool,
        /// Rewrite the files that are not formatted, in place (each through a temporary file
        /// and a rename, so a failure leaves it as it was).
        #[arg(long)]
        write: bool,
    },
    /// Plan a problem with a JSHOP2 domain (exit codes: 0 ok, 1 error, 2 bad command line, 3 no
    /// plan, 4 limit).
    Plan(plan::PlanArgs),
    /// Plan the assembly of a structure (assembly by disassembly, physics-checked) and write
    /// the partially ordered plan as XML.
    Assemble {
        /// Scene file (TOML); without it, the embedded `problems/arcas11` scene.
        scene: Option<PathBuf>,
        /// Where to write the plan's XML (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Also replay the plan in the physics engine: every prefix must stand.
        #[arg(long)]
        check: bool,
    },
    Allocate(allocation::AllocateArgs),
    Mission(mission::MissionArgs),
    Report(report::ReportArgs),
    Gantt(temporal::GanttArgs),
    Mtp(temporal::MtpArgs),
    Validate(temporal::ValidateArgs),
    /// Plan, query and edit domains interactively (`:help` inside lists the commands).
    ///
    /// With `--batch FILE`, or when standard input is not a terminal, the entries are read from
    /// there and echoed with their results (exit 1 if one failed).
    Repl {
        /// A domain file to load.
        domain: Option<PathBuf>,
        /// A problem file to load (after the domain, whichever of the two comes first).
        problem: Option<PathBuf>,
        /// Run the entries of this file instead of reading a terminal.
        #[arg(long, value_name = "FILE")]
        batch: Option<PathBuf>,
    },
}

/// The command line with every bare `--optimal` written `--optimal=cost`. Its value is optional
/// (`--optimal`, `--optimal cost`, `--optimal makespan`), and clap would take any next argument
/// for it: `aerie plan --optimal DOMAIN PROBLEM` would read DOMAIN as the objective.
fn bare_optimal(args: Vec<std::ffi::OsString>) -> Vec<std::ffi::OsString> {
    let mut out = Vec::with_capacity(args.len());
    for (i, a) in args.iter().enumerate() {
        if a == "--" {
            out.extend(args[i..].iter().cloned());
            break;
        }
        let valued = args
            .get(i + 1)
            .is_some_and(|n| n == "cost" || n == "makespan");
        if a == "--optimal" && !valued {
            out.push("--optimal=cost".into());
        } else {
            out.push(a.clone());
        }
    }
    out
}

pub fn main() -> ExitCode {
    let cli = match Cli::try_parse_from(bare_optimal(std::env::args_os().collect())) {
        Ok(cli) => cli,
        Err(e) => {
            // `--help` and `--version` are not errors.
            let exit = if e.use_stderr() {
                Exit::Usage
            } else {
                Exit::Ok
            };
            let _ = e.print();
            return exit.into();
        }
    };
    if let Some(max) = cli.max_input_size {
        aerie::input::set_max_size(max);
    }
    let exit = match cli.command {
        Command::Check { files } => read::check(&files),
        Command::Fmt {
            files,
            check,
            write,
        } => {
            let mode = match (check, write) {
                (true, _) => read::FmtMode::Check,
                (_, true) => read::FmtMode::Write,
                _ => read::FmtMode::Print,
            };
            read::fmt(&files, mode)
        }
        Command::Plan(args) => plan::run(args),
        Command::Assemble {
            scene,
            output,
            check,
        } => finish(assembly::assemble(scene, output, check)),
        Command::Allocate(a) => finish(allocation::allocate(a)),
        Command::Mission(a) => finish(mission::mission(&a)),
        Command::Report(a) => finish(report::report(&a)),
        Command::Gantt(a) => temporal::gantt(a),
        Command::Mtp(a) => temporal::mtp(a),
        Command::Validate(a) => temporal::validate(a),
        Command::Repl {
            domain,
            problem,
            batch,
        } => match aerie::repl::run(domain, problem, batch, |w| {
            eprintln!("warning: {}", aerie::syntax::visible(&w.to_string()))
        }) {
            Ok(aerie::repl::Outcome::Done) => Exit::Ok,
            Ok(aerie::repl::Outcome::Failed) => Exit::Error,
            Err(e) => fail(e),
        },
    };
    exit.into()
}
