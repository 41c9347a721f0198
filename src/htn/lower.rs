//! Lowering from the syntax tree: names interned, variables numbered per scope in order of first
//! appearance, calls resolved to built-ins or user function indices.

use super::domain::*;
use super::error::{PlanError, PlanErrorKind};
use super::state::FxMap;
use super::term::{CallTerm, Fun, Span, Symbols, Term};
use crate::syntax::{Source, ast};
use std::collections::HashSet;
use std::sync::Arc;

mod problem;
mod statics;
pub use problem::{ProblemReader, problem};
pub(crate) use statics::Reads;

/// The variables of one scope (an operator, method, axiom or problem), by first appearance.
#[derive(Default)]
struct Scope {
    names: Vec<String>,
}

impl Scope {
    fn slot(&mut self, v: &ast::Var) -> u32 {
        match self.names.iter().position(|n| *n == v.name) {
            Some(i) => i as u32,
            None => {
                self.names.push(v.name.clone());
                (self.names.len() - 1) as u32
            }
        }
    }
}

struct Lowerer<'a> {
    symbols: &'a mut Symbols,
    functions: &'a mut Vec<String>,
    comparators: &'a mut Vec<String>,
    /// In a problem no new user function may appear.
    closed: bool,
    scope: Scope,
    /// Where each user function and comparator is first used, by index.
    uses: Uses,
}

impl<'a> Lowerer<'a> {
    /// A lowerer over these tables, with an empty scope (`closed`: a problem's, see the field).
    fn new(
        symbols: &'a mut Symbols,
        functions: &'a mut Vec<String>,
        comparators: &'a mut Vec<String>,
        closed: bool,
    ) -> Self {
        Lowerer {
            symbols,
            functions,
            comparators,
            closed,
            scope: Scope::default(),
            uses: Uses::default(),
        }
    }
}

/// Where a domain first uses each of its user functions and comparators (for the error that
/// one is not registered).
#[derive(Clone, Debug, Default)]
pub(crate) struct Uses {
    pub functions: Vec<Span>,
    pub comparators: Vec<Span>,
}

fn first_use(spans: &mut Vec<Span>, index: u32, span: Span) {
    if index as usize == spans.len() {
        spans.push(span);
    }
}

fn index_of(table: &mut Vec<String>, name: &str) -> u32 {
    match table.iter().position(|n| n == name) {
        Some(i) => i as u32,
        None => {
            table.push(name.to_string());
            (table.len() - 1) as u32
        }
    }
}

impl Lowerer<'_> {
    fn term(&mut self, t: &ast::TermAst) -> Result<Term, PlanError> {
        Ok(match t {
            ast::TermAst::Var(v) => Term::Var(self.scope.slot(v)),
            ast::TermAst::Const(n) => Term::Sym(self.symbols.intern(&n.name)),
            ast::TermAst::Num { value, .. } => Term::Num(*value),
            ast::TermAst::Nil(_) => Term::Nil,
            ast::TermAst::List { items, tail, .. } => {
                let items = self.terms(items)?;
                let tail = match tail {
                    Some(t) => self.term(t)?,
                    None => Term::Nil,
                };
                Term::list(items, tail)
            }
            ast::TermAst::Call(c) => self.call(c)?,
        })
    }

    fn terms(&mut self, ts: &[ast::TermAst]) -> Result<Vec<Term>, PlanError> {
        ts.iter().map(|t| self.term(t)).collect()
    }

    fn call(&mut self, c: &ast::Call) -> Result<Term, PlanError> {
        let fun = match &c.fun {
            ast::FunName::Builtin { op, .. } => Fun::Builtin(*op),
            ast::FunName::User { name, span } => {
                if self.closed && !self.functions.iter().any(|n| n == name) {
                    return Err(PlanError::new(PlanErrorKind::UnusedFunction {
                        name: name.clone(),
                    })
                    .at(*span));
                }
                let i = index_of(self.functions, name);
                first_use(&mut self.uses.functions, i, *span);
                Fun::User(i)
            }
        };
        let args = self.terms(&c.args)?;
        Ok(Term::Call(Arc::new(CallTerm {
            fun,
            args: args.into_boxed_slice(),
            span: c.span,
        })))
    }

    fn atom(&mut self, a: &ast::Atom) -> Result<AtomPat, PlanError> {
        Ok(match a {
            ast::Atom::Pred(p) => {
                let args = self.terms(&p.args)?.into_boxed_slice();
                AtomPat::Pred {
                    pred: self.symbols.intern(&p.pred.name),
                    calls: args.iter().any(Term::has_call),
                    args,
                }
            }
            ast::Atom::Var(v) => AtomPat::Var {
                var: self.scope.slot(v),
                span: v.span,
            },
        })
    }

    fn expr(&mut self, e: &ast::ExprAst, top: bool) -> Result<Expr, PlanError> {
        Ok(match e {
            ast::ExprAst::Nil(_) => Expr::True,
            ast::ExprAst::And { items, .. } => match items.len() {
                0 => Expr::True,
                1 => self.expr(&items[0], top)?,
                _ => Expr::And(self.exprs(items, false)?),
            },
            ast::ExprAst::Or { items, .. } => match items.len() {
                1 => self.expr(&items[0], top)?,
                _ => Expr::Or(self.exprs(items, top)?),
            },
            ast::ExprAst::Not { expr, .. } => Expr::Not(Box::new(self.expr(expr, false)?)),
            ast::ExprAst::Imply {
                premise,
                consequence,
                ..
            } => {
                let not = Expr::Not(Box::new(self.expr(premise, false)?));
                Expr::Or(vec![not, self.expr(consequence, top)?].into_boxed_slice())
            }
            ast::ExprAst::Forall {
                premise,
                consequence,
                ..
            } => Expr::Forall(
                Box::new(self.expr(premise, false)?),
                Box::new(self.expr(consequence, false)?),
            ),
            ast::ExprAst::Assign { var, value, .. } => Expr::Assign {
                var: self.scope.slot(var),
                value: self.term(value)?,
                top,
            },
            ast::ExprAst::Call(c) => Expr::Call(self.call(c)?),
            ast::ExprAst::Atom(a) => Expr::Atom(self.atom(a)?),
        })
    }

    fn exprs(&mut self, es: &[ast::ExprAst], top: bool) -> Result<Box<[Expr]>, PlanError> {
        es.iter().map(|e| self.expr(e, top)).collect()
    }

    fn precondition(&mut self, p: &ast::Precondition) -> Result<Precondition, PlanError> {
        Ok(match p {
            ast::Precondition::Plain(e) => Precondition::Plain(self.expr(e, true)?),
            ast::Precondition::First { expr, .. } => Precondition::First(self.expr(expr, true)?),
            ast::Precondition::SortBy {
                var,
                cmp,
                expr,
                span,
            } => {
                let order = match cmp {
                    None
                    | Some(ast::FunName::Builtin {
                        op: ast::Builtin::Less,
                        ..
                    }) => Order::Less,
                    Some(ast::FunName::Builtin {
                        op: ast::Builtin::More,
                        ..
                    }) => Order::More,
                    Some(ast::FunName::Builtin { op, span }) => {
                        return Err(
                            PlanError::new(PlanErrorKind::BadComparator { op: *op }).at(*span)
                        );
                    }
                    Some(ast::FunName::User { name, span }) => {
                        let i = index_of(self.comparators, name);
                        first_use(&mut self.uses.comparators, i, *span);
                        Order::User(i)
                    }
                };
                let var = self.scope.slot(var);
                Precondition::SortBy {
                    var,
                    order,
                    expr: self.expr(expr, true)?,
                    span: *span,
                }
            }
        })
    }

    fn effects(&mut self, e: &ast::Effects) -> Result<Effects, PlanError> {
        Ok(match e {
            ast::Effects::Nil(_) => Effects::List(Box::new([])),
            ast::Effects::Var(v) => Effects::Var {
                var: self.scope.slot(v),
                span: v.span,
            },
            ast::Effects::List { items, .. } => Effects::List(
                items
                    .iter()
                    .map(|x| {
                        Ok(match x {
                            ast::Effect::Atom(a) => Effect::Atom(self.atom(a)?),
                            ast::Effect::Protection { atom, .. } => {
                                Effect::Protection(self.atom(atom)?)
                            }
                            ast::Effect::Forall {
                                condition, atoms, ..
                            } => Effect::Forall {
                                condition: self.expr(condition, true)?,
                                atoms: atoms
                                    .iter()
                                    .map(|a| self.atom(a))
                                    .collect::<Result<_, _>>()?,
                            },
                        })
                    })
                    .collect::<Result<_, PlanError>>()?,
            ),
        })
    }

    fn tasks(&mut self, t: &ast::TaskList) -> Result<TaskTree, PlanError> {
        Ok(match t {
            ast::TaskList::Nil(_) => TaskTree::List {
                unordered: false,
                items: Box::new([]),
            },
            ast::TaskList::List {
                unordered, items, ..
            } => TaskTree::List {
                unordered: *unordered,
                items: items
                    .iter()
                    .map(|i| match i {
                        ast::TaskItem::List(l) => self.tasks(l),
                        ast::TaskItem::Task(a) => Ok(TaskTree::Task(self.task(a)?)),
                    })
                    .collect::<Result<_, _>>()?,
            },
        })
    }

    fn task(&mut self, a: &ast::TaskAtom) -> Result<TaskPat, PlanError> {
        let args = self.terms(&a.args)?.into_boxed_slice();
        Ok(TaskPat {
            name: self.symbols.intern(&a.name.name),
            args,
            primitive: a.is_primitive(),
            immediate: a.immediate,
            span: a.span,
        })
    }

    fn take_vars(&mut self) -> Box<[String]> {
        std::mem::take(&mut self.scope).names.into_boxed_slice()
    }
}

fn collect_task_names(t: &TaskTree, out: &mut HashSet<super::term::Sym>) {
    match t {
        TaskTree::Task(p) => {
            out.insert(p.name);
        }
        TaskTree::List { items, .. } => items.iter().for_each(|i| collect_task_names(i, out)),
    }
}

/// Lowers a parsed domain.
pub fn domain(d: &ast::DomainAst) -> Result<Domain, PlanError> {
    let mut symbols = Symbols::default();
    let (mut functions, mut comparators) = (Vec::new(), Vec::new());
    let mut lw = Lowerer::new(&mut symbols, &mut functions, &mut comparators, false);
    let (mut operators, mut methods, mut axioms) = (Vec::new(), Vec::new(), Vec::new());
    for el in &d.elements {
        match el {
            ast::Element::Operator(o) => {
                let params = lw.terms(&o.head.args)?.into_boxed_slice();
                let name = lw.symbols.intern(&o.head.name.name);
                let pre = lw.precondition(&o.precondition)?;
                let del = lw.effects(&o.delete)?;
                let add = lw.effects(&o.add)?;
                let cost = match &o.cost {
                    Some(c) => lw.term(c)?,
                    None => Term::Num(1.0),
                };
                operators.push(Operator {
                    name,
                    params,
                    pre,
                    del,
                    add,
                    cost,
                    vars: lw.take_vars(),
                    span: o.span,
                });
            }
            ast::Element::Method(m) => {
                let params = lw.terms(&m.head.args)?.into_boxed_slice();
                let name = lw.symbols.intern(&m.head.name.name);
                let k = methods.len();
                let branches = m
                    .branches
                    .iter()
                    .enumerate()
                    .map(|(i, b)| {
                        Ok(Branch {
                            label: b
                                .label
                                .as_ref()
                                .map_or_else(|| format!("Method{k}Branch{i}"), |l| l.name.clone()),
                            pre: lw.precondition(&b.precondition)?,
                            tasks: lw.tasks(&b.tasks)?,
                        })
                    })
                    .collect::<Result<_, PlanError>>()?;
                methods.push(Method {
                    name,
                    params,
                    branches,
                    vars: lw.take_vars(),
                });
            }
            ast::Element::Axiom(a) => {
                let k = axioms.len();
                let head = lw.atom(&a.head)?;
                let branches = a
                    .branches
                    .iter()
                    .enumerate()
                    .map(|(i, b)| {
                        let label = b
                            .label
                            .as_ref()
                            .map_or_else(|| format!("Axiom{k}Branch{i}"), |l| l.name.clone());
                        Ok((label, lw.precondition(&b.precondition)?))
                    })
                    .collect::<Result<_, PlanError>>()?;
                let vars = lw.take_vars();
                // An axiom with a variable head is accepted and never used.
                if let AtomPat::Pred { pred, args, calls } = head {
                    axioms.push(Axiom {
                        pred,
                        params: args,
                        head_calls: calls,
                        branches,
                        vars,
                        span: a.span,
                    });
                }
            }
        }
    }
    let uses = std::mem::take(&mut lw.uses);
    let mut task_names = HashSet::new();
    let mut ops_by_name = FxMap::default();
    let mut methods_by_name = FxMap::default();
    let mut axioms_by_pred = FxMap::default();
    for (i, o) in operators.iter().enumerate() {
        ops_by_name.entry(o.name).or_insert_with(Vec::new).push(i);
        task_names.insert(o.name);
    }
    for (i, m) in methods.iter().enumerate() {
        methods_by_name
            .entry(m.name)
            .or_insert_with(Vec::new)
            .push(i);
        task_names.insert(m.name);
        for b in m.branches.iter() {
            collect_task_names(&b.tasks, &mut task_names);
        }
    }
    for (i, a) in axioms.iter().enumerate() {
        axioms_by_pred
            .entry(a.pred)
            .or_insert_with(Vec::new)
            .push(i);
    }
    let reads = statics::reads(&operators, &axioms);
    Ok(Domain {
        name: d.name.name.clone(),
        domain_symbols: symbols.len(),
        symbols,
        functions,
        comparators,
        uses,
        operators,
        methods,
        axioms,
        ops_by_name,
        methods_by_name,
        axioms_by_pred,
        reads,
        task_names,
        source: Source::new(d.name.name.clone(), String::new()),
    })
}

/// Lowers something typed at a prompt, in a scope of its own, against a problem's names;
/// returns it with the names of its variables, by slot.
fn at_prompt<T>(
    symbols: &mut Symbols,
    functions: &[String],
    f: impl FnOnce(&mut Lowerer<'_>) -> Result<T, PlanError>,
) -> Result<(T, Vec<String>), PlanError> {
    let (mut functions, mut comparators) = (functions.to_vec(), Vec::new());
    let mut lw = Lowerer::new(symbols, &mut functions, &mut comparators, true);
    let t = f(&mut lw)?;
    Ok((t, lw.scope.names))
}

/// Lowers an expression typed at a prompt (`?- expr`), as a precondition.
pub fn query(
    e: &ast::ExprAst,
    symbols: &mut Symbols,
    functions: &[String],
) -> Result<(Expr, Vec<String>), PlanError> {
    at_prompt(symbols, functions, |lw| lw.expr(e, true))
}

/// Lowers the ground arguments of an atom or task typed in a REPL, with a problem's symbols.
pub fn ground_terms(
    ts: &[ast::TermAst],
    pr: &mut Problem,
    span: Span,
) -> Result<Vec<Term>, PlanError> {
    let (args, vars) = at_prompt(&mut pr.symbols, &pr.functions, |lw| lw.terms(ts))?;
    if !vars.is_empty() || !args.iter().all(Term::is_ground) {
        return Err(PlanError::new(PlanErrorKind::NotGround).at(span));
    }
    Ok(args)
}
