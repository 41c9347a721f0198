//! The HTN planner: an interpreter for the SHOP2/JSHOP2 language that finds the same plans as
//! JSHOP2 1.0.3, in the same order (each rule is pinned by a domain of `tests/domains/`, checked
//! against JSHOP2's own output by the conformance and IPC-2002 runners).
//!
//! The API: read a [`Domain`] and a [`Problem`] (from [`syntax`] text), configure a [`Planner`]
//! ([`SearchOptions`], limits) and [`Planner::solve`] into a [`Solution`]: its [`Plan`]s ([`Step`]s,
//! cost, optionally the [`PlanTree`]), [`SearchStats`] and the [`Limit`] that stopped it. Printing:
//! [`Plan::jshop2`], [`Solution::text`], [`plan_json`]; names through [`Names`] and [`Show`].
//! For interactive sessions (the REPL): [`Planner::query`], [`Planner::reductions`] and
//! [`Planner::take`] (one reduction at a time, [`Reduction`], [`ReducedBy`]), [`Planner::apply_by_hand`]
//! on a [`State`], the trace hook ([`Tried`]) and the dead end of a failed search ([`DeadEnd`],
//! explained as [`BlockedTask`]s). Checking a plan: [`Planner::verify`] (a [`Refutation`],
//! explained as a [`Disproof`]) and [`Planner::replay`].
//! Errors are [`PlanError`]s: a [`PlanErrorKind`] (what failed, on what: the term, the name, the
//! function), its stable code and its span; [`PlanError::diagnostic`] draws one.
//! [`on_deep_stack`] runs a search on a thread with a deep stack ([`ThreadError`] if it fails).
//!
//! The crate's other stages use the same API; a few helpers are re-exported for them only
//! (`pub(crate) use` at the top of this file).
//!
//! Inside (private to `htn`, free to change): `term` (symbols, terms), `unify` (bindings,
//! matching), `state` (the ordered world state with undo), `prover` (logical expressions,
//! axioms, `:sort-by`), `operator` (effects), `network` (task networks), `search` (the
//! explicit-stack search), `plan` (plans, trees, output), `lower` (AST to the planner's form).
//!
//! ```
//! use aerie::htn::{Domain, Planner, Problem};
//! use aerie::syntax::Source;
//!
//! let domain = Domain::parse(&Source::new("basic", "(defdomain basic (
//!   (:operator (!pickup ?a) () () ((have ?a)))
//!   (:operator (!drop ?a) ((have ?a)) ((have ?a)) ())
//!   (:method (swap ?x ?y)
//!     ((have ?x) (not (have ?y))) ((!drop ?x) (!pickup ?y))
//!     ((have ?y) (not (have ?x))) ((!drop ?y) (!pickup ?x)))))")).unwrap();
//! let problem = Problem::parse(
//!     &Source::new("problem", "(defproblem problem basic ((have banjo)) ((swap banjo kiwi)))"),
//!     &domain,
//! ).unwrap();
//! let solution = Planner::new(&domain).solve(&problem).unwrap();
//! assert_eq!(solution.plans[0].steps.len(), 2);
//! assert_eq!(
//!     solution.plans[0].jshop2(problem.names()),
//!     "Plan cost: 2.0\n\n(!drop banjo)\n(!pickup kiwi)\n--------------------\n"
//! );
//! ```

mod builtins;
mod domain;
mod error;
mod explain;
mod guard;
mod inspect;
mod lower;
mod network;
mod operator;
mod plan;
mod prover;
mod search;
mod sort;
mod state;
mod term;
mod thread;
mod unify;
mod verify;

pub use domain::{Domain, Problem};
pub use domain::{Expr, Fact, ProblemPart, TaskTree};
pub use error::{Callable, PlanError, PlanErrorKind};
pub use explain::{Alternative, Attempt, BlockedTask};
pub use guard::{Budget, MemoryLimit};
pub use lower::query;
pub use network::{Net, Task};
pub use plan::{
    DoneBy, Plan, PlanTree, Step, TREE_ARGS_BYTES, TREE_INDENT_LEVELS, TreeNode, plan_json,
    task_text, term_json,
};
pub use search::by_hand::{ReducedBy, Reduction};
pub use search::{
    DeadEnd, ForallMode, Limit, Minimise, PlanCount, Progress, SearchOptions, SearchStats,
    StepMeasure, StepMeasureFn, Tracer, Tried,
};
pub use state::State;
pub use term::{CallTerm, Fun, List, Names, Show, Sym, Symbols, Term, java_double};
pub use thread::{DeepThread, ThreadError, on_deep_stack};
pub use verify::{
    DeadTask, Deviation, Disproof, Expected, Follow, Instance, Miss, Missed, Ordered, Refutation,
    Reject, Replayed, TaskOrigin, Touched, Verification,
};

// For the crate's other stages, not its API: the REPL's and the validator's explanations of a
// failed search (and their indentation), the REPL's reading of typed atoms, the hasher of a
// `Follow::fingerprint`.
pub(crate) use explain::{blocked_task, dead_end, head_text};
pub(crate) use lower::ground_terms;
pub(crate) use state::FxHasher;
pub(crate) use verify::indented;

use crate::syntax::{self, Diagnostics, Source};
use builtins::{Functions, UserFn};
use guard::Guard;
use network::build;
pub use prover::AxiomTable;
use prover::{Comparator, Ctx};
use std::cmp::Ordering;
use std::collections::HashMap;
use std::ops::ControlFlow;
use std::rc::Rc;
use std::sync::Arc;
use std::time::{Duration, Instant};
use unify::Bindings;

impl Domain {
    /// Reads and lowers a domain file.
    pub fn parse(source: &Source) -> Result<Domain, Diagnostics> {
        let ast = syntax::parse_domain(source)?;
        let mut d = Domain::lower(&ast)
            .map_err(|e| Diagnostics::new(source.clone(), vec![e.diagnostic(None, "here")]))?;
        d.source = source.clone();
        Ok(d)
    }

    /// Lowers a domain read by [`syntax::parse_domain`] (or built, as MTP builds one) into the
    /// planner's form; its `source` is empty (set it to the file the AST came from).
    pub fn lower(ast: &syntax::ast::DomainAst) -> Result<Domain, PlanError> {
        lower::domain(ast)
    }

    /// The names to print this domain's terms with.
    pub fn names(&self) -> Names<'_> {
        Names {
            symbols: &self.symbols,
            functions: &self.functions,
            domain: &self.name,
        }
    }
}

impl Problem {
    /// Reads a problem file and lowers it against `domain` (unknown tasks, a problem for
    /// another domain and non-ground initial atoms are errors).
    pub fn parse(source: &Source, domain: &Domain) -> Result<Problem, Diagnostics> {
        // The initial state is lowered atom by atom as it is read: its syntax tree is never
        // whole (for a state of millions of atoms it would be most of the memory).
        let mut reader = lower::ProblemReader::new(domain);
        let ast = syntax::parse_problem_with(source, &mut |part, atom| reader.fact(part, &atom))?;
        let mut p = reader.finish(&ast).map_err(|e| {
            Diagnostics::new(
                source.clone(),
                vec![e.diagnostic(Some(domain.names()), "here")],
            )
        })?;
        p.source = source.clone();
        Ok(p)
    }

    /// Lowers a problem read by [`syntax::parse_problem`] (or built) against `domain`, as
    /// [`Problem::parse`] does; its `source` is empty (set it to the file the AST came from).
    pub fn lower(ast: &syntax::ast::ProblemAst, domain: &Domain) -> Result<Problem, PlanError> {
        lower::problem(ast, domain)
    }

    /// The names to print plans of this problem with (the domain's plus the problem's).
    pub fn names(&self) -> Names<'_> {
        Names {
            symbols: &self.symbols,
            functions: &self.functions,
            domain: &self.domain_name,
        }
    }
}

/// The plans found for a problem (all its parts, concatenated), with statistics.
pub struct Solution {
    pub plans: Vec<Plan>,
    pub stats: SearchStats,
    /// Set when a limit stopped the search (the plans found so far are kept).
    pub limit: Option<Limit>,
    /// For each plan, the index of the problem part it solves.
    pub part_of: Vec<usize>,
    /// With [`SearchOptions::why`], the deepest dead end of a part that has no plan.
    pub dead_end: Option<search::DeadEnd>,
}

impl Solution {
    /// No plans yet, nothing searched.
    fn empty() -> Solution {
        Solution {
            plans: Vec::new(),
            stats: SearchStats::default(),
            limit: None,
            part_of: Vec::new(),
            dead_end: None,
        }
    }
}

/// Plans problems of one domain. Builder-style options; user functions and comparators (the
/// Java classes JSHOP2 loads) are registered as closures.
///
/// ```
/// use aerie::htn::{Planner, Domain, PlanCount, Term};
/// # use aerie::syntax::Source;
/// # let domain = Domain::parse(&Source::new("d", "(defdomain d ((:operator (!a ?x) () () ())))")).unwrap();
/// let mut planner = Planner::new(&domain);
/// planner
///     .plans(PlanCount::All)
///     .max_nodes(1_000_000)
///     .register_function("Double", |args| match args {
///         [Term::Num(x)] => Ok(Term::Num(2.0 * x)),
///         _ => Err("expects one number".into()),
///     });
/// ```
pub struct Planner<'d> {
    domain: &'d Domain,
    functions: HashMap<String, UserFn>,
    comparators: HashMap<String, Comparator>,
    options: SearchOptions,
    table: Option<&'d AxiomTable>,
}

impl<'d> Planner<'d> {
    pub fn new(domain: &'d Domain) -> Self {
        Planner {
            domain,
            functions: HashMap::new(),
            comparators: HashMap::new(),
            options: SearchOptions::default(),
            table: None,
        }
    }

    /// Registers `(call NAME args...)`: the closure gets ground arguments.
    pub fn register_function(
        &mut self,
        name: &str,
        f: impl Fn(&[Term]) -> Result<Term, String> + 'static,
    ) -> &mut Self {
        self.functions.insert(name.to_string(), Rc::new(f));
        self
    }

    /// Registers `(:sort-by ?v NAME ...)`: the closure compares the values of `?v` in two
    /// bindings (`Less` sorts the first earlier). The sort is Java's, step by step, so even an
    /// inconsistent comparator orders as in JSHOP2 (for fewer than 32 bindings).
    pub fn register_comparator(
        &mut self,
        name: &str,
        f: impl Fn(&Term, &Term) -> Ordering + 'static,
    ) -> &mut Self {
        self.comparators.insert(name.to_string(), Rc::new(f));
        self
    }

    pub fn plans(&mut self, n: PlanCount) -> &mut Self {
        self.options.plans = n;
        self
    }
    /// Branch and bound on plan cost: the cheapest plan (costs must be non-negative); on
    /// another [`Minimise`] with [`Planner::minimise`].
    pub fn optimal(&mut self, on: bool) -> &mut Self {
        self.options.optimal = on;
        self
    }
    /// What [`Planner::optimal`] minimises (default [`Minimise::Cost`]).
    pub fn minimise(&mut self, minimise: Minimise) -> &mut Self {
        self.options.minimise = minimise;
        self
    }
    pub fn time_limit(&mut self, d: Duration) -> &mut Self {
        self.options.time_limit = Some(d);
        self
    }
    pub fn max_nodes(&mut self, n: u64) -> &mut Self {
        self.options.max_nodes = Some(n);
        self
    }
    pub fn max_depth(&mut self, n: usize) -> &mut Self {
        self.options.max_depth = Some(n);
        self
    }
    /// The semantics of `forall` effects: [`ForallMode::Live`] (the default) reproduces
    /// JSHOP2's plans exactly; [`ForallMode::Snapshot`] is the SHOP2 manual's, which a domain
    /// needs when a `forall` effect deletes the atoms it iterates (`aerie check` warns there).
    ///
    /// ```
    /// use aerie::htn::{Domain, ForallMode, Planner, Problem};
    /// use aerie::syntax::Source;
    ///
    /// let domain = Domain::parse(&Source::new("d", "(defdomain d (
    ///   (:operator (!clear) () ((forall (?x) (f ?x) ((f ?x)))) ())
    ///   (:operator (!left ?x) ((f ?x)) () ())))")).unwrap();
    /// let problem = Problem::parse(
    ///     &Source::new("p", "(defproblem p d ((f 1) (f 2) (f 3)) ((!clear) (!left ?x)))"),
    ///     &domain,
    /// ).unwrap();
    /// // Live: the iteration skips every other atom, so (f 2) is left.
    /// let live = Planner::new(&domain).solve(&problem).unwrap();
    /// assert_eq!(live.plans.len(), 1);
    /// // Snapshot: all three are deleted, and `!left` finds nothing.
    /// let snap = Planner::new(&domain).forall(ForallMode::Snapshot).solve(&problem).unwrap();
    /// assert!(snap.plans.is_empty());
    /// ```
    pub fn forall(&mut self, mode: ForallMode) -> &mut Self {
        self.options.forall = mode;
        self
    }
    /// Keep the decomposition tree of every plan ([`Plan::tree_text`]).
    pub fn tree(&mut self, on: bool) -> &mut Self {
        self.options.tree = on;
        self
    }
    /// The memory budget ([`MemoryLimit::Auto`] by default: three quarters of the machine's
    /// available memory, and below the process's address-space limit when one is set); the
    /// search ends with [`Limit::Memory`] when it is reached.
    pub fn memory_limit(&mut self, limit: MemoryLimit) -> &mut Self {
        self.options.memory = limit;
        self
    }
    /// Calls `hook` between search nodes, at most once every `every` (node count, depth,
    /// plans found so far): for a progress display.
    pub fn progress(
        &mut self,
        every: Duration,
        hook: impl Fn(&Progress) + Send + Sync + 'static,
    ) -> &mut Self {
        self.options.progress = Some(search::ProgressHook {
            every,
            hook: Arc::new(hook),
        });
        self
    }
    /// Reads and keeps the answers of static and keyed axioms in `table` (see [`AxiomTable`]:
    /// for the searches of one thread on states of one problem); not while a trace is on.
    pub fn axiom_table(&mut self, table: &'d AxiomTable) -> &mut Self {
        self.table = Some(table);
        self
    }
    pub fn options(&self) -> &SearchOptions {
        &self.options
    }

    /// The user functions and comparators the domain calls, as the prover takes them (an error
    /// names one that is not registered). Used by `temporal::validate` to replay plans.
    pub fn tables(&self) -> Result<(Functions, Vec<Comparator>), PlanError> {
        let d = self.domain;
        let mut fns = Functions {
            table: Vec::new(),
            names: d.functions.clone(),
        };
        for (i, name) in d.functions.iter().enumerate() {
            let Some(f) = self.functions.get(name).cloned() else {
                let e = unregistered(Callable::Function, name);
                return Err(e.at(d.uses.functions[i]));
            };
            fns.table.push(f);
        }
        let mut cmps = Vec::new();
        for (i, name) in d.comparators.iter().enumerate() {
            let Some(c) = self.comparators.get(name).cloned() else {
                let e = unregistered(Callable::Comparator, name);
                return Err(e.at(d.uses.comparators[i]));
            };
            cmps.push(c);
        }
        Ok((fns, cmps))
    }

    /// The initial state of one part of a problem.
    pub fn initial_state(part: &domain::ProblemPart) -> State {
        initial_state(part, &Guard::default()).expect("no limits to reach")
    }

    /// Plans every part of the problem in order and concatenates the plans.
    pub fn solve(&self, problem: &Problem) -> Result<Solution, PlanError> {
        let (mut plans, mut part_of) = (Vec::new(), Vec::new());
        let mut sol = self.solve_with(problem, |part, plan| {
            plans.push(plan);
            part_of.push(part);
            ControlFlow::Continue(())
        })?;
        sol.plans = plans;
        sol.part_of = part_of;
        Ok(sol)
    }

    /// Plans every part of the problem in order and gives each plan to `found` (with the index
    /// of its part) as soon as it is complete, keeping none: `--plans all` over millions of
    /// plans needs the memory of one. With [`Planner::optimal`], `found` gets the cheapest plan
    /// of each part once its search is over. `found` returning `Break` ends the search (no
    /// [`Solution::limit`]). The returned solution has no plans, only the statistics, the
    /// limit and the dead end.
    ///
    /// ```
    /// use aerie::htn::{Domain, PlanCount, Planner, Problem};
    /// use aerie::syntax::Source;
    /// use std::ops::ControlFlow;
    ///
    /// let domain = Domain::parse(&Source::new("d", "(defdomain d (
    ///   (:operator (!go ?x) ((at ?x)) () ())
    ///   (:method (visit) () ((!go ?x)))))")).unwrap();
    /// let problem = Problem::parse(
    ///     &Source::new("p", "(defproblem p d ((at a) (at b) (at c)) ((visit)))"),
    ///     &domain,
    /// ).unwrap();
    /// let mut seen = Vec::new();
    /// let sol = Planner::new(&domain)
    ///     .plans(PlanCount::All)
    ///     .solve_with(&problem, |_part, plan| {
    ///         seen.push(plan.step(0, problem.names()));
    ///         ControlFlow::Continue(())
    ///     })
    ///     .unwrap();
    /// assert_eq!(seen, ["(!go a)", "(!go b)", "(!go c)"]);
    /// assert!(sol.plans.is_empty() && sol.limit.is_none());
    /// ```
    pub fn solve_with(
        &self,
        problem: &Problem,
        mut found: impl FnMut(usize, Plan) -> ControlFlow<()>,
    ) -> Result<Solution, PlanError> {
        self.solving(|cx, run, sol| {
            for (i, part) in problem.parts.iter().enumerate() {
                let mut state = match initial_state(part, &cx.guard) {
                    Ok(s) => s,
                    Err(e) if e.limit().is_some() => {
                        sol.limit = e.limit();
                        break;
                    }
                    Err(e) => return Err(e),
                };
                let stop = self.search_part(cx, part, &mut state, run, sol, |p| found(i, p))?;
                if sol.limit.is_some() || stop {
                    break;
                }
            }
            Ok(())
        })
    }

    /// Plans one part of a problem from `state`, its initial state as the caller keeps it
    /// ([`Planner::initial_state`], then edited), giving each plan to `found` as
    /// [`Planner::solve_with`] does: the plans of a problem whose state has the atoms of
    /// `state`, each predicate's in the order of `state`. A loop that plans many variants of
    /// one problem, which differ in a few facts, builds the state once instead of per variant.
    /// The search leaves `state` as it ended, its changes in the undo log: take them away with
    /// [`State::undo`] to a [`State::mark`] taken before (and before the variant's own facts),
    /// or plan the next variant on a copy of a clean state (a clone copies the atoms without
    /// hashing them again).
    ///
    /// ```
    /// use aerie::htn::{Domain, Planner, Problem, State, Term};
    /// use aerie::syntax::Source;
    /// use std::ops::ControlFlow;
    ///
    /// let domain = Domain::parse(&Source::new("d", "(defdomain d (
    ///   (:operator (!go ?x) ((at ?x) (open ?x)) ((at ?x)) ((gone ?x)))))")).unwrap();
    /// let problem = Problem::parse(
    ///     &Source::new("p", "(defproblem p d ((at a) (at b) (open z)) ((!go ?x)))"),
    ///     &domain,
    /// ).unwrap();
    /// let part = &problem.parts[0];
    /// let mut state = Planner::initial_state(part);
    /// let (open, b) = (problem.symbols.get("open").unwrap(), problem.symbols.get("b").unwrap());
    /// let planner = Planner::new(&domain);
    /// let first = |state: &mut State| {
    ///     let mut step = None;
    ///     planner.solve_in(part, state, |plan| {
    ///         step = Some(plan.step(0, problem.names()));
    ///         ControlFlow::Break(())
    ///     }).unwrap();
    ///     step
    /// };
    /// let before = state.fingerprint();
    /// assert_eq!(first(&mut state), None);
    /// let mark = state.mark();
    /// state.add(open, &[Term::Sym(b)]);
    /// assert_eq!(first(&mut state).as_deref(), Some("(!go b)"));
    /// assert!(state.atoms_of(problem.symbols.get("gone").unwrap()).next().is_some());
    /// state.undo(mark); // (!go b)'s effects and (open b) are gone
    /// assert_eq!(state.fingerprint(), before);
    /// assert_eq!(first(&mut state), None);
    /// ```
    pub fn solve_in(
        &self,
        part: &ProblemPart,
        state: &mut State,
        found: impl FnMut(Plan) -> ControlFlow<()>,
    ) -> Result<Solution, PlanError> {
        self.solving(|cx, run, sol| {
            self.search_part(cx, part, state, run, sol, found)?;
            Ok(())
        })
    }

    /// One call of a `solve`: this planner's user functions and comparators, its prover
    /// context (the time limit counted from now) and a fresh node budget, with which `body`
    /// fills an empty solution; then the solution's peak memory.
    fn solving(
        &self,
        body: impl FnOnce(&Ctx<'_>, &mut search::Run, &mut Solution) -> Result<(), PlanError>,
    ) -> Result<Solution, PlanError> {
        let (fns, cmps) = self.tables()?;
        let start = Instant::now();
        let cx = self.context(&fns, &cmps, start);
        let mut run = search::Run {
            nodes_left: self.options.max_nodes,
            nodes: 0,
            plans: 0,
            start,
        };
        let mut sol = Solution::empty();
        body(&cx, &mut run, &mut sol)?;
        sol.stats.peak_memory = cx.guard.peak_memory();
        Ok(sol)
    }

    /// Searches the tasks of `part` from `state`, adding the search's statistics, limit and
    /// dead end to `sol`; `Ok(true)` when `found` ended the search.
    fn search_part(
        &self,
        cx: &Ctx<'_>,
        part: &domain::ProblemPart,
        state: &mut State,
        run: &mut search::Run,
        sol: &mut Solution,
        mut found: impl FnMut(Plan) -> ControlFlow<()>,
    ) -> Result<bool, PlanError> {
        let items = build(&part.tasks, &Bindings::new(part.vars), cx.fns, true)?;
        let root = Net::prepend(items, Net::default());
        let mut stop = false;
        let out = search::search(cx, state, root, &self.options, run, &mut |p| {
            let flow = found(p);
            stop |= flow.is_break();
            flow
        })?;
        let s = &mut sol.stats;
        s.nodes += out.stats.nodes;
        s.backtracks += out.stats.backtracks;
        s.max_depth = s.max_depth.max(out.stats.max_depth);
        s.peak_state = s.peak_state.max(out.stats.peak_state);
        s.time += out.stats.time;
        if out.dead_end.is_some() {
            sol.dead_end = out.dead_end;
        }
        if out.limit.is_some() {
            sol.limit = out.limit;
        }
        Ok(stop)
    }

    /// The prover's context for this planner's options: its trace hook and its limits, the
    /// time limit counted from `start`.
    pub(crate) fn context<'a>(
        &'a self,
        fns: &'a Functions,
        cmps: &'a [Comparator],
        start: Instant,
    ) -> Ctx<'a> {
        let mut cx = Ctx::new(self.domain, fns, cmps);
        cx.trace = self.options.trace.clone();
        cx.table = self.table.filter(|_| cx.trace.is_none());
        cx.guard = Guard::new(&self.options, start);
        cx
    }
}

/// The initial state of one part of a problem, built under the limits of `guard` (a state of
/// millions of atoms can be what exhausts the memory).
fn initial_state(part: &domain::ProblemPart, guard: &Guard) -> Result<State, PlanError> {
    let mut s = State::new();
    for (p, args) in &part.state {
        guard.tick()?;
        s.add_shared(*p, args);
    }
    s.commit();
    Ok(s)
}

fn unregistered(callable: Callable, name: &str) -> PlanError {
    PlanError::new(PlanErrorKind::Unregistered {
        callable,
        name: name.to_string(),
    })
}
