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
