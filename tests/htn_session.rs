//! The pieces the REPL uses: querying the prover against a state, applying an operator by hand,
//! listing the reductions of a task.

use aerie::htn::{Domain, Planner, Problem};
use aerie::syntax::{Source, ast};

const DOMAIN: &str = "(defdomain d (
  (:operator (!move ?x ?from ?to) ((at ?x ?from)) ((at ?x ?from)) ((at ?x ?to)))
  (:method (go ?x ?to) ((at ?x ?to)) () ((at ?x ?from)) ((!move ?x ?from ?to)))
  (:- (near ?a ?b) ((link ?a ?b)))))";
const PROBLEM: &str = "(defproblem p d ((at r1 a) (at r2 b) (link a b) (link a c)) ((go r1 b)))";

/// Parses `(defdomain q ((:method (q) EXPR ((TASK)))))` to get typed expressions and tasks.
fn parts(expr: &str, task: &str) -> (ast::Expr, ast::TaskAtom) {
    let src = format!("(defdomain q ((:method (q) {expr} (({task})))))");
    let d = aerie::syntax::parse_domain(&Source::new("q", src)).unwrap();
    let ast::Element::Method(m) = &d.elements[0] else {
        panic!()
    };
    let ast::Precondition::Plain(e) = &m.branches[0].precondition else {
        panic!()
    };
    let ast::TaskList::List { items, .. } = &m.branches[0].tasks else {
        panic!()
    };
    let ast::TaskItem::Task(t) = &items[0] else {
        panic!()
    };
    (e.clone(), t.clone())
}

#[test]
fn query_apply_and_reductions() {
    let domain = Domain::parse(&Source::new("d", DOMAIN)).unwrap();
    let problem = Problem::parse(&Source::new("p", PROBLEM), &domain).unwrap();
    let planner = Planner::new(&domain);
    let mut s = planner.session(&problem, 0).unwrap();

    let (e, _) = parts("((at ?who ?where) (near a ?where))", "!x");
    let answers = s.query(&e, 10).unwrap();
    let shown: Vec<String> = answers
        .iter()
        .map(|a| {
            a.iter()
                .map(|(n, t)| format!("{n}={}", aerie::htn::term::Show(t, s.names())))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect();
    assert_eq!(shown, ["?who=r2 ?where=b"]);

    let (_, go) = parts("()", "go r1 b");
    let r = s.reductions(&go).unwrap();
    assert_eq!(r.len(), 1);
    assert_eq!(r[0].subtasks, ["(!move r1 a b)"]);

    let (_, mv) = parts("()", "!move r1 a b");
    let step = s.apply(&mv).unwrap().expect("applicable");
    assert_eq!(step.cost, 1.0);
    assert!(s.apply(&mv).unwrap().is_none(), "r1 is no longer at a");
    let (e, _) = parts("((at r1 ?where))", "!x");
    assert_eq!(s.query(&e, 10).unwrap().len(), 1);
    // Now the first branch of `go` applies: nothing to do.
    let r = s.reductions(&go).unwrap();
    assert_eq!((r[0].branch, r[0].subtasks.len()), (0, 0));
}
