//! The planner's limits and costs (issue 16): limits obeyed inside one node's enumeration,
//! exact node counts, costs saved and restored (never subtracted), NaN and negative costs as
//! errors, plans streamed as found.

use aerie::htn::{
    Budget, Callable, Domain, Limit, MemoryLimit, PlanCount, PlanErrorKind, Planner, Problem,
    java_double,
};
use aerie::syntax::Source;
use std::ops::ControlFlow;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

fn parse(domain: &str, problem: &str) -> (Domain, Problem) {
    let d = Domain::parse(&Source::new("d.jshop", domain)).unwrap();
    let p = Problem::parse(&Source::new("p.jshop", problem), &d).unwrap();
    (d, p)
}

/// `n` facts `(p 0) .. (p n-1)`.
fn facts(n: usize) -> String {
    (0..n).map(|i| format!("(p {i}) ")).collect()
}

/// One node whose precondition has 3000^3 satisfiers, none of them good.
const ENUMERATE: &str = "(defdomain d (
  (:operator (!never) ((p ?a) (p ?b) (p ?c) (nothing ?a ?b ?c)) () ())))";

#[test]
fn the_time_limit_stops_one_nodes_enumeration() {
    let (d, p) = parse(
        ENUMERATE,
        &format!("(defproblem p d ({}) ((!never)))", facts(3000)),
    );
    let t = Instant::now();
    let sol = Planner::new(&d)
        .time_limit(Duration::from_millis(300))
        .solve(&p)
        .unwrap();
    assert_eq!(sol.limit, Some(Limit::Time));
    assert!(sol.plans.is_empty());
    assert!(t.elapsed() < Duration::from_secs(30), "{:?}", t.elapsed());
}

#[test]
fn the_cancel_flag_stops_an_exponential_axiom() {
    // `(bad n)` tries both branches of every level: 2^60 proofs.
    let chain: String = (0..60).map(|i| format!("(succ {i} {}) ", i + 1)).collect();
    let (d, p) = parse(
        "(defdomain d (
          (:- (bad ?n) one ((succ ?n ?m) (bad ?m)) two ((succ ?n ?m) (bad ?m)))
          (:operator (!go) ((bad 0)) () ())))",
        &format!("(defproblem p d ({chain}) ((!go)))"),
    );
    let flag = Arc::new(AtomicBool::new(false));
    let setter = {
        let flag = flag.clone();
        std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(200));
            flag.store(true, Ordering::Relaxed);
        })
    };
    let t = Instant::now();
    let sol = Planner::new(&d).cancel_on(flag).solve(&p).unwrap();
    setter.join().unwrap();
    assert_eq!(sol.limit, Some(Limit::Interrupted));
    assert!(t.elapsed() < Duration::from_secs(30), "{:?}", t.elapsed());
}

#[test]
fn max_nodes_explores_exactly_that_many_nodes() {
    let (d, p) = parse(
        "(defdomain d ((:operator (!s) () () ()) (:method (loop) () ((!s) (loop)))))",
        "(defproblem p d () ((loop)))",
    );
    for n in [1, 2, 7, 100_000] {
        let sol = Planner::new(&d).max_nodes(n).solve(&p).unwrap();
        assert_eq!(sol.limit, Some(Limit::Nodes));
        assert_eq!(sol.stats.nodes, n, "--max-nodes {n}");
    }
}

#[test]
fn a_limit_of_zero_stops_the_search_before_its_first_node() {
    // Every limit alike: a node limit, a time limit and a memory budget of 0 stop a search
    // that would find its one-step plan at once (the memory is otherwise measured only every
    // TICKS * MEMORY_EVERY ticks, long after this search has ended).
    let (d, p) = parse(
        "(defdomain d ((:operator (!s) () () ())))",
        "(defproblem p d () ((!s)))",
    );
    let limits = [
        Limit::Nodes,
        Limit::Time,
        Limit::Memory(Budget::Resident(0)),
    ];
    for limit in limits {
        let mut planner = Planner::new(&d);
        match limit {
            Limit::Nodes => planner.max_nodes(0),
            Limit::Time => planner.time_limit(Duration::ZERO),
            _ => planner.memory_limit(MemoryLimit::Bytes(0)),
        };
        let sol = planner.solve(&p).unwrap();
        assert_eq!(sol.limit, Some(limit));
        assert!(sol.plans.is_empty() && sol.stats.nodes == 0, "{limit:?}");
    }
}

#[test]
fn peak_state_counts_the_initial_state() {
    let (d, p) = parse(
        "(defdomain d ((:operator (!s) ((p 0)) () ())))",
        &format!("(defproblem p d ({}) ((!s)))", facts(5)),
    );
    let sol = Planner::new(&d).solve(&p).unwrap();
    assert_eq!(sol.plans.len(), 1);
    assert_eq!(sol.stats.peak_state, 5);
}

/// `(!a)` costs 1, then a branch through a 1e20 step fails, then `(!b)` costs 1.
const BIG_DETOUR: &str = "(defdomain d (
  (:operator (!a) () () () 1)
  (:operator (!b) () () () 1)
  (:operator (!big) () () () 1e20)
  (:operator (!fail) ((nothing)) () ())
  (:method (rest) detour () ((!big) (!fail)))
  (:method (rest) plain () ((!b)))
  (:method (go) () ((!a) (rest)))))";

#[test]
fn a_cost_is_restored_after_backtracking_not_subtracted() {
    let (d, p) = parse(BIG_DETOUR, "(defproblem p d () ((go)))");
    for optimal in [false, true] {
        let sol = Planner::new(&d).optimal(optimal).solve(&p).unwrap();
        assert_eq!(sol.plans[0].cost, 2.0, "optimal {optimal}");
    }
}

/// `(!c 0.1) (!c 0.2)` and a dead end, then `(!c 0.1)` alone.
const FRACTION_DETOUR: &str = "(defdomain d (
  (:operator (!c ?x) () () () ?x)
  (:operator (!fail) ((nothing)) () ())
  (:method (go) detour () ((!c 0.1) (!c 0.2) (!fail)))
  (:method (go) plain () ((!c 0.1)))))";

/// Where `--format jshop2` differs from JSHOP2's output (README, "Formats"): JSHOP2 adds a
/// step's cost when it applies the step and subtracts it when it backtracks (`Plan.cost += c`,
/// `-= c`), so after this detour its running sum is 2.8E-17, not 0, and it prints the plan's
/// cost as 0.10000000000000003; Aerie restores the cost saved before the step and prints 0.1.
#[test]
fn the_jshop2_format_prints_the_exact_cost_where_jshop2s_running_sum_drifts() {
    let (d, p) = parse(FRACTION_DETOUR, "(defproblem p d () ((go)))");
    let sol = Planner::new(&d).plans(PlanCount::All).solve(&p).unwrap();
    assert!(sol.stats.backtracks > 0);
    let printed: Vec<String> = sol.plans.iter().map(|pl| pl.jshop2(p.names())).collect();
    assert_eq!(
        printed,
        ["Plan cost: 0.1\n\n(!c 0.1)\n--------------------\n"]
    );
    let mut jshop2 = 0.0;
    for c in [0.1, 0.2, -0.2, -0.1, 0.1] {
        jshop2 += c;
    }
    assert_eq!(java_double(jshop2), "0.10000000000000003");
}

#[test]
fn a_nan_cost_is_an_error_naming_the_step() {
    let (d, p) = parse(
        "(defdomain d ((:operator (!odd ?x) () () () (call / 0 ?x))))",
        "(defproblem p d () ((!odd 0)))",
    );
    let e = Planner::new(&d)
        .solve(&p)
        .err()
        .expect("a NaN cost is an error");
    assert_eq!(e.code(), "aerie::htn::cost_not_a_number");
    assert!(
        matches!(e.kind, PlanErrorKind::CostIsNaN { .. }),
        "{:?}",
        e.kind
    );
    let text = e.render(p.names());
    assert!(
        text.contains("(!odd 0.0)") && text.contains("NaN"),
        "{text}"
    );
}

#[test]
fn optimal_with_a_negative_cost_is_an_error_naming_the_operator() {
    let (d, p) = parse(
        "(defdomain d (
          (:operator (!pay) () () () 5)
          (:operator (!refund) () () () -10)
          (:method (go) () ((!pay) (!refund)))))",
        "(defproblem p d () ((go)))",
    );
    let plain = Planner::new(&d).solve(&p).unwrap();
    assert_eq!(plain.plans[0].cost, -5.0);
    let e = Planner::new(&d)
        .optimal(true)
        .solve(&p)
        .err()
        .expect("an error");
    assert_eq!(e.code(), "aerie::htn::negative_cost");
    assert!(
        matches!(e.kind, PlanErrorKind::NegativeCost { cost: -10.0, .. }),
        "{:?}",
        e.kind
    );
    let text = e.render(p.names());
    assert!(
        text.contains("(!refund)") && text.contains("-10.0"),
        "{text}"
    );
}

#[test]
fn plans_are_streamed_as_found_and_break_ends_the_search() {
    // 2^30 plans: 30 tasks, each done by one of two operators.
    let (d, p) = parse(
        "(defdomain d (
          (:operator (!x ?i) () () ()) (:operator (!y ?i) () () ())
          (:method (one ?i) () ((!x ?i))) (:method (one ?i) () ((!y ?i)))))",
        &format!(
            "(defproblem p d () ({}))",
            (0..30).map(|i| format!("(one {i}) ")).collect::<String>()
        ),
    );
    let mut seen = 0;
    let sol = Planner::new(&d)
        .plans(PlanCount::All)
        .solve_with(&p, |_, plan| {
            assert_eq!(plan.steps.len(), 30);
            seen += 1;
            if seen == 1000 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
    assert_eq!(seen, 1000);
    assert!(sol.plans.is_empty() && sol.limit.is_none());
}

#[test]
fn a_query_that_never_ends_is_stopped_by_the_cancel_flag() {
    // A REPL `?-` over 3000^3 bindings: Ctrl-C ends it with the limit error.
    let (d, mut p) = parse(ENUMERATE, &format!("(defproblem p d ({}) ())", facts(3000)));
    let src = "(defdomain q ((:method (q) ((p ?a) (p ?b) (p ?c) (nothing ?a ?b ?c)) ())))";
    let ast = aerie::syntax::parse_domain(&Source::new("q", src)).unwrap();
    let aerie::syntax::ast::Element::Method(m) = &ast.elements[0] else {
        panic!("a method")
    };
    let aerie::syntax::ast::Precondition::Plain(e) = &m.branches[0].precondition else {
        panic!("a plain precondition")
    };
    let (e, vars) = aerie::htn::query(e, &mut p.symbols, &p.functions).unwrap();
    let state = Planner::initial_state(&p.parts[0]);
    let flag = Arc::new(AtomicBool::new(true));
    let e = Planner::new(&d)
        .cancel_on(flag)
        .query(&state, &e, vars.len(), 1)
        .expect_err("stopped");
    assert_eq!(e.code(), "aerie::htn::limit");
    assert_eq!(e.limit(), Some(Limit::Interrupted));
    assert_eq!(e.render(p.names()), "stopped: an interruption reached");
}

#[test]
fn an_unregistered_user_function_is_reported_where_the_domain_first_uses_it() {
    let domain = "(defdomain d (\n  (:operator (!a ?x) ((assign ?y (call Foo ?x))) () ())))";
    let (d, p) = parse(domain, "(defproblem p d () ((!a 1)))");
    let e = Planner::new(&d).solve(&p).err().expect("not registered");
    assert_eq!(e.code(), "aerie::htn::unknown_function");
    assert_eq!(
        e.kind,
        PlanErrorKind::Unregistered {
            callable: Callable::Function,
            name: "Foo".into()
        }
    );
    let span = e.span.expect("a location");
    assert!(domain[span.start..].starts_with("Foo ?x)"), "{span:?}");
    let shown = e.diagnostics(&d, Some(&p)).render();
    assert!(shown.contains("d.jshop:2:"), "{shown}");
}
