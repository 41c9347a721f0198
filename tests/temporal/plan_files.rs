//! Plan files (`aerie::temporal::validate::read`): every format Aerie and JSHOP2 write, read
//! with each step's line; JSON and timed files that do not read say where.

use aerie::htn::{Domain, Term};
use aerie::syntax::{Source, parse_problem};
use aerie::temporal::validate::{
    ClaimedCost, Format, PlanFileError, PlanLine, TextProblem, plan_steps, read_any, read_jshop2,
    read_text,
};

/// The cost a plan claims: `value`, written `written` in the claim `said` at `line`.
fn claimed(value: f64, written: &str, said: &str, line: usize) -> Option<ClaimedCost> {
    Some(ClaimedCost {
        value,
        written: written.into(),
        said: said.into(),
        line,
    })
}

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
    assert_eq!(plans[1].cost, claimed(1.0, "1.0", "Plan cost: 1.0", 6));
    // the claimed cost as written
    let plans = read_jshop2("[Plan cost:  43\n(!c)\n--------------------\n]").unwrap();
    assert_eq!(plans[0].cost, claimed(43.0, "43", "Plan cost:  43", 1));
    assert_eq!(
        read_jshop2("[Plan cost: 1.0\n\n(!c)\n--------------------\n]")
            .unwrap()
            .len(),
        1
    );
    assert_eq!(read_jshop2("(!a)\n(!b)\n").unwrap()[0].steps.len(), 2);
    assert!(
        read_jshop2("Plan cost: 0.0\n\n--------------------\n").unwrap()[0]
            .steps
            .is_empty()
    );
    let (f, timed) = read_any("; plan 1\n0.000: (load p1 t1 a) [2.000]\n2.000: (drive t1 a b) [10.000]\n; plan 2 (part 2)\n0.000: (wait) [1.500]\n").unwrap();
    assert_eq!((f, timed.len()), (Format::Timed, 2));
    assert_eq!((timed[0].part, timed[1].part), (None, Some(2)));
    assert_eq!(timed[0].steps[1].text, "(!drive t1 a b)");
    assert_eq!(timed[0].steps[1].times, Some((2.0, 10.0)));
    assert_eq!(timed[1].steps[0].line, 5);
    let (f, json) = read_any(r#"{"plans": [{"part": 2, "cost": 3.0, "steps": [{"operator": "!a", "args": ["x", 2.0, [], ["p", 1.5], {"list": ["u"], "tail": "v"}]}]}]}"#).unwrap();
    assert_eq!(
        (f, json[0].part, json[0].cost.clone()),
        (
            Format::Json,
            Some(2),
            claimed(3.0, "3.0", "\"cost\":3.0", 1)
        )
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

/// `aerie plan`'s text: the header's cost and part, the numbered steps at their lines, the
/// decomposition skipped; a line the format does not have, a step out of its place or a step
/// count the header does not announce is refused at its line.
#[test]
fn text_plans_are_read_with_their_cost_part_and_steps() {
    let text = "plan 1 (part 2): cost 3.0, 2 steps\n     1. (!a x)\n     2. (!b (p 1.5))\ndecomposition:\n  (m x)  by one\n    (!a x)  = step 1\nplan 2 of 2: cost 0.0, 0 steps\n";
    let (f, plans) = read_any(text).unwrap();
    assert_eq!((f, plans.len()), (Format::Text, 2));
    let header = "plan 1 (part 2): cost 3.0, 2 steps";
    assert_eq!(
        (plans[0].cost.clone(), plans[0].part),
        (claimed(3.0, "3.0", header, 1), Some(2))
    );
    assert_eq!(
        plans[0].steps[1],
        PlanLine {
            line: 3,
            text: "(!b (p 1.5))".into(),
            times: None,
        }
    );
    let header = "plan 2 of 2: cost 0.0, 0 steps";
    assert_eq!(
        (plans[1].cost.clone(), plans[1].part),
        (claimed(0.0, "0.0", header, 7), None)
    );
    assert!(plans[1].steps.is_empty());
    fn refused(text: &str) -> (usize, &str, TextProblem) {
        match read_text(text) {
            Err(PlanFileError::NotText {
                line,
                span,
                problem,
            }) => (line, &text[span], problem),
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(
        refused("plan 1: cost 1.0, 1 step\n   1. (!a)\n   2. (!b)\n"),
        (
            1,
            "plan 1: cost 1.0, 1 step",
            TextProblem::StepCount {
                claimed: 1,
                listed: 2
            }
        )
    );
    assert_eq!(
        refused("plan 1: cost 1.0, 2 steps\n   2. (!a)\n"),
        (
            2,
            "   2. (!a)",
            TextProblem::StepNumber { next: 1, number: 2 }
        )
    );
    assert_eq!(
        refused("plan 1: cost 1.0, 1 step\n   1. (!a)\nPlan cost: 1.0\n"),
        (3, "Plan cost: 1.0", TextProblem::NotALine)
    );
    // the first line decides: a file whose first line no format starts with is none of them
    assert_eq!(
        read_any("\n; a comment\nsteps:\n(!a)\n"),
        Err(PlanFileError::UnknownFormat {
            line: 3,
            span: 13..19
        })
    );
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
        let lines = read_jshop2(text).unwrap().remove(0).steps;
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
