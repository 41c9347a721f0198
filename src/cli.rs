//! Command-line interface: clap subcommands and argument handling only; every subcommand calls
//! one entry point of a library module.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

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
    /// Plan a problem with a JSHOP2 domain (exit codes: 0 ok, 1 error, 3 no plan, 4 limit).
    Plan(aerie::htn::cli::PlanArgs),
    Gantt(temporal::GanttArgs),
    Mtp(temporal::MtpArgs),
    Validate(temporal::ValidateArgs),
}

pub fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Plan(args) => aerie::htn::cli::run(&args, |_| {}),
        Command::Gantt(a) => temporal::gantt(a),
        Command::Mtp(a) => temporal::mtp(a),
        Command::Validate(a) => temporal::validate(a),
    }
}
