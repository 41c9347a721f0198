//! The typed syntax tree of JSHOP2 domain and problem files (`grammar/jshop2.ebnf`).
//!
//! Every node keeps the [`Span`] of the source text it came from, so that diagnostics from every
//! later stage (semantic checks, the interpreter, the REPL) can point into the user's file.
//! Names are already case-folded as JSHOP2 does it: every symbol lower-cased, except the names of
//! user functions and comparators, which keep their case ([`FunName::User`]).
//!
//! The tree records meaning, not layout: `(a b)` and `(and a b)` are both [`ExprAst::And`]; the
//! pretty-printer writes one canonical form. `nil` and `()` stay distinct where the grammar makes
//! them distinct (a `nil` precondition is [`ExprAst::Nil`], `()` is an empty [`ExprAst::And`]).
//!
//! The four nodes that `htn` lowers into types of its own end in `Ast` ([`DomainAst`],
//! [`ProblemAst`], [`ExprAst`], [`TermAst`]): the tree as read, beside `htn::Domain`,
//! `htn::Problem`, `htn::Expr` and `htn::Term`, the form the planner runs.

use std::fmt;

/// A byte range `start..end` in one source file. Line and column are computed on demand from the
/// source text (see `syntax::Source`).
///
/// Trees compare with their spans: a tree read from a file equals only a tree read from the same
/// text. (The round-trip tests compare the structure of a file and of its canonical form apart,
/// and check every span of both against the text it was read from.)
#[derive(Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn new(start: usize, end: usize) -> Self {
        Span { start, end }
    }
    /// The smallest span covering both.
    pub fn to(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }
    pub fn len(&self) -> usize {
        self.end - self.start
    }
    pub fn is_empty(&self) -> bool {
        self.end == self.start
    }
}

impl fmt::Debug for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}..{}", self.start, self.end)
    }
}

/// A whole file: JSHOP2 reads one `defdomain` or one `defproblem` and ignores what follows.
#[derive(Clone, Debug, PartialEq)]
pub enum File {
    Domain(DomainAst),
    Problem(ProblemAst),
}

/// An identifier (`ID`, or `OPID` for primitive task names, which keep their `!`/`!!`),
/// lower-cased.
#[derive(Clone, Debug, PartialEq)]
pub struct Name {
    pub name: String,
    pub span: Span,
}

/// A variable (`VARID`), lower-cased, including its leading `?` (`?` alone is legal).
#[derive(Clone, Debug, PartialEq)]
pub struct Var {
    pub name: String,
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Domains

/// `(defdomain NAME (ELEMENT+))`
#[derive(Clone, Debug, PartialEq)]
pub struct DomainAst {
    pub name: Name,
    pub elements: Vec<Element>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // a domain holds few elements; boxing would only add noise
pub enum Element {
    Operator(Operator),
    Method(Method),
    Axiom(Axiom),
}

/// The head of an operator or method: `(NAME ARGS...)`. For operators the name is an `OPID`
/// (starts with `!`), for methods an `ID`.
#[derive(Clone, Debug, PartialEq)]
pub struct Head {
    pub name: Name,
    pub args: Vec<TermAst>,
    pub span: Span,
}

/// `(:operator HEAD PRECONDITION DELETE ADD [COST])`; the cost defaults to 1.0 when absent.
#[derive(Clone, Debug, PartialEq)]
pub struct Operator {
    pub head: Head,
    pub precondition: Precondition,
    pub delete: Effects,
    pub add: Effects,
    pub cost: Option<TermAst>,
    pub span: Span,
}

/// `(:method HEAD [LABEL] PRECONDITION TASKLIST ...)`: one or more branches, an if-then-else.
#[derive(Clone, Debug, PartialEq)]
pub struct Method {
    pub head: Head,
    pub branches: Vec<MethodBranch>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct MethodBranch {
    pub label: Option<Name>,
    pub precondition: Precondition,
    pub tasks: TaskList,
    pub span: Span,
}

/// `(:- HEAD [LABEL] PRECONDITION ...)`: one or more branches, an if-then-else. The head may be
/// a variable (JSHOP2 accepts it and never uses such an axiom).
#[derive(Clone, Debug, PartialEq)]
pub struct Axiom {
    pub head: Atom,
    pub branches: Vec<AxiomBranch>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AxiomBranch {
    pub label: Option<Name>,
    pub precondition: Precondition,
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Preconditions and logical expressions

/// The top of a precondition (`lp` in the grammar).
#[derive(Clone, Debug, PartialEq)]
pub enum Precondition {
    Plain(ExprAst),
    /// `(:first EXPR)`: only the first binding.
    First {
        expr: ExprAst,
        span: Span,
    },
    /// `(:sort-by ?v [CMP] EXPR)`: every binding, stably sorted by `?v`; `<` when `cmp` is absent.
    SortBy {
        var: Var,
        cmp: Option<FunName>,
        expr: ExprAst,
        span: Span,
    },
}

/// A logical expression (`le`).
#[derive(Clone, Debug, PartialEq)]
pub enum ExprAst {
    /// `nil`: true.
    Nil(Span),
    /// `(and E...)` or `(E...)`: a conjunction; `()` is the empty conjunction (true).
    And { items: Vec<ExprAst>, span: Span },
    /// `(or E+)`
    Or { items: Vec<ExprAst>, span: Span },
    /// `(not E)`
    Not { expr: Box<ExprAst>, span: Span },
    /// `(imply A B)`, evaluated as `(or (not A) B)`.
    Imply {
        premise: Box<ExprAst>,
        consequence: Box<ExprAst>,
        span: Span,
    },
    /// `(forall (VARS) PREMISE CONSEQUENCE)`; the variable list is parsed and not used.
    Forall {
        vars: Vec<Var>,
        premise: Box<ExprAst>,
        consequence: Box<ExprAst>,
        span: Span,
    },
    /// `(assign ?v TERM)`
    Assign {
        var: Var,
        value: TermAst,
        span: Span,
    },
    /// `(call F ARGS...)` as a condition: true unless it evaluates to NIL.
    Call(Call),
    /// A logical atom, or a variable atom bound at run time.
    Atom(Atom),
}

/// A logical atom (`la`).
#[derive(Clone, Debug, PartialEq)]
pub enum Atom {
    /// `(PRED ARGS...)`
    Pred(PredAtom),
    /// `?v`: a variable bound (by the head match) to a list `(pred args...)`.
    Var(Var),
}

#[derive(Clone, Debug, PartialEq)]
pub struct PredAtom {
    pub pred: Name,
    pub args: Vec<TermAst>,
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Effects

/// A delete or add list (`da`).
#[derive(Clone, Debug, PartialEq)]
pub enum Effects {
    /// `nil`
    Nil(Span),
    /// `(EFFECT...)`; `()` is an empty list.
    List { items: Vec<Effect>, span: Span },
    /// `?v`: bound at run time to a list of atoms `((p args...) ...)`.
    Var(Var),
}

/// One element of a delete or add list (`dae`).
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    Atom(Atom),
    /// `(:protection ATOM)`
    Protection {
        atom: Atom,
        span: Span,
    },
    /// `(forall (VARS) CONDITION (ATOM...))`; `atoms` is empty for `nil` or `()`.
    Forall {
        vars: Vec<Var>,
        condition: ExprAst,
        atoms: Vec<Atom>,
        span: Span,
    },
}

// ---------------------------------------------------------------------------------------------
// Task lists

/// A task list: `nil`, or `([:unordered] ITEM...)`. Ordered unless marked `:unordered`.
#[derive(Clone, Debug, PartialEq)]
pub enum TaskList {
    Nil(Span),
    List {
        unordered: bool,
        items: Vec<TaskItem>,
        span: Span,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub enum TaskItem {
    List(TaskList),
    Task(TaskAtom),
}

/// `([:immediate] NAME ARGS...)`; `name` is an `OPID` (primitive, starts with `!`) or an `ID`
/// (compound).
#[derive(Clone, Debug, PartialEq)]
pub struct TaskAtom {
    pub immediate: bool,
    pub name: Name,
    pub args: Vec<TermAst>,
    pub span: Span,
}

impl TaskAtom {
    pub fn is_primitive(&self) -> bool {
        self.name.name.starts_with('!')
    }
}

// ---------------------------------------------------------------------------------------------
// Terms

#[derive(Clone, Debug, PartialEq)]
pub enum TermAst {
    Var(Var),
    /// A constant symbol, lower-cased.
    Const(Name),
    /// Every number is an IEEE double, as `Double.parseDouble` reads it.
    Num {
        value: f64,
        span: Span,
    },
    /// `nil` or `()`: the empty list.
    Nil(Span),
    /// `(T...)` or `(T... . TAIL)`; never empty (that is [`TermAst::Nil`]).
    List {
        items: Vec<TermAst>,
        tail: Option<Box<TermAst>>,
        span: Span,
    },
    /// `(call F ARGS...)`, evaluated as soon as its arguments are ground.
    Call(Call),
}

/// `(call F ARGS...)`
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    pub fun: FunName,
    pub args: Vec<TermAst>,
    pub span: Span,
}

/// The function of a call term, or the comparator of `:sort-by`.
#[derive(Clone, Debug, PartialEq)]
pub enum FunName {
    Builtin {
        op: Builtin,
        span: Span,
    },
    /// A user function or comparator; the name keeps its case (`MyFunc`, `CheckNull`).
    User {
        name: String,
        span: Span,
    },
}

/// The built-in functions of JSHOP2's `StdLib`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Builtin {
    Plus,
    Minus,
    Mul,
    Div,
    Pow,
    Less,
    LessEq,
    More,
    MoreEq,
    Equal,
    NotEqual,
    Member,
}

impl Builtin {
    /// The token as written in JSHOP2 source (`member` for [`Builtin::Member`]).
    pub fn symbol(self) -> &'static str {
        match self {
            Builtin::Plus => "+",
            Builtin::Minus => "-",
            Builtin::Mul => "*",
            Builtin::Div => "/",
            Builtin::Pow => "^",
            Builtin::Less => "<",
            Builtin::LessEq => "<=",
            Builtin::More => ">",
            Builtin::MoreEq => ">=",
            Builtin::Equal => "=",
            Builtin::NotEqual => "!=",
            Builtin::Member => "member",
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Problems

/// `(defproblem NAME DOMAIN (STATE TASKLIST)+)`: each pair is a separate planning problem on the
/// same domain, solved in order.
#[derive(Clone, Debug, PartialEq)]
pub struct ProblemAst {
    pub name: Name,
    pub domain: Name,
    pub pairs: Vec<ProblemPair>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ProblemPair {
    /// The initial state; `nil` and `()` are both empty. JSHOP2 requires every atom to be ground
    /// (a semantic check reports the others).
    pub state: Vec<Atom>,
    pub tasks: TaskList,
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Spans of the enum nodes

impl Precondition {
    pub fn span(&self) -> Span {
        match self {
            Precondition::Plain(e) => e.span(),
            Precondition::First { span, .. } | Precondition::SortBy { span, .. } => *span,
        }
    }
}

impl ExprAst {
    pub fn span(&self) -> Span {
        match self {
            ExprAst::Nil(span)
            | ExprAst::And { span, .. }
            | ExprAst::Or { span, .. }
            | ExprAst::Not { span, .. }
            | ExprAst::Imply { span, .. }
            | ExprAst::Forall { span, .. }
            | ExprAst::Assign { span, .. } => *span,
            ExprAst::Call(c) => c.span,
            ExprAst::Atom(a) => a.span(),
        }
    }
}

impl Atom {
    pub fn span(&self) -> Span {
        match self {
            Atom::Pred(p) => p.span,
            Atom::Var(v) => v.span,
        }
    }
}

impl Effects {
    pub fn span(&self) -> Span {
        match self {
            Effects::Nil(span) | Effects::List { span, .. } => *span,
            Effects::Var(v) => v.span,
        }
    }
}

impl Effect {
    pub fn span(&self) -> Span {
        match self {
            Effect::Atom(a) => a.span(),
            Effect::Protection { span, .. } | Effect::Forall { span, .. } => *span,
        }
    }
}

impl TaskList {
    pub fn span(&self) -> Span {
        match self {
            TaskList::Nil(span) | TaskList::List { span, .. } => *span,
        }
    }
}

impl TaskItem {
    pub fn span(&self) -> Span {
        match self {
            TaskItem::List(l) => l.span(),
            TaskItem::Task(t) => t.span,
        }
    }
}

impl TermAst {
    pub fn span(&self) -> Span {
        match self {
            TermAst::Var(v) => v.span,
            TermAst::Const(n) => n.span,
            TermAst::Num { span, .. } | TermAst::Nil(span) | TermAst::List { span, .. } => *span,
            TermAst::Call(c) => c.span,
        }
    }
}

impl FunName {
    pub fn span(&self) -> Span {
        match self {
            FunName::Builtin { span, .. } | FunName::User { span, .. } => *span,
        }
    }
}

impl Element {
    pub fn span(&self) -> Span {
        match self {
            Element::Operator(o) => o.span,
            Element::Method(m) => m.span,
            Element::Axiom(a) => a.span,
        }
    }
}
