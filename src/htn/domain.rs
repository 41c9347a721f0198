//! The domain and problems as the interpreter runs them: names interned, variables turned into
//! slots of their scope (`tests/domains/downward_bindings`), `imply` turned into `or`/`not`, operators, methods and axioms
//! indexed by name. Built from the syntax tree by [`super::lower`].

use super::state::FxMap;
use super::term::{Span, Sym, Symbols, Term};
use crate::syntax::Source;
use std::sync::Arc;

/// A logical expression (`tests/domains/conjunction_order`).
#[derive(Clone, Debug)]
pub enum Expr {
    /// `nil`, `()`: one empty binding.
    True,
    And(Box<[Expr]>),
    Or(Box<[Expr]>),
    Not(Box<Expr>),
    Forall(Box<Expr>, Box<Expr>),
    /// `top`: the assign is reached from the top of its precondition through `or`, `:first`,
    /// `:sort-by` only, so its value replaces a head-bound variable (`tests/domains/assign`).
    Assign {
        var: u32,
        value: Term,
        top: bool,
    },
    /// A condition `(call f ...)`, kept as a `Term::Call`.
    Call(Term),
    Atom(AtomPat),
}

/// A logical atom: `(pred args...)`, or a variable bound at run time to such a list.
#[derive(Clone, Debug)]
pub enum AtomPat {
    Pred {
        pred: Sym,
        args: Box<[Term]>,
        /// An argument is or holds a call ([`Term::has_call`], known when the domain is
        /// lowered): a query instantiates such an atom when it is made, and reads any other
        /// through the binding as written.
        calls: bool,
    },
    Var {
        var: u32,
        span: Span,
    },
}

/// A sort order for `:sort-by`.
#[derive(Clone, Copy, Debug)]
pub enum Order {
    Less,
    More,
    /// A user comparator: index into [`Domain::comparators`].
    User(u32),
}

#[derive(Clone, Debug)]
pub enum Precondition {
    Plain(Expr),
    First(Expr),
    SortBy {
        var: u32,
        order: Order,
        expr: Expr,
        span: Span,
    },
}

#[derive(Clone, Debug)]
pub enum Effect {
    Atom(AtomPat),
    Protection(AtomPat),
    Forall {
        condition: Expr,
        atoms: Box<[AtomPat]>,
    },
}

#[derive(Clone, Debug)]
pub enum Effects {
    List(Box<[Effect]>),
    /// A variable bound to a list of atoms.
    Var {
        var: u32,
        span: Span,
    },
}

/// A task: primitive names keep their `!`.
#[derive(Clone, Debug)]
pub struct TaskPat {
    pub name: Sym,
    pub args: Box<[Term]>,
    pub primitive: bool,
    pub immediate: bool,
    pub span: Span,
}

/// A task list template (method tails, problem task lists).
#[derive(Clone, Debug)]
pub enum TaskTree {
    Task(TaskPat),
    List {
        unordered: bool,
        items: Box<[TaskTree]>,
    },
}

#[derive(Clone, Debug)]
pub struct Operator {
    pub name: Sym,
    pub params: Box<[Term]>,
    pub pre: Precondition,
    pub del: Effects,
    pub add: Effects,
    pub cost: Term,
    pub vars: Box<[String]>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Branch {
    pub label: String,
    pub pre: Precondition,
    pub tasks: TaskTree,
}

#[derive(Clone, Debug)]
pub struct Method {
    pub name: Sym,
    pub params: Box<[Term]>,
    pub branches: Box<[Branch]>,
    pub vars: Box<[String]>,
}

#[derive(Clone, Debug)]
pub struct Axiom {
    pub pred: Sym,
    pub params: Box<[Term]>,
    /// A parameter of the head is or holds a call ([`Term::has_call`]): the head is then
    /// instantiated as a whole before it is matched with a query.
    pub head_calls: bool,
    pub branches: Box<[(String, Precondition)]>,
    pub vars: Box<[String]>,
    pub span: Span,
}

/// A domain ready to plan with.
#[derive(Clone, Debug)]
pub struct Domain {
    pub name: String,
    pub symbols: Symbols,
    /// How many symbols the domain itself mentions; initial-state atoms whose predicate is not
    /// among them are dropped, as JSHOP2 does.
    pub(crate) domain_symbols: usize,
    /// User function names (case kept), by index.
    pub functions: Vec<String>,
    /// User comparator names, by index.
    pub comparators: Vec<String>,
    /// Where each user function and comparator is first used.
    pub(crate) uses: super::lower::Uses,
    pub(crate) operators: Vec<Operator>,
    pub(crate) methods: Vec<Method>,
    pub(crate) axioms: Vec<Axiom>,
    pub(crate) ops_by_name: FxMap<Sym, Vec<usize>>,
    pub(crate) methods_by_name: FxMap<Sym, Vec<usize>>,
    pub(crate) axioms_by_pred: FxMap<Sym, Vec<usize>>,
    /// What the axioms' proofs read and the operators change (which axioms are static).
    pub(crate) reads: super::lower::Reads,
    /// Every name used as a task (compound or primitive) anywhere in the domain.
    pub(crate) task_names: std::collections::HashSet<Sym>,
    /// The text it was read from (diagnostics point into it).
    pub source: Source,
}

/// An atom of an initial state: its predicate and its (ground) arguments, shared with the
/// planner's state when it plans (no copy per atom).
pub type Fact = (Sym, Arc<[Term]>);

/// One planning problem: an initial state and a task list (a `defproblem` may hold several).
#[derive(Clone, Debug)]
pub struct ProblemPart {
    pub state: Vec<Fact>,
    pub tasks: TaskTree,
    pub vars: usize,
}

/// A problem file lowered against a domain: the domain's symbols plus the problem's constants.
#[derive(Clone, Debug)]
pub struct Problem {
    pub name: String,
    pub domain: String,
    pub symbols: Symbols,
    /// The domain's user function names (for printing unevaluated calls).
    pub functions: Vec<String>,
    pub domain_name: String,
    pub parts: Vec<ProblemPart>,
    pub source: Source,
}

pub(crate) const EMPTY: &[usize] = &[];

impl Domain {
    /// The label of branch `branch` of method `method` (domain order, 0-based), as a plan tree
    /// or a trace names them: the branch's name if it has one, else JSHOP2's `MethodMBranchB`.
    pub fn branch_label(&self, method: usize, branch: usize) -> &str {
        &self.methods[method].branches[branch].label
    }
    pub fn operators_for(&self, name: Sym) -> &[usize] {
        self.ops_by_name.get(&name).map_or(EMPTY, Vec::as_slice)
    }
    pub fn methods_for(&self, name: Sym) -> &[usize] {
        self.methods_by_name.get(&name).map_or(EMPTY, Vec::as_slice)
    }
    pub fn axioms_for(&self, pred: Sym) -> &[usize] {
        self.axioms_by_pred.get(&pred).map_or(EMPTY, Vec::as_slice)
    }
}
