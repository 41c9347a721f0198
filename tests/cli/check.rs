//! `aerie check` and `aerie fmt` through the real binary.

use assert_cmd::Command;
use predicates::prelude::*;
use predicates::str::contains;

fn aerie() -> Command {
    Command::cargo_bin("aerie").unwrap()
}

fn fixture(name: &str) -> String {
    format!("{}/tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn check_clean_files_exits_0() {
    aerie()
        .args(["check", &fixture("valid/all_constructs.jshop")])
        .assert()
        .success()
        .stderr(contains("checked 1 file: 0 errors, 0 warnings"));
}

#[test]
fn check_with_warnings_only_exits_0() {
    let problem = fixture("invalid/listing4_misspelling.jshop");
    aerie()
        .args(["check", &fixture("valid/uav_domain.jshop"), &problem])
        .assert()
        .success()
        .stderr(contains(
            "the domain never mentions the predicate `quadrotror`",
        ))
        .stderr(contains("did you mean `quadrotor`?"))
        .stderr(contains("listing4_misspelling.jshop:4:22"));
}

#[test]
fn check_with_errors_exits_1() {
    aerie()
        .args([
            "check",
            &fixture("invalid/unclosed_domain.jshop"),
            &fixture("invalid/ordered.jshop"),
        ])
        .assert()
        .code(1)
        .stderr(contains("aerie::syntax::unclosed_list"))
        .stderr(contains("unclosed_domain.jshop:2:3"))
        .stderr(contains("aerie::syntax::unknown_keyword"))
        .stderr(contains("checked 2 files: 2 errors"));
}

#[test]
fn check_missing_file_exits_1() {
    aerie()
        .args(["check", "no/such/file.jshop"])
        .assert()
        .code(1)
        .stderr(contains("aerie::syntax::unreadable_file"))
        .stderr(contains("cannot read `no/such/file.jshop`"));
}

#[test]
fn check_needs_a_file() {
    aerie().arg("check").assert().code(2);
}

#[test]
fn fmt_prints_the_canonical_form() {
    let out = aerie()
        .args(["fmt", &fixture("valid/case_folding.jshop")])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    assert!(
        text.starts_with("; Names fold to lower case; user functions and comparators keep theirs; Member is the builtin.\n(defdomain folding\n"),
        "{text}"
    );
    assert!(text.contains("(call MyFunc ?x)"), "{text}");
    assert!(
        text.contains("(:sort-by ?c MyComparator ((cost ?c)))"),
        "{text}"
    );
}

#[test]
fn fmt_of_a_broken_file_exits_1() {
    aerie()
        .args(["fmt", &fixture("invalid/bare_task_atom.jshop")])
        .assert()
        .code(1)
        .stdout("")
        .stderr(contains("aerie::syntax::bare_task_atom"));
}

/// A kitchen domain whose `!pick` reads `robot_at` (for `robot-at`), and its problem.
fn kitchen(dir: &std::path::Path) -> (String, String) {
    let domain = dir.join("kitchen.jshop");
    let problem = dir.join("bread.jshop");
    std::fs::write(
        &domain,
        "(defdomain kitchen
  ((:operator (!move ?from ?to) ((robot-at ?from)) ((robot-at ?from)) ((robot-at ?to)))
   (:operator (!pick ?x ?l)
     ((robot_at ?l) (at ?x ?l))
     ((at ?x ?l))
     ((holding ?x)))
   (:method (fetch ?x ?from ?to)
     ((at ?x ?from) (priority ?x ?n))
     ((!move ?to ?from) (!pick ?x ?from)))))
",
    )
    .unwrap();
    std::fs::write(
        &problem,
        "(defproblem bread kitchen ((robot-at counter) (at bread shelf)) ((fetch bread shelf)))\n",
    )
    .unwrap();
    let s = |p: std::path::PathBuf| p.to_string_lossy().into_owned();
    (s(domain), s(problem))
}

#[test]
fn check_finds_a_misspelt_predicate_with_or_without_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let (domain, problem) = kitchen(dir.path());
    aerie()
        .args(["check", &domain])
        .assert()
        .success()
        .stderr(contains("aerie::check::unreachable_predicate"))
        .stderr(contains("kitchen.jshop:4:8"))
        .stderr(contains("did you mean `robot-at`?"));
    // With the problem: the misspelling is a warning; `priority`, which only some problems
    // would give, a note. The problem's task has 2 arguments for a method of 3: the error shows
    // the method's head in the domain file (once drawn against the problem: OutOfBounds).
    aerie()
        .args(["check", &domain, &problem])
        .assert()
        .code(1)
        .stderr(contains("nothing makes `robot_at` true"))
        .stderr(contains("no initial state (of the 1 problem checked)"))
        .stderr(contains("did you mean `robot-at`? every precondition"))
        .stderr(contains("nothing makes `priority` true"))
        .stderr(contains("bread.jshop:1:66]"))
        .stderr(contains("kitchen.jshop:7:13]"))
        .stderr(contains("checked 2 files: 1 error, 1 warning, 1 note"))
        .stderr(predicates::str::contains("OutOfBounds").not());
}
