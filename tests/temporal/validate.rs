//! `aerie validate`: every plan JSHOP2 printed for the conformance examples is verified (a
//! decomposition gives it) and replays; for every case, the plan with its last step removed,
//! two steps swapped or an argument changed is not; timed plans whose steps overlap on a
//! timeline are rejected, later starts are not.

use aerie::htn::{Planner, Term};
use aerie::syntax::Source;
use aerie::temporal::validate::{Files, Invalid, Mode, Valid, Verdict, run};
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
    check_in(domain, problem, plan, mtp, Mode::Verify)
}

pub(crate) fn check_in(
    domain: &Path,
    problem: &Path,
    plan: &str,
    mtp: bool,
    mode: Mode,
) -> Vec<Result<Valid, Invalid>> {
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
        part: None,
        mode,
    };
    run(&files, user_code)
        .unwrap_or_else(|e| panic!("{}", e.render()))
        .verdicts
        .into_iter()
        .map(|v| match v.verdict {
            Verdict::Valid(v) => Ok(v),
            Verdict::Invalid(e) => Err(e),
            Verdict::Undecided(l) => panic!("undecided: {l:?}"),
        })
        .collect()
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

#[test]
fn jshop2_plans_of_the_conformance_examples_are_verified() {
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

/// The plan texts of a JSHOP2 output, each as its step lines.
fn plans(raw: &str) -> Vec<Vec<String>> {
    raw.split("--------------------")
        .map(|p| {
            p.lines()
                .filter(|l| l.starts_with('('))
                .map(String::from)
                .collect::<Vec<_>>()
        })
        .filter(|p| !p.is_empty())
        .collect()
}

/// The step with one argument changed: its last symbol argument becomes a constant no domain
/// has, or else its last number grows by 1000.
fn change_an_argument(step: &str) -> Option<String> {
    let words: Vec<&str> = step.split(' ').collect();
    let token = |w: &str| w.trim_matches(|c| c == '(' || c == ')').to_string();
    let pick = |ok: &dyn Fn(&str) -> bool| (1..words.len()).rev().find(|&i| ok(&token(words[i])));
    let (i, new) = if let Some(i) = pick(&|t| t.starts_with(|c: char| c.is_ascii_lowercase())) {
        (i, "no-such-thing".to_string())
    } else {
        let i = pick(&|t| t.parse::<f64>().is_ok())?;
        (
            i,
            format!("{}", token(words[i]).parse::<f64>().ok()? + 1000.0),
        )
    };
    let mut words: Vec<String> = words.iter().map(|w| w.to_string()).collect();
    let old = token(&words[i]);
    words[i] = words[i].replacen(&old, &new, 1);
    Some(words.join(" "))
}

/// For every conformance case, its first plan with the last step removed, with two steps
/// swapped and with an argument changed is rejected by the verifier (a swap that gives another
/// of JSHOP2's plans of the case is skipped: it is valid).
#[test]
fn every_case_rejects_a_removed_last_step_a_swap_and_a_changed_argument() {
    let Some(root) = conformance() else { return };
    for (case, d, p) in CASES {
        let raw = std::fs::read_to_string(root.join(format!("expected/{case}.raw"))).unwrap();
        let all = plans(&raw);
        let s = all[0].clone();
        let (d, p) = (root.join(d), root.join(p));
        let verdict = |plan: &[String]| check(&d, &p, &plan.join("\n"), false).remove(0);
        let e = verdict(&s[..s.len() - 1]).expect_err(case);
        assert_eq!(e.step, s.len(), "{case}: the plan ends too early");
        assert!(e.ended, "{case}");
        assert!(
            e.reason.to_string().contains("the first task left undone"),
            "{case}: {}",
            e.reason
        );
        let swap = (0..s.len() - 1)
            .filter(|&k| s[k] != s[k + 1])
            .map(|k| {
                let mut w = s.clone();
                w.swap(k, k + 1);
                (k, w)
            })
            .find(|(_, w)| !all.contains(w))
            .unwrap_or_else(|| panic!("{case}: no swap gives another plan"));
        let e = verdict(&swap.1).expect_err(case);
        assert!(e.step <= swap.0 + 2, "{case}: the swap fails at its steps");
        let k = s.len() / 2;
        let (k, changed) = (k..s.len())
            .chain(0..k)
            .find_map(|k| Some((k, change_an_argument(&s[k])?)))
            .unwrap_or_else(|| panic!("{case}: no argument to change"));
        let mut w = s.clone();
        w[k] = changed;
        let e = verdict(&w).expect_err(case);
        assert_eq!(e.step, k + 1, "{case}: the changed step is the one refuted");
    }
}

/// The applicability-only mode replays the plans too, and accepts a prefix (what the verifier
/// exists to reject).
#[test]
fn replay_mode_only_checks_the_steps_are_executable() {
    let Some(root) = conformance() else { return };
    for (case, d, p) in CASES {
        let raw = std::fs::read_to_string(root.join(format!("expected/{case}.raw"))).unwrap();
        let (d, p) = (root.join(d), root.join(p));
        for (i, r) in check_in(&d, &p, &raw, false, Mode::Replay)
            .iter()
            .enumerate()
        {
            assert!(r.is_ok(), "{case} plan {}: {r:?}", i + 1);
        }
        let s = &plans(&raw)[0];
        let prefix = s[..s.len().div_ceil(2)].join("\n");
        assert!(
            check_in(&d, &p, &prefix, false, Mode::Replay)[0].is_ok(),
            "{case}"
        );
        assert!(check(&d, &p, &prefix, false)[0].is_err(), "{case}");
    }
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
fn hand_written_timed_plans_keep_the_times_their_domain_computes() {
    let (d, p) = ("domains/airlift.jshop", "problems/airlift.jshop");
    let plan = aerie_plan(&[d, p, "--format", "jshop2"]);
    let ok = own(d, p, &plan, false).unwrap();
    assert_eq!((ok.cost, ok.makespan), (220.0, Some(220.0)));
    // the domain declares no timelines: it is its own definition of time, so a step must start
    // when the domain says (the replay alone would accept any start)
    let overlapping = plan.replace(
        "(!fly plane1 seville lisbon 10.0 60.0)",
        "(!fly plane1 seville lisbon 5.0 60.0)",
    );
    let e = own(d, p, &overlapping, false).unwrap_err();
    assert_eq!(e.step, 5);
    assert!(
        e.reason.to_string().contains(
            "(!fly plane1 seville lisbon 10.0 60.0)\n      it is not the plan's next step"
        ),
        "{}",
        e.reason
    );
}

#[test]
fn validate_command() {
    let Some(root) = conformance() else { return };
    let run = |plan: &Path| {
        assert_cmd::Command::cargo_bin("aerie")
            .unwrap()
            .args(["validate", "--no-tree"])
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
        .stdout(predicates::str::contains("plan 1: INVALID at step 2"));
    std::fs::write(&bad, "(!navigate rover5 (waypoint7").unwrap();
    run(&bad)
        .code(1)
        .stderr(predicates::str::contains("bad.txt:1:"));
}

/// A reader that stops early (`aerie validate ... | head -1`) ends the output, not the program:
/// the exit code is still the verdict's, with no panic.
#[test]
fn validate_stops_quietly_when_its_reader_goes() {
    let Some(root) = conformance() else { return };
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("aerie"))
        .arg("validate")
        .args([
            root.join("rover/rover"),
            root.join("rover/problem"),
            root.join("expected/rover_r3.raw"),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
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
    validate(&["--forall", "snapshot", "--no-tree"])
        .success()
        .stdout("plan 1: valid: 2 steps, cost 2.0\n");
    validate(&[])
        .code(3)
        .stdout(predicates::str::contains("plan 1: INVALID at step 2"));
}

fn aerie_validate(args: &[&str]) -> assert_cmd::assert::Assert {
    assert_cmd::Command::cargo_bin("aerie")
        .unwrap()
        .arg("validate")
        .args(args)
        .assert()
}

/// The first steps of a plan are executable but not a solution: rejected, exit 3, naming the
/// first task left undone and the method that made it.
#[test]
fn an_incomplete_plan_is_rejected_with_the_first_task_left_undone() {
    let (d, p) = ("domains/delivery.jshop", "problems/delivery.jshop");
    let plan = aerie_plan(&[d, p, "--format", "jshop2"]);
    let dir = tempfile::tempdir().unwrap();
    let first3 = dir.path().join("first3.txt");
    let lines: Vec<&str> = plan
        .lines()
        .filter(|l| l.starts_with('('))
        .take(3)
        .collect();
    std::fs::write(&first3, lines.join("\n")).unwrap();
    let f = first3.to_str().unwrap();
    aerie_validate(&[d, p, f]).code(3).stdout(predicates::str::contains(
        "plan 1: INVALID after step 3, the plan's last\n  the plan ends after step 3 with tasks left undone; the first task left undone: (!load p2 t2 c), in (deliver p2 t2 d) (branch truck-there)",
    ));
    // replaying only checks the steps can be executed
    aerie_validate(&["--replay", d, p, f])
        .success()
        .stdout("plan 1: executable: 3 steps, cost 14.0\n");
    // the whole plan: valid, with its decomposition
    let whole = dir.path().join("plan.txt");
    std::fs::write(&whole, &plan).unwrap();
    aerie_validate(&[d, p, whole.to_str().unwrap()])
        .success()
        .stdout(predicates::str::starts_with(
            "plan 1: valid: 12 steps, cost 44.0\n  decomposition:\n    (deliver p1 t1 b)  by truck-there\n      (!load p1 t1 a)  = step 1\n",
        ));
}

/// A refuted plan says which precondition conjunct failed, in both modes.
#[test]
fn a_refutation_names_the_failing_conjunct() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let d = write(
        "kitchen.jshop",
        "(defdomain kitchen (
           (:operator (!fetch ?x) ((in-fridge ?x)) ((in-fridge ?x)) ((on-counter ?x)))
           (:operator (!toast ?x) ((on-counter ?x)) () ((toasted ?x)))
           (:method (breakfast) bread ((in-fridge bread) (on-counter plate))
              ((!fetch bread) (!toast bread)))))",
    );
    let p = write(
        "morning.jshop",
        "(defproblem morning kitchen ((in-fridge jam) (on-counter plate)) ((breakfast)))",
    );
    let plan = write("plan.txt", "(!fetch bread)\n(!toast bread)\n");
    aerie_validate(&[&d, &p, &plan])
        .code(3)
        .stdout(predicates::str::contains("plan 1: INVALID at step 1"))
        .stdout(predicates::str::contains(
            "method (breakfast) branch bread: fails at (in-fridge bread)",
        ));
    aerie_validate(&["--replay", &d, &p, &plan])
        .code(3)
        .stdout(predicates::str::contains(
            "operator (!fetch ?x) (with ?x = bread): fails at (in-fridge ?x)",
        ));
}

/// Waiting is legal: a timed step that starts later than its timelines require is accepted,
/// and the makespan grows with it.
#[test]
fn a_delayed_timed_step_is_accepted() {
    let (d, p) = ("domains/delivery.jshop", "problems/delivery.jshop");
    let plan = aerie_plan(&["--mtp", d, p, "--format", "jshop2"]);
    let late = plan.replace("(!unload p3 t1 c 21.0 2.0)", "(!unload p3 t1 c 25.0 2.0)");
    assert_ne!(late, plan);
    let ok = own(d, p, &late, true).unwrap();
    assert_eq!((ok.steps, ok.makespan, ok.waiting), (12, Some(27.0), 1));
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("late.txt");
    std::fs::write(&f, &late).unwrap();
    aerie_validate(&["--mtp", "--no-tree", d, p, f.to_str().unwrap()])
        .success()
        .stdout("plan 1: valid: 12 steps, cost 44.0, makespan 27.0 (timelines respected; 1 step starts later than needed)\n");
}

/// `aerie validate` reads every plan format `aerie plan` writes: jshop2, json and timed.
#[test]
fn every_plan_format_is_read() {
    let (d, p) = ("domains/delivery.jshop", "problems/delivery.jshop");
    let dir = tempfile::tempdir().unwrap();
    for format in ["jshop2", "json", "timed"] {
        let plan = aerie_plan(&["--mtp", d, p, "--format", format]);
        let f = dir.path().join(format!("plan.{format}"));
        std::fs::write(&f, &plan).unwrap();
        let valid = "plan 1: valid: 12 steps, cost 44.0, makespan 23.0 (timelines respected)\n";
        aerie_validate(&["--mtp", "--no-tree", d, p, f.to_str().unwrap()])
            .success()
            .stdout(valid)
            .stderr("");
        // without --mtp, the timed plan of the clean domain is recognised, and said so
        aerie_validate(&["--no-tree", d, p, f.to_str().unwrap()])
            .success()
            .stdout(valid)
            .stderr(predicates::str::contains(
                "is a timed plan of the clean domain domains/delivery.jshop: checked as with --mtp",
            ));
        // a wrong duration (the first step's) is caught in every format
        let early = plan.replacen("2.0", "1.5", 1);
        std::fs::write(&f, &early).unwrap();
        aerie_validate(&["--mtp", "--no-tree", d, p, f.to_str().unwrap()]).code(3);
        aerie_validate(&["--no-tree", d, p, f.to_str().unwrap()]).code(3);
    }
    let plan = aerie_plan(&[d, p, "--format", "json"]);
    let f = dir.path().join("untimed.json");
    std::fs::write(&f, &plan).unwrap();
    aerie_validate(&["--no-tree", d, p, f.to_str().unwrap()])
        .success()
        .stdout("plan 1: valid: 12 steps, cost 44.0\n")
        .stderr("");
}

/// Plan files that are no plan, or a request that does not fit them: exit 1, with the code.
#[test]
fn unusable_plan_files_are_errors() {
    let (d, p) = ("domains/delivery.jshop", "problems/delivery.jshop");
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str, text: &str| {
        let f = dir.path().join(name);
        std::fs::write(&f, text).unwrap();
        f.to_str().unwrap().to_string()
    };
    let empty = file("empty.txt", "; nothing here\n");
    aerie_validate(&[d, p, &empty])
        .code(1)
        .stderr(predicates::str::contains("aerie::validate::no_plan"));
    let json = file("bad.json", "{\"plans\": 3}");
    aerie_validate(&[d, p, &json])
        .code(1)
        .stderr(predicates::str::contains("aerie::validate::bad_plan"));
    let timed = file(
        "timed.txt",
        &aerie_plan(&["--mtp", d, p, "--format", "timed"]),
    );
    aerie_validate(&["--mtp", "--replay", d, p, &timed])
        .code(1)
        .stderr(predicates::str::contains("aerie::validate::cannot_replay"));
    let plan = file("plan.txt", &aerie_plan(&[d, p, "--format", "jshop2"]));
    aerie_validate(&["--part", "5", d, p, &plan])
        .code(1)
        .stderr(predicates::str::contains("aerie::validate::no_part"))
        .stderr(predicates::str::contains("the problem has 1 part; part 5"));
}
