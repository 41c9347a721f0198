//! Plan files (`aerie::temporal::validate::read`): every format Aerie and JSHOP2 write, read
//! with each step's line; JSON and timed files that do not read say where.

use aerie::htn::{Domain, Term};
use aerie::syntax::{Source, parse_problem};
use aerie::temporal::validate::{
    Format, PlanFileError, PlanLine, plan_steps, read_any, read_plans,
};

#[test]
fn plan_files_are_read_in_every_format() {
    let raw = "Plan cost: 2.0\n\n(!a x)\n(!b VAR0)\n--------------------\nPlan cost: 1.0\n\n(!c)\n--------------------\n";
    let (f, plans) = read_any(raw).unwrap();
    assert_eq!((f, plans.len()), (Format::Jshop2, 2));
    assert_eq!(
        plans[0].steps[1],
        PlanLine {
            line: 4,
            text: "(!b VAR0)".into(),
            times: None,
        }
    );
    assert_eq!(plans[1].cost, Some((1.0, 6)));
    assert_eq!(
        read_plans("[Plan cost: 1.0\n\n(!c)\n--------------------\n]").len(),
        1
    );
    assert_eq!(read_plans("(!a)\n(!b)\n")[0].steps.len(), 2);
    assert!(
        read_plans("Plan cost: 0.0\n\n--------------------\n")[0]
            .steps
            .is_empty()
    );
    let (f, timed) = read_any("; plan 1\n0.000: (load p1 t1 a) [2.000]\n2.000: (drive t1 a b) [10.000]\n; plan 2\n0.000: (wait) [1.500]\n").unwrap();
    assert_eq!((f, timed.len()), (Format::Timed, 2));
    assert_eq!(timed[0].steps[1].text, "(!drive t1 a b)");
    assert_eq!(timed[0].steps[1].times, Some((2.0, 10.0)));
    assert_eq!(timed[1].steps[0].line, 5);
    let (f, json) = read_any(r#"{"plans": [{"part": 2, "cost": 3.0, "steps": [{"operator": "!a", "args": ["x", 2.0, [], ["p", 1.5], {"list": ["u"], "tail": "v"}]}]}]}"#).unwrap();
    assert_eq!(
        (f, json[0].part, json[0].cost),
        (Format::Json, Some(2), Some((3.0, 1)))
    );
    assert_eq!(json[0].steps[0].text, "(!a x 2.0 nil (p 1.5) (u . v))");
    assert_eq!(
        read_any(r#"{"plans": [{"steps": [{"args": []}]}]}"#),
        Err(PlanFileError::NoOperator { plan: 1, step: 1 })
    );
    assert_eq!(
        read_any(r#"{"plans": [{"part": 0, "steps": []}]}"#),
        Err(PlanFileError::BadPart { plan: 1 })
    );
    let timed = "0.000: (a) [1.0]\r\n\r\n1.0 (b)\n";
    let e = read_any(timed).unwrap_err();
    assert_eq!(
        e,
        PlanFileError::NotTimed {
            line: 3,
            span: 20..27
        }
    );
    assert_eq!(&timed[e.span().unwrap()], "1.0 (b)");
}

/// JSHOP2 prints an unbound argument as `VAR<n>`: it is read back as a variable (a whole word
/// only, in a list too), and an error after one still points at the plan file's own place.
#[test]
fn unbound_arguments_are_read_back_as_variables() {
    let domain = Domain::parse(&Source::new(
        "d",
        "(defdomain d ((:operator (!b ?a ?b ?c ?d) () () ())))",
    ))
    .unwrap();
    let problem = parse_problem(&Source::new("p", "(defproblem p d () ((!b x y z w)))")).unwrap();
    let steps = |text: &str| {
        let plan = Source::new("plan.txt", text);
        let lines = read_plans(text).remove(0).steps;
        plan_steps(&plan, &lines, &problem, &domain).map(|(_, steps)| steps)
    };
    let read = steps("(!b VAR0 (VAR12) VARx xVAR1)\n").unwrap();
    let args = &read[0].1;
    assert!(matches!(args[0], Term::Var(_)), "{args:?}");
    let Term::List(l) = &args[1] else {
        panic!("{args:?}")
    };
    assert!(matches!(l.items()[0], Term::Var(_)), "{args:?}");
    assert!(
        matches!((&args[2], &args[3]), (Term::Sym(_), Term::Sym(_))),
        "{args:?}"
    );
    let text = "(!b VAR0 VAR1 x #)\n";
    let e = steps(text).unwrap_err();
    let at = e.items[0].labels[0].span.start;
    assert_eq!(at, text.find('#').unwrap(), "{}", e.render());
}
