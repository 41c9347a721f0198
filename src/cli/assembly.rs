//! `aerie assemble`: the assembly planner.

use super::Exit;
use aerie::assembly::{self, AssemblyError};
use aerie::output::Outputs;
use std::path::PathBuf;

/// Exit code 3 when the structure has no assembly sequence, 4 when the search stopped on a
/// limit, 1 for every other error.
pub fn assemble(scene: Option<PathBuf>, output: Option<PathBuf>, check: bool) -> Exit {
    match run(scene, output, check) {
        Ok(()) => Exit::Ok,
        Err(e) => {
            let exit = match e.downcast_ref::<AssemblyError>() {
                Some(AssemblyError::NoSequence { .. }) => Exit::NoResult,
                Some(AssemblyError::Limit { .. }) => Exit::Limit,
                _ => Exit::Error,
            };
            eprintln!("{e:?}");
            exit
        }
    }
}

fn run(scene: Option<PathBuf>, output: Option<PathBuf>, check: bool) -> miette::Result<()> {
    let mut outputs = Outputs::new(&scene);
    let slot = output.as_deref().map(|p| outputs.claim(p)).transpose()?;
    let scene = match &scene {
        Some(path) => aerie::scene::load(path)?,
        None => aerie::scene::arcas11(),
    };
    let planned = assembly::plan(&scene)?;
    let s = &planned.stats;
    let xml = assembly::xml::to_xml(&planned.plan);
    let checks = check
        .then(|| assembly::replay(&scene, &planned.plan))
        .transpose()?;
    match slot {
        Some(slot) => {
            outputs.set(slot, xml);
            outputs.commit()?;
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
    if let Some(checks) = checks {
        eprintln!(
            "check: every prefix and every operation's partial structure stands ({checks} simulations)"
        );
    }
    Ok(())
}
