//! `aerie allocate`: task allocation. Argument handling, the progress bar and printing only.

use super::mission::{Objective, best};
use super::numbers;
use aerie::allocation::exact::{self, ExactSettings};
use aerie::allocation::{self, AllocationProgress, Model, Settings, SetupPhase};
use aerie::mission::{Limits, MissionDomain, optimise};
use aerie::output::{Outputs, count};
use aerie::{assembly, scene};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// Allocate the assembly tasks to the UAVs (by default for the least makespan of the timed
/// plan, as `aerie mission`; or the paper's travel and balance) and write allocation.json: the
/// UAV, or the two UAVs, that carry each part, each UAV's route and the score.
#[derive(Args, Debug)]
pub struct AllocateArgs {
    /// Scene file (TOML) with its site and fleet; without it, the embedded `problems/arcas11`.
    scene: Option<PathBuf>,
    /// The assembly plan (XML of `aerie assemble`); without it, the assembly planner runs.
    #[arg(long, value_name = "PLAN.xml")]
    assembly: Option<PathBuf>,
    /// Fly this many UAVs (1 to 10000): the scene's first N, or more made from its own (as
    /// `aerie mission --uavs N`).
    #[arg(long, value_name = "N", value_parser = numbers::fleet)]
    uavs: Option<usize>,
    /// Where to write allocation.json (default: standard output).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Seed of the local search: the same seed gives the same allocation.
    #[arg(long, default_value_t = Settings::default().seed)]
    seed: u64,
    /// Seconds of travel one unit of the balance penalty costs (0 to 1e9).
    #[arg(long, value_name = "SECS", value_parser = numbers::balance_weight)]
    #[arg(default_value_t = Settings::default().balance_weight)]
    balance_weight: f64,
    /// Late Acceptance's history length, 1 to 16777216 (default: 400 for travel-balance,
    /// 20000 for makespan).
    #[arg(long, value_name = "STEPS", value_parser = numbers::history)]
    history: Option<usize>,
    /// Stop the local search after this many steps (default: 200000 for travel-balance and
    /// the travel + balance start of --exact; 400000 in each of the makespan objective's 4
    /// runs) ...
    #[arg(long, value_name = "N", visible_alias = "allocation-steps")]
    steps: Option<u64>,
    /// ... after this many steps without improvement (default: 20000; 200000 for makespan) ...
    #[arg(long, value_name = "N")]
    unimproved: Option<u64>,
    /// ... or after this many seconds from the command's start, its setup included (0 to 1e9;
    /// 0: the first allocation built, whatever the setup takes).
    #[arg(long, value_name = "SECS", visible_alias = "allocation-time-limit")]
    #[arg(value_parser = numbers::seconds, default_value_t = Settings::default().time_limit)]
    time_limit: f64,
    /// What the allocation minimises (as `aerie mission`): the makespan of the timed plan
    /// (then travel and balance), searched on the mission's timing model, allocations and part
    /// orders, the result planned by the HTN planner, which must agree; or the paper's travel
    /// time and balance.
    #[arg(long, value_enum, default_value_t = Objective::Makespan)]
    objective: Objective,
    /// With the makespan objective: keep the domain's own order of the parts (search the
    /// allocation only, not the problem's `priority` facts).
    #[arg(long)]
    domain_order: bool,
    /// Prove the least makespan over every allocation and part order (branch and bound from
    /// the travel + balance result, both within `--time-limit` seconds), or say how far the
    /// proof got: its best allocation and bound, and which of the two the limit stopped.
    #[arg(long, conflicts_with_all = ["domain_order", "objective"])]
    exact: bool,
    /// No progress bar (there is none anyway when standard error is not a terminal).
    #[arg(long)]
    no_progress: bool,
}

pub fn allocate(args: AllocateArgs) -> Result<(), aerie::Error> {
    // The time limit counts from here: reading the scene and the plan, the replay or the
    // assembly planner, the model and the planner's problem too.
    let since = Instant::now();
    let scene = match &args.scene {
        Some(path) => scene::load_mission(path)?,
        None => scene::arcas11_mission(),
    };
    let inputs = args
        .scene
        .iter()
        .chain(&args.assembly)
        .map(PathBuf::as_path);
    let mut outputs = Outputs::new(inputs.chain(scene.mesh_files()));
    let slot = args
        .output
        .as_deref()
        .map(|p| outputs.claim(p))
        .transpose()?;
    let scene = match args.uavs {
        Some(n) => scene.with_fleet(n)?,
        None => scene,
    };
    // The exact mode's local search is its travel + balance start.
    let defaults = match args.exact {
        true => Settings::default(),
        false => args.objective.settings(args.domain_order)?,
    };
    let settings = Settings {
        seed: args.seed,
        balance_weight: args.balance_weight,
        history: args.history.unwrap_or(defaults.history),
        step_limit: args.steps.unwrap_or(defaults.step_limit),
        unimproved_limit: args.unimproved.unwrap_or(defaults.unimproved_limit),
        time_limit: args.time_limit,
        since: Some(since),
        ..defaults
    };
    aerie::mission::check_reach(&scene)?;
    let until = settings.setup_deadline();
    let plan = match &args.assembly {
        Some(path) => {
            let text = aerie::input::read_to_string(path).map_err(|error| {
                allocation::AllocationError::Io {
                    path: path.display().to_string(),
                    error,
                }
            })?;
            let names: Vec<String> = scene.parts.iter().map(|p| p.name.clone()).collect();
            let shown = path.display().to_string();
            let plan = assembly::xml::from_xml(&text, &shown, Some(&names))?;
            // A plan from a file may have been edited by hand: replayed as `assemble --check`.
            assembly::replay_until(&scene, &plan, until).map_err(|e| match e {
                assembly::AssemblyError::Replay { assembled, moved } => {
                    allocation::AllocationError::PlanDoesNotStand {
                        path: shown,
                        assembled,
                        moved,
                    }
                    .into()
                }
                e => in_setup(e, &settings, SetupPhase::Replay),
            })?;
            plan
        }
        None => {
            let planned = assembly::plan_until(&scene, until);
            planned
                .map_err(|e| in_setup(e, &settings, SetupPhase::Assembly))?
                .plan
        }
    };
    let model = Model::new(&scene, &plan)?;
    settings.check_time(SetupPhase::Model)?;
    let bar = (!args.no_progress && std::io::stderr().is_terminal()).then(|| {
        let bar = ProgressBar::new(settings.step_limit);
        bar.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} steps {msg}")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        bar
    });
    let mut report = |p: &AllocationProgress| {
        if let Some(bar) = &bar {
            bar.set_position(p.step);
            bar.set_message(best(p));
        }
    };
    let makespan = args.exact || args.objective == Objective::Makespan;
    let domain = makespan.then(MissionDomain::embedded).transpose()?;
    let cost = match &domain {
        Some(d) => Some(optimise::PlannerCost::new(
            d,
            &scene,
            &plan,
            &model,
            Limits::default(),
        )?),
        None => None,
    };
    settings.check_time(SetupPhase::PlannerCost)?;
    let mut found = String::new();
    let solved = match &cost {
        None => allocation::solve(&model, &settings, None, &mut report)?,
        Some(cost) if args.exact => {
            let limits = ExactSettings {
                time_limit: args.time_limit,
                since: Some(since),
                ..ExactSettings::default()
            };
            let done = exact::allocate(&model, &limits, &settings, Some(cost), &mut report)?;
            let e = &done.exact;
            let best = match &e.best {
                Some((_, makespan)) => format!(
                    "makespan {makespan:.1} s, bound {:.1} s (gap {:.1}%; ",
                    e.bound,
                    100.0 * allocation::bounds::gap(*makespan, e.bound)
                ),
                None => format!("no mission found, bound {:.1} s (", e.bound),
            };
            found = format!(
                "; exact: {}, {best}before the search {:.1} s), {}, {:.3} s",
                match e.stopped_by {
                    None => "proven optimal".to_string(),
                    Some(stop) => format!("proof not finished, stopped by {}", stop.describe()),
                },
                e.root.value,
                count(e.nodes, "node"),
                done.solved.construction_seconds + done.solved.search_seconds
            );
            done.solved
        }
        Some(cost) => {
            // Before the search, within the limit (`until`): the search has what the bound left.
            let limited = allocation::bounds::lower_bound_within(&model, args.time_limit, until);
            let o = optimise::optimise(cost, &model, &settings, &mut report)?;
            let tb = o.travel_balance;
            let mut solved = o.solved;
            solved.allocation.bound = limited.as_ref().and_then(allocation::json::CutBound::of);
            found = match (o.makespan, limited) {
                (Some(m), Some(b)) => format!(
                    "; makespan {m:.1} s ({}; travel + balance's allocation: {tb}), bound \
                     {:.1} s{}, gap {:.1}%",
                    o.scored_by.describe(),
                    b.bound.value,
                    match b.stopped_by {
                        None => String::new(),
                        stop => format!(" ({})", super::mission::cut(stop, "")),
                    },
                    100.0 * b.bound.gap(m)
                ),
                (Some(m), None) => format!(
                    "; makespan {m:.1} s ({}; travel + balance's allocation: {tb}), no bound \
                     (more than {} ways to carry the parts)",
                    o.scored_by.describe(),
                    allocation::bounds::MAX_WAYS
                ),
                (None, _) => format!("; no plan (travel + balance's allocation: {tb})"),
            };
            solved
        }
    };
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
    let counts: Vec<String> = a
        .routes
        .iter()
        .map(|r| format!("{} {}", r.uav, r.visits.len()))
        .collect();
    let counts = super::summary::listed(&counts, "UAVs", || {
        let hidden = &a.routes[super::summary::SHOWN..];
        let busy = hidden.iter().filter(|r| !r.visits.is_empty()).count();
        let place = match &args.output {
            Some(p) => p.display().to_string(),
            None => "the JSON above".to_string(),
        };
        format!("{busy} of them with tasks: every route in {place}")
    });
    let searched = match &a.search {
        Some(search) => format!(
            "{}, stopped by {}; {:.3} s",
            count(search.steps, "step"),
            search.stopped_by.describe(),
            solved.construction_seconds + solved.search_seconds
        ),
        None => "branch and bound".to_string(),
    };
    eprintln!(
        "{}: {}, {}, {}; travel {:.1} s, balance {} (tasks: {}); {searched}{found}",
        a.scene,
        count(model.parts.len(), "part"),
        count(model.tasks.len(), "task"),
        count(model.uavs.len(), "UAV"),
        a.score.travel,
        a.score.balance,
        counts,
    );
    Ok(())
}

/// An assembly error, or the time limit's own when it stopped the assembly planner or the
/// replay (the scene's `time_limit` and the command's end them alike): the command's limit
/// once it has run out.
fn in_setup(e: assembly::AssemblyError, settings: &Settings, phase: SetupPhase) -> aerie::Error {
    let timed_out = matches!(
        &e,
        assembly::AssemblyError::Limit {
            limit: assembly::AssemblyLimit::Time { .. },
            ..
        }
    );
    match settings.check_time(phase) {
        Err(limit) if timed_out => limit.into(),
        _ => e.into(),
    }
}
