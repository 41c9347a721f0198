//! `aerie assemble`: the assembly planner.

use aerie::assembly;
use std::path::PathBuf;

pub fn assemble(
    scene: Option<PathBuf>,
    output: Option<PathBuf>,
    check: bool,
) -> miette::Result<()> {
    let scene = match &scene {
        Some(path) => aerie::scene::load(path)?,
        None => aerie::scene::arcas11(),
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
