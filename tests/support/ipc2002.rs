//! The IPC-2002 tests' helpers: the corpus folder and planning one of its problems through
//! the library.

use aerie::htn::{Domain, ForallMode, Planner, Problem, Solution};
use aerie::syntax::Source;
use std::path::{Path, PathBuf};

/// `../shared/benchmarks/ipc2002`, or `None` (with a message) when it is absent.
pub fn corpus() -> Option<PathBuf> {
    super::shared::require(super::root().join("../shared/benchmarks/ipc2002"))
}

/// Plans `folder/stem.jshop` with `folder/domain.jshop`; returns the problem, for printing.
pub fn plan(folder: &Path, stem: &str, mode: ForallMode) -> (Domain, Problem, Solution) {
    let read = |p: PathBuf| Source::read(&p).unwrap_or_else(|_| panic!("{}", p.display()));
    let domain = Domain::parse(&read(folder.join("domain.jshop")))
        .unwrap_or_else(|d| panic!("{}", d.render()));
    let problem = Problem::parse(&read(folder.join(format!("{stem}.jshop"))), &domain)
        .unwrap_or_else(|d| panic!("{}", d.render()));
    let sol = Planner::new(&domain)
        .forall(mode)
        .solve(&problem)
        .unwrap_or_else(|e| {
            panic!(
                "{stem}: {}",
                e.diagnostics(&domain, Some(&problem)).render()
            )
        });
    (domain, problem, sol)
}

/// What `aerie plan --format jshop2` prints for a solution.
pub fn jshop2_text(problem: &Problem, sol: &Solution) -> String {
    sol.plans
        .iter()
        .map(|p| p.jshop2(problem.names()))
        .collect()
}
