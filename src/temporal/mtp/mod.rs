//! Multi-Timeline Preprocessing (`grammar/mtp.md`): a clean domain, in which each timed operator's
//! duration is its cost, becomes an ordinary JSHOP2 domain whose operators compute their own
//! start times from read-time and write-time atoms, so that the totally ordered plan is also a
//! parallel schedule.
//!
//! # What the transformation writes
//!
//! Every operator whose name does not start with `!!` is *timed*. A *timeline* is a timeline
//! predicate together with the first `k` arguments of an atom (its key; `k` = 1 unless declared,
//! so by default every object has its own timeline per property). For a timed operator:
//!
//! * it *reads* the timelines of the positive atoms of its precondition's top-level conjunction,
//!   and *writes* those of the atoms of its delete and add lists (a timeline both read and
//!   written counts as written);
//! * one atom per timeline, `(mtp-time-P KEY... W R)`, holds its write time `W` (end of the last
//!   operator that changed it) and read time `R` (latest end of the operators that needed it
//!   since; never below `W`);
//! * the duration is the cost (1 when absent) itself when that is a number or a variable the
//!   head or the precondition binds; otherwise a variable `?d`;
//! * the precondition is the original one followed by: `(assign ?d COST)` for a variable
//!   duration; the times of every timeline it touches,
//!   `(or (mtp-time-P KEY... ?w ?r) ((not (mtp-time-P KEY... ?w ?r)) (assign ?w 0) (assign ?r 0)))`
//!   (`0 0` for a timeline never touched); the start, the maximum of the write times of what it
//!   reads and the read times of what it writes, folded with an inline
//!   `(or ((call >= A B) (assign ?m A)) ((call < A B) (assign ?m B)))` (JSHOP2 has no `max`);
//!   the comparisons `(call = ?start START)` (and `(call = ?d COST)`), which catch a replayed
//!   plan whose head gives other times; the end; the new read times `max(R, end)` of what it reads;
//! * the effects move the timelines to the end: the old time atoms are deleted, the new ones
//!   added (a written timeline gets `end end`);
//! * the head gets the start and the duration as its last two arguments (SHOP2's convention), and
//!   every task atom of it in the methods (and problems, [`problem`]) gets two fresh variables;
//! * the cost stays the duration (the makespan is the schedule's, see `temporal::Schedule`).
//!
//! `!!` operators, axioms and methods are unchanged otherwise. The output stays inside `grammar/jshop2.ebnf`'s
//! grammar and built-ins (`assign`, `or`, `not`, `call +`, `call =`, `call >=`, `call <`), so it
//! runs in JSHOP2 itself.
//!
//! # Declarations (`grammar/mtp.md`)
//!
//! Axioms with an empty precondition, which JSHOP2 parses and never uses, declare the timelines:
//!
//! * `(:- (mtp-timeline P [K]) nil)`: predicate `P` carries timelines keyed by its first `K`
//!   arguments (default 1; 0 = one timeline for the whole predicate). Once any predicate is
//!   declared this way, only the declared ones carry timelines. Without any, every predicate a
//!   timed operator changes does.
//! * `(:- (mtp-bookkeeping P...) nil)`: the predicates `P...` are bookkeeping (a task counter
//!   such as `remaining_tasks`): changing them does not serialise the plan.
//! * `(:- (mtp-exclusive TYPE...) nil)`: every constant `c` with a fact `(TYPE c)` is an
//!   exclusive resource, which a timed step naming it occupies for its duration. Whether an
//!   argument is one is known only when the step is applied, so every constant or variable
//!   argument `C` of a timed operator's head gets `(or (mtp-busy C ?e) ((not (mtp-busy C ?e))
//!   (assign ?e 0)))` in the precondition (`?e` joins the maxima of the start) and, in the
//!   effects, `(forall nil (TYPE C) ((mtp-busy C ?e)))` deleted and `(forall nil (TYPE C)
//!   ((mtp-busy C END)))` added: a `forall` over no variables is JSHOP2's conditional effect. A
//!   term that is no resource never gets a `mtp-busy` atom, so it reads 0 and delays nothing.
//!   The types must be fixed facts (no operator changes them, no axiom defines them), as
//!   `aerie validate` reads them from the initial state.
//!
//! The declarations are dropped from the output.
//!
//! # Limits (reported as warnings, never silently)
//!
//! Reads under `or`, `not`, `imply`, `forall`, and reads through axioms whose bodies mention
//! timeline predicates, are not stamped; neither are `forall` effects whose key arguments are
//! bound only by the `forall`. A timed operator with a variable delete or add list is an error.

use crate::syntax::ast::*;
use crate::syntax::check::java_name_like;
use crate::syntax::{Diagnostics, Source, parse_domain};
use std::collections::{BTreeSet, HashSet};

mod build;
mod declare;
mod error;
mod operator;
mod rule;
mod scan;
mod timed;
use build::*;
use declare::{Timelines, exclusive_types, is_decl};
pub use declare::{declares, exclusive, timelines};
pub use error::{
    ALREADY_TIMED, CANNOT_TRANSFORM, DeclaredAs, EffectList, Malformation, MtpError, MtpProblem,
    Unstamped, Warning,
};
use operator::operator;
pub use rule::{key, touches};
use scan::*;

/// The transformed domain, and what is needed to transform problems and read plans.
#[derive(Clone, Debug, PartialEq)]
pub struct Mtp {
    pub domain: DomainAst,
    /// The timed primitive task names (each with two more arguments in the output).
    pub timed: BTreeSet<String>,
    pub warnings: Vec<Warning>,
}

/// Reads a domain file and transforms it: the result and its warnings (as diagnostics into the
/// file), or every error.
pub fn domain_source(source: &Source) -> Result<(Mtp, Diagnostics), Diagnostics> {
    let d = parse_domain(source)?;
    let out = domain(&d).map_err(|e| Diagnostics::new(source.clone(), vec![e.diagnostic()]))?;
    let warnings = out.warnings.iter().map(Warning::diagnostic).collect();
    Ok((out, Diagnostics::new(source.clone(), warnings)))
}

/// `(mtp-busy C T)`: exclusive resource `C` is occupied until `T`.
const BUSY: &str = "mtp-busy";

/// Whether an operator is timed: not an internal `!!` one.
fn timed(op: &Operator) -> bool {
    !op.head.name.name.starts_with("!!")
}

/// Transforms a clean domain (see the module documentation).
pub fn domain(domain: &DomainAst) -> Result<Mtp, MtpError> {
    let mut warnings = Vec::new();
    for e in &domain.elements {
        let own = match e {
            Element::Axiom(ax) if !is_decl(ax) => match &ax.head {
                Atom::Pred(h) => vec![h],
                Atom::Var(_) => vec![],
            },
            Element::Operator(op) => effect_atoms(&op.delete)
                .chain(effect_atoms(&op.add))
                .map(|(a, _)| a)
                .collect(),
            _ => vec![],
        };
        if let Some(a) = own
            .iter()
            .find(|a| a.pred.name.starts_with("mtp-time-") || a.pred.name == BUSY)
        {
            return Err(MtpError {
                problem: MtpProblem::KeepsMtpAtoms {
                    predicate: a.pred.name.clone(),
                },
                span: a.span,
            });
        }
        if let Some(a) = own.iter().find(|a| a.pred.name.starts_with("mtp-")) {
            return Err(MtpError {
                problem: MtpProblem::ReservedPrefix {
                    predicate: a.pred.name.clone(),
                },
                span: a.span,
            });
        }
    }
    let ops: Vec<&Operator> = domain
        .elements
        .iter()
        .filter_map(|e| match e {
            Element::Operator(o) if timed(o) => Some(o),
            _ => None,
        })
        .collect();
    timed::shop2(domain, &ops)?;
    let timelines = Timelines {
        keys: timelines(domain)?,
    };
    let through_axioms = timeline_axioms(domain, &timelines);
    let exclusive = exclusive_types(domain)?;
    let prefix = fresh_prefix(domain);
    let timed_names: BTreeSet<String> = ops.iter().map(|o| o.head.name.name.clone()).collect();

    let mut elements = Vec::new();
    for e in &domain.elements {
        match e {
            Element::Axiom(ax) if is_decl(ax) => {}
            Element::Operator(op) if timed(op) => {
                let out = operator(
                    op,
                    &timelines,
                    &through_axioms,
                    &exclusive,
                    &prefix,
                    &mut warnings,
                )?;
                elements.push(Element::Operator(out));
            }
            Element::Method(m) => {
                let mut m = m.clone();
                let mut n = 0;
                for b in &mut m.branches {
                    stamp_tasks(&mut b.tasks, &timed_names, &prefix, &mut n);
                }
                elements.push(Element::Method(m));
            }
            other => elements.push(other.clone()),
        }
    }
    Ok(Mtp {
        domain: DomainAst {
            name: domain.name.clone(),
            elements,
            span: domain.span,
        },
        timed: timed_names,
        warnings,
    })
}

/// Appends two fresh variables (start, duration) to every timed primitive task of a task list.
fn stamp_tasks(list: &mut TaskList, timed: &BTreeSet<String>, prefix: &str, n: &mut usize) {
    let TaskList::List { items, .. } = list else {
        return;
    };
    for item in items {
        match item {
            TaskItem::List(l) => stamp_tasks(l, timed, prefix, n),
            TaskItem::Task(t) if timed.contains(&t.name.name) => {
                *n += 1;
                t.args.push(tvar(&format!("{prefix}s{n}")));
                t.args.push(tvar(&format!("{prefix}d{n}")));
            }
            TaskItem::Task(_) => {}
        }
    }
}

/// The transformed domain as a file for JSHOP2 (`aerie mtp`): its name is made a Java class
/// name (JSHOP2 compiles a domain into a class of that name, so `my-domain` would not compile;
/// it becomes `my_domain`).
pub fn jshop2_domain(mtp: &Mtp) -> DomainAst {
    let mut d = mtp.domain.clone();
    d.name.name = java_name_like(&d.name.name);
    d
}

/// The transformed problem as a file for JSHOP2 (`aerie mtp --problem`): [`problem`], with its
/// name and its domain's made Java class names as [`jshop2_domain`] does (`delivery-2` becomes
/// `delivery_2`).
pub fn jshop2_problem(problem: &ProblemAst, mtp: &Mtp) -> ProblemAst {
    let mut p = self::problem(problem, mtp);
    p.name.name = java_name_like(&p.name.name);
    p.domain.name = java_name_like(&p.domain.name);
    p
}

/// The problem to plan with an MTP domain: two fresh variables for every timed primitive task.
pub fn problem(problem: &ProblemAst, mtp: &Mtp) -> ProblemAst {
    let mut p = problem.clone();
    let prefix = "?mtp-";
    let mut n = 0;
    for pair in &mut p.pairs {
        stamp_tasks(&mut pair.tasks, &mtp.timed, prefix, &mut n);
    }
    p
}
