//! Schedules (`aerie::temporal::Schedule`): the PDDL 2.1 timed plan, plans in SHOP2's
//! convention, the JSON form written and read back, inconsistent steps refused.

use aerie::temporal::{Schedule, ScheduleError, StepProblem, TimedStep, timed_args};
use serde_json::json;
use std::collections::HashSet;

fn step(index: usize, op: &str, args: &[&str], start: f64, duration: f64) -> TimedStep {
    TimedStep {
        index,
        operator: op.into(),
        args: args.iter().map(|s| s.to_string()).collect(),
        start,
        duration,
        end: start + duration,
        rows: vec![],
        label: None,
        group: None,
    }
}

#[test]
fn timed_plan_is_sorted_by_start_and_stable() {
    let s = Schedule::new(
        vec![],
        vec![
            step(0, "!load", &["pk", "t1", "a"], 0.0, 2.0),
            step(1, "!drive", &["t1", "a", "b"], 2.0, 10.0),
            step(2, "!drive", &["t2", "c", "d"], 0.0, 5.0),
        ],
    );
    assert_eq!(s.makespan, 12.0);
    assert_eq!(
        s.timed_plan(),
        "0.000: (load pk t1 a) [2.000]\n0.000: (drive t2 c d) [5.000]\n2.000: (drive t1 a b) [10.000]\n"
    );
}

#[test]
fn plans_in_shop2_convention() {
    let plan: Vec<(&str, Vec<&str>)> = vec![
        ("!load", vec!["pk", "t1", "a", "0.0", "2.0"]),
        ("!!cost", vec!["12.0", "0.0"]),
        ("!swap", vec!["t2", "t1", "pk", "2.0", "1.0E-1"]),
        ("!note", vec!["t2", "x"]),
    ];
    let labels = HashSet::from(["pk".to_string()]);
    let s = Schedule::from_plan(
        plan.iter().map(|(o, a)| (*o, a.as_slice())),
        vec!["t1".into(), "t2".into()],
        &labels,
    );
    assert_eq!(s.steps.len(), 2, "!! and untimed steps are left out");
    assert_eq!(s.steps[1].index, 2);
    assert_eq!(s.steps[1].rows, ["t1", "t2"]);
    assert_eq!(s.steps[1].args, ["t2", "t1", "pk"]);
    assert_eq!(s.steps[1].label.as_deref(), Some("pk"));
    assert!((s.makespan - 2.1).abs() < 1e-12);
    // a time is a printed JSHOP2 number (Java's `Infinity` too), never a symbol
    let times = |args: &[&str]| timed_args("!a", args).map(|(t, _)| t);
    assert_eq!(times(&["x", "infinity", "1.0"]), None);
    assert_eq!(times(&["x", "-3", "1.0E-1"]), Some((-3.0, 0.1)));
    assert_eq!(times(&["x", "Infinity", "2"]), Some((f64::INFINITY, 2.0)));
}

#[test]
fn json_round_trip_and_plans_wrapper() {
    let s = Schedule::new(
        vec!["t1".into()],
        vec![step(0, "!load", &["pk", "t1", "a"], 0.0, 2.0)],
    );
    let json = s.to_json();
    assert_eq!(Schedule::from_json("x", &json, 1).unwrap(), s);
    let wrapped = format!("{{\"plans\": [{json}, {json}], \"stats\": {{}}}}");
    assert_eq!(Schedule::from_json("x", &wrapped, 2).unwrap(), s);
    // a plan as `aerie plan --format json` prints it, annotated
    let mut plan = json!({"cost": 2.0, "steps": [
        {"operator": "!!ra", "args": [[], []], "cost": 0.0},
        {"operator": "!load", "args": ["pk", "t1", "a", 0.0, 2.0], "cost": 0.0}]});
    let mut one = s.clone();
    one.steps[0].index = 1;
    one.annotate(&mut plan);
    assert_eq!(Schedule::from_json("x", &plan.to_string(), 1).unwrap(), one);
    let err = Schedule::from_json("x.json", &wrapped, 3).unwrap_err();
    assert_eq!(
        err.to_string(),
        "x.json: the file holds 2 plans; plan number 3 does not exist"
    );
}

#[test]
fn inconsistent_steps_are_rejected() {
    let text = r#"{"steps": [{"operator": "!a", "start": 1, "duration": 2, "end": 4}]}"#;
    let err = Schedule::from_json("s.json", text, 1).unwrap_err();
    assert_eq!(
        err.to_string(),
        "s.json: step 0: `!a` has an end that is not start + duration (1 + 2 is not 4)"
    );
    assert!(matches!(
        err,
        ScheduleError::BadStep {
            index: 0,
            problem: StepProblem::EndNotSum { .. },
            ..
        }
    ));
    let err = Schedule::from_json("s.json", "[1, 2]", 1).unwrap_err();
    assert!(err.to_string().starts_with("s.json: not a schedule"));
}
