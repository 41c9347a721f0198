//! `aerie validate` reads back every plan file `aerie plan` writes: each format (text, jshop2,
//! json, timed) with several plans (`--plans N`, `--plans all`, `--optimal`), `--tree`,
//! `--stats`, `--mtp`, plans of `aerie mtp`'s files and of a problem of several parts, each
//! file made by the real `aerie plan`; and a text plan corrupted by hand is refused where it
//! was corrupted: at reading for its structure, at the step for a step.

use super::run::{aerie, fails, root, says, write};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// `(m ?x)` has three methods (one, two and one step): several plans per task, of different
/// costs (`!a` costs 1, `!b` 2).
const DOMAIN: &str = "(defdomain d (
  (:operator (!a ?x) () () ((did ?x)) 1)
  (:operator (!b ?x) () () ((did ?x)) 2)
  (:method (m ?x) one () ((!a ?x)))
  (:method (m ?x) two () ((!b ?x) (!a ?x)))
  (:method (m ?x) three () ((!b ?x)))))";

/// Nine plans.
const PROBLEM: &str = "(defproblem p d () ((m x) (m y)))";

/// Two parts: three plans, then nine.
const PARTS: &str = "(defproblem p d () ((m x)) () ((m y) (m z)))";

/// `aerie ARGS`' standard output; it must succeed.
#[track_caller]
fn stdout(args: &[&dyn AsRef<std::ffi::OsStr>]) -> String {
    let out = aerie(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    String::from_utf8(out.stdout).unwrap()
}

/// What `aerie plan DOMAIN PROBLEM --format json OPTS` found: per plan its part (1-based),
/// its number of steps and its cost.
fn plans_of(domain: &Path, problem: &Path, opts: &[&str]) -> Vec<(u64, u64, f64)> {
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> =
        vec![&"plan", &domain, &problem, &"--format", &"json"];
    args.extend(opts.iter().map(|o| o as &dyn AsRef<std::ffi::OsStr>));
    let v: Value = serde_json::from_str(&stdout(&args)).unwrap();
    v["plans"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let steps = p["steps"].as_array().unwrap().len() as u64;
            (
                p["part"].as_u64().unwrap(),
                steps,
                p["cost"].as_f64().unwrap(),
            )
        })
        .collect()
}

/// `aerie plan DOMAIN PROBLEM --format FORMAT OPTS > FILE`, then `aerie validate DOMAIN
/// PROBLEM FILE CHECK --format json`: every plan printed is valid, with its steps and cost
/// (`expected`, from the JSON of the same plans). Returns the plan file's text.
#[track_caller]
fn round_trip(
    dir: &Path,
    [domain, problem]: [&Path; 2],
    format: &str,
    opts: &[&str],
    check: &[&str],
    expected: &[(u64, u64, f64)],
) -> String {
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> =
        vec![&"plan", &domain, &problem, &"--format", &format];
    args.extend(opts.iter().map(|o| o as &dyn AsRef<std::ffi::OsStr>));
    let text = stdout(&args);
    let file = write(dir, "plan.out", &text);
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> =
        vec![&"validate", &domain, &problem, &file, &"--format", &"json"];
    args.extend(check.iter().map(|o| o as &dyn AsRef<std::ffi::OsStr>));
    let out = aerie(&args);
    let said = String::from_utf8_lossy(&out.stdout).into_owned();
    let what = format!("--format {format} {opts:?}, validate {check:?}:\n{text}\n{said}");
    assert_eq!(out.status.code(), Some(0), "{what}");
    let v: Value = serde_json::from_str(&said).unwrap();
    let verdicts = v["plans"].as_array().unwrap();
    assert_eq!(verdicts.len(), expected.len(), "{what}");
    // a timed file has only the timed steps, each plan after a `; plan N` line
    let timed: Vec<u64> = text
        .split("; plan ")
        .map(|plan| plan.lines().filter(|l| l.contains(": (")).count() as u64)
        .filter(|&n| n > 0)
        .collect();
    // each verdict names the part it was checked against, when the problem has several (the
    // problems here have a plan in each part)
    let several = expected.iter().any(|e| e.0 > 1);
    for (i, (v, &(part, steps, cost))) in verdicts.iter().zip(expected).enumerate() {
        let steps = if format == "timed" { timed[i] } else { steps };
        assert_eq!(v["plan"], i + 1, "{what}");
        assert_eq!(
            v["part"],
            if several { part.into() } else { Value::Null },
            "{what}"
        );
        assert_eq!(v["verdict"], "valid", "{what}");
        assert_eq!(v["steps"], steps, "{what}");
        assert_eq!(v["cost"], cost, "{what}");
    }
    text
}

/// The test's domain and `problem` in `dir`.
fn files(dir: &Path, problem: &str) -> [PathBuf; 2] {
    [
        write(dir, "d.jshop", DOMAIN),
        write(dir, "p.jshop", problem),
    ]
}

#[test]
fn every_format_and_option_of_aerie_plan_reads_back_valid() {
    let dir = tempfile::tempdir().unwrap();
    let [d, p] = files(dir.path(), PROBLEM);
    let options: [&[&str]; 8] = [
        &[],
        &["--plans", "2"],
        &["--plans", "all"],
        &["--tree"],
        &["--plans", "all", "--tree"],
        &["--stats"],
        &["--optimal"],
        &["--plans", "3", "--tree", "--stats"],
    ];
    for opts in options {
        let expected = plans_of(&d, &p, opts);
        for format in ["text", "jshop2", "json"] {
            round_trip(dir.path(), [&d, &p], format, opts, &[], &expected);
            round_trip(dir.path(), [&d, &p], format, opts, &["--replay"], &expected);
        }
    }
    // the nine plans, each checked: the text names them `plan N:` as they are found
    assert_eq!(plans_of(&d, &p, &["--plans", "all"]).len(), 9);
}

#[test]
fn text_and_json_plans_of_a_problem_of_several_parts_are_checked_against_their_parts() {
    let dir = tempfile::tempdir().unwrap();
    let [d, p] = files(dir.path(), PARTS);
    for opts in [&["--plans", "all"][..], &["--plans", "2", "--tree"]] {
        let expected = plans_of(&d, &p, opts);
        assert!(expected.iter().any(|e| e.0 == 2), "{expected:?}");
        for format in ["text", "json"] {
            let text = round_trip(dir.path(), [&d, &p], format, opts, &[], &expected);
            if format == "text" {
                assert!(
                    text.starts_with("plan 1 (part 1): cost 1.0, 1 step\n"),
                    "{text}"
                );
                assert!(text.contains(" (part 2): cost 2.0, 2 steps\n"), "{text}");
                // validate's text names each plan's part as `aerie plan` does
                let file = write(dir.path(), "plan.out", &text);
                let said = stdout(&[&"validate", &d, &p, &file, &"--no-tree"]);
                let first = format!("plan {} (part 2): valid: ", expected.len());
                assert!(
                    said.starts_with("plan 1 (part 1): valid: 1 step, cost 1.0\n"),
                    "{said}"
                );
                assert!(said.contains(&first), "{said}");
            }
        }
    }
    // timed heads each plan with its part too (`; plan N (part P)`, a comment)
    let opts = ["--mtp", "--plans", "all"];
    let expected = plans_of(&d, &p, &opts);
    let timed = round_trip(dir.path(), [&d, &p], "timed", &opts, &["--mtp"], &expected);
    let first = expected.iter().position(|e| e.0 == 2).unwrap() + 1;
    assert!(
        timed.contains(&format!("; plan {first} (part 2)\n")),
        "{timed}"
    );
}

#[test]
fn jshop2_plans_of_a_problem_of_several_parts_are_checked_against_each_part() {
    let dir = tempfile::tempdir().unwrap();
    let [d, p] = files(dir.path(), PARTS);
    // jshop2 names no part (nor does JSHOP2): each plan is checked against each part, and its
    // verdict names the part it solves
    let expected = plans_of(&d, &p, &["--plans", "all"]);
    let jshop2 = round_trip(
        dir.path(),
        [&d, &p],
        "jshop2",
        &["--plans", "all"],
        &[],
        &expected,
    );
    let file = write(dir.path(), "parts.txt", &jshop2);
    let out = aerie(&[&"validate", &d, &p, &file, &"--no-tree"]);
    assert_eq!(out.status.code(), Some(0));
    let said = String::from_utf8(out.stdout).unwrap();
    let last = expected.len();
    assert!(said.starts_with("plan 1 (part 1): valid: "), "{said}");
    assert!(
        said.contains(&format!("\nplan {last} (part 2): valid: ")),
        "{said}"
    );
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains(
            "parts.txt: each plan that does not say which part of the problem it solves was checked against its 2 parts (--part N checks them against one)"
        ),
        "{err}"
    );
    // with --part, against that part only: the plans of part 1 are not plans of part 2
    let out = aerie(&[&"validate", &d, &p, &file, &"--part", &"2", &"--no-tree"]);
    assert_eq!(out.status.code(), Some(3));
    let said = String::from_utf8(out.stdout).unwrap();
    let part1 = expected.iter().filter(|e| e.0 == 1).count();
    assert_eq!(said.matches(" (part 2): INVALID ").count(), part1, "{said}");
    assert_eq!(
        said.matches(" (part 2): valid: ").count(),
        last - part1,
        "{said}"
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // a plan of no part: a verdict for each part, each saying why
    let file = write(dir.path(), "none.txt", "(!a w)\n");
    let out = aerie(&[&"validate", &d, &p, &file, &"--format", &"json"]);
    assert_eq!(out.status.code(), Some(3));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let verdicts: Vec<(u64, u64, &str)> = v["plans"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| {
            let (plan, part) = (v["plan"].as_u64().unwrap(), v["part"].as_u64().unwrap());
            (plan, part, v["verdict"].as_str().unwrap())
        })
        .collect();
    assert_eq!(verdicts, [(1, 1, "invalid"), (1, 2, "invalid")], "{v}");
}

#[test]
fn timed_plans_of_mtp_and_of_aerie_mtp_files_read_back_valid() {
    let dir = tempfile::tempdir().unwrap();
    let d = root("domains/delivery.jshop");
    let p = root("problems/delivery.jshop");
    let options: [&[&str]; 3] = [&["--mtp"], &["--mtp", "--tree"], &["--mtp", "--stats"]];
    for opts in options {
        let expected = plans_of(&d, &p, opts);
        for format in ["text", "jshop2", "json", "timed"] {
            // recognised as a plan of --mtp, and with --mtp
            round_trip(dir.path(), [&d, &p], format, opts, &[], &expected);
            round_trip(dir.path(), [&d, &p], format, opts, &["--mtp"], &expected);
        }
    }
    // the files of `aerie mtp`, planned as a plain JSHOP2 domain: checked against them, and
    // against the clean domain with --mtp
    let dm = dir.path().join("d-mtp.jshop");
    let pm = dir.path().join("p-mtp.jshop");
    stdout(&[
        &"mtp",
        &d,
        &"-o",
        &dm,
        &"--problem",
        &p,
        &"--problem-output",
        &pm,
    ]);
    let expected = plans_of(&dm, &pm, &[]);
    assert_eq!(expected, plans_of(&d, &p, &["--mtp"]));
    for format in ["text", "jshop2", "json", "timed"] {
        round_trip(dir.path(), [&dm, &pm], format, &["--tree"], &[], &expected);
        let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![&"plan", &dm, &pm];
        args.extend([&"--format" as &dyn AsRef<std::ffi::OsStr>, &format]);
        let file = write(dir.path(), "of-mtp.out", stdout(&args));
        let out = aerie(&[&"validate", &"--mtp", &d, &p, &file]);
        assert_eq!(out.status.code(), Some(0), "{format}: {out:?}");
    }
    // a timed domain (SHOP2's convention), several plans
    let d = root("domains/airlift.jshop");
    let p = root("problems/airlift.jshop");
    let expected = plans_of(&d, &p, &["--plans", "2"]);
    for format in ["text", "jshop2", "json", "timed"] {
        round_trip(
            dir.path(),
            [&d, &p],
            format,
            &["--plans", "2", "--tree"],
            &[],
            &expected,
        );
    }
}

/// `aerie validate` of the delivery plan in text as `aerie plan` prints it, edited by `edit`.
fn corrupted(dir: &Path, edit: impl Fn(&str) -> String) -> std::process::Output {
    let d = root("domains/delivery.jshop");
    let p = root("problems/delivery.jshop");
    let text = stdout(&[&"plan", &d, &p, &"--tree"]);
    assert!(
        text.starts_with("plan 1 of 1: cost 44.0, 12 steps\n"),
        "{text}"
    );
    let bad = edit(&text);
    assert_ne!(bad, text);
    let file = write(dir, "plan.txt", &bad);
    aerie(&[&"validate", &d, &p, &file])
}

#[test]
fn a_text_plan_corrupted_by_hand_is_refused_where_it_was_corrupted() {
    let dir = tempfile::tempdir().unwrap();
    // a step changed: read, then refused at that step, with its line
    let out = corrupted(dir.path(), |t| {
        t.replace("3. (!unload p1 t1 b)", "3. (!unload p1 t1 c)")
    });
    assert_eq!(out.status.code(), Some(3));
    let said = String::from_utf8(out.stdout).unwrap();
    assert!(
        said.starts_with("plan 1: INVALID at step 3 (")
            && said.contains("plan.txt:4): (!unload p1 t1 c)"),
        "{said}"
    );
    // the last step left out: the header says 12, the plan lists 11
    let out = corrupted(dir.path(), |t| t.replace("    12. (!unload p4 t2 a)\n", ""));
    let said = fails(&out, 1, &["aerie::validate::not_text"]);
    says(
        &said,
        &[
            "plan.txt: line 1: the plan says it has 12 steps, and lists 11",
            "plan.txt:1:1",
        ],
    );
    // a step left out, or steps out of order: numbered 8 where 7 comes
    let out = corrupted(dir.path(), |t| {
        t.replace(
            "     7. (!load p3 t1 b)\n     8. (!drive t1 b c)\n",
            "     8. (!drive t1 b c)\n     7. (!load p3 t1 b)\n",
        )
    });
    let said = fails(&out, 1, &["aerie::validate::not_text"]);
    says(&said, &["plan.txt: line 8: step 8 where step 7 comes next"]);
    let out = corrupted(dir.path(), |t| t.replace("     7. (!load p3 t1 b)\n", ""));
    let said = fails(&out, 1, &["aerie::validate::not_text"]);
    says(
        &said,
        &[
            "plan.txt: line 8: step 8 where step 7 comes next",
            "plan.txt:8:1",
        ],
    );
    // a line the format does not have, and a tree line that is not indented
    let out = corrupted(dir.path(), |t| {
        t.replace("     5. (!drive t2 c d)", "     5. drive t2 c d")
    });
    let said = fails(&out, 1, &["aerie::validate::not_text"]);
    says(
        &said,
        &[
            "plan.txt: line 6: expected a numbered step `N. (!op args)`",
            "6 │      5. drive t2 c d",
        ],
    );
    let out = corrupted(dir.path(), |t| {
        t.replace("  (deliver p2 t2 d)", "(deliver p2 t2 d)")
    });
    let said = fails(&out, 1, &["aerie::validate::not_text"]);
    says(&said, &["plan.txt: line 19: expected a numbered step"]);
    // a header edited: its cost is claimed, and checked
    let out = corrupted(dir.path(), |t| t.replace("cost 44.0", "cost 43.0"));
    assert_eq!(out.status.code(), Some(3));
    let said = String::from_utf8(out.stdout).unwrap();
    assert!(
        said.contains("plan.txt:1): plan 1 of 1: cost 43.0, "),
        "{said}"
    );
    assert!(
        said.contains("\n  the plan claims cost 43.0, its steps cost 44.0\n"),
        "{said}"
    );
    // a header no format has: not read as any of them
    let out = corrupted(dir.path(), |t| {
        t.replace("plan 1 of 1: cost", "plan 1 of 1 cost")
    });
    let said = fails(&out, 1, &["aerie::validate::unknown_format"]);
    says(
        &said,
        &[
            "plan.txt: line 1 starts none of the plan files read: text, jshop2, json or timed",
            "plan.txt:1:1",
            "`plan 1: cost C, K steps` (`aerie plan`'s text)",
        ],
    );
}

#[test]
fn a_jshop2_plan_file_with_a_line_it_cannot_have_is_refused_at_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = root("domains/delivery.jshop");
    let p = root("problems/delivery.jshop");
    let text = stdout(&[&"plan", &d, &p, &"--format", &"jshop2"]);
    let file = write(
        dir.path(),
        "plan.txt",
        text.replace("(!drive t1 a b)", "drive t1 a b"),
    );
    let said = fails(
        &aerie(&[&"validate", &d, &p, &file]),
        1,
        &["aerie::validate::not_jshop2"],
    );
    says(
        &said,
        &[
            "plan.txt: line 4: expected a step `(!op args)`, `Plan cost: C` or the dashes",
            "plan.txt:4:1",
        ],
    );
}
