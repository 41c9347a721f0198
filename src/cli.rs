//! Command-line interface: clap subcommands and argument handling only; every subcommand calls
//! one entry point of a library module.

use aerie::assembly;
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
}

pub fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Assemble {
            scene,
            output,
            check,
        } => assemble(scene, output, check),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::FAILURE
        }
    }
}

fn assemble(scene: Option<PathBuf>, output: Option<PathBuf>, check: bool) -> miette::Result<()> {
    let scene = match &scene {
        Some(path) => assembly::scene::load(path)?,
        None => assembly::scene::parse(
            assembly::ARCAS11,
            "problems/arcas11/scene.toml (embedded)",
            ".".as_ref(),
        )?,
    };
    let planned = assembly::plan(&scene)?;
    let s = &planned.stats;
    let xml = assembly::xml::to_xml(&planned.plan);
    match &output {
        Some(path) => {
            std::fs::write(path, &xml).map_err(|e| miette::miette!("{}: {e}", path.display()))?
        }
        None => print!("{xml}"),
    }
    eprintln!(
        "{}: {} parts, {} levels, widest level {}, {} stability checks (median {:.2} ms), {:.3} s",
        scene.name,
        s.parts,
        s.levels,
        s.widest_level,
        s.checks,
        s.median_check * 1e3,
        s.seconds
    );
    if check {
        let checks = assembly::replay(&scene, &planned.plan)?;
        eprintln!(
            "check: every prefix and every operation's partial structure stands ({checks} simulations)"
        );
    }
    Ok(())
}
