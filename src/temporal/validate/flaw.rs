//! Why a plan is not valid, as data ([`PlanFlaw`], [`TimingFlaw`]); their `Display` is what
//! `aerie validate` prints under `INVALID`.

use crate::htn::{BlockedTask, Disproof, Reject, indented, java_double};
use crate::temporal::StepProblem;
use std::fmt;

/// Why a plan is not valid: which check failed, on what ([`super::Invalid`] says at which step).
#[derive(Clone, Debug, PartialEq)]
pub enum PlanFlaw {
    /// No operator of the step's name takes as many arguments: the domain's operator `operator`
    /// takes `takes` (one count per operator of that name), the step has `given`; `timed`: a
    /// timed step of `--mtp`, which has two more (its start and duration).
    WrongArity {
        operator: String,
        takes: Vec<usize>,
        given: usize,
        timed: bool,
    },
    /// A step of a timed operator, in a plan of `aerie plan --mtp`, without its start and
    /// duration as its last two arguments.
    NoTimes,
    /// Replay (`--replay`): step `step` (from 1) cannot be executed where it stands: why its
    /// operators fail there, and the instances that apply but were refused (their times).
    NotExecutable {
        step: usize,
        tasks: Vec<BlockedTask>,
        refused: Vec<Refused>,
    },
    /// No decomposition of the problem's tasks gives the plan. `timed_steps`: the plan is a
    /// timed plan file (`aerie plan --format timed`) of that many steps, followed in any order.
    Refuted {
        disproof: Box<Disproof>,
        timed_steps: Option<usize>,
    },
    /// The plan file claims a cost that is not the cost of its steps (`written`: the claimed
    /// number as the file writes it).
    WrongCost {
        claimed: f64,
        written: String,
        found: f64,
    },
}

/// An instance of a replayed step that applies, refused (by its times: [`Refused::timing`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Refused {
    /// The instance, `(name args...)`.
    pub instance: String,
    pub why: Reject,
}

impl Refused {
    /// Why its times are wrong, when that is why it was refused.
    pub fn timing(&self) -> Option<&TimingFlaw> {
        self.why.follower()
    }
}

/// Why the times of a timed step are not those of the plan's timelines (grammar/mtp.md,
/// "Validating timed plans"): the verifier's follower refuses the instance with it
/// ([`Reject::Follower`]; [`Reject::follower`] finds it back).
#[derive(Clone, Debug, PartialEq)]
pub enum TimingFlaw {
    /// Its start or duration is no time (not finite, negative, beyond the largest).
    BadTime(StepProblem),
    /// With `--mtp`, a step's duration is its cost.
    DurationNotCost { cost: f64, duration: f64 },
    /// It starts while earlier steps still use timelines it needs (each of them), so the
    /// earliest start they allow is `earliest`.
    Overlaps {
        overlaps: Vec<Overlap>,
        earliest: f64,
    },
}

/// A timeline that a step would use while an earlier step still does.
#[derive(Clone, Debug, PartialEq)]
pub struct Overlap {
    pub timeline: TimelineOf,
    /// How the step uses it: writing it must wait for every earlier use, reading it for every
    /// earlier write.
    pub access: TimelineAccess,
    /// The step's start.
    pub start: f64,
    /// The earlier step, and the end of its use.
    pub other: NumberedStep,
    pub until: f64,
    /// The other dependencies that start breaks: back from `other` through the steps whose
    /// ends set the starts (the steps it must follow), the nearest first, at most three;
    /// `more`: there are others.
    pub chain: Vec<Wait>,
    pub more: bool,
}

/// A dependency of a chain ([`Overlap::chain`]): `step` waits for `waits_for` on `timeline`
/// until `until`.
#[derive(Clone, Debug, PartialEq)]
pub struct Wait {
    pub step: NumberedStep,
    pub waits_for: NumberedStep,
    pub timeline: TimelineOf,
    pub until: f64,
}

/// A step of the plan file: its number (from 1) and its text.
#[derive(Clone, Debug, PartialEq)]
pub struct NumberedStep {
    pub number: usize,
    pub text: String,
}

/// A timeline: a timeline predicate with its key (the constants that name it), or an
/// exclusive resource (`(:- (mtp-exclusive TYPE) nil)`).
#[derive(Clone, Debug, PartialEq)]
pub enum TimelineOf {
    Predicate { predicate: String, key: Vec<String> },
    Resource { constant: String },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimelineAccess {
    Reads,
    Writes,
}

impl fmt::Display for NumberedStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.number, self.text)
    }
}

impl fmt::Display for TimelineOf {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TimelineOf::Predicate { predicate, key } => {
                write!(f, "({predicate}")?;
                for k in key {
                    write!(f, " {k}")?;
                }
                f.write_str(" …)")
            }
            TimelineOf::Resource { constant } => write!(f, "of the exclusive resource {constant}"),
        }
    }
}

impl fmt::Display for Overlap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (what, other_use) = match self.access {
            TimelineAccess::Writes => ("writes", "uses"),
            TimelineAccess::Reads => ("reads", "writes"),
        };
        write!(
            f,
            "it {what} the timeline {} from {} while step {} {other_use} it until {}",
            self.timeline, self.start, self.other, self.until
        )?;
        for w in &self.chain {
            write!(
                f,
                "\n  and step {}, which it must follow, waits for step {} on the timeline {} until {}",
                w.step, w.waits_for, w.timeline, w.until
            )?;
        }
        if self.more {
            f.write_str("\n  …")?;
        }
        Ok(())
    }
}

impl fmt::Display for TimingFlaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TimingFlaw::BadTime(p) => write!(f, "{p}"),
            TimingFlaw::DurationNotCost { cost, duration } => {
                write!(f, "its duration is its cost, {cost}, not {duration}")
            }
            TimingFlaw::Overlaps { overlaps, earliest } => {
                for (i, o) in overlaps.iter().enumerate() {
                    if i > 0 {
                        f.write_str(";\n")?;
                    }
                    write!(f, "{o}")?;
                }
                if overlaps.len() > 1 {
                    write!(
                        f,
                        "\n({} timelines; the earliest start they allow is {earliest})",
                        overlaps.len()
                    )?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for TimingFlaw {}

impl fmt::Display for Refused {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.why {
            Reject::Follower(why) => write!(f, "its instance {}: {why}", self.instance),
            Reject::Differs | Reject::PlanEnded => {
                write!(f, "its instance {}: not the plan's step", self.instance)
            }
        }
    }
}

/// A sentence, then indented lines (`aerie validate` indents them all under its `INVALID`).
impl fmt::Display for PlanFlaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanFlaw::WrongArity {
                operator,
                takes,
                given,
                timed,
            } => {
                let plus = if *timed {
                    ", and as a timed step of `--mtp` two more (its start and duration)"
                } else {
                    ""
                };
                write!(
                    f,
                    "the domain's `{operator}` takes {}{plus}; this step has {given}",
                    crate::output::either(takes, "argument")
                )
            }
            PlanFlaw::NoTimes => f.write_str(
                "a timed step needs its start and duration as its last two arguments (the plan of `aerie plan --mtp`)",
            ),
            PlanFlaw::NotExecutable {
                step,
                tasks,
                refused,
            } => {
                write!(f, "step {step} cannot be executed")?;
                for t in tasks {
                    indented(f, "\n  ", "\n  ", &t.to_string())?;
                }
                for r in refused {
                    indented(f, "\n    ", "\n      ", &r.to_string())?;
                }
                Ok(())
            }
            PlanFlaw::Refuted {
                disproof,
                timed_steps,
            } => f.write_str(&disproof.describe(&|k| match timed_steps {
                Some(n) => format!("all {n} timed steps of the plan (at most {k} of them)"),
                None => format!("step {}", k + 1),
            })),
            PlanFlaw::WrongCost { written, found, .. } => write!(
                f,
                "the plan claims cost {written}, its steps cost {}",
                java_double(*found)
            ),
        }
    }
}
