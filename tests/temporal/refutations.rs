//! Almost-right plans, each refuted for its own reason: through the real `aerie validate`
//! (its whole output) and through the library (the typed `PlanFlaw` says which check failed,
//! at which step, on what). The delivery domain's plans of `aerie plan` (untimed, `--mtp`,
//! `--format timed`) with one thing changed: a swapped, missing, duplicated or extra step, the
//! plan cut short, a wrong argument count or cost, a start moved earlier (beyond the tolerance
//! of 1e-9 and within it), a step that reads a timeline before its writer has ended, a wrong
//! duration.

use super::validate::check_in;
use aerie::htn::{Alternative, Deviation, Disproof, Reject};
use aerie::temporal::validate::{Invalid, Mode, PlanFlaw, TimelineAccess, TimelineOf, TimingFlaw};
use std::path::Path;

const DOMAIN: &str = "domains/delivery.jshop";
const PROBLEM: &str = "problems/delivery.jshop";

fn aerie(args: &[&str]) -> std::process::Output {
    std::process::Command::new(assert_cmd::cargo::cargo_bin("aerie"))
        .args(args)
        .output()
        .unwrap()
}

/// `aerie plan DOMAIN PROBLEM --format F` (with `extra` options).
fn planned(extra: &[&str], format: &str) -> String {
    let mut args = vec!["plan"];
    args.extend(extra);
    args.extend([DOMAIN, PROBLEM, "--format", format]);
    let out = aerie(&args);
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

/// The plan of `aerie plan` (`--mtp`: timed) with `old` replaced by `new` (which must be there).
fn changed(plan: &str, old: &str, new: &str) -> String {
    assert!(plan.contains(old), "{old} is not in\n{plan}");
    plan.replacen(old, new, 1)
}

/// The step lines of an untimed JSHOP2 plan.
fn steps(plan: &str) -> Vec<String> {
    plan.lines()
        .filter(|l| l.starts_with('('))
        .map(String::from)
        .collect()
}

/// `aerie validate` (`options`, then the delivery domain and problem) of `plan`: exit code and
/// standard output, the plan file's name replaced by `PLAN`.
fn validate(options: &[&str], plan: &str) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("plan.txt");
    std::fs::write(&file, plan).unwrap();
    let f = file.to_str().unwrap();
    let mut args = vec!["validate", "--no-tree"];
    args.extend(options);
    args.extend([DOMAIN, PROBLEM, f]);
    let out = aerie(&args);
    let stdout = String::from_utf8(out.stdout).unwrap().replace(f, "PLAN");
    (out.status.code().unwrap(), stdout)
}

/// The library's refutation of the first plan of `plan` (with `--mtp`: `mtp`).
fn invalid(plan: &str, mtp: bool, mode: Mode) -> Invalid {
    let (d, p) = (Path::new(DOMAIN), Path::new(PROBLEM));
    match check_in(d, p, plan, mtp, mode).remove(0) {
        Err(e) => e,
        Ok(v) => panic!("not refuted: {v:?}"),
    }
}

/// Why no decomposition gives the plan, and the number of steps of a timed plan file.
fn disproof(e: &Invalid) -> (&Disproof, Option<usize>) {
    match &e.reason {
        PlanFlaw::Refuted {
            disproof,
            timed_steps,
        } => (disproof, *timed_steps),
        r => panic!("not refuted by the verifier: {r:?}"),
    }
}

/// The timing flaw a refuted timed plan's first dead-end task gave.
fn timing_of(e: &Invalid) -> TimingFlaw {
    let (Disproof::DeadEnd { tasks, .. }, _) = disproof(e) else {
        panic!("not a dead end: {:?}", e.reason);
    };
    match &tasks[0].deviations[..] {
        [Deviation::Gives { refused, .. }] => refused
            .follower::<TimingFlaw>()
            .unwrap_or_else(|| panic!("not refused for its times: {refused:?}"))
            .clone(),
        d => panic!("{d:?}"),
    }
}

#[test]
fn a_swapped_step_is_refuted_where_the_order_breaks() {
    let s = steps(&planned(&[], "jshop2"));
    let mut swapped = s.clone();
    swapped.swap(0, 1);
    let plan = swapped.join("\n");
    assert_eq!(
        validate(&[], &plan),
        (
            3,
            "plan 1: INVALID at step 1 (PLAN:1): (!drive t1 a b)
  no decomposition gives step 1
    the first tasks of the problem, and why none leads there:
      (!load p1 t1 a)
        it is not the plan's next step
    (the first of them: (!load p1 t1 a), in (deliver p1 t1 b) (branch truck-there))
"
            .into()
        )
    );
    let e = invalid(&plan, false, Mode::Verify);
    assert_eq!((e.step, e.line, e.ended), (1, 1, false));
    let (
        Disproof::DeadEnd {
            steps: 0,
            tasks,
            first: Some(first),
        },
        None,
    ) = disproof(&e)
    else {
        panic!("{:?}", e.reason);
    };
    assert_eq!(tasks[0].task.task, "(!load p1 t1 a)");
    assert_eq!(tasks[0].deviations, [Deviation::NotNext]);
    assert_eq!(
        first.within,
        [("(deliver p1 t1 b)".to_string(), "truck-there".to_string())]
    );
    // replayed, the truck is not where the load needs it: the failing conjunct is named
    assert_eq!(
        validate(&["--replay"], &plan),
        (
            3,
            "plan 1: INVALID at step 2 (PLAN:2): (!load p1 t1 a)
  step 2 cannot be executed
    (!load p1 t1 a)
      operator (!load ?p ?t ?l) (with ?p = p1, ?t = t1, ?l = a): fails at (at ?t ?l)
"
            .into()
        )
    );
    let e = invalid(&plan, false, Mode::Replay);
    let PlanFlaw::NotExecutable {
        step: 2,
        tasks,
        refused,
    } = &e.reason
    else {
        panic!("{:?}", e.reason);
    };
    assert!(refused.is_empty());
    let a = &tasks[0].attempts[0];
    assert_eq!(
        a.by,
        Alternative::Operator {
            head: "(!load ?p ?t ?l)".into()
        }
    );
    assert_eq!(a.fails_at.as_deref(), Some("(at ?t ?l)"));
    assert_eq!(a.bound[1], ("?t".to_string(), "t1".to_string()));
}

#[test]
fn a_missing_or_duplicated_step_is_refuted_at_the_step_after_the_last_right_one() {
    let s = steps(&planned(&[], "jshop2"));
    let refuted = "
  no decomposition gives step 4
    where a decomposition got furthest (steps 1 to 3), the next tasks and why none leads on:
      (!load p2 t2 c)
        it is not the plan's next step
    (the first of them: (!load p2 t2 c), in (deliver p2 t2 d) (branch truck-there))
";
    let missing = [&s[..3], &s[4..]].concat().join("\n");
    assert_eq!(
        validate(&[], &missing),
        (
            3,
            format!("plan 1: INVALID at step 4 (PLAN:4): (!drive t2 c d){refuted}")
        )
    );
    let duplicated = [&s[..3], &s[2..]].concat().join("\n");
    assert_eq!(
        validate(&[], &duplicated),
        (
            3,
            format!("plan 1: INVALID at step 4 (PLAN:4): (!unload p1 t1 b){refuted}")
        )
    );
    for plan in [&missing, &duplicated] {
        let e = invalid(plan, false, Mode::Verify);
        assert!(
            matches!(disproof(&e).0, Disproof::DeadEnd { steps: 3, .. }),
            "{:?}",
            e.reason
        );
    }
    // replayed, the duplicate unloads a package that is no longer in the truck
    let e = invalid(&duplicated, false, Mode::Replay);
    let PlanFlaw::NotExecutable { step: 4, tasks, .. } = &e.reason else {
        panic!("{:?}", e.reason);
    };
    assert_eq!(tasks[0].attempts[0].fails_at.as_deref(), Some("(in ?p ?t)"));
}

#[test]
fn a_plan_cut_short_or_going_on_is_refuted_with_what_is_left() {
    let s = steps(&planned(&[], "jshop2"));
    let short = s[..3].join("\n");
    assert_eq!(
        validate(&[], &short),
        (
            3,
            "plan 1: INVALID after step 3, the plan's last
  the plan ends after step 3 with tasks left undone; the first task left undone: (!load p2 t2 c), in (deliver p2 t2 d) (branch truck-there)
    then: (!drive t2 c d) (!unload p2 t2 d) (deliver p3 t1 c) (deliver p4 t2 a)
"
            .into()
        )
    );
    let e = invalid(&short, false, Mode::Verify);
    assert_eq!((e.step, e.ended), (4, true));
    let (
        Disproof::TasksLeft {
            steps: 3,
            first,
            then,
            more: false,
        },
        _,
    ) = disproof(&e)
    else {
        panic!("{:?}", e.reason);
    };
    assert_eq!(first.task, "(!load p2 t2 c)");
    assert_eq!(then.len(), 4);
    let longer = [&s[..], &s[11..]].concat().join("\n");
    assert_eq!(
        validate(&[], &longer),
        (
            3,
            "plan 1: INVALID at step 13 (PLAN:13): (!unload p4 t2 a)
  the decomposition is complete after step 12, but the plan goes on with step 13
"
            .into()
        )
    );
    assert_eq!(
        disproof(&invalid(&longer, false, Mode::Verify)),
        (&Disproof::PlanGoesOn { steps: 12 }, None)
    );
}

#[test]
fn a_wrong_argument_count_or_cost_is_refuted_before_any_search() {
    let plan = planned(&[], "jshop2");
    let arity = changed(&plan, "(!load p1 t1 a)", "(!load p1 t1 a b)");
    assert_eq!(
        validate(&[], &arity),
        (
            3,
            "plan 1: INVALID at step 1 (PLAN:3): (!load p1 t1 a b)
  the domain's `!load` takes 3 arguments; this step has 4
"
            .into()
        )
    );
    assert_eq!(
        invalid(&arity, false, Mode::Verify).reason,
        PlanFlaw::WrongArity {
            operator: "!load".into(),
            takes: vec![3],
            given: 4,
            timed: false
        }
    );
    let cost = changed(&plan, "Plan cost: 44.0", "Plan cost: 45.0");
    assert_eq!(
        validate(&[], &cost),
        (
            3,
            "plan 1: INVALID at step 12 (PLAN:1): Plan cost: 45.0
  the plan claims cost 45.0, its steps cost 44.0
"
            .into()
        )
    );
    assert_eq!(
        invalid(&cost, false, Mode::Replay).reason,
        PlanFlaw::WrongCost {
            claimed: 45.0,
            written: "45.0".into(),
            found: 44.0
        }
    );
    let timed = planned(&["--mtp"], "jshop2");
    let untimed = changed(&timed, "(!drive t1 a b 2.0 10.0)", "(!drive t1 a b x 10.0)");
    let e = invalid(&untimed, true, Mode::Verify);
    assert_eq!((e.step, e.reason), (2, PlanFlaw::NoTimes));
}

/// The tolerance of 1e-9 (README): a start 1e-9 earlier than its timelines allow passes (the
/// last bit of a double another tool rounds otherwise), 1e-8 earlier does not.
#[test]
fn a_start_moved_earlier_is_refuted_beyond_the_tolerance_only() {
    let plan = planned(&["--mtp"], "jshop2");
    let within = changed(
        &plan,
        "(!drive t1 a b 2.0 10.0)",
        "(!drive t1 a b 1.999999999 10.0)",
    );
    assert_eq!(
        validate(&["--mtp"], &within),
        (
            0,
            "plan 1: valid: 12 steps, cost 44.0, makespan 23.0 (timelines respected)\n".into()
        )
    );
    let early = changed(
        &plan,
        "(!drive t1 a b 2.0 10.0)",
        "(!drive t1 a b 1.99999999 10.0)",
    );
    assert_eq!(
        validate(&["--mtp"], &early),
        (
            3,
            "plan 1: INVALID at step 2 (PLAN:4): (!drive t1 a b 1.99999999 10.0)
  no decomposition gives step 2
    where a decomposition got furthest (steps 1 to 1), the next tasks and why none leads on:
      (!drive t1 a b)
        it gives (!drive t1 a b): it writes the timeline (at t1 …) from 1.99999999 while step 1 ((!load p1 t1 a 0.0 2.0)) uses it until 2
    (the first of them: (!drive t1 a b), in (deliver p1 t1 b) (branch truck-there))
"
            .into()
        )
    );
    let TimingFlaw::Overlaps { overlaps, earliest } =
        timing_of(&invalid(&early, true, Mode::Verify))
    else {
        panic!()
    };
    assert_eq!(earliest, 2.0);
    let [o] = &overlaps[..] else {
        panic!("{overlaps:?}")
    };
    assert_eq!(
        o.timeline,
        TimelineOf::Predicate {
            predicate: "at".into(),
            key: vec!["t1".into()]
        }
    );
    assert_eq!(
        (o.access, o.start, o.other.number, o.until),
        (TimelineAccess::Writes, 1.99999999, 1, 2.0)
    );
    assert!(o.chain.is_empty() && !o.more);
}

/// Loading reads the truck's position, which the drive before it writes until it arrives.
#[test]
fn a_timeline_read_before_its_writer_ends_is_refuted() {
    let plan = planned(&["--mtp"], "jshop2");
    let early = changed(
        &plan,
        "(!load p3 t1 b 12.0 2.0)",
        "(!load p3 t1 b 11.0 2.0)",
    );
    let (code, out) = validate(&["--mtp"], &early);
    assert_eq!(code, 3);
    assert!(
        out.contains(
            "        it gives (!load p3 t1 b): it reads the timeline (at t1 …) from 11 while step 2 ((!drive t1 a b 2.0 10.0)) writes it until 12\n"
        ),
        "{out}"
    );
    let TimingFlaw::Overlaps { overlaps, .. } = timing_of(&invalid(&early, true, Mode::Verify))
    else {
        panic!()
    };
    assert_eq!(
        (
            overlaps[0].access,
            overlaps[0].other.number,
            &*overlaps[0].other.text
        ),
        (TimelineAccess::Reads, 2, "(!drive t1 a b 2.0 10.0)")
    );
    // several timelines at once: each, then the earliest start they all allow
    let unload = changed(
        &plan,
        "(!unload p3 t1 c 21.0 2.0)",
        "(!unload p3 t1 c 13.0 2.0)",
    );
    let (_, out) = validate(&["--mtp"], &unload);
    assert!(
        out.contains(
            ";\n          it reads the timeline (at t1 …) from 13 while step 8 ((!drive t1 b c 14.0 7.0)) writes it until 21\n          (3 timelines; the earliest start they allow is 21)\n"
        ),
        "{out}"
    );
    let TimingFlaw::Overlaps { overlaps, earliest } =
        timing_of(&invalid(&unload, true, Mode::Verify))
    else {
        panic!()
    };
    assert_eq!((overlaps.len(), earliest), (3, 21.0));
}

/// With `--mtp` a step's duration is its operator's cost: refuted in the plan order, in a
/// timed plan file (whose steps are followed in any order) and replayed.
#[test]
fn a_wrong_duration_is_refuted_in_every_mode() {
    let plan = planned(&["--mtp"], "jshop2");
    let wrong = changed(&plan, "(!drive t2 c d 2.0 5.0)", "(!drive t2 c d 2.0 4.0)");
    let flaw = TimingFlaw::DurationNotCost {
        cost: 5.0,
        duration: 4.0,
    };
    assert_eq!(timing_of(&invalid(&wrong, true, Mode::Verify)), flaw);
    assert_eq!(
        validate(&["--mtp", "--replay"], &wrong),
        (
            3,
            "plan 1: INVALID at step 5 (PLAN:7): (!drive t2 c d 2.0 4.0)
  step 5 cannot be executed
    (!drive t2 c d)
      operator (!drive ?t ?from ?to) (with ?t = t2, ?from = c, ?to = d): its precondition holds (its effects or the tasks after it fail)
      its instance (!drive t2 c d): its duration is its cost, 5, not 4
"
            .into()
        )
    );
    let e = invalid(&wrong, true, Mode::Replay);
    let PlanFlaw::NotExecutable { refused, .. } = &e.reason else {
        panic!("{:?}", e.reason);
    };
    assert_eq!(refused[0].instance, "(!drive t2 c d)");
    assert_eq!(refused[0].timing(), Some(&flaw));
    let timed = planned(&["--mtp"], "timed");
    let wrong = changed(
        &timed,
        "2.000: (drive t2 c d) [5.000]",
        "2.000: (drive t2 c d) [4.000]",
    );
    assert_eq!(
        validate(&["--mtp"], &wrong),
        (
            3,
            "plan 1: INVALID at step 5
  no decomposition gives all 12 timed steps of the plan (at most 4 of them)
    where a decomposition got furthest (steps 1 to 4), the next tasks and why none leads on:
      (!drive t2 c d)
        it gives (!drive t2 c d): its duration is its cost, 5, not 4
    (the first of them: (!drive t2 c d), in (deliver p2 t2 d) (branch truck-there))
"
            .into()
        )
    );
    let e = invalid(&wrong, true, Mode::Verify);
    assert_eq!(disproof(&e).1, Some(12));
    assert_eq!(timing_of(&e), flaw);
    // the follower's reason is found back by its type only
    assert!(Reject::Differs.follower::<TimingFlaw>().is_none());
}
