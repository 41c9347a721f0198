//! Plan validation (`aerie validate DOMAIN PROBLEM PLAN`): is a plan a solution of the
//! problem? By default the plan is *verified* ([`crate::htn::Planner::verify`]): its steps must be
//! exactly the primitives of some decomposition of the problem's task network by the domain's
//! methods. [`Mode::Replay`] only checks that every step is executable in turn.
//!
//! Timed plans (SHOP2's convention: start and duration are a timed step's last two arguments)
//! are checked against their timelines (grammar/mtp.md, "Validating timed plans"):
//!
//! * with `mtp` (a clean domain, planned with `aerie plan --mtp`), the plan is verified against
//!   the clean domain, each timed step's duration must be its cost, and each start must respect
//!   the timelines MTP uses (a later start is allowed: waiting is legal); without `mtp`, a plan
//!   file of a clean domain whose timed steps carry their start and duration is recognised as
//!   such and checked the same way ([`Validation::recognised_mtp`]);
//! * a timed domain that declares its timelines (`(:- (mtp-timeline P) nil)`,
//!   `(:- (mtp-exclusive TYPE) nil)`) is checked the same way, its steps' durations as the
//!   domain computes them and their starts free;
//! * a timed domain that declares none is its own definition of time: every step's start and
//!   duration must be the ones the domain computes.
//!
//! Plan files are read in every format Aerie writes ([`read`]).

use super::mtp;
use crate::htn::{
    Domain, Expected, Follow, Limit, Miss, Plan, PlanError, Planner, Problem, Replayed, Sym, Term,
    Verification, blocked_task, java_double,
};
use crate::syntax::{Diagnostics, Source};

mod flaw;
pub mod json;
mod lines;
pub mod read;
mod setup;
mod steps;
mod timeline;

pub use flaw::{
    NumberedStep, Overlap, PlanFlaw, Refused, TimelineAccess, TimelineOf, TimingFlaw, Wait,
};
pub use lines::{read_jshop2, read_text};
pub use read::{
    ArgumentProblem, ClaimedCost, Format, PlanFileError, PlanLine, PlanText, TextProblem, read_any,
};
use setup::{Setup, setup};
pub use steps::{GroundStep, plan_steps};
use timeline::{AnyOrder, InOrder, Rule, Timing};

/// How thoroughly to check.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mode {
    /// The plan is a decomposition of the problem's tasks (and its times respect the timelines).
    #[default]
    Verify,
    /// Every step is executable in turn, from the initial state (and the times respect the
    /// timelines); no decomposition. Faster.
    Replay,
}

/// How the times of a timed plan were checked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Times {
    /// No timed steps.
    Untimed,
    /// Against the timelines (a later start than needed is allowed).
    Timelines,
    /// As the domain computes them (a timed domain that declares no timelines).
    Computed,
}

/// A valid plan's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct Valid {
    pub steps: usize,
    pub cost: f64,
    /// The latest end of a timed step, when the plan has any.
    pub makespan: Option<f64>,
    /// How many timed steps start later than their timelines require.
    pub waiting: usize,
    pub times: Times,
    /// The decomposition found (verification only), as indented text.
    pub tree: Option<String>,
}

/// Why a plan is not valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Invalid {
    /// The first step (1-based) no decomposition gives, and its line in the plan file (0: none).
    pub step: usize,
    pub line: usize,
    pub text: String,
    /// Why: which check failed, on what (displayed: a sentence, then indented lines).
    pub reason: PlanFlaw,
    /// The plan ended before the decomposition did (`step` is one past its last step).
    pub ended: bool,
}

/// The verdict on one plan of a plan file.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Valid(Valid),
    Invalid(Invalid),
    /// A limit (`--time-limit`, `--max-nodes`) stopped the verification first.
    Undecided(Limit),
}

/// What to validate: the domain (clean, with `mtp` to check it as `aerie plan --mtp` plans it),
/// the problem, the plan file, and which part of the problem (0-based) its plans that name
/// none solve (a plan of a text, JSON or timed file of a problem of several parts names its
/// own; JSHOP2's format cannot). Without `part`, such a plan of a problem of several parts is
/// checked against each part: the verdict of the first part it solves, or else one per part.
pub struct Files<'a> {
    pub domain: &'a Source,
    pub problem: &'a Source,
    pub plan: &'a Source,
    pub mtp: bool,
    pub part: Option<usize>,
    pub mode: Mode,
}

/// The start and duration of a timed step (SHOP2's convention), given whether its operator is
/// internal.
fn times_of(internal: bool, args: &[Term]) -> Option<(f64, f64)> {
    match args {
        [.., Term::Num(s), Term::Num(d)] if !internal => Some((*s, *d)),
        _ => None,
    }
}

/// What [`run`] found: a verdict per plan of the file, and whether the plans were recognised
/// as timed plans of a clean domain (what `aerie plan --mtp` writes) and so checked as with
/// [`Files::mtp`], which was not set.
///
/// A plan checked against each part ([`Files::part`]) has one verdict per part it was checked
/// against, in the order of the parts, unless one part's is valid: then that one only.
#[derive(Clone, Debug, PartialEq)]
pub struct Validation {
    pub verdicts: Vec<PlanVerdict>,
    pub recognised_mtp: bool,
    /// `Some(n)`: the plans naming no part were checked against each of the problem's `n`
    /// parts (no [`Files::part`] given).
    pub each_part: Option<usize>,
}

impl Validation {
    /// Whether some plan is invalid: against its part, or against each part it was checked
    /// against.
    pub fn any_invalid(&self) -> bool {
        self.by_plan()
            .any(|v| v.iter().all(|v| matches!(v.verdict, Verdict::Invalid(_))))
    }

    /// Whether some plan was left undecided by a limit (against a part, and valid against
    /// none).
    pub fn any_undecided(&self) -> bool {
        self.by_plan()
            .any(|v| v.iter().any(|v| matches!(v.verdict, Verdict::Undecided(_))))
    }

    /// The verdicts of each plan.
    fn by_plan(&self) -> impl Iterator<Item = &[PlanVerdict]> {
        self.verdicts.chunk_by(|a, b| a.plan == b.plan)
    }
}

/// The verdict on one plan of the plan file, and the part of the problem it was checked
/// against.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanVerdict {
    /// The plan's place in the file (1-based).
    pub plan: usize,
    /// The problem's part (1-based), for a problem of several parts (`None`: it has one).
    pub part: Option<usize>,
    pub verdict: Verdict,
}

/// Validates every plan of a plan file (see the module documentation); `setup_planner`
/// registers the user functions the domain calls and sets the limits. Errors are unreadable or
/// inconsistent input.
pub fn run(
    files: &Files<'_>,
    setup_planner: impl FnOnce(&mut Planner<'_>),
) -> Result<Validation, Diagnostics> {
    let mut s = setup(files)?;
    let (format, plans) = read_any(&files.plan.text).map_err(|e| e.diagnostics(files.plan))?;
    if plans.is_empty() {
        return Err(PlanFileError::NoPlan.diagnostics(files.plan));
    }
    if format == Format::Timed && files.mode == Mode::Replay {
        return Err(PlanFileError::CannotReplay.diagnostics(files.plan));
    }
    let recognised_mtp = !files.mtp && s.recognise_mtp(format, &plans[0]);
    let mut planner = Planner::new(&s.domain);
    setup_planner(&mut planner);
    let parts = s.problem.parts.len();
    let mut verdicts = Vec::new();
    let mut each_part = None;
    for (i, plan) in plans.iter().enumerate() {
        let checked = |part: usize| -> Result<PlanVerdict, Diagnostics> {
            Ok(PlanVerdict {
                plan: i + 1,
                part: (parts > 1).then_some(part + 1),
                verdict: one(&s, &planner, format, plan, part)?,
            })
        };
        let part = match (plan.part, files.part) {
            (Some(p), _) => p - 1,
            (None, Some(p)) => p,
            (None, None) if parts == 1 => 0,
            (None, None) => {
                each_part = Some(parts);
                let mut tried = Vec::new();
                for part in 0..parts {
                    let v = checked(part)?;
                    if matches!(v.verdict, Verdict::Valid(_)) {
                        tried = vec![v];
                        break;
                    }
                    tried.push(v);
                }
                verdicts.extend(tried);
                continue;
            }
        };
        if part >= parts {
            return Err(PlanFileError::NoPart {
                part: part + 1,
                parts,
            }
            .diagnostics(files.plan));
        }
        verdicts.push(checked(part)?);
    }
    Ok(Validation {
        verdicts,
        recognised_mtp,
        each_part,
    })
}

/// The plan's steps to follow, and the times of those whose timelines are checked.
fn expected(
    s: &Setup<'_>,
    format: Format,
    plan: &PlanText,
) -> Result<Result<Steps, Invalid>, Diagnostics> {
    let mut lines = plan.steps.clone();
    if format == Format::Timed && s.mtp_timed.is_none() {
        for l in &mut lines {
            let (st, d) = l.times.expect("a timed step");
            l.text = format!(
                "{} {} {})",
                &l.text[..l.text.len() - 1],
                java_double(st),
                java_double(d)
            );
        }
    }
    let (problem, steps) = plan_steps(s.files.plan, &lines, &s.problem_ast, &s.domain)?;
    let mut exp = Vec::new();
    let mut times = Vec::new();
    for (k, ((name, args), line)) in steps.into_iter().zip(&plan.steps).enumerate() {
        let internal = s.internal.contains(&name);
        // with `--mtp`, a timed step has two arguments more than its operator (but in a timed
        // plan file, which has its times beside it)
        let timed =
            format != Format::Timed && s.mtp_timed.as_ref().is_some_and(|t| t.contains(&name));
        if let Some(reason) = arity_mismatch(&s.domain, name, args.len(), timed) {
            return Ok(Err(Invalid {
                step: k + 1,
                line: line.line,
                text: line.text.clone(),
                reason,
                ended: false,
            }));
        }
        if let Some(timed) = &s.mtp_timed
            && timed.contains(&name)
        {
            let t = match (format, line.times) {
                (Format::Timed, Some(t)) => Some((t, args.clone())),
                _ => times_of(false, &args).map(|t| (t, args[..args.len() - 2].into())),
            };
            let Some((t, clean)) = t else {
                return Ok(Err(Invalid {
                    step: k + 1,
                    line: line.line,
                    text: line.text.clone(),
                    reason: PlanFlaw::NoTimes,
                    ended: false,
                }));
            };
            exp.push(Expected {
                name,
                args: clean,
                free: None,
            });
            times.push(Some(t));
            continue;
        }
        let t = times_of(internal, &args).filter(|_| s.timelines);
        exp.push(Expected {
            name,
            free: t.map(|_| args.len() - 2),
            args,
        });
        times.push(t);
    }
    Ok(Ok(Steps {
        problem,
        expected: exp,
        times,
    }))
}

/// Why a step of `given` arguments cannot be an instance of the domain's operator `name`, if
/// it cannot: no operator of that name takes that many (two fewer for a `timed` step of
/// `--mtp`). A step of an operator the domain does not have is an error of its own, at reading.
fn arity_mismatch(domain: &Domain, name: Sym, given: usize, timed: bool) -> Option<PlanFlaw> {
    let extra = if timed { 2 } else { 0 };
    let takes = domain.operator_arities(name);
    if takes.is_empty() || takes.iter().any(|&n| n + extra == given) {
        return None;
    }
    Some(PlanFlaw::WrongArity {
        operator: domain.symbols.name(name).to_string(),
        takes,
        given,
        timed,
    })
}

/// The steps of a plan to follow: the problem lowered with the plan's constants, the steps,
/// and the times of those whose timelines are checked.
struct Steps {
    problem: Problem,
    expected: Vec<Expected>,
    times: Vec<Option<(f64, f64)>>,
}

fn one(
    s: &Setup<'_>,
    planner: &Planner<'_>,
    format: Format,
    plan: &PlanText,
    part: usize,
) -> Result<Verdict, Diagnostics> {
    let files = s.files;
    let Steps {
        problem,
        expected: exp,
        times,
    } = match expected(s, format, plan)? {
        Ok(e) => e,
        Err(inv) => return Ok(Verdict::Invalid(inv)),
    };
    let names = problem.names();
    let timing = s.timelines.then(|| {
        let keys = mtp::timelines(&s.ast).unwrap_or_default();
        let types = mtp::exclusive(&s.ast).unwrap_or_default();
        let resources = types
            .iter()
            .flat_map(|ty| super::read::constants_of_type(&problem, part, ty))
            .filter_map(|c| names.symbols.get(&c).map(Term::Sym))
            .collect();
        Timing::new(Rule {
            keys: keys
                .into_iter()
                .filter_map(|(p, k)| Some((names.symbols.get(&p)?, k)))
                .collect(),
            resources,
            duration_is_cost: s.mtp,
            texts: plan.steps.iter().map(|l| l.text.clone()).collect(),
            names,
        })
    });
    let timed_steps = (format == Format::Timed).then_some(exp.len());
    let invalid = |k: usize, reason: PlanFlaw| {
        let l = plan.steps.get(k).filter(|_| format != Format::Timed);
        Invalid {
            step: k + 1,
            line: l.map_or(0, |l| l.line),
            text: l.map_or_else(String::new, |l| l.text.clone()),
            reason,
            ended: k >= plan.steps.len() && format != Format::Timed,
        }
    };
    let err = |e: PlanError| e.diagnostics(&s.domain, Some(&problem));
    let (found, timing, tree) = if format == Format::Timed {
        let times = times.into_iter().map(|t| t.unwrap_or((0.0, 0.0))).collect();
        let mut f = AnyOrder::new(exp, times, timing, s.internal.clone());
        match decide(s, planner, &problem, part, &mut f, timed_steps)? {
            Ok((plan, tree)) => (plan, f.timing, Some(tree)),
            Err(v) => return Ok(v.map_invalid(invalid)),
        }
    } else {
        let mut f = InOrder::new(exp.clone(), times, timing);
        match files.mode {
            Mode::Verify => match decide(s, planner, &problem, part, &mut f, None)? {
                Ok((plan, tree)) => (plan, f.timing, Some(tree)),
                Err(v) => return Ok(v.map_invalid(invalid)),
            },
            Mode::Replay => match planner.replay(&problem, part, &exp, &mut f).map_err(err)? {
                Replayed::Done(plan) => (plan, f.timing, None),
                Replayed::Failed { step, dead, missed } => {
                    let flaw = PlanFlaw::NotExecutable {
                        step: step + 1,
                        tasks: dead
                            .tasks
                            .iter()
                            .map(|t| blocked_task(t, &s.ast, &s.domain, names))
                            .collect(),
                        refused: missed
                            .into_iter()
                            .filter_map(|m| match m.miss {
                                Miss::Instance(st, why) => Some(Refused {
                                    instance: st.text(names),
                                    why,
                                }),
                                Miss::NotNext => None,
                            })
                            .collect(),
                    };
                    return Ok(Verdict::Invalid(invalid(step, flaw)));
                }
            },
        }
    };
    if let Some(claimed) = &plan.cost
        && (claimed.value - found.cost).abs() > 1e-9 * claimed.value.abs().max(1.0)
    {
        return Ok(Verdict::Invalid(Invalid {
            step: found.steps.len(),
            line: claimed.line,
            text: claimed.said.clone(),
            reason: PlanFlaw::WrongCost {
                claimed: claimed.value,
                written: claimed.written.clone(),
                found: found.cost,
            },
            ended: false,
        }));
    }
    let computed = || {
        found
            .steps
            .iter()
            .filter_map(|st| times_of(s.internal.contains(&st.name), &st.args))
            .map(|(a, d)| a + d)
            .reduce(f64::max)
    };
    let (makespan, waiting, how) = match &timing {
        Some(t) if t.makespan().is_some() => (t.makespan(), t.waiting(), Times::Timelines),
        _ => match computed() {
            Some(m) => (Some(m), 0, Times::Computed),
            None => (None, 0, Times::Untimed),
        },
    };
    Ok(Verdict::Valid(Valid {
        steps: plan.steps.len(),
        cost: found.cost,
        makespan,
        waiting,
        times: how,
        tree: tree.filter(|t| !t.is_empty()),
    }))
}

/// An undecided or refuted verification, before it knows its plan lines.
enum NotProved {
    Refuted(usize, PlanFlaw),
    Undecided(Limit),
}

impl NotProved {
    fn map_invalid(self, invalid: impl Fn(usize, PlanFlaw) -> Invalid) -> Verdict {
        match self {
            NotProved::Refuted(k, reason) => Verdict::Invalid(invalid(k, reason)),
            NotProved::Undecided(l) => Verdict::Undecided(l),
        }
    }
}

/// Verifies with the follower: the plan as the domain makes it and its tree, or why not.
fn decide(
    s: &Setup<'_>,
    planner: &Planner<'_>,
    problem: &Problem,
    part: usize,
    f: &mut dyn Follow,
    timed_steps: Option<usize>,
) -> Result<Result<(Plan, String), NotProved>, Diagnostics> {
    let names = problem.names();
    let (verdict, _) = planner
        .verify(problem, part, f)
        .map_err(|e| e.diagnostics(&s.domain, Some(problem)))?;
    Ok(match verdict {
        Verification::Proved(plan) => {
            let tree = plan.tree_text(&s.domain, names).unwrap_or_default();
            Ok((plan, tree))
        }
        Verification::Refuted(r) => Err(NotProved::Refuted(
            r.reached(),
            PlanFlaw::Refuted {
                disproof: Box::new(r.explain(&s.ast, &s.domain, names)),
                timed_steps,
            },
        )),
        Verification::Undecided(l) => Err(NotProved::Undecided(l)),
    })
}
