//! Command-line interface: clap subcommands and argument handling only; every subcommand calls
//! one entry point of a library module.

use clap::{Parser, Subcommand};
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
    /// Draw the Gantt chart (SVG) of a schedule: the JSON of `aerie plan --format json --rows TYPE`
    /// or one schedule object (schema: rustdoc of `aerie::temporal::schedule`).
    Gantt {
        /// The schedule or plans JSON file.
        schedule: PathBuf,
        /// Where to write the SVG.
        #[arg(short, long)]
        output: PathBuf,
        /// Which plan of the file to draw (1-based).
        #[arg(long, default_value_t = 1)]
        plan: usize,
        /// Write this argument (0-based) over the steps instead of their label.
        #[arg(long)]
        label_arg: Option<usize>,
        /// Width of the time axis in pixels.
        #[arg(long, default_value_t = 1200.0)]
        width: f64,
        /// A title over the chart.
        #[arg(long)]
        title: Option<String>,
    },
}

/// Prints a library error with miette's graphical report; the exit code of every failed command.
fn fail(err: impl miette::Diagnostic + Send + Sync + 'static) -> ExitCode {
    eprintln!("{:?}", miette::Report::new(err));
    ExitCode::from(1)
}

fn io_fail(path: &std::path::Path, what: &str, err: std::io::Error) -> ExitCode {
    eprintln!("error: cannot {what} {}: {err}", path.display());
    ExitCode::from(1)
}

pub fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Gantt {
            schedule,
            output,
            plan,
            label_arg,
            width,
            title,
        } => {
            let text = match std::fs::read_to_string(&schedule) {
                Ok(t) => t,
                Err(e) => return io_fail(&schedule, "read", e),
            };
            let name = schedule.display().to_string();
            let s = match aerie::temporal::Schedule::from_json(&name, &text, plan) {
                Ok(s) => s,
                Err(e) => return fail(e),
            };
            let options = aerie::report::gantt::Options {
                width,
                label_arg,
                title,
            };
            match std::fs::write(&output, aerie::report::gantt::svg(&s, &options)) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => io_fail(&output, "write", e),
            }
        }
    }
}
