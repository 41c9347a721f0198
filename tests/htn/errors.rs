//! Errors of the interpreter as the user sees them: a run-time error names the offending value,
//! points at the text that produced it, and a problem's error is drawn against the problem file.

use aerie::htn::{Domain, Fun, PlanErrorKind, Planner, Problem, Term};
use aerie::syntax::Source;
use aerie::syntax::ast::Builtin;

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

/// The planning error of `tasks` with the domain `text` (problem state `(w a b)`), as data.
fn kind_of(text: &str, tasks: &str) -> PlanErrorKind {
    let domain = Domain::parse(&Source::new("d.jshop", text)).unwrap();
    let problem = Problem::parse(
        &Source::new("p.jshop", format!("(defproblem p d ((w a b)) ({tasks}))")),
        &domain,
    )
    .unwrap();
    let e = Planner::new(&domain)
        .solve(&problem)
        .err()
        .expect("an error");
    assert_eq!(e.code(), e.kind.code());
    e.kind.clone()
}

#[test]
fn each_error_carries_the_offending_item() {
    let see = "(:operator (!see ?x) () () ())";
    let kind = kind_of(
        &format!("(defdomain d ({see} (:method (m) ((assign ?y (call member 1))) ((!see ?y)))))"),
        "(m)",
    );
    assert_eq!(
        kind,
        PlanErrorKind::TooFewArguments {
            builtin: Builtin::Member,
            given: 1
        }
    );
    assert_eq!(kind.code(), "aerie::htn::arity");
    let kind = kind_of(
        &format!("(defdomain d ({see} (:method (m) ((assign ?y (call + 1 a))) ((!see ?y)))))"),
        "(m)",
    );
    assert!(
        matches!(
            &kind,
            PlanErrorKind::NotANumber {
                fun: Fun::Builtin(Builtin::Plus),
                got: Term::Sym(_)
            }
        ),
        "{kind:?}"
    );
    assert_eq!(
        kind_of(DOMAIN, "(!add 5)"),
        PlanErrorKind::NotAnAtomList {
            got: Term::Num(5.0)
        }
    );
    let kind = kind_of(
        &format!("(defdomain d ({see} (:method (m) (:sort-by ?n ((w ?x ?y))) ((!see ?x)))))"),
        "(m)",
    );
    assert!(
        matches!(kind, PlanErrorKind::SortByUnbound { var: Term::Var(_) }),
        "{kind:?}"
    );
    assert_eq!(kind.code(), "aerie::htn::sort_by_not_a_number");
    assert_eq!(kind.help(), None);
    // 20,000 levels of axioms: on the planner's deep stack, as `aerie plan` runs it.
    let kind = aerie::htn::on_deep_stack(aerie::htn::DeepThread::Planner, || {
        kind_of(
            "(defdomain d ((:operator (!see ?x) () () ())\n(:- (loop ?x) ((loop ?x)))\n(:method (m) ((loop ?x)) ((!see ?x)))))",
            "(m)",
        )
    })
    .unwrap();
    assert!(
        matches!(kind, PlanErrorKind::AxiomDepth { max: 20000, .. }),
        "{kind:?}"
    );
    assert_eq!(
        kind.help().as_deref(),
        Some("a left-recursive axiom never terminates")
    );
}

#[test]
fn a_problem_for_another_domain_names_both() {
    let domain = Domain::parse(&Source::new("d.jshop", DOMAIN)).unwrap();
    let ast = aerie::syntax::parse_problem(&Source::new("p.jshop", "(defproblem p other () ())"))
        .unwrap();
    let e = Problem::lower(&ast, &domain).unwrap_err();
    assert_eq!(
        e.kind,
        PlanErrorKind::WrongDomain {
            problem: "p".into(),
            wants: "other".into(),
            domain: "d".into()
        }
    );
    assert!(e.in_problem);
    assert_eq!(
        e.to_string(),
        "the problem `p` is for the domain `other`, not `d`"
    );
}
