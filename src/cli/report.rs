//! `aerie report`: redraw the pictures of a mission (site.svg, structure.svg, report.html)
//! from its output folder. Argument handling and writing only; the work is `aerie::report`.

use aerie::output::Outputs;
use aerie::report::{self, Colouring};
use aerie::scene;
use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// `--colour level|uav`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ColourArg {
    /// By assembly level.
    #[default]
    Level,
    /// By the UAVs that carry each part.
    Uav,
}

impl From<ColourArg> for Colouring {
    fn from(c: ColourArg) -> Colouring {
        match c {
            ColourArg::Level => Colouring::Level,
            ColourArg::Uav => Colouring::Uav,
        }
    }
}

/// Draw a mission's site (site.svg), structure (structure.svg) and the HTML replay
/// (report.html) from the folder `aerie mission` wrote, into that folder.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// The mission's output folder.
    dir: PathBuf,
    /// The scene the mission flew (its files hold no part geometry); without it, the embedded
    /// `problems/arcas11` scene.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Colour the structure's parts by assembly level or by UAV.
    #[arg(long, value_enum, default_value_t = ColourArg::Level)]
    colour: ColourArg,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
}

pub fn report(args: &ReportArgs) -> Result<(), aerie::Error> {
    let scene = match &args.scene {
        Some(path) => scene::load_mission(path)?,
        None => scene::arcas11_mission(),
    };
    let folder = report::read::folder(&args.dir, &scene)?;
    let options = report::ReportOptions {
        colour: args.colour.into(),
    };
    let inputs = folder
        .files
        .iter()
        .map(PathBuf::as_path)
        .chain(args.scene.as_deref())
        .chain(scene.mesh_files());
    let mut files = Outputs::new(inputs);
    for (name, text) in report::figures(&folder.mission(), &options)? {
        let slot = files.claim(&args.dir.join(name))?;
        files.set(slot, text);
    }
    let written = files.commit()?;
    if !args.quiet {
        for path in written {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}
