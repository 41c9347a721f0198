//! Errors of the interpreter: lowering (unknown names, non-ground initial atoms), evaluation
//! (built-ins on non-numbers, unbound variable atoms) and limits. Each is a [`PlanErrorKind`]
//! that carries the offending item (a term, a name, a function), with a stable code, help and,
//! where it comes from the user's text, the span.

use super::domain::{Domain, Problem};
use super::search::Limit;
use super::term::{Builtin, Fun, Names, Show, ShowIn, Span, Sym, Term, java_double};
use crate::syntax::{Diagnostic, Diagnostics};
use std::fmt;

/// Boxed, so that the `Result`s of the prover's hot paths stay two words wide (an unboxed
/// error made every `Result<bool, PlanError>` 120 bytes).
#[derive(Clone, Debug)]
pub struct PlanError(Box<Details>);

/// What a [`PlanError`] says (reached through `Deref`: `e.kind`, `e.span`).
#[derive(Clone, Debug)]
pub struct Details {
    /// What went wrong, on what.
    pub kind: PlanErrorKind,
    /// The variable names of the operator, method or axiom the kind's term belongs to
    /// ([`PlanError::in_scope`]): a variable left in the term is shown as the user wrote it.
    pub vars: Option<Box<[String]>>,
    pub span: Option<Span>,
    /// `true` when the span points into the problem file rather than the domain file.
    pub in_problem: bool,
}

/// What went wrong in lowering, proving or searching, and on what. A term is printed with the
/// domain's names ([`PlanError::render`]); [`PlanError::code`] names each kind.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanErrorKind {
    /// A limit stopped the prover or the search (`aerie::htn::limit`): not a failure of the
    /// domain, the search reports it as [`Limit`] with the plans found so far.
    Stopped(Limit),
    /// A built-in (or a call) given something other than a number (`aerie::htn::not_a_number`).
    NotANumber { fun: Fun, got: Term },
    /// A built-in called with `given` arguments, fewer than it needs (`member` two, `-`, `/`
    /// and `^` one; `aerie::htn::arity`).
    TooFewArguments { builtin: Builtin, given: usize },
    /// `member`'s second argument is not a list (`aerie::htn::not_a_list`).
    NotAList { got: Term },
    /// A user function returned an error: its own message (`aerie::htn::user_function`).
    UserFunction { name: String, message: String },
    /// The domain calls a user function or comparator that is not registered with the
    /// planner (`aerie::htn::unknown_function`).
    Unregistered { callable: Callable, name: String },
    /// A query typed at a prompt calls a user function the domain never uses, so none is
    /// registered for it (`aerie::htn::unknown_function`).
    UnusedFunction { name: String },
    /// A built-in other than `<` and `>` as the order of `:sort-by`
    /// (`aerie::htn::bad_comparator`).
    BadComparator { op: Builtin },
    /// The `:sort-by` variable is bound to something other than a number
    /// (`aerie::htn::sort_by_not_a_number`).
    SortByNotANumber { got: Term },
    /// A satisfier leaves the `:sort-by` variable unbound
    /// (`aerie::htn::sort_by_not_a_number`).
    SortByUnbound { var: Term },
    /// An operator's cost evaluates to something other than a number, or stays unbound (a
    /// variable) (`aerie::htn::cost_not_a_number`).
    CostNotANumber { got: Term },
    /// A step (`(!op args...)`) costs NaN (`aerie::htn::cost_not_a_number`).
    CostIsNaN { step: Term },
    /// A step's cost makes the plan's cost NaN (infinite costs of both signs;
    /// `aerie::htn::cost_not_a_number`).
    CostSumIsNaN { step: Term, cost: f64, before: f64 },
    /// A step with a negative cost under branch and bound (`aerie::htn::negative_cost`).
    NegativeCost { step: Term, cost: f64 },
    /// A variable used as an atom (or a list of atoms) is unbound when it is evaluated
    /// (`aerie::htn::unbound_variable_atom`).
    UnboundAtom,
    /// A variable used as an atom is bound to something else (`aerie::htn::not_an_atom`).
    NotAnAtom { got: Term },
    /// A variable delete or add list is bound to something other than a list of atoms
    /// (`aerie::htn::not_an_atom_list`).
    NotAnAtomList { got: Term },
    /// The axiom `axiom` (a predicate) recursed deeper than `max` (`aerie::htn::axiom_depth`).
    AxiomDepth { axiom: Sym, max: u32 },
    /// A step of `operator` would nest lists deeper than `max`, more than a plan file can
    /// hold (`aerie::htn::step_too_deep`).
    StepTooDeep { operator: String, max: usize },
    /// The problem `problem` is for the domain `wants`, not for `domain`
    /// (`aerie::htn::wrong_domain`).
    WrongDomain {
        problem: String,
        wants: String,
        domain: String,
    },
    /// A task of the problem that the domain does not define (`aerie::htn::unknown_task`).
    UnknownTask { task: String, domain: String },
    /// An initial atom with a variable or a call (`predicate`), or a variable as a whole atom
    /// (`None`) (`aerie::htn::non_ground_initial_atom`).
    NonGroundInitialAtom { predicate: Option<String> },
    /// Arguments typed at a prompt that are not ground (`aerie::htn::not_ground`).
    NotGround,
}

/// What [`PlanErrorKind::Unregistered`] names: a user function or a user comparator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Callable {
    Function,
    Comparator,
}

impl PlanErrorKind {
    /// The stable code, `aerie::htn::WHAT`.
    pub fn code(&self) -> &'static str {
        use PlanErrorKind::*;
        match self {
            Stopped(_) => "aerie::htn::limit",
            NotANumber { .. } => "aerie::htn::not_a_number",
            TooFewArguments { .. } => "aerie::htn::arity",
            NotAList { .. } => "aerie::htn::not_a_list",
            UserFunction { .. } => "aerie::htn::user_function",
            Unregistered { .. } | UnusedFunction { .. } => "aerie::htn::unknown_function",
            BadComparator { .. } => "aerie::htn::bad_comparator",
            SortByNotANumber { .. } | SortByUnbound { .. } => "aerie::htn::sort_by_not_a_number",
            CostNotANumber { .. } | CostIsNaN { .. } | CostSumIsNaN { .. } => {
                "aerie::htn::cost_not_a_number"
            }
            NegativeCost { .. } => "aerie::htn::negative_cost",
            UnboundAtom => "aerie::htn::unbound_variable_atom",
            NotAnAtom { .. } => "aerie::htn::not_an_atom",
            NotAnAtomList { .. } => "aerie::htn::not_an_atom_list",
            AxiomDepth { .. } => "aerie::htn::axiom_depth",
            StepTooDeep { .. } => "aerie::htn::step_too_deep",
            WrongDomain { .. } => "aerie::htn::wrong_domain",
            UnknownTask { .. } => "aerie::htn::unknown_task",
            NonGroundInitialAtom { .. } => "aerie::htn::non_ground_initial_atom",
            NotGround => "aerie::htn::not_ground",
        }
    }

    /// What to do about it, where there is something to say.
    pub fn help(&self) -> Option<String> {
        use PlanErrorKind::*;
        Some(match self {
            Unregistered { callable, .. } => format!(
                "register it from Rust with `Planner::{}`",
                match callable {
                    Callable::Function => "register_function",
                    Callable::Comparator => "register_comparator",
                }
            ),
            BadComparator { .. } => "use `<`, `>` or a user comparator".into(),
            CostIsNaN { .. } => {
                "a cost must be a number: check the operator's cost expression (0/0, inf - inf)"
                    .into()
            }
            CostSumIsNaN { .. } => "infinite costs of both signs cannot be summed".into(),
            NegativeCost { .. } => {
                "plan without `--optimal` (every plan with `--plans all`), or make costs non-negative"
                    .into()
            }
            UnboundAtom => "bind it in the head of the operator, method or axiom".into(),
            AxiomDepth { .. } => "a left-recursive axiom never terminates".into(),
            StepTooDeep { .. } => "build flatter terms: a JSHOP2 list `(a b c)` or `(a . rest)` is one level however long it is".into(),
            _ => return None,
        })
    }

    /// The term the message shows, if any (printed with the domain's names).
    pub fn term(&self) -> Option<&Term> {
        use PlanErrorKind::*;
        match self {
            NotANumber { got, .. }
            | NotAList { got }
            | SortByNotANumber { got }
            | CostNotANumber { got }
            | NotAnAtom { got }
            | NotAnAtomList { got } => Some(got),
            SortByUnbound { var } => Some(var),
            CostIsNaN { step } | CostSumIsNaN { step, .. } | NegativeCost { step, .. } => {
                Some(step)
            }
            _ => None,
        }
    }
}

/// The message of `kind`, its term printed with `names` (in the scope `vars`), or as `…`
/// without names.
struct Message<'a> {
    kind: &'a PlanErrorKind,
    names: Option<Names<'a>>,
    vars: Option<&'a [String]>,
}

/// A term of a [`Message`].
struct Shown<'a>(&'a Term, &'a Message<'a>);

impl fmt::Display for Shown<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.1.names, self.1.vars) {
            (Some(names), Some(vars)) => ShowIn(self.0, names, vars).fmt(f),
            (Some(names), None) => Show(self.0, names).fmt(f),
            (None, _) => f.write_str("…"),
        }
    }
}

impl fmt::Display for Message<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use PlanErrorKind::*;
        let t = |t| Shown(t, self);
        match self.kind {
            Stopped(limit) => write!(f, "stopped: {limit} reached"),
            NotANumber { fun, got } => {
                let fun = match fun {
                    Fun::Builtin(b) => b.symbol(),
                    Fun::User(_) => "call",
                };
                write!(f, "`{fun}` expects numbers, but got `{}`", t(got))
            }
            TooFewArguments { builtin, given } => {
                let needs = match builtin {
                    Builtin::Member => 2,
                    _ => 1,
                };
                write!(
                    f,
                    "this call needs more arguments: `{}` takes at least {needs}, it has {given}",
                    builtin.symbol()
                )
            }
            NotAList { got } => write!(
                f,
                "`member` expects a list as its second argument, but got `{}`",
                t(got)
            ),
            UserFunction { name, message } => write!(f, "`{name}` failed: {message}"),
            Unregistered { callable, name } => {
                let what = match callable {
                    Callable::Function => "function",
                    Callable::Comparator => "comparator",
                };
                write!(
                    f,
                    "the domain uses the user {what} `{name}`, which is not registered"
                )
            }
            UnusedFunction { name } => write!(f, "the function `{name}` is not used by the domain"),
            BadComparator { op } => write!(f, "`{}` cannot order `:sort-by`", op.symbol()),
            SortByNotANumber { got } => write!(
                f,
                "the `:sort-by` variable must be bound to a number, not `{}`",
                t(got)
            ),
            SortByUnbound { var } => write!(
                f,
                "the `:sort-by` variable `{}` must be bound to a number, but a satisfier leaves it unbound",
                t(var)
            ),
            CostNotANumber {
                got: got @ Term::Var(_),
            } => write!(
                f,
                "the cost of an operator must be a number, but `{}` is unbound",
                t(got)
            ),
            CostNotANumber { got } => write!(
                f,
                "the cost of an operator must be a number, not `{}`",
                t(got)
            ),
            CostIsNaN { step } => write!(f, "the cost of `{}` is NaN (not a number)", t(step)),
            CostSumIsNaN { step, cost, before } => write!(
                f,
                "the plan's cost becomes NaN when `{}` (cost {}) follows steps costing {}",
                t(step),
                java_double(*cost),
                java_double(*before)
            ),
            NegativeCost { step, cost } => write!(
                f,
                "`{}` costs {}: `--optimal` (branch and bound) needs costs of 0 or more",
                t(step),
                java_double(*cost)
            ),
            UnboundAtom => f.write_str(
                "this variable must be bound to an atom `(pred args...)` when it is evaluated",
            ),
            NotAnAtom { got } => write!(f, "expected an atom `(pred args...)`, got `{}`", t(got)),
            NotAnAtomList { got } => write!(
                f,
                "a variable delete or add list must be bound to a list of atoms, not `{}`",
                t(got)
            ),
            AxiomDepth { axiom, max } => write!(
                f,
                "axioms recursed more than {max} levels deep (in `{}`)",
                t(&Term::Sym(*axiom))
            ),
            StepTooDeep { operator, max } => write!(
                f,
                "a step of `{operator}` would nest lists more than {max} deep in its arguments, more than a plan file can hold"
            ),
            WrongDomain {
                problem,
                wants,
                domain,
            } => write!(
                f,
                "the problem `{problem}` is for the domain `{wants}`, not `{domain}`"
            ),
            UnknownTask { task, domain } => write!(
                f,
                "the task `{task}` is not defined by the domain `{domain}`"
            ),
            NonGroundInitialAtom { predicate: None } => {
                f.write_str("the atoms of an initial state must be ground, not a variable")
            }
            NonGroundInitialAtom { predicate: Some(p) } => write!(
                f,
                "the atoms of an initial state must be ground: this `({p} ...)` has a variable or a call"
            ),
            NotGround => f.write_str("the arguments must be ground: no variables and no calls"),
        }
    }
}

impl PlanError {
    pub fn new(kind: PlanErrorKind) -> Self {
        PlanError(Box::new(Details {
            kind,
            vars: None,
            span: None,
            in_problem: false,
        }))
    }

    /// A limit reached inside the prover or the search ([`Limit`]: time, nodes, depth, memory,
    /// an interruption).
    pub fn stopped(limit: Limit) -> Self {
        PlanError::new(PlanErrorKind::Stopped(limit))
    }

    /// The stable code of its kind ([`PlanErrorKind::code`]).
    pub fn code(&self) -> &'static str {
        self.kind.code()
    }

    /// The limit that stopped the prover or the search, if that is what this is.
    pub fn limit(&self) -> Option<Limit> {
        match self.kind {
            PlanErrorKind::Stopped(limit) => Some(limit),
            _ => None,
        }
    }

    /// Names the variables of the term by the scope it was built in (`vars` of the operator,
    /// method or axiom), unless an inner scope (an axiom under a method) named them already.
    pub fn in_scope(mut self, vars: &[String]) -> Self {
        if self.vars.is_none() && self.kind.term().is_some_and(|t| !t.is_ground()) {
            self.vars = Some(vars.into());
        }
        self
    }
    pub fn at(mut self, span: Span) -> Self {
        self.span = Some(span);
        self
    }
    pub fn in_problem(mut self) -> Self {
        self.in_problem = true;
        self
    }

    /// The message with its term printed, a variable of the term by its name in the domain
    /// (`?x`).
    pub fn render(&self, names: Names<'_>) -> String {
        Message {
            kind: &self.kind,
            names: Some(names),
            vars: self.vars.as_deref(),
        }
        .to_string()
    }

    /// The error as a diagnostic: its code, its message with its term printed with `names`
    /// (`None` for errors of lowering a domain, which have no term), its span labelled `label`
    /// and its help. Every conversion of a `PlanError` goes through here.
    pub fn diagnostic(&self, names: Option<Names<'_>>, label: &str) -> Diagnostic {
        let message = match names {
            Some(names) => self.render(names),
            None => self.to_string(),
        };
        let mut d = Diagnostic::error(self.code(), message);
        if let Some(span) = self.span {
            d = d.with_label(span, label);
        }
        if let Some(h) = self.kind.help() {
            d = d.with_help(h);
        }
        d
    }

    /// The error as a diagnostic of the file it points into, the domain's or the problem's.
    pub fn diagnostics(&self, domain: &Domain, problem: Option<&Problem>) -> Diagnostics {
        let (names, source) = match problem {
            Some(p) if self.in_problem => (p.names(), &p.source),
            Some(p) => (p.names(), &domain.source),
            None => (domain.names(), &domain.source),
        };
        Diagnostics::new(source.clone(), vec![self.diagnostic(Some(names), "here")])
    }
}

impl std::ops::Deref for PlanError {
    type Target = Details;
    fn deref(&self) -> &Details {
        &self.0
    }
}

impl std::ops::DerefMut for PlanError {
    fn deref_mut(&mut self) -> &mut Details {
        &mut self.0
    }
}

/// The message without the domain's names: its term, if any, shows as `…` (use
/// [`PlanError::render`] or [`PlanError::diagnostic`] to print it).
impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        Message {
            kind: &self.kind,
            names: None,
            vars: None,
        }
        .fmt(f)
    }
}

impl std::error::Error for PlanError {}
