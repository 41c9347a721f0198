//! Errors of the interpreter: lowering (unknown names, non-ground initial atoms), evaluation
//! (built-ins on non-numbers, unbound variable atoms) and limits. Each has a stable code and,
//! where it comes from the user's text, the span.

use super::search::Limit;
use super::term::{Names, Show, ShowIn, Span, Term};
use std::fmt;

/// Boxed, so that the `Result`s of the prover's hot paths stay two words wide (an unboxed
/// error made every `Result<bool, PlanError>` 120 bytes).
#[derive(Clone, Debug)]
pub struct PlanError(Box<Details>);

/// What a [`PlanError`] says (reached through `Deref`: `e.code`, `e.span`).
#[derive(Clone, Debug)]
pub struct Details {
    /// A stable code such as `aerie::htn::not_a_number`.
    pub code: &'static str,
    /// The message; `{}` stands for [`PlanError::term`], rendered with the domain's names.
    pub message: String,
    pub term: Option<Term>,
    /// The variable names of the operator, method or axiom the term belongs to
    /// ([`PlanError::in_scope`]): a variable left in the term is shown as the user wrote it.
    pub vars: Option<Box<[String]>>,
    pub span: Option<Span>,
    /// `true` when the span points into the problem file rather than the domain file.
    pub in_problem: bool,
    pub help: Option<String>,
    /// Set when a limit stopped the prover or the search ([`PlanError::stopped`]): not a
    /// failure of the domain, the search reports it as [`Limit`] with the plans found so far.
    pub limit: Option<Limit>,
}

impl PlanError {
    pub fn new(code: &'static str, message: impl Into<String>) -> Self {
        PlanError(Box::new(Details {
            code,
            message: message.into(),
            term: None,
            vars: None,
            span: None,
            in_problem: false,
            help: None,
            limit: None,
        }))
    }

    /// A limit reached inside the prover or the search ([`Limit`]: time, nodes, depth, memory,
    /// an interruption).
    pub fn stopped(limit: Limit) -> Self {
        let mut e = PlanError::new("aerie::htn::limit", format!("stopped: {limit} reached"));
        e.limit = Some(limit);
        e
    }
    pub fn with_term(mut self, t: Term) -> Self {
        self.term = Some(t);
        self
    }
    /// Names the variables of the term by the scope it was built in (`vars` of the operator,
    /// method or axiom), unless an inner scope (an axiom under a method) named them already.
    pub fn in_scope(mut self, vars: &[String]) -> Self {
        if self.vars.is_none() && self.term.as_ref().is_some_and(|t| !t.is_ground()) {
            self.vars = Some(vars.into());
        }
        self
    }
    pub fn at(mut self, span: Span) -> Self {
        self.span = Some(span);
        self
    }
    pub fn at_opt(mut self, span: Option<Span>) -> Self {
        self.span = span;
        self
    }
    pub fn in_problem(mut self) -> Self {
        self.in_problem = true;
        self
    }
    pub fn help(mut self, h: impl Into<String>) -> Self {
        self.help = Some(h.into());
        self
    }
    /// The message with its term printed, a variable of the term by its name in the domain
    /// (`?x`).
    pub fn render(&self, names: Names<'_>) -> String {
        match (&self.term, &self.vars) {
            (Some(t), Some(vars)) => self
                .message
                .replace("{}", &ShowIn(t, names, vars).to_string()),
            (Some(t), None) => self.message.replace("{}", &Show(t, names).to_string()),
            (None, _) => self.message.clone(),
        }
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
        match self.term {
            Some(_) => f.write_str(&self.message.replace("{}", "…")),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for PlanError {}
