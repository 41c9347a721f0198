//! `aerie allocate`: task allocation. Argument handling, the progress bar and printing only.

use aerie::allocation::{self, Model, Progress, Settings};
use aerie::output::Outputs;
use aerie::{assembly, scene};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;

/// Allocate the assembly tasks to the UAVs (First Fit Decreasing, then Late Acceptance) and
/// write allocation.json: the UAV(s) that carry each part, each UAV's route and the score.
#[derive(Args, Debug)]
pub struct AllocateArgs {
    /// Scene file (TOML) with its site and fleet; without it, the embedded `problems/arcas11`.
    scene: Option<PathBuf>,
    /// The assembly plan (XML of `aerie assemble`); without it, the assembly planner runs.
    #[arg(long, value_name = "PLAN.xml")]
    assembly: Option<PathBuf>,
    /// Fly this many UAVs: the scene's first N, or more made from its own (as `aerie mission
    /// --uavs N`).
    #[arg(long, value_name = "N")]
    uavs: Option<usize>,
    /// Where to write allocation.json (default: standard output).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Seed of the local search: the same seed gives the same allocation.
    #[arg(long, default_value_t = Settings::default().seed)]
    seed: u64,
    /// Seconds of travel one unit of the balance penalty costs.
    #[arg(long, default_value_t = Settings::default().balance_weight)]
    balance_weight: f64,
    /// Late Acceptance's history length.
    #[arg(long, default_value_t = Settings::default().history)]
    history: usize,
    /// Stop the local search after this many steps ...
    #[arg(long, default_value_t = Settings::default().step_limit)]
    steps: u64,
    /// ... after this many steps without improvement ...
    #[arg(long, default_value_t = Settings::default().unimproved_limit)]
    unimproved: u64,
    /// ... or after this many seconds.
    #[arg(long, default_value_t = Settings::default().time_limit)]
    time_limit: f64,
    /// No progress bar (there is none anyway when standard error is not a terminal).
    #[arg(long)]
    no_progress: bool,
}

pub fn allocate(args: AllocateArgs) -> Result<(), aerie::Error> {
    let mut outputs = Outputs::new(args.scene.iter().chain(&args.assembly));
    let slot = args
        .output
        .as_deref()
        .map(|p| outputs.claim(p))
        .transpose()?;
    let scene = match &args.scene {
        Some(path) => scene::load_mission(path)?,
        None => scene::arcas11_mission(),
    };
    let scene = match args.uavs {
        Some(n) => scene.with_fleet(n)?,
        None => scene,
    };
    let plan = match &args.assembly {
        Some(path) => {
            let text = aerie::input::read_to_string(path).map_err(|e| {
                allocation::AllocationError::Io {
                    path: path.display().to_string(),
                    message: e.reason(),
                }
            })?;
            let names: Vec<String> = scene.parts.iter().map(|p| p.name.clone()).collect();
            assembly::xml::from_xml(&text, &path.display().to_string(), Some(&names))?
        }
        None => assembly::plan(&scene)?.plan,
    };
    let model = Model::new(&scene, &plan)?;
    let settings = Settings {
        seed: args.seed,
        balance_weight: args.balance_weight,
        history: args.history,
        step_limit: args.steps,
        unimproved_limit: args.unimproved,
        time_limit: args.time_limit,
        ..Settings::default()
    };
    let bar = (!args.no_progress && std::io::stderr().is_terminal()).then(|| {
        let bar = ProgressBar::new(settings.step_limit);
        bar.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} steps {msg}")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        bar
    });
    let mut report = |p: &Progress| {
        if let Some(bar) = &bar {
            bar.set_position(p.step);
            bar.set_message(format!("best travel {:.1} s", p.best.travel));
        }
    };
    let solved = allocation::solve(&model, &settings, None, &mut report)?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let json = allocation::json::to_json(&solved.allocation);
    match slot {
        Some(slot) => {
            outputs.set(slot, json);
            outputs.commit()?;
        }
        None => print!("{json}"),
    }
    let a = &solved.allocation;
    let search = a
        .search
        .as_ref()
        .expect("a solved allocation has its search");
    let counts: Vec<String> = a
        .routes
        .iter()
        .map(|r| format!("{} {}", r.uav, r.visits.len()))
        .collect();
    eprintln!(
        "{}: {} parts, {} tasks, {} UAVs; travel {:.1} s, balance {} (tasks: {}); \
         {} steps, stopped by {}; {:.3} s",
        a.scene,
        model.parts.len(),
        model.tasks.len(),
        model.uavs.len(),
        a.score.travel,
        a.score.balance,
        counts.join(", "),
        search.steps,
        search.stopped_by.describe(),
        solved.construction_seconds + solved.search_seconds
    );
    Ok(())
}
