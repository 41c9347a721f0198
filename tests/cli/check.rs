//! `aerie check` and `aerie fmt` through the real binary.

use assert_cmd::Command;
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
        .stderr(contains("checked 1 file(s): 0 error(s), 0 warning(s)"));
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
        .stderr(contains("checked 2 file(s): 2 error(s)"));
}

#[test]
fn check_missing_file_exits_1() {
    aerie()
        .args(["check", "no/such/file.jshop"])
        .assert()
        .code(1)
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
    assert!(text.starts_with("(defdomain folding\n"), "{text}");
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
