//! Command-line interface: clap subcommands and argument handling only; every subcommand calls
//! one entry point of a library module.

use aerie::syntax;
use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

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
    /// Print a JSHOP2 domain or problem in canonical form.
    Fmt { file: PathBuf },
    /// Plan a problem with a JSHOP2 domain (exit codes: 0 ok, 1 error, 3 no plan, 4 limit).
    Plan(aerie::htn::cli::PlanArgs),
}

pub fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Check { files } => check(&files),
        Command::Fmt { file } => fmt(&file),
        Command::Plan(args) => aerie::htn::cli::run(&args, |_| {}),
    }
}

fn check(files: &[PathBuf]) -> ExitCode {
    let color = std::io::stderr().is_terminal();
    let checked = syntax::files::check_files(files);
    let (mut errors, mut warnings) = (0, 0);
    for c in &checked {
        eprint!("{}", c.render(color));
        errors += c.errors();
        warnings += c.warnings();
    }
    eprintln!(
        "checked {} file(s): {errors} error(s), {warnings} warning(s)",
        checked.len()
    );
    if errors > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

fn fmt(file: &PathBuf) -> ExitCode {
    let color = std::io::stderr().is_terminal();
    let checked = syntax::files::check_files(std::slice::from_ref(file));
    let c = &checked[0];
    match &c.file {
        Some(tree) => {
            print!("{}", syntax::print::file(tree));
            ExitCode::SUCCESS
        }
        None => {
            eprint!("{}", c.render(color));
            ExitCode::FAILURE
        }
    }
}
