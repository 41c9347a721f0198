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
use crate::syntax::{Diagnostic, Diagnostics, Source, parse_domain};
use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};

mod operator;
mod rule;
mod timed;
use operator::operator;
pub use rule::{key, touches};

/// Something the transformation could not stamp, or a declaration problem that does not stop it.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    pub message: String,
    pub span: Span,
}

/// Why a domain cannot be transformed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct MtpError {
    /// [`CANNOT_TRANSFORM`] or [`ALREADY_TIMED`].
    pub code: &'static str,
    pub message: String,
    pub span: Span,
}

/// The code of a domain MTP cannot transform.
pub const CANNOT_TRANSFORM: &str = "aerie::mtp::cannot_transform";
/// The code of a domain that is already timed (grammar/mtp.md, "Already timed").
pub const ALREADY_TIMED: &str = "aerie::mtp::already_timed";

/// The transformed domain, and what is needed to transform problems and read plans.
#[derive(Clone, Debug, PartialEq)]
pub struct Mtp {
    pub domain: DomainAst,
    /// The timed primitive task names (each with two more arguments in the output).
    pub timed: BTreeSet<String>,
    pub warnings: Vec<Warning>,
}

impl Warning {
    pub fn diagnostic(&self) -> Diagnostic {
        Diagnostic::warning("aerie::mtp::not_stamped", &self.message)
            .with_label(self.span, "here")
            .with_help(
                "see grammar/mtp.md (limits); declare timelines with (:- (mtp-timeline P) nil)",
            )
    }
}

impl MtpError {
    pub fn diagnostic(&self) -> Diagnostic {
        Diagnostic::error(self.code, &self.message).with_label(self.span, "here")
    }
}

/// Reads a domain file and transforms it: the result and its warnings (as diagnostics into the
/// file), or every error.
pub fn domain_source(source: &Source) -> Result<(Mtp, Diagnostics), Diagnostics> {
    let d = parse_domain(source)?;
    let out = domain(&d).map_err(|e| Diagnostics::new(source.clone(), vec![e.diagnostic()]))?;
    let warnings = out.warnings.iter().map(Warning::diagnostic).collect();
    Ok((out, Diagnostics::new(source.clone(), warnings)))
}

const DECL_TIMELINE: &str = "mtp-timeline";
const DECL_BOOKKEEPING: &str = "mtp-bookkeeping";
const DECL_EXCLUSIVE: &str = "mtp-exclusive";
/// `(mtp-busy C T)`: exclusive resource `C` is occupied until `T`.
const BUSY: &str = "mtp-busy";

fn name(s: &str) -> Name {
    Name {
        name: s.to_string(),
        span: Span::default(),
    }
}
fn var(s: &str) -> Var {
    Var {
        name: s.to_string(),
        span: Span::default(),
    }
}
fn tvar(s: &str) -> TermAst {
    TermAst::Var(var(s))
}
fn num(v: f64) -> TermAst {
    TermAst::Num {
        value: v,
        span: Span::default(),
    }
}
fn atom(pred: &str, args: Vec<TermAst>) -> Atom {
    Atom::Pred(PredAtom {
        pred: name(pred),
        args,
        span: Span::default(),
    })
}
fn call(op: Builtin, args: Vec<TermAst>) -> Call {
    Call {
        fun: FunName::Builtin {
            op,
            span: Span::default(),
        },
        args,
        span: Span::default(),
    }
}
fn assign(v: &str, value: TermAst) -> ExprAst {
    ExprAst::Assign {
        var: var(v),
        value,
        span: Span::default(),
    }
}
fn conj(items: Vec<ExprAst>) -> ExprAst {
    ExprAst::And {
        items,
        span: Span::default(),
    }
}

/// Which predicates carry timelines, and with how many key arguments.
struct Timelines {
    keys: HashMap<String, usize>,
}

impl Timelines {
    fn key<'a>(&self, a: &'a PredAtom) -> Option<&'a [TermAst]> {
        Some(key(*self.keys.get(&a.pred.name)?, &a.args))
    }
}

fn is_decl(axiom: &Axiom) -> bool {
    matches!(&axiom.head, Atom::Pred(p) if [DECL_TIMELINE, DECL_BOOKKEEPING, DECL_EXCLUSIVE].contains(&p.pred.name.as_str()))
}

fn timed(op: &Operator) -> bool {
    !op.head.name.name.starts_with("!!")
}

/// The declarations of a domain.
#[derive(Default)]
struct Declared {
    /// Timeline predicates: key length, where.
    timelines: BTreeMap<String, (usize, Span)>,
    /// Bookkeeping predicates: where.
    bookkeeping: HashMap<String, Span>,
    /// Exclusive resource types, in order: where.
    exclusive: Vec<(String, Span)>,
}

/// Reads the declarations; `Err` for a malformed one.
fn declarations(domain: &DomainAst) -> Result<Declared, MtpError> {
    let mut d = Declared::default();
    for e in &domain.elements {
        let Element::Axiom(ax) = e else { continue };
        let Atom::Pred(head) = &ax.head else { continue };
        if !is_decl(ax) {
            continue;
        }
        let bad = |what: &str| MtpError {
            code: CANNOT_TRANSFORM,
            message: format!("malformed MTP declaration `{}`: {what}", head.pred.name),
            span: head.span,
        };
        let empty = ax.branches.len() == 1
            && matches!(
                &ax.branches[0].precondition,
                Precondition::Plain(ExprAst::Nil(_))
            )
            || matches!(&ax.branches[0].precondition, Precondition::Plain(ExprAst::And { items, .. }) if items.is_empty());
        if !empty {
            return Err(bad("its precondition must be nil"));
        }
        if head.pred.name == DECL_TIMELINE {
            let (pred, k) = match head.args.as_slice() {
                [TermAst::Const(p)] => (p, 1.0),
                [TermAst::Const(p), TermAst::Num { value, .. }] => (p, *value),
                _ => return Err(bad("expected (mtp-timeline PREDICATE [KEY-ARGUMENTS])")),
            };
            if !(0.0..=64.0).contains(&k) || k.fract() != 0.0 {
                return Err(bad(
                    "the number of key arguments must be a whole number 0..64",
                ));
            }
            d.timelines
                .insert(pred.name.clone(), (k as usize, head.span));
        } else {
            let exclusive = head.pred.name == DECL_EXCLUSIVE;
            if head.args.is_empty() {
                return Err(bad(if exclusive {
                    "expected (mtp-exclusive TYPE...)"
                } else {
                    "expected (mtp-bookkeeping PREDICATE...)"
                }));
            }
            for a in &head.args {
                let TermAst::Const(p) = a else {
                    return Err(bad(if exclusive {
                        "expected type names (unary predicates)"
                    } else {
                        "expected predicate names"
                    }));
                };
                if exclusive {
                    d.exclusive.push((p.name.clone(), head.span));
                } else {
                    d.bookkeeping.insert(p.name.clone(), head.span);
                }
            }
        }
    }
    Ok(d)
}

/// Whether the domain declares its timelines or exclusive resources (then `aerie validate`
/// checks a timed domain's plans against them, grammar/mtp.md).
pub fn declares(domain: &DomainAst) -> bool {
    declarations(domain).is_ok_and(|d| !d.timelines.is_empty() || !d.exclusive.is_empty())
}

/// The exclusive resource types `(:- (mtp-exclusive TYPE...) nil)` declares, in order.
pub fn exclusive(domain: &DomainAst) -> Result<Vec<String>, MtpError> {
    Ok(declarations(domain)?
        .exclusive
        .into_iter()
        .map(|(t, _)| t)
        .collect())
}

/// The exclusive resource types, each once; `Err` for one that an operator changes or an axiom
/// defines: MTP tests a step's arguments against the type when the step is applied, `aerie
/// validate` against the initial state, and both must name the same resources.
fn exclusive_types(domain: &DomainAst) -> Result<Vec<String>, MtpError> {
    let mut types: Vec<(String, Span)> = Vec::new();
    for (t, span) in declarations(domain)?.exclusive {
        if !types.iter().any(|(u, _)| *u == t) {
            types.push((t, span));
        }
    }
    for e in &domain.elements {
        let (what, atoms): (String, Vec<&PredAtom>) = match e {
            Element::Operator(op) => (
                format!("the operator `{}` changes it", op.head.name.name),
                effect_atoms(&op.delete)
                    .chain(effect_atoms(&op.add))
                    .map(|(a, _)| a)
                    .collect(),
            ),
            Element::Axiom(ax) if !is_decl(ax) => match &ax.head {
                Atom::Pred(h) => ("an axiom defines it".into(), vec![h]),
                Atom::Var(_) => continue,
            },
            _ => continue,
        };
        if let Some(a) = atoms
            .iter()
            .find(|a| types.iter().any(|(t, _)| a.pred.name == *t))
        {
            return Err(MtpError {
                code: CANNOT_TRANSFORM,
                message: format!(
                    "`{}` is declared an exclusive resource type, which must be a fixed set of facts of the initial state, but {what}",
                    a.pred.name
                ),
                span: a.span,
            });
        }
    }
    Ok(types.into_iter().map(|(t, _)| t).collect())
}

/// Atoms of an effect list that change the state (protections do not).
fn effect_atoms(effects: &Effects) -> impl Iterator<Item = (&PredAtom, bool)> {
    let items: &[Effect] = match effects {
        Effects::List { items, .. } => items,
        _ => &[],
    };
    items.iter().flat_map(|e| {
        let (atoms, in_forall): (Vec<&Atom>, bool) = match e {
            Effect::Atom(a) => (vec![a], false),
            Effect::Protection { .. } => (vec![], false),
            Effect::Forall { atoms, .. } => (atoms.iter().collect(), true),
        };
        atoms.into_iter().filter_map(move |a| match a {
            Atom::Pred(p) => Some((p, in_forall)),
            Atom::Var(_) => None,
        })
    })
}

fn term_vars<'a>(t: &'a TermAst, out: &mut HashSet<&'a str>) {
    match t {
        TermAst::Var(v) => {
            out.insert(&v.name);
        }
        TermAst::List { items, tail, .. } => {
            items.iter().for_each(|i| term_vars(i, out));
            if let Some(t) = tail {
                term_vars(t, out);
            }
        }
        TermAst::Call(c) => c.args.iter().for_each(|a| term_vars(a, out)),
        TermAst::Const(_) | TermAst::Num { .. } | TermAst::Nil(_) => {}
    }
}

/// Variables a precondition binds for sure-ish: everything outside `not`, `forall` and `imply`.
fn bound_vars<'a>(e: &'a ExprAst, out: &mut HashSet<&'a str>) {
    match e {
        ExprAst::And { items, .. } | ExprAst::Or { items, .. } => {
            items.iter().for_each(|i| bound_vars(i, out))
        }
        ExprAst::Assign { var, .. } => {
            out.insert(&var.name);
        }
        ExprAst::Atom(Atom::Pred(p)) => p.args.iter().for_each(|a| term_vars(a, out)),
        ExprAst::Atom(Atom::Var(_))
        | ExprAst::Nil(_)
        | ExprAst::Not { .. }
        | ExprAst::Imply { .. }
        | ExprAst::Forall { .. }
        | ExprAst::Call(_) => {}
    }
}

fn expr_of(p: &Precondition) -> &ExprAst {
    match p {
        Precondition::Plain(e) | Precondition::First { expr: e, .. } => e,
        Precondition::SortBy { expr, .. } => expr,
    }
}

/// Positive atoms of the top-level conjunction (`reads`), and every other atom (`hidden`).
fn precondition_atoms<'a>(
    e: &'a ExprAst,
    top: bool,
    reads: &mut Vec<&'a PredAtom>,
    hidden: &mut Vec<&'a PredAtom>,
) {
    match e {
        ExprAst::And { items, .. } => items
            .iter()
            .for_each(|i| precondition_atoms(i, top, reads, hidden)),
        ExprAst::Or { items, .. } => items
            .iter()
            .for_each(|i| precondition_atoms(i, false, reads, hidden)),
        ExprAst::Not { expr, .. } => precondition_atoms(expr, false, reads, hidden),
        ExprAst::Imply {
            premise,
            consequence,
            ..
        }
        | ExprAst::Forall {
            premise,
            consequence,
            ..
        } => {
            precondition_atoms(premise, false, reads, hidden);
            precondition_atoms(consequence, false, reads, hidden);
        }
        ExprAst::Atom(Atom::Pred(p)) if top => reads.push(p),
        ExprAst::Atom(Atom::Pred(p)) => hidden.push(p),
        ExprAst::Atom(Atom::Var(_))
        | ExprAst::Nil(_)
        | ExprAst::Assign { .. }
        | ExprAst::Call(_) => {}
    }
}

/// Axiom predicates whose bodies (transitively) mention a timeline predicate.
fn timeline_axioms(domain: &DomainAst, timelines: &Timelines) -> HashSet<String> {
    let mut deps: HashMap<&str, Vec<&str>> = HashMap::new();
    for e in &domain.elements {
        let Element::Axiom(ax) = e else { continue };
        let Atom::Pred(head) = &ax.head else { continue };
        for b in &ax.branches {
            let (mut r, mut h) = (vec![], vec![]);
            precondition_atoms(expr_of(&b.precondition), true, &mut r, &mut h);
            let entry = deps.entry(head.pred.name.as_str()).or_default();
            entry.extend(r.iter().chain(&h).map(|a| a.pred.name.as_str()));
        }
    }
    let mut found: HashSet<String> = HashSet::new();
    loop {
        let before = found.len();
        for (head, body) in &deps {
            if !found.contains(*head)
                && body
                    .iter()
                    .any(|p| timelines.keys.contains_key(*p) || found.contains(*p))
            {
                found.insert(head.to_string());
            }
        }
        if found.len() == before {
            return found;
        }
    }
}

/// One timeline an operator touches: the predicate and the key terms (as written in the operator).
#[derive(Clone)]
struct Touch<'a> {
    pred: &'a str,
    key: &'a [TermAst],
}

impl PartialEq for Touch<'_> {
    /// The same predicate and the same key terms, wherever in the operator they are written.
    fn eq(&self, other: &Self) -> bool {
        self.pred == other.pred
            && self.key.len() == other.key.len()
            && self
                .key
                .iter()
                .zip(other.key)
                .all(|(a, b)| a.to_string() == b.to_string())
    }
}

/// A variable prefix used nowhere in the domain: no variable name starts with it.
fn fresh_prefix(domain: &DomainAst) -> String {
    let vars = variable_names(domain);
    (0..)
        .map(|i| {
            if i == 0 {
                "?mtp-".to_string()
            } else {
                format!("?mtp{i}-")
            }
        })
        .find(|p| !vars.iter().any(|v| v.starts_with(p.as_str())))
        .expect("some prefix is free")
}

/// The name of every variable the domain writes, in any role (the variable lists of `forall`
/// included, which nothing reads).
fn variable_names(domain: &DomainAst) -> HashSet<&str> {
    let mut names = crate::syntax::check::walk::Mentions::default();
    let mut listed = Vec::new();
    for e in &domain.elements {
        names.element(e);
        match e {
            Element::Operator(op) => {
                forall_vars(pre(&op.precondition), &mut listed);
                for effects in [&op.delete, &op.add] {
                    let Effects::List { items, .. } = effects else {
                        continue;
                    };
                    for item in items {
                        if let Effect::Forall {
                            vars, condition, ..
                        } = item
                        {
                            listed.extend(vars);
                            forall_vars(condition, &mut listed);
                        }
                    }
                }
            }
            Element::Method(m) => {
                for b in &m.branches {
                    forall_vars(pre(&b.precondition), &mut listed);
                }
            }
            Element::Axiom(ax) => {
                for b in &ax.branches {
                    forall_vars(pre(&b.precondition), &mut listed);
                }
            }
        }
    }
    names
        .vars
        .iter()
        .copied()
        .chain(listed)
        .map(|v| v.name.as_str())
        .collect()
}

/// A precondition's expression.
fn pre(p: &Precondition) -> &ExprAst {
    match p {
        Precondition::Plain(e)
        | Precondition::First { expr: e, .. }
        | Precondition::SortBy { expr: e, .. } => e,
    }
}

/// The variable lists of the `forall`s in an expression.
fn forall_vars<'a>(e: &'a ExprAst, out: &mut Vec<&'a Var>) {
    match e {
        ExprAst::And { items, .. } | ExprAst::Or { items, .. } => {
            items.iter().for_each(|e| forall_vars(e, out));
        }
        ExprAst::Not { expr, .. } => forall_vars(expr, out),
        ExprAst::Imply {
            premise,
            consequence,
            ..
        } => {
            forall_vars(premise, out);
            forall_vars(consequence, out);
        }
        ExprAst::Forall {
            vars,
            premise,
            consequence,
            ..
        } => {
            out.extend(vars);
            forall_vars(premise, out);
            forall_vars(consequence, out);
        }
        ExprAst::Nil(_) | ExprAst::Assign { .. } | ExprAst::Call(_) | ExprAst::Atom(_) => {}
    }
}

/// A declaration naming a predicate the domain never mentions (a misspelt name would otherwise
/// leave every real predicate without a timeline, and every step starting at 0).
fn undeclarable(domain: &DomainAst, declared: &Declared) -> Option<MtpError> {
    let mut names = crate::syntax::check::walk::Mentions::default();
    for e in &domain.elements {
        match e {
            Element::Axiom(ax) if is_decl(ax) => {}
            e => names.element(e),
        }
    }
    let used: HashSet<&str> = names.preds.iter().map(|n| n.name.as_str()).collect();
    let mut unknown: Vec<(&String, Span, &str)> = declared
        .timelines
        .iter()
        .map(|(p, (_, span))| (p, *span, "a timeline"))
        .chain(
            declared
                .bookkeeping
                .iter()
                .map(|(p, span)| (p, *span, "bookkeeping")),
        )
        .filter(|(p, ..)| !used.contains(p.as_str()))
        .collect();
    unknown.sort_by_key(|(_, span, _)| span.start);
    let (p, span, what) = unknown.first()?;
    Some(MtpError {
        code: CANNOT_TRANSFORM,
        message: format!(
            "`{p}` is declared {what}, but no operator, method or axiom of the domain mentions it"
        ),
        span: *span,
    })
}

/// The timeline predicates of a domain and the length of their keys: the declared ones, or
/// every predicate a timed operator changes except bookkeeping and MTP's own `mtp-` atoms.
pub fn timelines(domain: &DomainAst) -> Result<HashMap<String, usize>, MtpError> {
    let all = declarations(domain)?;
    let (declared, bookkeeping) = (&all.timelines, &all.bookkeeping);
    let mut keys: HashMap<String, usize> = HashMap::new();
    if declared.is_empty() {
        for e in &domain.elements {
            let Element::Operator(op) = e else { continue };
            if !timed(op) {
                continue;
            }
            for (a, _) in effect_atoms(&op.delete).chain(effect_atoms(&op.add)) {
                let p = &a.pred.name;
                if !bookkeeping.contains_key(p) && !p.starts_with("mtp-") {
                    keys.insert(p.clone(), 1);
                }
            }
        }
    }
    for (p, (k, span)) in declared {
        if let Some(b) = bookkeeping.get(p) {
            return Err(MtpError {
                code: CANNOT_TRANSFORM,
                message: format!("`{p}` is declared both a timeline and bookkeeping"),
                span: if b.start < span.start { *b } else { *span },
            });
        }
        keys.insert(p.clone(), *k);
    }
    match undeclarable(domain, &all) {
        Some(e) => Err(e),
        None => Ok(keys),
    }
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
                code: ALREADY_TIMED,
                message: format!(
                    "the domain is already timed: it keeps MTP's own `{}` atoms, as the output of `aerie mtp` does; plan it as it is, without --mtp",
                    a.pred.name
                ),
                span: a.span,
            });
        }
        if let Some(a) = own.iter().find(|a| a.pred.name.starts_with("mtp-")) {
            return Err(MtpError {
                code: CANNOT_TRANSFORM,
                message: format!(
                    "the predicate `{}` uses the prefix `mtp-` that MTP keeps for its own atoms",
                    a.pred.name
                ),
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
