//! What an interactive session needs from the interpreter besides [`Planner::solve`]: proving a
//! query against a state, the reductions of a network's next tasks ([`search::by_hand`]), applying
//! an operator instance by hand, and planning from an edited state.

use super::domain::Expr;
use super::network::{Item, Net, Task};
use super::plan::Step;
use super::prover::{Ctx, make};
use super::search::by_hand::{self, ReducedBy, Reduction, Tracer, Tried};
use super::state::State;
use super::term::{Sym, Term};
use super::unify::Bindings;
use super::{PlanError, Planner, Problem, network};
use std::rc::Rc;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

impl Planner<'_> {
    /// Stops the search with [`super::Limit::Interrupted`] once `flag` is set.
    pub fn cancel_on(&mut self, flag: Arc<AtomicBool>) -> &mut Self {
        self.options.cancel = Some(flag);
        self
    }
    /// Calls `hook` for every operator, method and axiom tried ([`Tried`]).
    pub fn trace_with(&mut self, hook: impl Fn(&Tried<'_>, bool, usize) + 'static) -> &mut Self {
        self.options.trace = Some(Tracer(Rc::new(hook)));
        self
    }
    /// Keeps the deepest dead end of a search without a plan ([`super::Solution::dead_end`]).
    pub fn why(&mut self, on: bool) -> &mut Self {
        self.options.why = on;
        self
    }

    /// Runs `f` with this planner's prover context (its user functions and comparators).
    fn with_ctx<R>(
        &self,
        f: impl FnOnce(&Ctx<'_>) -> Result<R, PlanError>,
    ) -> Result<R, PlanError> {
        let (fns, cmps) = self.tables()?;
        f(&self.context(&fns, &cmps, std::time::Instant::now()))
    }

    /// Every binding of the `vars` variables of `e` that satisfies it in `state`, in the
    /// prover's order, at most `max` (`None` for a variable the answer leaves unbound).
    pub fn query(
        &self,
        state: &State,
        e: &Expr,
        vars: usize,
        max: usize,
    ) -> Result<Vec<Vec<Option<Term>>>, PlanError> {
        self.with_ctx(|cx| {
            let mut b = Bindings::new(vars);
            let mut it = make(e, cx, state, &b)?;
            let mut out = Vec::new();
            while out.len() < max && it.next(cx, state, &mut b)? {
                out.push((0..vars as u32).map(|v| b.get(v).cloned()).collect());
            }
            Ok(out)
        })
    }

    /// The reductions of the next tasks of `net` in `state`, in the search's order (at most
    /// `max`); the state is unchanged.
    pub fn reductions(
        &self,
        state: &mut State,
        net: &Net,
        max: usize,
    ) -> Result<Vec<Reduction>, PlanError> {
        self.with_ctx(|cx| by_hand::reductions(cx, state, net, max))
    }

    /// Takes the `k`-th of [`Planner::reductions`]; an operator's effects stay in the state.
    pub fn take(
        &self,
        state: &mut State,
        net: &Net,
        k: usize,
    ) -> Result<Option<Reduction>, PlanError> {
        self.with_ctx(|cx| by_hand::take(cx, state, net, k))
    }

    /// Applies the operator instance `(name args...)` by hand: the first instance the search
    /// would apply (operators of that name in domain order, the first satisfier of the
    /// precondition). `None`, state unchanged, when no instance applies.
    pub fn apply_by_hand(
        &self,
        state: &mut State,
        name: Sym,
        args: Vec<Term>,
    ) -> Result<Option<Step>, PlanError> {
        let task = Task {
            name,
            args: args.into_boxed_slice(),
            primitive: true,
            immediate: false,
        };
        let net = Net::prepend(vec![Item::Task(Rc::new(task))], Net::default());
        Ok(self.take(state, &net, 0)?.map(|c| match c.how {
            ReducedBy::Operator { step, .. } => step,
            ReducedBy::Method { .. } => unreachable!("a primitive task is reduced by an operator"),
        }))
    }

    /// The task network of a problem part, as the search starts from it.
    pub fn initial_net(&self, problem: &Problem, part: usize) -> Result<Net, PlanError> {
        let (fns, _) = self.tables()?;
        let p = &problem.parts[part];
        let items = network::build(&p.tasks, &Bindings::new(p.vars), &fns, true)?;
        Ok(Net::prepend(items, Net::default()))
    }
}

impl Problem {
    /// The problem with its first part's initial state replaced by `state`.
    pub fn with_state(&self, state: &State) -> Problem {
        let mut p = self.clone();
        if let Some(first) = p.parts.first_mut() {
            first.state = state.atoms().map(|(s, a)| (s, a.into())).collect();
        }
        p
    }
}
