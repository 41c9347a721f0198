//! `aerie validate`: every plan JSHOP2 printed for the conformance examples replays; plans with
//! one step removed, two steps swapped or a wrong argument do not; timed plans whose steps
//! overlap on a timeline are rejected.

use aerie::htn::{Planner, Term};
use aerie::syntax::Source;
use aerie::temporal::validate::{Files, Invalid, Valid, run};
use std::path::Path;

const CONFORMANCE: &str = "../shared/conformance/jshop2";

/// The user code of JSHOP2's examples (`../shared/conformance/README.md`).
fn user_code(p: &mut Planner<'_>) {
    let num = |t: &Term| t.as_num().unwrap_or(0.0);
    p.register_function("MyFunc", move |a| Ok(Term::Num(a.iter().map(num).sum())))
        .register_function("CheckNull", |a| {
            Ok(if matches!(a.first(), Some(Term::Nil)) {
                a[1].clone()
            } else {
                Term::Num(0.0)
            })
        })
        .register_comparator("MyComparator", |a, b| {
            let odd = |t: &Term| t.as_num().is_some_and(|x| (x as i64) % 2 != 0);
            match (odd(a), odd(b)) {
                (true, _) => std::cmp::Ordering::Less,
                (false, true) => std::cmp::Ordering::Greater,
                _ => std::cmp::Ordering::Equal,
            }
        });
}

fn check(domain: &Path, problem: &Path, plan: &str, mtp: bool) -> Vec<Result<Valid, Invalid>> {
    let (d, p) = (
        Source::read(domain).unwrap(),
        Source::read(problem).unwrap(),
    );
    let plan = Source::new("plan.txt", plan);
    let files = Files {
        domain: &d,
        problem: &p,
        plan: &plan,
        mtp,
        part: 0,
    };
    run(&files, user_code).unwrap_or_else(|e| panic!("{}", e.render()))
}

/// (case, domain folder/file, problem file) of every conformance case with a plan.
const CASES: [(&str, &str, &str); 20] = [
    ("basic", "basic/basic", "basic/problem"),
    ("basic_ra", "basic/basic", "basic/problem"),
    ("blocks", "blocks/blocks", "blocks/problem"),
    ("blocks_r3", "blocks/blocks", "blocks/problem"),
    ("smallproblem", "blocks/blocks", "blocks/smallproblem"),
    ("forall", "forall/forall", "forall/problem"),
    ("freecell", "freecell/freecell", "freecell/problem"),
    ("freecell_r3", "freecell/freecell", "freecell/problem"),
    ("logistics", "logistics/logistics", "logistics/problem"),
    ("logistics_r3", "logistics/logistics", "logistics/problem"),
    ("logistics_r100", "logistics/logistics", "logistics/problem"),
    ("madrts", "madrts/madrts", "madrts/problem"),
    ("oldblocks", "oldblocks/oldblocks", "oldblocks/problem"),
    ("oldblocks_ra", "oldblocks/oldblocks", "oldblocks/problem"),
    (
        "propagation",
        "propagation/propagation",
        "propagation/problem",
    ),
    (
        "propagation_ra",
        "propagation/propagation",
        "propagation/problem",
    ),
    ("rover", "rover/rover", "rover/problem"),
    ("rover_r3", "rover/rover", "rover/problem"),
    ("test", "test/test", "test/problem"),
    ("test_ra", "test/test", "test/problem"),
];

fn conformance() -> Option<&'static Path> {
    crate::support::shared::require(CONFORMANCE).map(|_| Path::new(CONFORMANCE))
}

/// The step lines of the first plan of a JSHOP2 output.
fn steps(raw: &str) -> Vec<String> {
    raw.split("--------------------")
        .next()
        .unwrap()
        .lines()
        .filter(|l| l.starts_with('('))
        .map(String::from)
        .collect()
}

#[test]
fn jshop2_plans_of_the_conformance_examples_replay() {
    let Some(root) = conformance() else { return };
    for (case, d, p) in CASES {
        let raw = std::fs::read_to_string(root.join(format!("expected/{case}.raw"))).unwrap();
        let results = check(&root.join(d), &root.join(p), &raw, false);
        assert_eq!(results.len(), raw.matches("Plan cost:").count(), "{case}");
        for (i, r) in results.iter().enumerate() {
            assert!(r.is_ok(), "{case} plan {}: {r:?}", i + 1);
        }
    }
}

/// `(!op sym ...)` with `sym` replaced by a constant no domain has.
fn break_first_symbol(step: &str) -> Option<String> {
    let (head, rest) = step.split_once(' ')?;
    let end = rest.find([' ', ')'])?;
    let arg = &rest[..end];
    arg.starts_with(|c: char| c.is_ascii_lowercase())
        .then(|| format!("{head} no-such-thing{}", &rest[end..]))
}

#[test]
fn mutated_plans_are_rejected() {
    let Some(root) = conformance() else { return };
    let mut total = [0usize; 3];
    for (case, d, p) in CASES {
        let raw = std::fs::read_to_string(root.join(format!("expected/{case}.raw"))).unwrap();
        let s = steps(&raw);
        let (d, p) = (root.join(d), root.join(p));
        let header = raw.lines().next().unwrap();
        let verdict = |plan: Vec<String>| {
            let text = format!("{header}\n\n{}\n--------------------\n", plan.join("\n"));
            check(&d, &p, &text, false).remove(0)
        };
        let n = s.len().min(12);
        let mut counts = [0usize; 3];
        for k in (0..n).map(|i| i * s.len() / n) {
            let mut removed = s.clone();
            removed.remove(k);
            counts[0] += usize::from(verdict(removed).is_err());
            if k + 1 < s.len() && s[k] != s[k + 1] {
                let mut swapped = s.clone();
                swapped.swap(k, k + 1);
                counts[1] += usize::from(verdict(swapped).is_err());
            }
            if let Some(b) = break_first_symbol(&s[k]) {
                let mut wrong = s.clone();
                wrong[k] = b;
                let r = verdict(wrong);
                if let Err(e) = &r {
                    assert!(
                        e.step > k,
                        "{case}: a wrong argument fails at its step or later"
                    );
                }
                counts[2] += usize::from(r.is_err());
            }
        }
        println!(
            "{case}: {n} positions: rejected removed {} swapped {} wrong {}",
            counts[0], counts[1], counts[2]
        );
        // Operators without preconditions (logistics' drive, basic's pickup) accept any
        // arguments and any order, so not every mutation can be caught by a replay; removing a
        // step with a cost always is, through the claimed plan cost.
        assert!(counts[0] > 0, "{case}: some removal is rejected");
        total = [0, 1, 2].map(|i| total[i] + counts[i]);
    }
    assert!(total.iter().all(|&t| t > 10), "{total:?}");
}

fn own(domain: &str, problem: &str, plan: &str, mtp: bool) -> Result<Valid, Invalid> {
    check(Path::new(domain), Path::new(problem), plan, mtp).remove(0)
}

fn aerie_plan(args: &[&str]) -> String {
    let out = assert_cmd::Command::cargo_bin("aerie")
        .unwrap()
        .arg("plan")
        .args(args)
        .assert()
        .success();
    String::from_utf8(out.get_output().stdout.clone()).unwrap()
}

#[test]
fn timed_plans_replay_and_wrong_times_are_caught() {
    let (d, p) = ("domains/delivery.jshop", "problems/delivery.jshop");
    let plan = aerie_plan(&["--mtp", d, p, "--format", "jshop2"]);
    let ok = own(d, p, &plan, true).unwrap();
    assert_eq!((ok.steps, ok.cost, ok.makespan), (12, 44.0, Some(23.0)));
    // the drive of t1 cannot start before the load that reads t1's place has ended
    let early = plan.replace("(!drive t1 a b 2.0 10.0)", "(!drive t1 a b 1.0 10.0)");
    let e = own(d, p, &early, true).unwrap_err();
    assert_eq!((e.step, e.line), (2, 4));
    // a duration that is not the operator's
    let e = own(
        d,
        p,
        &plan.replace("(!drive t2 c d 2.0 5.0)", "(!drive t2 c d 2.0 4.0)"),
        true,
    )
    .unwrap_err();
    assert_eq!(e.step, 5);
    // a constant duration (load takes 2) given otherwise
    let e = own(
        d,
        p,
        &plan.replace("(!load p1 t1 a 0.0 2.0)", "(!load p1 t1 a 0.0 3.0)"),
        true,
    )
    .unwrap_err();
    assert_eq!(e.step, 1);
    // unloading before driving there; a wrong truck
    let swapped = plan.replace(
        "(!drive t1 a b 2.0 10.0)\n(!unload p1 t1 b 12.0 2.0)",
        "(!unload p1 t1 b 12.0 2.0)\n(!drive t1 a b 2.0 10.0)",
    );
    assert_eq!(own(d, p, &swapped, true).unwrap_err().step, 2);
    assert_eq!(
        own(
            d,
            p,
            &plan.replace("(!load p1 t1 a", "(!load p1 t2 a"),
            true
        )
        .unwrap_err()
        .step,
        1
    );
}

#[test]
fn hand_written_timed_plans_are_checked_on_their_timelines() {
    let (d, p) = ("domains/airlift.jshop", "problems/airlift.jshop");
    let plan = aerie_plan(&[d, p, "--format", "jshop2"]);
    let ok = own(d, p, &plan, false).unwrap();
    assert_eq!((ok.cost, ok.makespan), (220.0, Some(220.0)));
    // the replay accepts any start (the operators do not look at it); the timelines do not:
    // plane1 flies off while ana is still boarding it
    let overlapping = plan.replace(
        "(!fly plane1 seville lisbon 10.0 60.0)",
        "(!fly plane1 seville lisbon 5.0 60.0)",
    );
    let e = own(d, p, &overlapping, false).unwrap_err();
    assert_eq!(e.step, 5);
    assert!(e.reason.contains("writes the timeline (at plane1 …) from 5 while step 2 ((!board ana plane1 seville 0.0 10.0)) uses it until 10"), "{}", e.reason);
}

#[test]
fn validate_command() {
    let Some(root) = conformance() else { return };
    let run = |plan: &Path| {
        assert_cmd::Command::cargo_bin("aerie")
            .unwrap()
            .arg("validate")
            .args([
                root.join("rover/rover"),
                root.join("rover/problem"),
                plan.to_path_buf(),
            ])
            .assert()
    };
    run(&root.join("expected/rover_r3.raw"))
        .success()
        .stdout("plan 1: valid: 571 steps, cost 571.0\nplan 2: valid: 568 steps, cost 568.0\nplan 3: valid: 577 steps, cost 577.0\n");
    let raw = std::fs::read_to_string(root.join("expected/rover.raw")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.txt");
    let mut lines: Vec<&str> = raw.lines().collect();
    lines.remove(3);
    std::fs::write(&bad, lines.join("\n")).unwrap();
    run(&bad)
        .code(3)
        .stdout(predicates::str::contains("plan 1: INVALID at step 3"));
    std::fs::write(&bad, "(!navigate rover5 (waypoint7").unwrap();
    run(&bad)
        .code(1)
        .stderr(predicates::str::contains("bad.txt:1:"));
}

/// A plan made with `--forall snapshot` replays only with the same semantics: `!clear` deletes
/// every `p` it iterates, which the live semantics does for every other atom only.
#[test]
fn validate_replays_forall_effects_as_the_plan_was_made() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let domain = write(
        "d.jshop",
        "(defdomain d ((:operator (!clear) () ((forall (?x) ((p ?x)) ((p ?x)))) ())
                       (:operator (!check) ((not (p ?y))) () ())))",
    );
    let problem = write(
        "p.jshop",
        "(defproblem p d ((p a) (p b) (p c) (p d)) ((!clear) (!check)))",
    );
    let plan = aerie_plan(&[
        "--forall",
        "snapshot",
        domain.to_str().unwrap(),
        problem.to_str().unwrap(),
        "--format",
        "jshop2",
    ]);
    let plan = write("plan.txt", &plan);
    let validate = |extra: &[&str]| {
        assert_cmd::Command::cargo_bin("aerie")
            .unwrap()
            .arg("validate")
            .args([&domain, &problem, &plan])
            .args(extra)
            .assert()
    };
    validate(&["--forall", "snapshot"])
        .success()
        .stdout("plan 1: valid: 2 steps, cost 2.0\n");
    validate(&[])
        .code(3)
        .stdout(predicates::str::contains("plan 1: INVALID at step 2"));
}
