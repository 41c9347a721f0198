//! Deep plans: the search keeps its own stack, so a 200,000-step plan (400,000 nested calls of
//! JSHOP2's `findPlanHelper`) plans on the 2 MB stack of a test thread.

use aerie::htn::{Domain, Planner, Problem};
use aerie::syntax::Source;

const DOMAIN: &str = "(defdomain deep (
  (:operator (!step ?n) () () ((did ?n)) 1)
  (:method (count ?n) ((call > ?n 0)) ((!step ?n) (count (call - ?n 1))) () ())))";

#[test]
fn a_200000_step_plan_needs_no_deep_stack() {
    let domain = Domain::parse(&Source::new("deep", DOMAIN)).unwrap();
    let problem = Problem::parse(
        &Source::new("p", "(defproblem p deep () ((count 200000)))"),
        &domain,
    )
    .unwrap();
    let sol = Planner::new(&domain).solve(&problem).unwrap();
    let plan = &sol.plans[0];
    assert_eq!(plan.steps.len(), 200_000);
    assert_eq!(plan.cost, 200_000.0);
    assert_eq!(plan.step(0, problem.names()), "(!step 200000.0)");
    assert_eq!(plan.step(199_999, problem.names()), "(!step 1.0)");
    assert_eq!(sol.stats.max_depth, 400_001);
}

#[test]
fn a_problem_with_200000_tasks() {
    let domain = Domain::parse(&Source::new("deep", DOMAIN)).unwrap();
    let tasks: String = (0..200_000).map(|i| format!("(!step {i})")).collect();
    let problem = Problem::parse(
        &Source::new("p", format!("(defproblem p deep () ({tasks}))")),
        &domain,
    )
    .unwrap();
    let sol = Planner::new(&domain).solve(&problem).unwrap();
    assert_eq!(sol.plans[0].steps.len(), 200_000);
}

/// The `--tree` text of `(count n)`, a tree `n` levels deep.
fn tree_of_depth(n: usize) -> String {
    let domain = Domain::parse(&Source::new("deep", DOMAIN)).unwrap();
    let text = format!("(defproblem p deep () ((count {n})))");
    let problem = Problem::parse(&Source::new("p", text), &domain).unwrap();
    let sol = Planner::new(&domain).tree(true).solve(&problem).unwrap();
    sol.plans[0].tree_text(&domain, problem.names()).unwrap()
}

/// Indentation stops growing past `TREE_INDENT_LEVELS`: the tree text of a 10,000-deep
/// recursion is linear in its depth (indenting every level would make it ~200 MB), and the
/// deep lines say their depth instead.
#[test]
fn a_10000_deep_tree_prints_in_linear_size() {
    let (half, full) = (tree_of_depth(5_000), tree_of_depth(10_000));
    let lines = full.lines().count();
    assert_eq!(lines, 2 * 10_000 + 1);
    let widest = full.lines().map(str::len).max().unwrap();
    assert!(widest < 2 * aerie::htn::TREE_INDENT_LEVELS + 60, "{widest}");
    assert!(
        full.len() < 2 * half.len() + 2 * 10_000,
        "{} vs {}",
        full.len(),
        half.len()
    );
    assert!(full.starts_with("(count 10000.0)  by Method0Branch0\n  (!step 10000.0)  = step 1\n"));
    let deep = full.lines().find(|l| l.contains("(count 9000.0)")).unwrap();
    let indent = " ".repeat(2 * aerie::htn::TREE_INDENT_LEVELS);
    assert_eq!(
        deep,
        format!("{indent}[1000] (count 9000.0)  by Method0Branch0")
    );
}
