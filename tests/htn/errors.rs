//! Errors of the interpreter as the user sees them: a run-time error names the offending value,
//! points at the text that produced it, and a problem's error is drawn against the problem file.

use aerie::htn::{Domain, Planner, Problem};
use aerie::syntax::Source;

const DOMAIN: &str = "(defdomain d (
  (:operator (!add ?l) () () ?l)))";

/// The error of planning `tasks` with [`DOMAIN`]: as shown to the user, and its `Display`.
fn run_error(tasks: &str) -> (String, String) {
    let domain = Domain::parse(&Source::new("d.jshop", DOMAIN)).unwrap();
    let text = format!("(defproblem p d () ({tasks}))");
    let problem = Problem::parse(&Source::new("p.jshop", text), &domain).unwrap();
    let e = Planner::new(&domain)
        .solve(&problem)
        .err()
        .expect("an error");
    (
        e.diagnostics(&domain, Some(&problem)).render(),
        e.to_string(),
    )
}

#[test]
fn an_add_list_of_non_atoms_names_the_value() {
    let (shown, _) = run_error("(!add ((1 2)))");
    assert!(shown.contains("aerie::htn::not_an_atom"), "{shown}");
    assert!(shown.contains("got `(1.0 2.0)`"), "{shown}");
    assert!(shown.contains("d.jshop:2:"), "{shown}");
    assert!(!shown.contains("{}"), "{shown}");
}

#[test]
fn an_add_list_bound_to_a_number_names_the_number() {
    let (shown, display) = run_error("(!add 5)");
    assert!(shown.contains("aerie::htn::not_an_atom_list"), "{shown}");
    assert!(shown.contains("list of atoms, not `5.0`"), "{shown}");
    assert!(shown.contains("d.jshop:2:"), "{shown}");
    // Without the domain's names the value is elided, never a raw template.
    assert_eq!(
        display,
        "a variable delete or add list must be bound to a list of atoms, not `…`"
    );
}

#[test]
fn an_unknown_name_in_a_problem_points_into_the_problem_file() {
    let domain = Domain::parse(&Source::new("d.jshop", DOMAIN)).unwrap();
    let text = "(defproblem p d ()\n  ((!nosuch a)))";
    let e = Problem::parse(&Source::new("p.jshop", text), &domain).unwrap_err();
    let shown = e.render();
    assert!(shown.contains("p.jshop:2:"), "{shown}");
}

#[test]
fn a_failing_user_function_is_reported_at_its_call() {
    let text = "(defdomain d ((:operator (!see ?x) () () ())\n  (:method (m) ((assign ?y (call Half 3))) ((!see ?y)))))";
    let domain = Domain::parse(&Source::new("d.jshop", text)).unwrap();
    let problem = Problem::parse(
        &Source::new("p.jshop", "(defproblem p d () ((m)))"),
        &domain,
    )
    .unwrap();
    let e = Planner::new(&domain)
        .register_function("Half", |args| match args {
            [aerie::htn::Term::Num(x)] if x % 2.0 == 0.0 => Ok(aerie::htn::Term::Num(x / 2.0)),
            _ => Err("expects an even number".into()),
        })
        .solve(&problem)
        .err()
        .expect("an error");
    let shown = e.diagnostics(&domain, Some(&problem)).render();
    assert!(shown.contains("aerie::htn::user_function"), "{shown}");
    assert!(
        shown.contains("`Half` failed: expects an even number"),
        "{shown}"
    );
    assert!(shown.contains("d.jshop:2:28"), "{shown}");
}

/// The error of planning `problem` with `domain`, as shown to the user.
fn shown_error(domain: &str, problem: &str) -> String {
    let domain = Domain::parse(&Source::new("d.jshop", domain)).unwrap();
    let problem = Problem::parse(&Source::new("p.jshop", problem), &domain).unwrap();
    let e = Planner::new(&domain)
        .solve(&problem)
        .err()
        .expect("an error");
    e.diagnostics(&domain, Some(&problem)).render()
}

const UNBOUND: &str = "(defdomain d (
  (:operator (!count ?x) () () () (call + ?count 1))
  (:operator (!take ?x) () () () ?x)
  (:method (counted) () ((!count ?y)))
  (:method (taken) () ((!take ?q)))
  (:method (sorted) (:sort-by ?z ((p ?w))) ((!take ?w)))
  (:- (q ?z) ((assign ?l (?u ?z)) ?l))
  (:method (asked ?k) ((q ?k)) ((!take 1)))))";

/// An unbound variable in a message is named as the user wrote it, never by its slot (`VAR1`).
#[test]
fn unbound_variables_in_messages_have_the_users_names() {
    let cases = [
        (
            "(counted)",
            "the cost of an operator must be a number, not `(CALL StdLib.plus ?count 1.0)`",
        ),
        (
            "(taken)",
            "the cost of an operator must be a number, but `?x` is unbound",
        ),
        (
            "(sorted)",
            "the `:sort-by` variable `?z` must be bound to a number, but a satisfier leaves it unbound",
        ),
        // An axiom's variable, evaluated under a method: the axiom's name for it.
        (
            "(asked 1)",
            "expected an atom `(pred args...)`, got `(?u 1.0)`",
        ),
    ];
    for (task, message) in cases {
        let problem = format!("(defproblem p d ((p 1)) ({task}))");
        let shown = shown_error(UNBOUND, &problem);
        assert!(shown.contains(message), "{task}: {shown}");
        assert!(!shown.contains("VAR"), "{task}: {shown}");
    }
}
