//! `aerie plan DOMAIN PROBLEM`.
//!
//! Exit codes (the table in the README): `0` plans printed (or, with `--format jshop2`, no plan:
//! nothing printed, as JSHOP2); `1` unreadable or invalid input, or an error while planning;
//! `2` bad command line; `3` no plan exists (`--format text` or `json`); `4` a limit
//! (`--time-limit`, `--max-nodes`, `--max-depth`, `--max-memory`, Ctrl-C) stopped the search;
//! the plans found before it are printed (on Ctrl-C with the statistics; a second Ctrl-C ends at
//! once, 130). On a terminal, a search that runs over a second shows a progress line.
//!
//! `--format json` prints one object, each plan as soon as it is found:
//! `{"domain", "problem", "plans": [{"part", "cost", "steps": [{"operator", "args", "cost"}],
//! "tree"?}], "limit": null | "time" | "nodes" | "depth" | "interrupted" | "memory", "stats":
//! {"nodes", "backtracks", "max_depth", "peak_state", "time_ms"}}`, where `part` is the problem's
//! part the plan solves (1-based, as `--part`), `tree` the decomposition as a flat table of
//! nodes with long arguments written once (`super::json`), `time_ms` rounded to microseconds, and arguments are JSON numbers, strings
//! for symbols, arrays for lists (`[]` for NIL, `{"list": [...], "tail": t}` for a dotted list)
//! and `"VAR<n>"` for an unbound variable. A number JSON cannot carry (an infinite cost) is an
//! error.

use super::{Exit, ForallArg, fail, json, progress, read_source, warn};
use aerie::error::UsageError;
use aerie::htn::plan_json;
use aerie::htn::{Domain, Limit, MemoryLimit, Plan, PlanCount, Planner, Problem, Solution};
use aerie::output::OutputError;
use aerie::syntax::Diagnostics;
use aerie::temporal::{Layout, ScheduleError, mtp, read};
use clap::ValueEnum;
use std::collections::BTreeSet;
use std::io::Write;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::Duration;

/// Output formats.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Readable: numbered steps, costs.
    Text,
    /// One JSON object: domain, problem, plans (part, cost, steps with operator, args and
    /// cost; with `--tree` the decomposition; with `--rows` the schedule), limit, stats.
    Json,
    /// Byte for byte what JSHOP2's `Plan.toString()` prints, plans concatenated.
    Jshop2,
    /// The PDDL 2.1 timed plan of each plan: a line `START: (action args) [DURATION]` per timed
    /// step (a step whose last two arguments are its start and duration).
    Timed,
}

/// What `--optimal` minimises.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptimalArg {
    /// The plan's cost (the sum of its steps' costs).
    Cost,
    /// The schedule's makespan (the latest end of a timed step).
    Makespan,
}

fn parse_count(s: &str) -> Result<PlanCount, String> {
    if s.eq_ignore_ascii_case("all") {
        return Ok(PlanCount::All);
    }
    match s.parse::<usize>() {
        Ok(n) if n > 0 => Ok(PlanCount::First(n)),
        _ => Err(format!("`{s}` is not a positive number or `all`")),
    }
}

pub(super) fn parse_secs(s: &str) -> Result<Duration, aerie::input::SecondsError> {
    aerie::input::parse_seconds(s)
}

/// Arguments of `aerie plan`.
#[derive(clap::Args, Debug, Clone)]
pub struct PlanArgs {
    /// The domain file (`defdomain`).
    pub domain: PathBuf,
    /// The problem file (`defproblem`).
    pub problem: PathBuf,
    /// How many plans: a positive number or `all` (duplicates kept, as JSHOP2).
    #[arg(long, default_value = "1", value_parser = parse_count)]
    pub plans: PlanCount,
    /// Print the best plan (branch and bound): `--optimal cost`, or `--optimal` alone, the
    /// cheapest (costs must be non-negative); `--optimal makespan` the one with the shortest
    /// schedule (the latest end of a timed step: plans of `--mtp` or of a timed domain).
    #[arg(long, value_enum, value_name = "OBJECTIVE", num_args = 0..=1, default_missing_value = "cost")]
    pub optimal: Option<OptimalArg>,
    /// How plans are printed.
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
    /// Stop after this many seconds (exit code 4).
    #[arg(long, value_name = "SECS", value_parser = parse_secs)]
    pub time_limit: Option<Duration>,
    /// Stop after this many search nodes (exit code 4).
    #[arg(long, value_name = "N")]
    pub max_nodes: Option<u64>,
    /// Stop when the search stack gets this deep (exit code 4).
    #[arg(long, value_name = "N")]
    pub max_depth: Option<usize>,
    /// Stop when the planner has taken this many MiB more memory (exit code 4; 0 stops at
    /// once). Default: three quarters of the memory available on the machine, and below the
    /// process's address-space limit (`ulimit -v`) when one is set.
    #[arg(long, value_name = "MIB", value_parser = super::numbers::memory_mib)]
    pub max_memory: Option<u64>,
    /// No progress line (it shows only on a terminal, for searches over a second).
    #[arg(long)]
    pub no_progress: bool,
    /// Print search statistics on stderr.
    #[arg(long)]
    pub stats: bool,
    /// Print each plan's decomposition tree (text and JSON formats).
    #[arg(long)]
    pub tree: bool,
    /// `forall` effects: `live` iterates while changing the state, as JSHOP2 (exact plans);
    /// `snapshot` collects every binding first, as the SHOP2 manual says.
    #[arg(long, value_enum, default_value = "live")]
    pub forall: ForallArg,
    #[command(flatten)]
    pub time: TimeArgs,
}

/// The time options of `aerie plan`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct TimeArgs {
    /// Apply Multi-Timeline Preprocessing to the domain (and problem) before planning, as
    /// `aerie mtp` would: each timed operator's cost is its duration, and the plan's steps get
    /// their start and duration as two more arguments.
    #[arg(long)]
    pub mtp: bool,
    /// The schedule's rows: every constant `c` with a fact `(TYPE c)` in the initial state
    /// (`--format json` then carries start, duration, end and rows per step). As in JSHOP2,
    /// facts whose predicate the domain never mentions are not in the state.
    #[arg(long, value_name = "TYPE")]
    pub rows: Option<String>,
    /// Label each timed step with its first argument that is a constant of this type.
    #[arg(long, value_name = "TYPE")]
    pub label: Option<String>,
}

impl TimeArgs {
    fn layout(&self) -> Layout {
        Layout {
            rows: self.rows.clone(),
            label: self.label.clone(),
        }
    }
}

/// Runs `aerie plan` (on a deep stack, for deeply recursive axioms).
pub fn run(args: PlanArgs) -> Exit {
    aerie::htn::on_deep_stack(aerie::htn::DeepThread::Planner, move || run_here(&args))
        .unwrap_or_else(fail)
}

fn run_here(args: &PlanArgs) -> Exit {
    if args.optimal.is_some() && args.plans != PlanCount::First(1) {
        let plans = match args.plans {
            PlanCount::All => "all".to_string(),
            PlanCount::First(n) => n.to_string(),
        };
        return fail(UsageError::OptimalPlans { plans });
    }
    let (dsrc, psrc) = match (read_source(&args.domain), read_source(&args.problem)) {
        (Ok(d), Ok(p)) => (d, p),
        (Err(c), _) | (_, Err(c)) => return c,
    };
    let (domain, mtp) = match read::domain(&dsrc, args.time.mtp) {
        Ok(d) => d,
        Err(e) => return fail(e),
    };
    if let Some(m) = mtp.as_ref().filter(|m| !m.warnings.is_empty()) {
        let warnings = m.warnings.iter().map(mtp::Warning::diagnostic).collect();
        warn(&Diagnostics::new(dsrc.clone(), warnings));
    }
    let problem = match read::problem(&psrc, &domain, mtp.as_ref()) {
        Ok(p) => p,
        Err(e) => return fail(e),
    };
    if let Err(e) = args.time.layout().check(&problem) {
        return fail(e);
    }
    let mut planner = Planner::new(&domain);
    planner
        .plans(args.plans)
        .optimal(args.optimal.is_some())
        .tree(args.tree)
        .forall(args.forall.into());
    if let Some(t) = args.time_limit {
        planner.time_limit(t);
    }
    if let Some(n) = args.max_nodes {
        planner.max_nodes(n);
    }
    if let Some(n) = args.max_depth {
        planner.max_depth(n);
    }
    if let Some(mb) = args.max_memory {
        planner.memory_limit(MemoryLimit::Bytes(mb << 20));
    }
    planner.cancel_on(progress::ctrl_c());
    if args.optimal == Some(OptimalArg::Makespan) {
        planner.minimise(read::makespan(&problem));
    }
    let line = progress::Line::new(!args.no_progress);
    let hook = line.clone();
    planner.progress(progress::EVERY, move |p| hook.update(p));
    let out = std::io::stdout();
    let mut printer = Printer {
        out: std::io::BufWriter::new(out.lock()),
        args,
        domain: &domain,
        problem: &problem,
        timed: mtp.as_ref().map(|m| &m.timed),
        plans: 0,
        closed: false,
        failed: None,
    };
    printer.start();
    // Each plan is printed (and flushed) as soon as it is found, and not kept.
    let result = planner.solve_with(&problem, |part, plan| {
        line.suspend(|| printer.plan(part, &plan))
    });
    line.clear();
    let found = printer.plans;
    let sol = match result {
        Ok(s) => s,
        Err(e) => {
            printer.end(None);
            return fail(e.diagnostics(&domain, Some(&problem)));
        }
    };
    if let Some(e) = printer.failed.take() {
        printer.end(None);
        return fail(e);
    }
    printer.end(Some(&sol));
    let interrupted = sol.limit == Some(Limit::Interrupted);
    if args.stats || interrupted {
        let s = &sol.stats;
        eprintln!(
            "stats: {} plans, {} nodes, {} backtracks, max depth {}, peak state {} atoms, {:.3} ms",
            found,
            s.nodes,
            s.backtracks,
            s.max_depth,
            s.peak_state,
            s.time.as_secs_f64() * 1e3
        );
    }
    if interrupted {
        eprintln!(
            "search stopped: interrupted (Ctrl-C) after {} nodes ({found} plans found)",
            sol.stats.nodes
        );
        return Exit::Limit;
    }
    if let Some(l) = sol.limit {
        eprintln!(
            "search stopped: {l} reached after {} nodes ({found} plans found)",
            sol.stats.nodes,
        );
        return Exit::Limit;
    }
    if found == 0 {
        eprintln!("no plan found for `{}`", problem.name);
        if args.format != Format::Jshop2 {
            return Exit::NoResult;
        }
    }
    Exit::Ok
}

/// Prints plans as the search finds them. A closed pipe (`| head`) is not an error of the
/// planner: the search stops, and nothing more is written.
struct Printer<'a, W: Write> {
    out: W,
    args: &'a PlanArgs,
    domain: &'a Domain,
    problem: &'a Problem,
    /// With `--mtp`: the timed operators, whose steps' times are checked.
    timed: Option<&'a BTreeSet<String>>,
    plans: usize,
    closed: bool,
    /// A plan that cannot be written (a number JSON cannot carry): the search stops.
    failed: Option<aerie::Error>,
}

impl<W: Write> Printer<'_, W> {
    fn start(&mut self) {
        if self.args.format == Format::Json {
            let head =
                serde_json::json!({"domain": self.domain.name, "problem": self.problem.name});
            let head = head.to_string();
            // `{"domain":..,"problem":..}` opened for the plans that follow.
            let r = write!(self.out, "{},\"plans\":[", &head[..head.len() - 1]);
            self.closed |= r.is_err();
        }
    }

    fn plan(&mut self, part: usize, plan: &Plan) -> ControlFlow<()> {
        self.plans += 1;
        match self.write_plan(part, plan) {
            Ok(()) => self.closed |= self.out.flush().is_err(),
            Err(Unwritten::Closed) => self.closed = true,
            Err(Unwritten::Failed(e)) => {
                self.failed = Some(e);
                return ControlFlow::Break(());
            }
        }
        if self.closed {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }

    /// Whether at most one plan can be found (so the text says `plan 1 of 1`).
    fn single(&self) -> bool {
        let one = self.args.plans == PlanCount::First(1) || self.args.optimal.is_some();
        one && self.problem.parts.len() == 1
    }

    fn write_plan(&mut self, part: usize, p: &Plan) -> Result<(), Unwritten> {
        let (args, problem) = (self.args, self.problem);
        let names = problem.names();
        // `--optimal makespan` of a plan without timed steps minimised nothing
        if args.optimal == Some(OptimalArg::Makespan)
            && !p.steps.is_empty()
            && read::schedule(p, problem, part, &Layout::default())
                .steps
                .is_empty()
        {
            return Err(Unwritten::Failed(
                ScheduleError::Untimed {
                    name: problem.source.name.clone(),
                    plan: self.plans,
                }
                .into(),
            ));
        }
        // The timed steps of a plan of `--mtp` (their durations are their operators' costs)
        // hold times a schedule can: finite, durations of 0 or more.
        if let Some(timed) = self.timed {
            let mut s = read::schedule(p, problem, part, &Layout::default());
            s.steps.retain(|t| timed.contains(&t.operator));
            s.check(&problem.source.name, self.plans)
                .map_err(|e| Unwritten::Failed(e.into()))?;
        }
        match args.format {
            Format::Jshop2 => Ok(self.out.write_all(p.jshop2(names).as_bytes())?),
            Format::Timed => {
                let s = read::schedule(p, problem, part, &args.time.layout());
                if s.steps.is_empty() && !p.steps.is_empty() {
                    return Err(Unwritten::Failed(
                        ScheduleError::Untimed {
                            name: problem.source.name.clone(),
                            plan: self.plans,
                        }
                        .into(),
                    ));
                }
                s.check(&problem.source.name, self.plans)
                    .map_err(|e| Unwritten::Failed(e.into()))?;
                if !self.single() {
                    // as the text heads a plan: its part, for a problem of several
                    match problem.parts.len() {
                        1 => writeln!(self.out, "; plan {}", self.plans)?,
                        _ => writeln!(self.out, "; plan {} (part {})", self.plans, part + 1)?,
                    }
                }
                Ok(self.out.write_all(s.timed_plan().as_bytes())?)
            }
            Format::Text => {
                let of = self.single().then_some(1);
                let several = problem.parts.len() > 1;
                let text = p.text(
                    self.plans,
                    of,
                    several.then_some(part + 1),
                    self.domain,
                    names,
                );
                Ok(self.out.write_all(text.as_bytes())?)
            }
            Format::Json => {
                let mut v = plan_json(p, names);
                v["part"] = (part + 1).into();
                let s = read::schedule(p, problem, part, &args.time.layout());
                if !s.steps.is_empty() || args.time.rows.is_some() {
                    s.annotate(&mut v);
                }
                if let Some(at) = json::non_finite(&v) {
                    let plan = self.plans;
                    return Err(Unwritten::Failed(
                        OutputError::NotFinite { plan, at }.into(),
                    ));
                }
                // The tree goes in as text, written with a stack (a million nodes) and its
                // table of long arguments.
                let mut text = v.to_string();
                if let Some(t) = json::tree_json(p, self.domain, names) {
                    text.pop();
                    text = format!("{text},\"tree\":{t}}}");
                }
                let sep = if self.plans > 1 { "," } else { "" };
                Ok(write!(self.out, "{sep}{text}")?)
            }
        }
    }

    /// Closes the output: for JSON the plan array, then the statistics and the limit (or,
    /// after an error, nothing more).
    fn end(&mut self, sol: Option<&Solution>) {
        if self.args.format == Format::Json && !self.closed {
            let tail = match sol {
                Some(sol) => {
                    let s = &sol.stats;
                    let v = serde_json::json!({
                        "stats": {
                            "nodes": s.nodes,
                            "backtracks": s.backtracks,
                            "max_depth": s.max_depth,
                            "peak_state": s.peak_state,
                            "time_ms": (s.time.as_secs_f64() * 1e6).round() / 1e3,
                        },
                        "limit": sol.limit.map(limit_name),
                    })
                    .to_string();
                    format!(",{}", &v[1..])
                }
                None => "}".to_string(),
            };
            let _ = writeln!(self.out, "]{tail}");
        }
        let _ = self.out.flush();
    }
}

/// Why a plan was not written.
enum Unwritten {
    /// The reader closed the output (`| head`): not an error, nothing more is written.
    Closed,
    /// The plan cannot be written in the format asked for.
    Failed(aerie::Error),
}

impl From<std::io::Error> for Unwritten {
    fn from(_: std::io::Error) -> Unwritten {
        Unwritten::Closed
    }
}

/// The JSON name of a limit.
fn limit_name(l: Limit) -> &'static str {
    match l {
        Limit::Time => "time",
        Limit::Nodes => "nodes",
        Limit::Depth => "depth",
        Limit::Interrupted => "interrupted",
        Limit::Memory(_) => "memory",
    }
}
