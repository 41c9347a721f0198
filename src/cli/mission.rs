//! `aerie mission`: the whole pipeline. Argument handling, progress, writing the six files of
//! the stages and the report's three, and the summary only; the work is `aerie::mission::run`.

use super::numbers;
use super::report::ColourArg;
use aerie::allocation::Settings;
use aerie::allocation::exact::ExactSettings;
use aerie::error::UsageError;
use aerie::mission::{self, Allocator, Event, Limits, Mission, MissionOptions, Stage};
use aerie::output::{OutputError, Outputs, count};
use aerie::scene;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Plan a whole mission: assembly plan, allocation, JSHOP2 problem, timed plan (HTN + MTP),
/// schedule and Gantt chart, written to a folder with the site, the structure and an HTML replay
/// (exit codes: 0 ok, 1 error, 2 bad command line, 3 no assembly sequence or a fleet that
/// cannot build the structure, 4 a limit stopped the assembly planner or the HTN search).
#[derive(Args, Debug)]
pub struct MissionArgs {
    /// Scene file (TOML); without it, the embedded `problems/arcas11` scene.
    scene: Option<PathBuf>,
    /// Fly this many UAVs (1 to 10000): the scene's first N, or, for more, copies of its UAVs
    /// with new homes.
    #[arg(long, value_name = "N", value_parser = numbers::fleet)]
    uavs: Option<usize>,
    /// Seed of the allocation's local search: the same seed gives the same files.
    #[arg(long, default_value_t = Settings::default().seed)]
    seed: u64,
    /// The folder for the nine files (created if needed); default `out/SCENE-NAME`.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Stop the allocation's local search after this many steps (default: 200000 for
    /// travel-balance; 400000 in each of the makespan objective's 4 runs).
    #[arg(long, value_name = "N")]
    allocation_steps: Option<u64>,
    /// ... or after this many seconds (0 to 1e9; 0: the first allocation built).
    #[arg(long, value_name = "SECS", value_parser = numbers::seconds)]
    #[arg(default_value_t = Settings::default().time_limit)]
    allocation_time_limit: f64,
    /// What the allocation minimises: the makespan of the timed plan (then travel and
    /// balance), searched on the mission's timing model, allocations and part orders, the
    /// result planned by the HTN planner, which must agree; or the paper's travel time and
    /// balance.
    #[arg(long, value_enum, default_value_t = Objective::Makespan)]
    objective: Objective,
    /// With the makespan objective: keep the domain's own order of the parts (search the
    /// allocation only, not the problem's `priority` facts).
    #[arg(long)]
    domain_order: bool,
    /// Prove the least makespan over every allocation and part order (branch and bound from
    /// the travel + balance result, both within `--allocation-time-limit` seconds), or say how
    /// far the proof got: its best mission and bound, and which of the two the limit stopped.
    #[arg(long, conflicts_with_all = ["domain_order", "objective"])]
    exact: bool,
    /// Stop the HTN search after this many seconds ...
    #[arg(long, value_name = "SECS", value_parser = numbers::seconds)]
    #[arg(default_value_t = Limits::default().time.as_secs_f64())]
    plan_time_limit: f64,
    /// ... or this many nodes.
    #[arg(long, value_name = "N", default_value_t = Limits::default().nodes)]
    max_nodes: u64,
    /// Colour the parts of structure.svg by assembly level or by UAV.
    #[arg(long, value_enum, default_value_t = ColourArg::Level)]
    colour: ColourArg,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
    /// No progress display (there is none anyway when standard error is not a terminal).
    #[arg(long)]
    no_progress: bool,
}

/// The allocation's objective (`aerie mission` and `aerie allocate`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Objective {
    TravelBalance,
    Makespan,
}

impl Objective {
    /// The objective's search settings before the command line's: the paper's defaults, or
    /// the makespan objective's ([`mission::optimise::settings`]), with the domain's order of
    /// parts kept for `--domain-order`, which only the makespan objective searches.
    pub(crate) fn settings(self, domain_order: bool) -> Result<Settings, aerie::Error> {
        match self {
            Objective::TravelBalance if domain_order => Err(UsageError::DomainOrder.into()),
            Objective::TravelBalance => Ok(Settings::default()),
            Objective::Makespan => Ok(Settings {
                orders: !domain_order,
                ..mission::optimise::settings()
            }),
        }
    }
}

/// How a summary says that a limit cut a bound short (after `before`; "" for a complete
/// bound).
pub(crate) fn cut(
    stopped_by: Option<aerie::allocation::bounds::BoundStop>,
    before: &str,
) -> String {
    match stopped_by {
        None => String::new(),
        Some(stop) => format!(
            "{before}cut short by {}: the largest proven by then",
            stop.describe()
        ),
    }
}

/// The progress bar's message: the best makespan so far (the makespan objective) or travel.
pub(crate) fn best(p: &aerie::allocation::AllocationProgress) -> String {
    match p.best.cost {
        Some(makespan) => format!("best makespan {makespan:.1} s"),
        None => format!("best travel {:.1} s", p.best.travel),
    }
}

/// Runs the mission; its errors' exit codes (3 no assembly sequence, or the fleet cannot build
/// the structure: a part too heavy, a battery too small, no plan; 4 a limit of the assembly
/// planner or of the HTN search) are [`aerie::Error::kind`]'s.
pub fn mission(args: &MissionArgs) -> Result<(), aerie::Error> {
    let scene = match &args.scene {
        Some(path) => scene::load_mission(path)?,
        None => scene::arcas11_mission(),
    };
    let defaults = args.objective.settings(args.domain_order)?;
    let settings = Settings {
        seed: args.seed,
        step_limit: args.allocation_steps.unwrap_or(defaults.step_limit),
        time_limit: args.allocation_time_limit,
        ..defaults
    };
    let exact = ExactSettings {
        time_limit: args.allocation_time_limit,
        ..ExactSettings::default()
    };
    let options = MissionOptions {
        uavs: args.uavs,
        allocator: match args.objective {
            _ if args.exact => Allocator::Exact(exact),
            Objective::TravelBalance => Allocator::Solve(settings),
            Objective::Makespan => Allocator::Optimise(settings),
        },
        limits: Limits {
            time: Duration::from_secs_f64(args.plan_time_limit),
            nodes: args.max_nodes,
        },
        domain: None,
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scene.name));
    // The nine outputs are claimed before the work, so that one that would overwrite an input
    // (the scene or one of its meshes, also through a link) is refused at once, not after a
    // long run, and so is a folder that is a file (or would be made under one); they are
    // written only when all of them are ready.
    if let Some(file) = out.ancestors().find(|a| a.exists()).filter(|a| !a.is_dir()) {
        let path = file.display().to_string();
        return Err(OutputError::NotAFolder { path }.into());
    }
    let inputs = args.scene.iter().map(PathBuf::as_path);
    let mut files = Outputs::new(inputs.chain(scene.mesh_files()));
    let mut slots = Vec::new();
    for name in mission::FILES.into_iter().chain(aerie::report::FIGURES) {
        slots.push((name, files.claim(&out.join(name))?));
    }
    let show = !args.quiet && !args.no_progress && std::io::stderr().is_terminal();
    let mut bar = StageBar::new(show, options_steps(&options));
    let m = mission::run(&scene, &options, &mut |e| bar.event(e))?;
    bar.clear();
    let report = m.report(&aerie::report::ReportOptions {
        colour: args.colour.into(),
    })?;
    for (name, text) in m.files().into_iter().chain(report) {
        if let Some((_, slot)) = slots.iter().find(|(n, _)| *n == name) {
            files.set(*slot, text);
        }
    }
    std::fs::create_dir_all(&out).map_err(|e| OutputError::Io {
        path: out.display().to_string(),
        error: e.into(),
    })?;
    let written = files.commit()?;
    if !args.quiet {
        print!("{}", summary(&m, &out, &written));
    }
    Ok(())
}

fn options_steps(options: &MissionOptions) -> u64 {
    match &options.allocator {
        Allocator::Solve(s) | Allocator::Optimise(s) => s.step_limit,
        Allocator::Given(_) | Allocator::Exact(_) => 0,
    }
}

/// What `aerie mission` shows on a terminal while it runs: a spinner naming the running stage
/// ([`Event::Started`]), and during the allocation its steps as a bar with the best result so
/// far ([`Event::Allocation`]).
struct StageBar {
    bar: Option<ProgressBar>,
    steps: u64,
}

impl StageBar {
    fn new(show: bool, steps: u64) -> StageBar {
        StageBar {
            bar: show.then(ProgressBar::new_spinner),
            steps,
        }
    }

    fn event(&mut self, e: Event<'_>) {
        let Some(bar) = &self.bar else { return };
        match e {
            Event::Started(Stage::Allocation) => {
                bar.set_length(self.steps);
                bar.set_position(0);
                bar.set_style(
                    ProgressStyle::with_template("allocation [{bar:30}] {pos}/{len} steps {msg}")
                        .expect("a valid template")
                        .progress_chars("=> "),
                );
            }
            Event::Started(stage) => {
                bar.set_style(
                    ProgressStyle::with_template("{spinner} {msg} {elapsed}")
                        .expect("a valid template"),
                );
                bar.set_message(stage.name());
                bar.enable_steady_tick(Duration::from_millis(120));
            }
            Event::Allocation(p) => {
                bar.set_position(p.step);
                bar.set_message(best(p));
            }
            Event::Finished(..) => {}
        }
    }

    fn clear(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// The summary printed after a mission has written the files `written` into `out`.
fn summary(m: &Mission, out: &Path, written: &[PathBuf]) -> String {
    use super::summary::SHOWN;
    use std::fmt::Write as _;
    let s = &m.schedule;
    let mut text = String::new();
    let steps = s.schedule.steps.len();
    let _ = writeln!(
        text,
        "{}: {}, {}",
        m.scene.name,
        count(m.scene.parts.len(), "part"),
        count(m.scene.uavs.len(), "UAV"),
    );
    let _ = writeln!(
        text,
        "makespan {:.1} s, total flight time {:.1} s, {} ({})",
        s.schedule.makespan,
        s.total_flight,
        count(steps, "timed step"),
        count(m.plan_nodes, "search node")
    );
    let makespan = s.schedule.makespan;
    if let Some(b) = &m.bound {
        let _ = match &m.allocation.exact {
            Some(e) => writeln!(
                text,
                "lower bound {:.1} s ({}; before the search {:.1} s: chain {:.1}, work {:.1}, \
                 pairs {:.1}): gap {:.1}%",
                e.bound,
                match e.stopped_by {
                    None => "proven optimal",
                    Some(_) => "proof not finished",
                },
                b.value,
                b.chain,
                b.work,
                b.pairs,
                100.0 * aerie::allocation::bounds::gap(makespan, e.bound)
            ),
            None => writeln!(
                text,
                "lower bound {:.1} s (chain {:.1}, work {:.1}, pairs {:.1}{}): gap {:.1}%",
                b.value,
                b.chain,
                b.work,
                b.pairs,
                cut(m.allocation.bound.as_ref().map(|c| c.stopped_by), "; "),
                100.0 * b.gap(makespan)
            ),
        };
    }
    if let Some(e) = &m.allocation.exact {
        let _ = writeln!(
            text,
            "exact search: {}, {} ({} cut by the bound, {} by dominance), {}",
            match e.stopped_by {
                None => "complete".to_string(),
                Some(stop) => format!("stopped by {}", stop.describe()),
            },
            count(e.nodes, "node"),
            e.cut_by_bound,
            e.cut_by_dominance,
            count(e.improvements, "improvement")
        );
    }
    let mut compared = Vec::new();
    if let Some(by) = m.scored_by {
        compared.push(by.describe().to_string());
    }
    if let Some(tb) = m.travel_balance {
        compared.push(format!("travel + balance's allocation {tb}"));
    }
    if let Some(l4) = m.listing4 {
        compared.push(format!("Listing 4's allocation {l4:.1} s"));
    }
    if !compared.is_empty() {
        let _ = writeln!(
            text,
            "objective {}{}: makespan {makespan:.1} s; {}",
            m.allocation.objective.name,
            if m.allocation.exact.is_some() {
                " (exact)"
            } else {
                ""
            },
            compared.join("; ")
        );
    }
    let _ = writeln!(
        text,
        "{:<8} {:>5} {:>10} {:>10} {:>10} {:>16}",
        "uav", "tasks", "busy s", "flight s", "idle s", "battery used"
    );
    for (u, scene_uav) in s.uavs.iter().zip(&m.scene.uavs).take(SHOWN) {
        let _ = writeln!(
            text,
            "{:<8} {:>5} {:>10.1} {:>10.1} {:>10.1} {:>9.1} / {}",
            u.uav,
            u.parts.len(),
            u.busy,
            u.flight,
            u.idle,
            u.battery_used,
            scene_uav.battery
        );
    }
    if let Some(hidden) = s.uavs.get(SHOWN..).filter(|h| !h.is_empty()) {
        let busy = hidden.iter().filter(|u| !u.parts.is_empty()).count();
        let _ = writeln!(
            text,
            "… and {} more UAVs ({busy} of them with tasks): every UAV's figures in schedule.json",
            hidden.len()
        );
    }
    let stages: Vec<String> = m
        .times
        .iter()
        .map(|(stage, t)| format!("{} {:.1} ms", stage.name(), t.as_secs_f64() * 1e3))
        .collect();
    let total: Duration = m.times.iter().map(|(_, t)| *t).sum();
    let _ = writeln!(
        text,
        "stages: {}; total {:.1} ms",
        stages.join(", "),
        total.as_secs_f64() * 1e3
    );
    let names: Vec<String> = written
        .iter()
        .map(|p| {
            p.file_name()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    let _ = writeln!(
        text,
        "wrote {} files in {}: {}",
        names.len(),
        out.display(),
        names.join(", ")
    );
    text
}
