//! The interpreter's pieces for interactive sessions (`htn::inspect`, `htn::search::by_hand`):
//! queries against a state, the reductions of a network as the search enumerates them, applying
//! an operator by hand with undo, the dead end of a failed search, the trace hook, cancellation.

use aerie::htn::{Domain, Limit, Planner, Problem, ReducedBy, Show, Term, Tried};
use aerie::syntax::{Source, ast};
use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

const DOMAIN: &str = "(defdomain d (
  (:operator (!move ?x ?from ?to) ((at ?x ?from)) ((at ?x ?from)) ((at ?x ?to)))
  (:method (go ?x ?to) ((at ?x ?to)) () ((at ?x ?from)) ((!move ?x ?from ?to)))
  (:- (near ?a ?b) ((link ?a ?b)))))";
const PROBLEM: &str = "(defproblem p d ((at r1 a) (at r2 b) (link a b) (link a c)) ((go r1 b)))";

fn setup() -> (Domain, Problem) {
    let domain = Domain::parse(&Source::new("d", DOMAIN)).unwrap();
    let problem = Problem::parse(&Source::new("p", PROBLEM), &domain).unwrap();
    (domain, problem)
}

/// The expression of `(defdomain q ((:method (q) EXPR ())))`.
fn expr(text: &str) -> ast::ExprAst {
    let src = format!("(defdomain q ((:method (q) {text} ())))");
    let d = aerie::syntax::parse_domain(&Source::new("q", src)).unwrap();
    let ast::Element::Method(m) = &d.elements[0] else {
        panic!("a method")
    };
    let ast::Precondition::Plain(e) = &m.branches[0].precondition else {
        panic!("a plain precondition")
    };
    e.clone()
}

fn sym(p: &Problem, name: &str) -> Term {
    Term::Sym(p.symbols.get(name).unwrap())
}

#[test]
fn query_reductions_apply_and_undo() {
    let (domain, mut problem) = setup();
    let planner = Planner::new(&domain);
    let mut state = Planner::initial_state(&problem.parts[0]);

    let e = expr("((at ?who ?where) (near a ?where))");
    let (e, vars) = aerie::htn::query(&e, &mut problem.symbols, &problem.functions).unwrap();
    let answers = planner.query(&state, &e, vars.len(), 10).unwrap();
    let shown: Vec<String> = answers
        .iter()
        .map(|a| {
            let a: Vec<String> = vars
                .iter()
                .zip(a)
                .map(|(v, t)| format!("{v}={}", Show(t.as_ref().unwrap(), problem.names())))
                .collect();
            a.join(" ")
        })
        .collect();
    assert_eq!(shown, ["?who=r2 ?where=b"]);

    let net = planner.initial_net(&problem, 0).unwrap();
    let cs = planner.reductions(&mut state, &net, 10).unwrap();
    assert_eq!(cs.len(), 1);
    assert!(matches!(cs[0].how, ReducedBy::Method { branch: 1, .. }));
    let next: Vec<String> = cs[0]
        .net
        .tasks()
        .iter()
        .map(|t| aerie::htn::task_text(t, problem.names()))
        .collect();
    assert_eq!(next, ["(!move r1 a b)"]);

    let mark = state.mark();
    let mv = problem.symbols.get("!move").unwrap();
    let args = vec![sym(&problem, "r1"), sym(&problem, "a"), sym(&problem, "b")];
    let step = planner.apply_by_hand(&mut state, mv, args.clone()).unwrap();
    assert_eq!(step.expect("applicable").cost, 1.0);
    assert!(
        planner
            .apply_by_hand(&mut state, mv, args)
            .unwrap()
            .is_none(),
        "r1 left a"
    );
    // Now the first branch of `go` applies, with nothing to do.
    let cs = planner.reductions(&mut state, &net, 10).unwrap();
    assert!(matches!(cs[0].how, ReducedBy::Method { branch: 0, .. }));
    assert!(cs[0].net.is_empty());
    state.undo(mark);
    let cs = planner.reductions(&mut state, &net, 10).unwrap();
    assert!(
        matches!(cs[0].how, ReducedBy::Method { branch: 1, .. }),
        "undone"
    );

    // Taking a reduction keeps an operator's effects.
    let taken = planner.take(&mut state, &cs[0].net, 0).unwrap().unwrap();
    assert!(matches!(taken.how, ReducedBy::Operator { .. }));
    assert!(taken.net.is_empty());
    assert!(
        planner.take(&mut state, &cs[0].net, 0).unwrap().is_none(),
        "r1 is at b now"
    );
}

#[test]
fn a_failed_search_names_its_dead_end_and_the_trace_sees_it() {
    let (domain, _) = setup();
    let problem = Problem::parse(
        &Source::new("p", "(defproblem p d ((at r2 b)) ((go r1 b)))"),
        &domain,
    )
    .unwrap();
    let tried = Rc::new(RefCell::new(Vec::new()));
    let log = tried.clone();
    let mut planner = Planner::new(&domain);
    planner.why(true).trace_with(move |t, ok, depth| {
        let what = match t {
            Tried::Operator { .. } => "operator",
            Tried::Method { .. } => "method",
            Tried::Axiom { .. } => "axiom",
        };
        log.borrow_mut().push(format!("{what} {ok} {depth}"));
    });
    let sol = planner.solve(&problem).unwrap();
    assert!(sol.plans.is_empty());
    let dead = sol.dead_end.expect("a dead end");
    assert_eq!(dead.depth, 1);
    let f = &dead.tasks[0].tries;
    assert_eq!(f.len(), 2, "both branches of `go` were tried");
    assert_eq!((f[0].first_failing, f[1].first_failing), (Some(0), Some(0)));
    assert_eq!(*tried.borrow(), ["method false 1"]);
}

#[test]
fn a_set_cancel_flag_stops_the_search() {
    let d = "(defdomain e ((:operator (!m ?d) () () ())
      (:method (down ?n) ((digit ?d)) ((!m ?d) (down ?n)))))";
    let domain = Domain::parse(&Source::new("e", d)).unwrap();
    let p = "(defproblem p e ((digit 0) (digit 1) (digit 2)) ((down 0)))";
    let problem = Problem::parse(&Source::new("p", p), &domain).unwrap();
    let mut planner = Planner::new(&domain);
    planner.cancel_on(Arc::new(AtomicBool::new(true)));
    let sol = planner.solve(&problem).unwrap();
    assert_eq!(sol.limit, Some(Limit::Interrupted));
}
