//! A world state to work with by hand (the REPL's `?- expr`, applying an operator, listing the
//! reductions of a task), with the same prover, effects and method semantics as the search.

use super::builtins::Functions;
use super::domain::{Domain, Problem};
use super::error::PlanError;
use super::network::{Net, build};
use super::operator::{apply, cost};
use super::plan::{Step, task_text};
use super::prover::{Comparator, Ctx, PreIt, make};
use super::state::State;
use super::term::{Names, Symbols, Term};
use super::unify::{Bindings, instantiate_all, matches_all};
use super::{Planner, lower};
use crate::syntax::ast;

/// The state of one part of a problem, with the planner's user functions.
pub struct Session<'d> {
    domain: &'d Domain,
    symbols: Symbols,
    functions: Functions,
    comparators: Vec<Option<Comparator>>,
    pub state: State,
}

/// One way a method can reduce a task: the method, its active branch, the subtasks as text.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduction {
    pub method: usize,
    pub branch: usize,
    pub label: String,
    pub subtasks: Vec<String>,
}

/// The bindings of one answer to a query: each variable's name and value.
pub type Answer = Vec<(String, Term)>;

impl<'d> Planner<'d> {
    /// A session on the initial state of part `part` of `problem`.
    pub fn session(&self, problem: &Problem, part: usize) -> Result<Session<'d>, PlanError> {
        let (functions, comparators) = self.tables()?;
        let p = problem.parts.get(part).ok_or_else(|| {
            PlanError::new(
                "aerie::htn::no_such_part",
                format!("the problem has {} parts", problem.parts.len()),
            )
        })?;
        Ok(Session {
            domain: self.domain,
            symbols: problem.symbols.clone(),
            functions,
            comparators,
            state: Planner::initial_state(p),
        })
    }
}

impl Session<'_> {
    pub fn names(&self) -> Names<'_> {
        Names {
            symbols: &self.symbols,
            functions: &self.functions.names,
            domain: &self.domain.name,
        }
    }

    /// The first `max` satisfiers of `e` in the current state, in JSHOP2's order.
    pub fn query(&mut self, e: &ast::Expr, max: usize) -> Result<Vec<Answer>, PlanError> {
        let (expr, vars) = lower::query(e, &mut self.symbols, &self.functions.names)?;
        let cx = Ctx::new(self.domain, &self.functions, &self.comparators);
        let mut b = Bindings::new(vars.len());
        let mut it = make(&expr, &cx, &self.state, &b)?;
        let mut out = Vec::new();
        while out.len() < max && it.next(&cx, &self.state, &mut b)? {
            let answer = vars
                .iter()
                .enumerate()
                .filter_map(|(i, n)| b.get(i as u32).map(|t| (n.clone(), t.clone())))
                .collect();
            out.push(answer);
        }
        Ok(out)
    }

    /// Applies the first applicable instance of a primitive task (operators in domain order,
    /// satisfiers in order) and returns its step, or `None` when no instance applies.
    pub fn apply(&mut self, t: &ast::TaskAtom) -> Result<Option<Step>, PlanError> {
        let task = lower::task(t, &mut self.symbols, &self.functions.names)?;
        let cx = Ctx::new(self.domain, &self.functions, &self.comparators);
        let args = instantiate_all(&task.args, &Bindings::new(0), &self.functions)?;
        for &i in self.domain.operators_for(task.name) {
            let op = &self.domain.operators[i];
            let mut b = Bindings::new(op.vars.len());
            if !matches_all(&op.params, &args, &mut b, &self.functions)? {
                continue;
            }
            let mut it = PreIt::new(&op.pre, &cx, &self.state, &mut b)?;
            while it.next(&cx, &self.state, &mut b)? {
                let mark = self.state.mark();
                if apply(op, &mut b, &cx, &mut self.state)? {
                    let args = instantiate_all(&op.params, &b, &self.functions)?;
                    let step = Step {
                        name: op.name,
                        args: args.into_boxed_slice(),
                        cost: cost(op, &b, &cx)?,
                    };
                    self.state.commit();
                    return Ok(Some(step));
                }
                self.state.undo(mark);
            }
        }
        Ok(None)
    }

    /// Every reduction of a compound task in the current state: methods in domain order, each
    /// with the satisfiers of its active branch (the first branch that has any).
    pub fn reductions(&mut self, t: &ast::TaskAtom) -> Result<Vec<Reduction>, PlanError> {
        let task = lower::task(t, &mut self.symbols, &self.functions.names)?;
        let cx = Ctx::new(self.domain, &self.functions, &self.comparators);
        let args = instantiate_all(&task.args, &Bindings::new(0), &self.functions)?;
        let mut out = Vec::new();
        for &i in self.domain.methods_for(task.name) {
            let m = &self.domain.methods[i];
            let mut b = Bindings::new(m.vars.len());
            if !matches_all(&m.params, &args, &mut b, &self.functions)? {
                continue;
            }
            for (k, br) in m.branches.iter().enumerate() {
                let mut it = PreIt::new(&br.pre, &cx, &self.state, &mut b)?;
                let mut found = false;
                while it.next(&cx, &self.state, &mut b)? {
                    found = true;
                    let items = build(&br.tasks, &b, &self.functions, false)?;
                    let subtasks = Net::prepend(items, Net::default())
                        .tasks()
                        .iter()
                        .map(|t| task_text(t, self.names()))
                        .collect();
                    out.push(Reduction {
                        method: i,
                        branch: k,
                        label: br.label.clone(),
                        subtasks,
                    });
                }
                if found {
                    break;
                }
            }
        }
        Ok(out)
    }
}
