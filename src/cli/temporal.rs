//! The time subcommands: `gantt`, `mtp` (and `validate`). Argument handling only.

use super::{Exit, ForallArg, fail, numbers, read_source, warn};
use aerie::htn::java_double;
use aerie::output::Outputs;
use aerie::syntax::{parse_problem, print};
use aerie::temporal::{Schedule, mtp, validate};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

/// Draw the Gantt chart (SVG) of a schedule: the output of `aerie plan --format json --rows TYPE`
/// or the schedule.json of `aerie mission` (steps with start, duration and rows; a row per
/// resource, the makespan marked).
#[derive(Args, Debug)]
pub struct GanttArgs {
    /// The plans or schedule JSON file.
    schedule: PathBuf,
    /// Where to write the SVG.
    #[arg(short, long)]
    output: PathBuf,
    /// Which plan of the file to draw (1-based).
    #[arg(long, default_value_t = 1, value_parser = one_based())]
    plan: u64,
    /// Write this argument (0-based, 0 to 9999) over the steps instead of their label.
    #[arg(long, value_parser = numbers::label_arg)]
    label_arg: Option<usize>,
    /// Width of the time axis in pixels (200 to 100000).
    #[arg(long, default_value_t = 1200.0, value_parser = numbers::width)]
    width: f64,
    /// A title over the chart.
    #[arg(long)]
    title: Option<String>,
}

/// Multi-Timeline Preprocessing: turn a clean domain (each timed operator's duration is its
/// cost) into a plain JSHOP2 domain whose timed operators take their start and duration as two
/// more arguments, each start the earliest the atoms it reads and writes allow, so that steps
/// that touch different atoms overlap in time. The files are for JSHOP2 too: a domain or problem
/// name that is not a Java class name (JSHOP2 compiles each into a class) is written as one
/// (`delivery-2` as `delivery_2`), with a note.
#[derive(Args, Debug)]
pub struct MtpArgs {
    /// The clean domain.
    domain: PathBuf,
    /// Where to write the transformed domain.
    #[arg(short, long)]
    output: PathBuf,
    /// A problem to transform too (its timed primitive tasks get two time variables).
    #[arg(long, requires = "problem_output")]
    problem: Option<PathBuf>,
    /// Where to write the transformed problem.
    #[arg(long, requires = "problem")]
    problem_output: Option<PathBuf>,
}

/// Check that plans solve a problem: by default, that each plan's steps are exactly the
/// primitives of a decomposition of the problem's tasks by the domain's methods (printed as a
/// tree); for timed plans, also that every start respects the timelines and every duration is
/// right (a later start is allowed: waiting is legal). Reads every format `aerie plan` writes
/// (text, jshop2, json, timed: recognised from the file's first line) and checks every plan in
/// the file, each against its part of the problem (named in text, json and timed files of a
/// problem of several parts; else `--part`, or without it each part). Exit codes: 0 every plan
/// valid, 1 unreadable input, 2 bad command line, 3 a plan is invalid, 4 a limit stopped the
/// verification.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// The domain file (`defdomain`): the clean domain for plans of `aerie plan --mtp`.
    domain: PathBuf,
    /// The problem file (`defproblem`) the plans solve.
    problem: PathBuf,
    /// The plan file: the output of `aerie plan` in any format (`--format text|jshop2|json|timed`,
    /// with any `--plans`, `--tree`, `--mtp`), JSHOP2's, or one step per line.
    plan: PathBuf,
    /// The domain is clean: check the plans of `aerie plan --mtp` (durations are the costs,
    /// starts are checked against the timelines of Multi-Timeline Preprocessing, and against
    /// the exclusive resources the domain declares with `(:- (mtp-exclusive TYPE) nil)`: a
    /// timed step occupies every constant of that type it names). A timed plan of a clean domain
    /// is recognised without it, with a note.
    #[arg(long)]
    mtp: bool,
    /// Which part (state and task list pair) of the problem the plans solve (1-based). A text,
    /// json or timed plan file of a problem of several parts names each plan's part itself;
    /// without `--part`, a plan that names none (jshop2) is checked against each part.
    #[arg(long, value_parser = one_based())]
    part: Option<u64>,
    /// How `forall` effects apply: as the plans were made (`aerie plan --forall`).
    #[arg(long, value_enum, default_value = "live")]
    forall: ForallArg,
    /// Only replay the steps in order (each executable where it stands), without looking for a
    /// decomposition: faster, weaker.
    #[arg(long)]
    replay: bool,
    /// Do not print the decomposition of valid plans.
    #[arg(long)]
    no_tree: bool,
    /// Stop verifying a plan after this many seconds (exit code 4).
    #[arg(long, value_name = "SECS", value_parser = super::plan::parse_secs)]
    time_limit: Option<std::time::Duration>,
    /// Stop verifying a plan after this many search nodes (exit code 4).
    #[arg(long, value_name = "N")]
    max_nodes: Option<u64>,
    /// How to write the verdicts.
    #[arg(long, value_enum, default_value = "text")]
    format: VerdictFormat,
}

/// How `aerie validate` writes its verdicts.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum VerdictFormat {
    /// A line per plan (`plan 1: valid: ...`, `plan 2: INVALID at step 3 ...`), why indented
    /// under it.
    Text,
    /// One JSON object: per plan its verdict and, for an invalid one, the flaw as data (kind,
    /// step, task, failing precondition, timeline, times) with its text.
    Json,
}

/// The parser of a 1-based number option: 0 is refused (exit 2), not read as 1.
fn one_based() -> clap::builder::RangedU64ValueParser {
    clap::value_parser!(u64).range(1..)
}

/// A number option as an index (saturated on a 32-bit machine: no such plan or part there).
fn index(n: u64) -> usize {
    usize::try_from(n).unwrap_or(usize::MAX)
}

pub fn gantt(a: GanttArgs) -> Exit {
    let mut outputs = Outputs::new([&a.schedule]);
    let slot = match outputs.claim(&a.output) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let text = match aerie::input::read_to_string(&a.schedule) {
        Ok(t) => t,
        Err(e) => return fail(e),
    };
    let name = a.schedule.display().to_string();
    let s = match Schedule::from_json(&name, &text, index(a.plan)) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    if let Some(i) = a.label_arg
        && !s.steps.iter().any(|step| step.args.len() > i)
    {
        let most = s
            .steps
            .iter()
            .map(|step| step.args.len())
            .max()
            .unwrap_or(0);
        eprintln!(
            "warning: no step of {} has an argument {i} (0-based; they take at most {most}): \
             --label-arg {i} writes no label",
            aerie::syntax::visible(&name)
        );
    }
    let options = aerie::report::gantt::GanttOptions {
        width: a.width,
        label_arg: a.label_arg,
        title: a.title,
    };
    outputs.set(slot, aerie::report::gantt::svg(&s, &options));
    match outputs.commit() {
        Ok(_) => Exit::Ok,
        Err(e) => fail(e),
    }
}

pub fn mtp(a: MtpArgs) -> Exit {
    let mut outputs = Outputs::new([Some(&a.domain), a.problem.as_ref()].into_iter().flatten());
    let slots = outputs.claim(&a.output).and_then(|d| {
        let p = a.problem_output.as_deref().map(|p| outputs.claim(p));
        Ok((d, p.transpose()?))
    });
    let (domain_slot, problem_slot) = match slots {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let src = match read_source(&a.domain) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let (out, warnings) = match mtp::domain_source(&src) {
        Ok(r) => r,
        Err(d) => return fail(d),
    };
    warn(&warnings);
    let header = format!(
        "; Generated by `aerie mtp` from {}: Multi-Timeline Preprocessing (grammar/mtp.md).\n",
        a.domain.display()
    );
    let domain = mtp::jshop2_domain(&out);
    renamed("domain", &out.domain.name.name, &domain.name.name);
    outputs.set(domain_slot, header + &print::domain(&domain));
    if let (Some(p), Some(slot)) = (a.problem, problem_slot) {
        let psrc = match read_source(&p) {
            Ok(s) => s,
            Err(code) => return code,
        };
        let problem = match parse_problem(&psrc) {
            Ok(p) => p,
            Err(d) => return fail(d),
        };
        let emitted = mtp::jshop2_problem(&problem, &out);
        renamed("problem", &problem.name.name, &emitted.name.name);
        outputs.set(slot, print::problem(&emitted));
    }
    match outputs.commit() {
        Ok(_) => Exit::Ok,
        Err(e) => fail(e),
    }
}

/// Says that `aerie mtp` wrote a name other than the input's (to make a Java class name).
fn renamed(what: &str, old: &str, new: &str) {
    if old != new {
        eprintln!(
            "note: the {what} `{old}` is written as `{new}`: JSHOP2 makes a Java class of the name"
        );
    }
}

pub fn validate(a: ValidateArgs) -> Exit {
    aerie::htn::on_deep_stack(aerie::htn::DeepThread::Validation, move || {
        validate_here(&a)
    })
    .unwrap_or_else(fail)
}

fn validate_here(a: &ValidateArgs) -> Exit {
    let mut sources = Vec::new();
    for p in [&a.domain, &a.problem, &a.plan] {
        match read_source(p) {
            Ok(s) => sources.push(s),
            Err(code) => return code,
        }
    }
    let files = validate::Files {
        domain: &sources[0],
        problem: &sources[1],
        plan: &sources[2],
        mtp: a.mtp,
        part: a.part.map(|p| index(p) - 1),
        mode: if a.replay {
            validate::Mode::Replay
        } else {
            validate::Mode::Verify
        },
    };
    let forall = a.forall.into();
    let mut validation = match validate::run(&files, |p| {
        p.forall(forall);
        if let Some(t) = a.time_limit {
            p.time_limit(t);
        }
        if let Some(n) = a.max_nodes {
            p.max_nodes(n);
        }
    }) {
        Ok(r) => r,
        Err(d) => return fail(d),
    };
    if validation.recognised_mtp {
        eprintln!(
            "note: {} is a timed plan of the clean domain {}: checked as with --mtp (durations are the costs, starts against the timelines)",
            files.plan.name, files.domain.name
        );
    }
    if let Some(parts) = validation.each_part {
        eprintln!(
            "note: {}: each plan that does not say which part of the problem it solves was checked against its {parts} parts (--part N checks them against one)",
            files.plan.name
        );
    }
    let invalid = validation.any_invalid();
    let undecided = validation.any_undecided();
    if a.no_tree {
        for v in &mut validation.verdicts {
            if let validate::Verdict::Valid(v) = &mut v.verdict {
                v.tree = None;
            }
        }
    }
    let out = match a.format {
        VerdictFormat::Text => text(a, &validation),
        VerdictFormat::Json => format!("{}\n", validation.json(&files.plan.name, files.mode)),
    };
    // A reader that closed stdout (`| head`) ends the output quietly, as `aerie plan` does.
    let _ = std::io::stdout().lock().write_all(out.as_bytes());
    if invalid {
        Exit::NoResult
    } else if undecided {
        Exit::Limit
    } else {
        Exit::Ok
    }
}

/// The verdicts as `aerie validate` prints them: a line per plan, why indented under it.
fn text(a: &ValidateArgs, validation: &validate::Validation) -> String {
    let mut out = String::new();
    let mut say = |line: String| {
        out.push_str(&line);
        out.push('\n');
    };
    for v in &validation.verdicts {
        // as `aerie plan` heads a plan of a problem of several parts
        let plan = match v.part {
            Some(part) => format!("plan {} (part {part})", v.plan),
            None => format!("plan {}", v.plan),
        };
        match &v.verdict {
            validate::Verdict::Valid(v) => {
                let span = v
                    .makespan
                    .map_or(String::new(), |m| format!(", makespan {}", java_double(m)));
                let times = match v.times {
                    validate::Times::Untimed => String::new(),
                    validate::Times::Timelines if v.waiting > 0 => format!(
                        " (timelines respected; {} later than needed)",
                        if v.waiting == 1 {
                            "1 step starts".to_string()
                        } else {
                            format!("{} steps start", v.waiting)
                        }
                    ),
                    validate::Times::Timelines => " (timelines respected)".into(),
                    validate::Times::Computed => " (times as the domain computes them)".into(),
                };
                let what = if a.replay { "executable" } else { "valid" };
                say(format!(
                    "{plan}: {what}: {}, cost {}{span}{times}",
                    aerie::output::count(v.steps, "step"),
                    java_double(v.cost)
                ));
                if let Some(t) = &v.tree {
                    say("  decomposition:".into());
                    for line in t.lines() {
                        say(format!("    {line}"));
                    }
                }
            }
            validate::Verdict::Invalid(e) => {
                let at = if e.ended {
                    format!("after step {}, the plan's last", e.step - 1)
                } else if e.line > 0 {
                    format!(
                        "at step {} ({}:{}): {}",
                        e.step,
                        a.plan.display(),
                        e.line,
                        e.text
                    )
                } else if e.text.is_empty() {
                    format!("at step {}", e.step)
                } else {
                    format!("at step {}: {}", e.step, e.text)
                };
                say(format!("{plan}: INVALID {at}"));
                for line in e.reason.to_string().lines() {
                    say(format!("  {line}"));
                }
            }
            validate::Verdict::Undecided(l) => {
                say(format!("{plan}: UNDECIDED: {l} stopped the verification"));
            }
        }
    }
    out
}
