//! Built-in calls and `:sort-by` through plans: the n-ary arithmetic and comparisons of JSHOP2's
//! standard library on doubles (`tests/domains/builtins/` pins more of them against JSHOP2), an
//! arithmetic call on a symbol as an error, and Java's sort, which even an inconsistent
//! comparator orders as JSHOP2 does, stably.

use aerie::htn::{Domain, PlanCount, Planner, Problem, Term};
use aerie::syntax::Source;
use std::cmp::Ordering;

fn domain(text: &str) -> Domain {
    Domain::parse(&Source::new("d.jshop", text)).unwrap_or_else(|d| panic!("{}", d.render()))
}

fn problem(domain: &Domain, text: &str) -> Problem {
    Problem::parse(&Source::new("p.jshop", text), domain)
        .unwrap_or_else(|d| panic!("{}", d.render()))
}

/// The value of `call` (a built-in call's text) as the plan's step prints it.
fn value(call: &str) -> String {
    let d = domain(&format!(
        "(defdomain d ((:operator (!show ?v) () () ()) (:method (m) ((assign ?v {call})) ((!show ?v)))))"
    ));
    let p = problem(&d, "(defproblem p d () ((m)))");
    let solution = Planner::new(&d).solve(&p).unwrap();
    let step = solution.plans[0].steps[0].text(p.names());
    step.strip_prefix("(!show ")
        .and_then(|s| s.strip_suffix(')'))
        .unwrap_or_else(|| panic!("{step}"))
        .to_string()
}

#[test]
fn builtins_follow_stdlib() {
    assert_eq!(value("(call - 5)"), "5.0");
    assert_eq!(value("(call - 2 12 5)"), "-15.0");
    assert_eq!(value("(call / 12 6 5)"), "0.4");
    assert_eq!(value("(call ^ 2 2 3)"), "64.0");
    assert_eq!(
        value("(call ^ 480.56560199999996 0.5)"),
        "21.921806540520333"
    );
    assert_eq!(value("(call < 1 2 3)"), "1.0");
    assert_eq!(value("(call < 1 3 2)"), "NIL");
    assert_eq!(value("(call != 1 2 1)"), "1.0");
    assert_eq!(value("(call + )"), "0.0");
    assert_eq!(value("(call / 1 0)"), "Infinity");
}

#[test]
fn arithmetic_on_a_symbol_is_an_error() {
    let d = domain(
        "(defdomain d ((:operator (!show ?v) () () ()) (:method (m) ((assign ?v (call + nil))) ((!show ?v)))))",
    );
    let p = problem(&d, "(defproblem p d () ((m)))");
    let Err(e) = Planner::new(&d).solve(&p) else {
        panic!("planned");
    };
    assert_eq!(e.diagnostic(None, "").code, "aerie::htn::not_a_number");
}

/// The order in which `(:sort-by ?k cmp ((n ?k ?tag)))` takes the facts `(n K TAG)` given in
/// this order: the tags of the plans, all of them, in the search's order.
fn sorted(facts: &[(i32, &str)], cmp: fn(&i32, &i32) -> Ordering) -> Vec<String> {
    let d = domain(
        "(defdomain d ((:operator (!take ?t) () () ()) (:method (m) (:sort-by ?k cmp ((n ?k ?t))) ((!take ?t)))))",
    );
    let state: String = facts.iter().map(|(k, t)| format!("(n {k} {t}) ")).collect();
    let p = problem(&d, &format!("(defproblem p d ({state}) ((m)))"));
    let number = |t: &Term| t.as_num().unwrap() as i32;
    let solution = Planner::new(&d)
        .register_comparator("cmp", move |a, b| cmp(&number(a), &number(b)))
        .plans(PlanCount::All)
        .solve(&p)
        .unwrap();
    solution
        .plans
        .iter()
        .map(|plan| {
            let step = plan.steps[0].text(p.names());
            step.trim_start_matches("(!take ")
                .trim_end_matches(')')
                .to_string()
        })
        .collect()
}

/// The test example's comparator: odd first, else the second odd is larger, else equal.
fn my_comparator(a: &i32, b: &i32) -> Ordering {
    if a % 2 != 0 {
        Ordering::Less
    } else if b % 2 != 0 {
        Ordering::Greater
    } else {
        Ordering::Equal
    }
}

#[test]
fn timsort_with_an_inconsistent_comparator_matches_java() {
    // Java's Arrays.sort of [6, 5, 2] with this comparator gives [5, 6, 2].
    assert_eq!(
        sorted(&[(6, "six"), (5, "five"), (2, "two")], my_comparator),
        ["five", "six", "two"]
    );
}

#[test]
fn binary_insertion_is_stable() {
    assert_eq!(
        sorted(&[(1, "a"), (0, "b"), (1, "c"), (0, "d")], |x, y| x.cmp(y)),
        ["b", "d", "a", "c"]
    );
}
