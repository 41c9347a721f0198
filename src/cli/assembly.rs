//! `aerie assemble`: the assembly planner.

use aerie::assembly;
use aerie::output::{Outputs, count};
use std::path::PathBuf;

/// Plans and writes the assembly; its errors' exit codes (3 no assembly sequence, 4 a limit
/// of the scene's `[planner]`) are [`aerie::Error::kind`]'s.
pub fn assemble(
    scene: Option<PathBuf>,
    output: Option<PathBuf>,
    check: bool,
) -> Result<(), aerie::Error> {
    let file = scene;
    let mut scene = match &file {
        Some(path) => aerie::scene::load(path)?,
        None => aerie::scene::arcas11(),
    };
    let mut outputs = Outputs::new(file.iter().map(PathBuf::as_path).chain(scene.mesh_files()));
    let slot = output.as_deref().map(|p| outputs.claim(p)).transpose()?;
    let start = std::time::Instant::now();
    let planned = assembly::plan(&scene)?;
    let s = &planned.stats;
    let xml = assembly::xml::to_xml(&planned.plan);
    // The replay has what is left of the scene's one time limit.
    scene.time_spent += start.elapsed();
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
        "{}: {}, {}, widest level {}, {} (median {:.2} ms), {:.3} s",
        scene.name,
        count(s.parts, "part"),
        count(s.levels, "level"),
        s.widest_level,
        count(s.checks, "stability check"),
        s.median_check * 1e3,
        s.seconds
    );
    if let Some(checks) = checks {
        eprintln!(
            "check: every prefix and every operation's partial structure stands ({})",
            count(checks, "simulation")
        );
    }
    Ok(())
}
