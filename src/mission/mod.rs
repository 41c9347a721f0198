//! The whole mission (`aerie mission`): a scene in; its assembly plan, an allocation of the
//! tasks to UAVs, the JSHOP2 problem, the timed plan (HTN + Multi-Timeline Preprocessing), its
//! schedule and Gantt chart out, as data (the caller writes the files).
//!
//! ```no_run
//! use aerie::mission::{self, MissionOptions};
//! let scene = aerie::scene::arcas11_mission();
//! let m = mission::run(&scene, &MissionOptions::default(), &mut |_| {})?;
//! println!("makespan {} s", m.schedule.schedule.makespan);
//! for (file, text) in m.files() {
//!     std::fs::write(file, text)?;
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Stages, in order ([`Stage`]): the assembly planner ([`crate::assembly::plan`]); the
//! allocation ([`crate::allocation::solve`], or an allocation given as data); the problem
//! ([`problem::generate`], printed and read back); the plan ([`MissionDomain::plan`]); the
//! schedule ([`schedule::build`]); the Gantt chart ([`crate::report::gantt`]). Before planning,
//! every UAV must be able to fly the trip of each of its parts on a full battery.

pub mod error;
mod homes;
pub mod optimise;
mod planning;
pub mod problem;
mod reach;
pub mod schedule;

pub use error::MissionError;
pub use planning::{DOMAIN, DOMAIN_FILE, Limits, MissionDomain, Planned};
use reach::check_batteries;
pub use reach::{ReachStats, check_reach};
pub use schedule::{MissionSchedule, UavTotals};

use crate::allocation::bounds::{self, Bound};
use crate::allocation::exact::ExactSettings;
use crate::allocation::json::CutBound;
use crate::allocation::{self, Allocation, AllocationError, Model, Settings, SetupPhase, timing};
use crate::assembly::{self, AssemblyPlan};
use crate::output::count;
use crate::report::{self, gantt};
use crate::scene::Scene;
use crate::syntax::{Source, print};
use std::collections::HashMap;
use std::time::{Duration, Instant};

/// Width of the Gantt chart's time axis, pixels: wide enough for a part name over a 10 s
/// assembly step in a mission of 300 s (arcas11).
const GANTT_WIDTH: f64 = 1600.0;

/// Where the allocation comes from.
#[derive(Debug, Clone)]
pub enum Allocator {
    /// The paper's planner: First Fit Decreasing, then Late Acceptance.
    Solve(Settings),
    /// The makespan objective ([`optimise::optimise`], `aerie mission`'s default, with
    /// [`optimise::settings`]): Late Acceptance with the makespan as the first level of the
    /// score, on the timing model, its result planned by the HTN planner (the planner in the
    /// loop if it disagrees); with [`Settings::orders`], the part order too.
    Optimise(Settings),
    /// The exact mode ([`crate::allocation::exact`]): branch and bound over allocations and
    /// part orders from the travel + balance result, each new best planned by the HTN planner.
    Exact(ExactSettings),
    /// Given `(UAV, parts)` lists, as Listing 4's `assigned` facts (see
    /// [`crate::allocation::paper::ARCAS11`]).
    Given(Vec<problem::Assignment>),
}

impl Allocator {
    /// The same allocator, its time limit counted from `since` (the allocation stage's
    /// start: [`Settings::since`], [`ExactSettings::since`]) unless it already has a start.
    pub fn counted_from(&self, since: Instant) -> Allocator {
        let mut allocator = self.clone();
        match &mut allocator {
            Allocator::Solve(s) | Allocator::Optimise(s) => {
                s.since.get_or_insert(since);
            }
            Allocator::Exact(e) => {
                e.since.get_or_insert(since);
            }
            Allocator::Given(_) => {}
        }
        allocator
    }

    /// `Err(TimeLimitInSetup)` when its time limit ran out in `phase`, before the search
    /// ([`Settings::check_time`]).
    pub fn check_time(&self, phase: SetupPhase) -> Result<(), AllocationError> {
        match self {
            Allocator::Solve(s) | Allocator::Optimise(s) => s.check_time(phase),
            Allocator::Exact(e) => e.check_time(phase),
            Allocator::Given(_) => Ok(()),
        }
    }
}

/// The names of the six files of [`Mission::files`], in order: known before the mission runs,
/// so that a caller can check its outputs first.
pub const FILES: [&str; 6] = [
    "assembly_plan.xml",
    "allocation.json",
    "problem.jshop",
    "plan.txt",
    "schedule.json",
    "gantt.svg",
];

/// How to run a mission. The default allocator is the paper's (travel + balance, cheap);
/// `aerie mission`'s is the makespan objective,
/// `Allocator::Optimise(optimise::settings())`.
#[derive(Debug, Clone)]
pub struct MissionOptions {
    /// Fly a fleet of this many UAVs made from the scene's ([`Scene::with_fleet`]).
    pub uavs: Option<usize>,
    pub allocator: Allocator,
    pub limits: Limits,
    /// The clean domain to plan with; `None`: the embedded [`DOMAIN`].
    pub domain: Option<Source>,
}

impl Default for MissionOptions {
    fn default() -> Self {
        MissionOptions {
            uavs: None,
            allocator: Allocator::Solve(Settings::default()),
            limits: Limits::default(),
            domain: None,
        }
    }
}

/// The stages of a mission, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stage {
    Assembly,
    Allocation,
    Problem,
    Plan,
    Schedule,
    Gantt,
}

impl Stage {
    pub const ALL: [Stage; 6] = [
        Stage::Assembly,
        Stage::Allocation,
        Stage::Problem,
        Stage::Plan,
        Stage::Schedule,
        Stage::Gantt,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Stage::Assembly => "assembly",
            Stage::Allocation => "allocation",
            Stage::Problem => "problem",
            Stage::Plan => "plan",
            Stage::Schedule => "schedule",
            Stage::Gantt => "gantt",
        }
    }
}

/// What [`run`] reports while it works.
#[derive(Debug, Clone, Copy)]
pub enum Event<'a> {
    Started(Stage),
    Finished(Stage, Duration),
    /// The allocation's search, after its construction and every 1024 steps.
    Allocation(&'a allocation::AllocationProgress),
}

/// Everything a mission produced.
#[derive(Debug, Clone)]
pub struct Mission {
    /// The scene as flown (with the fleet of [`MissionOptions::uavs`]), its
    /// [`Scene::time_spent`] counting the assembly stage too (the report has what is left).
    pub scene: Scene,
    pub assembly: assembly::PlannedAssembly,
    pub allocation: Allocation,
    /// problem.jshop: the generated problem, as printed.
    pub problem: String,
    /// plan.txt: the timed plan in JSHOP2's form.
    pub plan: String,
    /// Nodes the HTN search expanded.
    pub plan_nodes: u64,
    pub schedule: MissionSchedule,
    /// gantt.svg.
    pub gantt: String,
    /// Wall time of each stage, in order.
    pub times: Vec<(Stage, Duration)>,
    /// The makespan lower bound of the mission (`None` without the scene's durations), with
    /// a quarter of the allocation's time limit before it (when that cuts it short, the
    /// allocation's `bound` says so); the gap is [`Bound::gap`] of the schedule's makespan.
    pub bound: Option<Bound>,
    /// With [`Allocator::Optimise`] or [`Allocator::Exact`]: what the planner made of the
    /// allocation the paper's objective (travel + balance) finds with the same settings.
    pub travel_balance: Option<optimise::PlannedMakespan>,
    /// With [`Allocator::Optimise`]: which makespan its search minimised.
    pub scored_by: Option<optimise::ScoredBy>,
    /// The makespan of Listing 4's allocation (the paper's) on this scene and fleet, when its
    /// UAVs and parts are the scene's (arcas11 with its 4 UAVs); from the timing model, which
    /// is the planner's makespan to the bit (`tests/mission/optimise.rs`).
    pub listing4: Option<f64>,
}

impl Mission {
    /// The six output files, by name ([`FILES`]), in the order the stages made them.
    pub fn files(&self) -> [(&'static str, String); 6] {
        let [
            plan_xml,
            allocation_json,
            problem_jshop,
            plan_txt,
            schedule_json,
            gantt_svg,
        ] = FILES;
        [
            (plan_xml, assembly::xml::to_xml(&self.assembly.plan)),
            (allocation_json, allocation::json::to_json(&self.allocation)),
            (problem_jshop, self.problem.clone()),
            (plan_txt, self.plan.clone()),
            (schedule_json, self.schedule.to_json(&self.scene.name)),
            (gantt_svg, self.gantt.clone()),
        ]
    }

    /// The report's three files drawn from this mission ([`crate::report::figures`]):
    /// site.svg, structure.svg, report.html.
    pub fn report(
        &self,
        options: &report::ReportOptions,
    ) -> Result<[(&'static str, String); 3], report::ReportError> {
        let uavs: Vec<report::UavFigures> = self
            .schedule
            .uavs
            .iter()
            .map(|u| report::UavFigures {
                uav: u.uav.clone(),
                parts: u.parts.clone(),
                busy: u.busy,
                flight: u.flight,
                idle: u.idle,
                battery_used: u.battery_used,
            })
            .collect();
        let data = report::MissionView {
            scene: &self.scene,
            assembly: &self.assembly.plan,
            allocation: &self.allocation,
            schedule: &self.schedule.schedule,
            uavs: &uavs,
            gantt: &self.gantt,
        };
        report::figures(&data, options)
    }
}

/// Runs the whole mission on `scene`; `events` hears each stage start and finish and the
/// allocation's progress.
pub fn run(
    scene: &Scene,
    options: &MissionOptions,
    events: &mut dyn FnMut(Event<'_>),
) -> Result<Mission, MissionError> {
    let mut scene = match options.uavs {
        Some(n) => scene.with_fleet(n)?,
        None => scene.clone(),
    };
    scene.check_mission()?;
    check_reach(&scene)?;
    let domain = match &options.domain {
        Some(source) => MissionDomain::read(source)?,
        None => MissionDomain::embedded()?,
    };
    let mut times = Vec::with_capacity(Stage::ALL.len());
    let mut clock = Clock::start(Stage::Assembly, events);
    let planned_assembly = assembly::plan(&scene)?;
    clock.next(Stage::Allocation, &mut times, events);
    // One `[planner] time_limit` for all the work on the scene: what comes after the assembly
    // (the report's drawing of meshes split into pieces) has what is left of it.
    scene.time_spent += times.last().map_or(Duration::ZERO, |t| t.1);
    // The allocation's time limit counts from here: its model and planner's problem too.
    let allocator = options.allocator.counted_from(Instant::now());
    let model = Model::new(&scene, &planned_assembly.plan)?;
    allocator.check_time(SetupPhase::Model)?;
    let (time_limit, until) = match &allocator {
        Allocator::Solve(s) | Allocator::Optimise(s) => (s.time_limit, s.setup_deadline()),
        Allocator::Exact(e) => (e.time_limit, e.deadline()),
        Allocator::Given(_) => (f64::INFINITY, None),
    };
    let limited = bounds::lower_bound_within(&model, time_limit, until);
    let bound = limited.map(|b| b.bound);
    let listing4 = allocation::paper::candidate(&model, &allocation::paper::ARCAS11)
        .ok()
        .and_then(|c| timing::makespan(&model, &c)?.ok());
    let allocated = allocate(
        &scene,
        &planned_assembly.plan,
        &model,
        (&domain, options.limits),
        &allocator,
        events,
    )?;
    let Allocated {
        mut allocation,
        assigned,
        travel_balance,
        scored_by,
    } = allocated;
    allocation.bound = limited.as_ref().and_then(CutBound::of);
    clock.next(Stage::Problem, &mut times, events);
    let carriers: HashMap<String, Vec<String>> = allocation
        .parts
        .iter()
        .map(|p| (p.part.clone(), p.uavs.clone()))
        .collect();
    check_batteries(&scene, &carriers)?;
    let mut ast = problem::generate(&scene, &planned_assembly.plan, &assigned, &domain.name)?;
    if let Some(order) = &allocation.order {
        problem::add_priority(&mut ast, order);
    }
    let text = problem_text(&scene, &ast);
    let problem = domain.problem(&Source::new("problem.jshop", text.clone()))?;
    clock.next(Stage::Plan, &mut times, events);
    let planned = domain.plan(problem, options.limits)?;
    let plan = planned.plan.jshop2(planned.problem.names());
    clock.next(Stage::Schedule, &mut times, events);
    let schedule = schedule::build(&scene, &planned, &carriers);
    clock.next(Stage::Gantt, &mut times, events);
    let title = format!(
        "{}: {}, {}, makespan {:.1} s",
        scene.name,
        count(scene.parts.len(), "part"),
        count(scene.uavs.len(), "UAV"),
        schedule.schedule.makespan
    );
    let chart = gantt::svg(
        &schedule.schedule,
        &gantt::GanttOptions {
            title: Some(title),
            width: GANTT_WIDTH,
            label_arg: None,
        },
    );
    clock.finish(&mut times, events);
    Ok(Mission {
        scene,
        assembly: planned_assembly,
        allocation,
        problem: text,
        plan,
        plan_nodes: planned.stats.nodes,
        schedule,
        gantt: chart,
        times,
        bound,
        travel_balance,
        scored_by,
        listing4,
    })
}

/// The problem as written to problem.jshop: a comment saying where it comes from, then the
/// printed tree.
fn problem_text(scene: &Scene, ast: &crate::syntax::ast::ProblemAst) -> String {
    format!(
        "; The mission of scene {} ({}, {}), generated by `aerie mission` for\n\
         ; domains/uav_assembly.jshop: Listing 4's facts, then the travel and duration data\n\
         ; (fact schema: domains/README.md).\n{}",
        scene.name,
        count(scene.parts.len(), "part"),
        count(scene.uavs.len(), "UAV"),
        print::problem(ast)
    )
}

/// The stage running now and since when.
struct Clock {
    stage: Stage,
    since: Instant,
}

impl Clock {
    fn start(stage: Stage, events: &mut dyn FnMut(Event<'_>)) -> Clock {
        events(Event::Started(stage));
        Clock {
            stage,
            since: Instant::now(),
        }
    }

    fn finish(&self, times: &mut Vec<(Stage, Duration)>, events: &mut dyn FnMut(Event<'_>)) {
        let t = self.since.elapsed();
        times.push((self.stage, t));
        events(Event::Finished(self.stage, t));
    }

    fn next(
        &mut self,
        stage: Stage,
        times: &mut Vec<(Stage, Duration)>,
        events: &mut dyn FnMut(Event<'_>),
    ) {
        self.finish(times, events);
        *self = Clock::start(stage, events);
    }
}

/// An allocation, the `(UAV, parts)` lists its `assigned` facts are written from (the routes'
/// visits, the planner-in-the-loop cost's lists, or the lists given) and, for the planner in
/// the loop, the paper objective's makespan.
struct Allocated {
    allocation: Allocation,
    assigned: Vec<problem::Assignment>,
    travel_balance: Option<optimise::PlannedMakespan>,
    scored_by: Option<optimise::ScoredBy>,
}

fn allocate(
    scene: &Scene,
    plan: &AssemblyPlan,
    model: &Model,
    (domain, limits): (&MissionDomain, Limits),
    allocator: &Allocator,
    events: &mut dyn FnMut(Event<'_>),
) -> Result<Allocated, MissionError> {
    let plain = |(allocation, assigned)| Allocated {
        allocation,
        assigned,
        travel_balance: None,
        scored_by: None,
    };
    match allocator {
        Allocator::Optimise(settings) => {
            let cost = optimise::PlannerCost::new(domain, scene, plan, model, limits)?;
            settings.check_time(SetupPhase::PlannerCost)?;
            let mut progress = |p: &allocation::AllocationProgress| events(Event::Allocation(p));
            let o = optimise::optimise(&cost, model, settings, &mut progress)?;
            Ok(Allocated {
                assigned: optimise::assignment(model, &o.solved.candidate),
                allocation: o.solved.allocation,
                travel_balance: Some(o.travel_balance),
                scored_by: Some(o.scored_by),
            })
        }
        Allocator::Exact(exact) => {
            let cost = optimise::PlannerCost::new(domain, scene, plan, model, limits)?;
            exact.check_time(SetupPhase::PlannerCost)?;
            let mut progress = |p: &allocation::AllocationProgress| events(Event::Allocation(p));
            let start = Settings::default();
            // The travel + balance allocation's plan, for the summary, by the same limit.
            let deadline = exact.deadline();
            let done =
                allocation::exact::allocate(model, exact, &start, Some(&cost), &mut progress)?;
            let travel_balance = cost.plan_by(model, &done.start.candidate, deadline);
            Ok(Allocated {
                assigned: optimise::assignment(model, &done.solved.candidate),
                allocation: done.solved.allocation,
                travel_balance: Some(travel_balance),
                scored_by: None,
            })
        }
        Allocator::Solve(settings) => {
            let mut progress = |p: &allocation::AllocationProgress| events(Event::Allocation(p));
            let a = allocation::solve(model, settings, None, &mut progress)?.allocation;
            let assigned = a
                .routes
                .iter()
                .map(|r| (r.uav.clone(), r.visits.clone()))
                .collect();
            Ok(plain((a, assigned)))
        }
        Allocator::Given(assigned) => {
            let lists: Vec<(&str, Vec<&str>)> = assigned
                .iter()
                .map(|(u, parts)| (u.as_str(), parts.iter().map(String::as_str).collect()))
                .collect();
            let refs: Vec<(&str, &[&str])> =
                lists.iter().map(|(u, p)| (*u, p.as_slice())).collect();
            let candidate = allocation::paper::candidate(model, &refs)?;
            let settings = Settings::default();
            let score = allocation::evaluate(model, &candidate, settings.balance_weight, None);
            let objective = allocation::json::Objective {
                name: "given".into(),
                balance_weight: settings.balance_weight,
            };
            let a = allocation::json::allocation(model, &candidate, score, objective, None);
            Ok(plain((a, assigned.clone())))
        }
    }
}
