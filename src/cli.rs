//! Command-line interface: clap subcommands and argument handling only; every subcommand calls
//! one entry point of a library module. Each area's handlers live in a submodule of `cli/`.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

mod allocation;
mod assembly;
mod output;
mod read;
mod temporal;

/// Aerie: HTN planning (SHOP2/JSHOP2 language) for teams of aerial robots that build structures.
#[derive(Parser, Debug)]
#[command(name = "aerie", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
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
    /// Plan a problem with a JSHOP2 domain (exit codes: 0 ok, 1 error, 3 no plan, 4 limit).
    Plan(aerie::htn::cli::PlanArgs),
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
    Gantt(temporal::GanttArgs),
    Mtp(temporal::MtpArgs),
    Validate(temporal::ValidateArgs),
    /// Plan, query and edit domains interactively (`:help` inside lists the commands).
    ///
    /// With `--batch FILE`, or when standard input is not a terminal, the entries are read from
    /// there and echoed with their results (exit 1 if one failed).
    Repl {
        /// A domain file to load first.
        domain: Option<PathBuf>,
        /// A problem file to load after it.
        problem: Option<PathBuf>,
        /// Run the entries of this file instead of reading a terminal.
        #[arg(long, value_name = "FILE")]
        batch: Option<PathBuf>,
    },
}

pub fn main() -> ExitCode {
    match Cli::parse().command {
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
        Command::Plan(args) => aerie::htn::cli::run(&args, |_| {}),
        Command::Assemble {
            scene,
            output,
            check,
        } => report(assembly::assemble(scene, output, check)),
        Command::Allocate(a) => report(allocation::allocate(a)),
        Command::Gantt(a) => temporal::gantt(a),
        Command::Mtp(a) => temporal::mtp(a),
        Command::Validate(a) => temporal::validate(a),
        Command::Repl {
            domain,
            problem,
            batch,
        } => aerie::repl::run(domain, problem, batch),
    }
}

/// Print a library error with its diagnostics and turn it into exit code 1.
fn report(result: miette::Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::FAILURE
        }
    }
}
