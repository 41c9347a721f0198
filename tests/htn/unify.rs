//! Matching and calls in preconditions, through plans: a dotted pattern binds the rest of a
//! list, a repeated variable tests equality, bindings are undone on backtracking, and a
//! built-in test in a precondition holds exactly when its instance, evaluated, is true (the
//! prover reads such calls in place, without making the instance).

use aerie::htn::{Domain, PlanCount, Planner, Problem};
use aerie::syntax::Source;

fn domain(text: &str) -> Domain {
    Domain::parse(&Source::new("d.jshop", text)).unwrap_or_else(|d| panic!("{}", d.render()))
}

/// The plans of `task` in `domain` from `state`, as JSHOP2 prints their steps.
fn plans(domain: &Domain, state: &str, task: &str) -> Result<Vec<String>, &'static str> {
    let p = Problem::parse(
        &Source::new(
            "p.jshop",
            format!("(defproblem p d ({state}) (({task})))").as_str(),
        ),
        domain,
    )
    .unwrap_or_else(|d| panic!("{}", d.render()));
    let solution = Planner::new(domain)
        .plans(PlanCount::All)
        .solve(&p)
        .map_err(|e| e.diagnostic(None, "").code)?;
    Ok(solution
        .plans
        .iter()
        .map(|plan| {
            let steps: Vec<String> = plan.steps.iter().map(|s| s.text(p.names())).collect();
            steps.join(" ")
        })
        .collect())
}

#[test]
fn dotted_pattern_binds_the_rest() {
    let d = domain(
        "(defdomain d ((:operator (!show ?x ?r) () () ())
          (:method (m) ((l (?x . ?r))) ((!show ?x ?r)))
          (:method (last) ((l (?x . ?r)) (same ?r nil)) ((!show ?x ?r)))))",
    );
    let state = "(l (a b c)) (l (d)) (same nil nil)";
    assert_eq!(
        plans(&d, state, "m"),
        Ok(vec!["(!show a (b c))".into(), "(!show d NIL)".into()])
    );
    // The first fact's bindings are undone before the second is tried.
    assert_eq!(plans(&d, state, "last"), Ok(vec!["(!show d NIL)".into()]));
}

#[test]
fn repeated_variable_tests_equality_and_nil_is_no_symbol() {
    let d = domain(
        "(defdomain d ((:operator (!show ?x) () () ())
          (:method (twice) ((pair ?x ?x)) ((!show ?x)))
          (:method (nothing) ((f nil)) ((!show nil)))))",
    );
    let state = "(pair a c) (pair a a) (pair c a) (pair c c) (f a)";
    assert_eq!(
        plans(&d, state, "twice"),
        Ok(vec!["(!show a)".into(), "(!show c)".into()])
    );
    assert_eq!(plans(&d, state, "nothing"), Ok(vec![]));
}

/// Every built-in test (`=`, `!=`, `member`, `<`, `+`) on every pair of arguments from a small
/// universe (numbers, `-0`, symbols, NIL, a ground list, a list with an unbound tail, an unbound
/// variable and a bound one), with the bound one holding each value in turn: the call as a
/// precondition holds (the method applies) exactly when the same call, assigned, is true (not
/// NIL), and fails with the same error when it has one.
#[test]
fn a_call_read_in_place_holds_as_its_instance() {
    let values = ["1", "0", "-0", "a", "c", "nil", "(a c)", "(c . ?u)"];
    let args: Vec<&str> = values.iter().copied().chain(["?u", "?b"]).collect();
    let ops = ["=", "!=", "member", "<", "+"];
    let mut methods = String::new();
    let mut cases = Vec::new();
    for (k, bound) in values.iter().enumerate() {
        for op in ops {
            for x in &args {
                for y in &args {
                    let i = cases.len();
                    let bind = format!("(assign ?b {bound})");
                    methods.push_str(&format!(
                        "(:method (holds{i}) ({bind} (call {op} {x} {y})) ((!yes)))\n\
                         (:method (value{i}) ({bind} (assign ?r (call {op} {x} {y}))) ((!value ?r)))\n"
                    ));
                    cases.push((k, op, *x, *y));
                }
            }
        }
    }
    let d = domain(&format!(
        "(defdomain d ((:operator (!yes) () () ()) (:operator (!value ?r) () () ())\n{methods}))"
    ));
    let (mut compared, mut errors) = (0, 0);
    for (i, (k, op, x, y)) in cases.iter().enumerate() {
        let holds = plans(&d, "", &format!("holds{i}"));
        let value = plans(&d, "", &format!("value{i}"));
        let case = format!("(call {op} {x} {y}) with ?b = {}", values[*k]);
        match (&holds, &value) {
            (Ok(h), Ok(v)) => {
                assert_eq!(v.len(), 1, "{case}: {v:?}");
                let is_true = v[0] != "(!value NIL)";
                assert_eq!(h.len(), usize::from(is_true), "{case}: {h:?} but {v:?}");
            }
            (Err(a), Err(b)) => {
                assert_eq!(a, b, "{case}");
                errors += 1;
            }
            _ => panic!("{case}: {holds:?} as a precondition, {value:?} assigned"),
        }
        compared += 1;
    }
    assert_eq!(compared, 8 * 5 * 10 * 10);
    assert!(errors < compared / 2, "{errors} of {compared} are errors");
}

/// The bindings of a method or operator are reused from one application to the next (of any
/// number of variables): each comes back unbound, and undoes only its own bindings. Here a
/// method binding five variables fails, then its alternative with two is tried; a seven-variable
/// method binds some and backtracks over its facts; the two-variable task again after it.
#[test]
fn reused_bindings_come_back_unbound() {
    let d = domain(
        "(defdomain d ((:operator (!see ?x ?y) () () ())
          (:method (two)
            ((p ?a ?b ?c ?d ?e) (never ?e)) ((!see ?a ?b))
            ((r ?x ?y)) ((!see ?x ?y)))
          (:method (seven)
            ((q ?a ?b) (q ?b ?c) (q ?c ?d) (s ?d ?e ?f ?g)) ((!see ?a ?g)))))",
    );
    let state =
        "(p a b c d e) (r a b) (r c d) (q a b) (q b c) (q c a) (q c d) (s a 1 2 3) (s d 4 5 6)";
    assert_eq!(
        plans(&d, state, "two"),
        Ok(vec!["(!see a b)".into(), "(!see c d)".into()])
    );
    assert_eq!(
        plans(&d, state, "seven"),
        Ok(vec!["(!see a 3.0)".into(), "(!see a 6.0)".into()])
    );
    let p = Problem::parse(
        &Source::new(
            "p.jshop",
            format!("(defproblem p d ({state}) ((two) (seven) (two)))").as_str(),
        ),
        &d,
    )
    .unwrap();
    let solution = Planner::new(&d).plans(PlanCount::All).solve(&p).unwrap();
    let texts: Vec<String> = solution
        .plans
        .iter()
        .map(|plan| {
            let steps: Vec<String> = plan.steps.iter().map(|s| s.text(p.names())).collect();
            steps.join(" ")
        })
        .collect();
    let mut want = Vec::new();
    for first in ["(!see a b)", "(!see c d)"] {
        for middle in ["(!see a 3.0)", "(!see a 6.0)"] {
            for last in ["(!see a b)", "(!see c d)"] {
                want.push(format!("{first} {middle} {last}"));
            }
        }
    }
    assert_eq!(texts, want);
}
