//! Every failure of the REPL's own, in batch mode: each entry that a session refuses is drawn
//! with its code `aerie::repl::WHAT`, message and help, as `aerie` draws every error (the
//! script's exit code is 1); a script that cannot be read is an error on standard error naming
//! it, with the exit code of unreadable input (1), before any entry runs.

use super::batch::outputs;
use assert_cmd::Command;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// `aerie repl ARGS` from the crate root with `stdin` on standard input: (exit code, standard
/// output, standard error).
fn repl(args: &[&str], stdin: impl Into<Vec<u8>>) -> (Option<i32>, String, String) {
    let out = Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(ROOT)
        .arg("repl")
        .args(args)
        .write_stdin(stdin)
        .output()
        .unwrap();
    let text = |b: Vec<u8>| String::from_utf8(b).unwrap();
    (out.status.code(), text(out.stdout), text(out.stderr))
}

const TINY: &str = "(defdomain tiny ((:operator (!a ?x) () () ((done ?x)))))";

#[test]
fn each_refused_entry_has_its_code_message_and_help() {
    // (entry, its code, a part of its message, a part of its help); an entry with no code
    // prepares the next ones and must succeed.
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            ":plan",
            "aerie::repl::no_domain",
            "no domain is loaded",
            "(defdomain ...)",
        ),
        (
            ":load problems/delivery.jshop",
            "aerie::repl::problem_first",
            "problems/delivery.jshop is a problem, and no domain is loaded",
            "`aerie repl DOMAIN PROBLEM`",
        ),
        (
            ":frobnicate",
            "aerie::repl::unknown_command",
            "unknown command `:frobnicate`",
            "`:help`",
        ),
        (
            "hello",
            "aerie::repl::not_an_entry",
            "`hello` is neither a command nor a form",
            "with `(`",
        ),
        (
            ":load",
            "aerie::repl::missing_argument",
            "`:load` needs a file name",
            ":load FILE",
        ),
        (
            ":trace maybe",
            "aerie::repl::bad_argument",
            "`maybe` is not an argument of `:trace`",
            ":trace on|off",
        ),
        (
            ":undo",
            "aerie::repl::nothing_to_undo",
            "nothing to undo",
            "`:apply`",
        ),
        (TINY, "", "", ""),
        (
            ":step",
            "aerie::repl::no_problem",
            "no problem is loaded",
            "(defproblem ...)",
        ),
        (
            "(have a) ?x",
            "aerie::repl::variable_atom",
            "`?x`: an atom of the state cannot be a variable",
            "ground",
        ),
        (
            ":tree",
            "aerie::repl::no_plan_yet",
            "no plan yet",
            "`:plan` first",
        ),
        (
            ":reload",
            "aerie::repl::not_from_file",
            "typed, not loaded from a file",
            "`:save FILE`",
        ),
        ("(defproblem p tiny () ((!a one)))", "", "", ""),
        (
            ":plan --time-limit 1e30",
            "aerie::repl::bad_argument",
            "`1e30` is not an argument of `:plan --time-limit`",
            "from 0 to 1e9",
        ),
        (
            ":plan --max-nodes",
            "aerie::repl::missing_argument",
            "`:plan --max-nodes` needs a number of nodes",
            ":plan [N|all]",
        ),
        (":plan", "", "", ""),
        (
            ":tree 3",
            "aerie::repl::no_such_plan",
            "there is no plan 3: the last :plan found 1",
            "numbered from 1",
        ),
        (
            ":why",
            "aerie::repl::nothing_to_explain",
            "the last :plan found a plan: nothing to explain",
            "`:why` explains",
        ),
        (
            ":step stop",
            "aerie::repl::not_stepping",
            "not stepping",
            "`:step` starts",
        ),
        (
            ":step 7",
            "aerie::repl::no_such_reduction",
            "there is no reduction 7",
            "`:step` lists them",
        ),
        (
            ":apply (!b one)",
            "aerie::repl::unknown_operator",
            "the domain has no operator `!b`",
            "`:domain`",
        ),
        (":mtp", "", "", ""),
        (
            ":mtp",
            "aerie::repl::mtp_applied",
            "Multi-Timeline Preprocessing is applied already",
            "`:reload`",
        ),
    ];
    let script: Vec<&str> = cases.iter().map(|c| c.0).collect();
    let (code, out, err) = repl(&[], script.join("\n"));
    assert_eq!(code, Some(1), "{out}");
    assert!(err.is_empty(), "{err}");
    let outputs = outputs(&out);
    assert_eq!(outputs.len(), cases.len(), "{out}");
    for ((entry, what, message, help), (echoed, shown)) in cases.iter().zip(outputs) {
        assert_eq!(*entry, echoed, "{out}");
        if what.is_empty() {
            assert!(!shown.contains("aerie::"), "`{entry}` failed:\n{shown}");
            continue;
        }
        let (code, message_shown, help_shown) = drawn(shown);
        assert_eq!(code, *what, "`{entry}`:\n{shown}");
        assert!(message_shown.contains(message), "`{entry}`:\n{shown}");
        assert!(help_shown.contains(help), "`{entry}`:\n{shown}");
    }
}

/// An error as the session draws it, after whatever the entry printed first: (its code, its
/// message, its help), the lines miette wraps at 80 columns joined again.
fn drawn(shown: &str) -> (&str, String, String) {
    let from = shown.find("aerie::").expect("an error");
    let mut lines = shown[from..].lines();
    let code = lines.next().unwrap();
    let (mut message, mut help) = (String::new(), String::new());
    for line in lines {
        if let Some(m) = line.strip_prefix("  × ") {
            message.push_str(m);
        } else if let Some(m) = line.strip_prefix("  │ ") {
            message.push(' ');
            message.push_str(m);
        } else if let Some(h) = line.strip_prefix("  help: ") {
            help.push_str(h);
        } else if let Some(h) = line.strip_prefix("        ") {
            help.push(' ');
            help.push_str(h);
        }
    }
    (code, message, help)
}

#[test]
fn why_after_a_stopped_search_has_nothing_to_explain() {
    let script = format!("{TINY}\n(defproblem p tiny () ((!a one)))\n:plan --max-nodes 0\n:why\n");
    let (code, out, _) = repl(&[], script);
    assert_eq!(code, Some(1), "{out}");
    let (code, message, _) = drawn(outputs(&out).pop().unwrap().1);
    assert_eq!(code, "aerie::repl::nothing_to_explain", "{out}");
    assert_eq!(
        message, "a limit stopped the last search before it was exhausted: nothing to explain",
        "{out}"
    );
}

#[test]
fn an_unclosed_list_at_the_end_of_a_script_is_an_error_with_a_code() {
    let (code, out, _) = repl(&[], format!("{TINY}\n(:method (m)\n  () ((!a x))\n:plan\n"));
    assert_eq!(code, Some(1), "{out}");
    let last = outputs(&out).pop().unwrap();
    assert_eq!(last.0, "(:method (m)", "{out}");
    let (code, message, help) = drawn(last.1);
    assert_eq!(code, "aerie::repl::unclosed_list", "{out}");
    assert_eq!(
        message,
        "line 2: a list opened in this entry is never closed: lines 2-4 (the rest of the \
         script) were read as part of this entry, which was not run",
        "{out}"
    );
    assert!(help.starts_with("close the entry's lists"), "{out}");
}

/// A script that cannot be read: the exit code of unreadable input, nothing on standard
/// output (no entry ran), the error with its code on standard error.
fn unreadable(args: &[&str], stdin: impl Into<Vec<u8>>, code: &str, message: &str) {
    let (exit, out, err) = repl(args, stdin);
    assert_eq!(exit, Some(1), "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.starts_with(code), "{err}");
    assert!(err.contains(message), "{err}");
}

#[test]
fn a_script_file_that_cannot_be_read_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such.repl");
    let missing = missing.to_str().unwrap();
    unreadable(
        &["--batch", missing],
        "",
        "aerie::input::missing",
        &format!("{missing}: no such file"),
    );
    let folder = dir.path().to_str().unwrap();
    unreadable(
        &["--batch", folder],
        "",
        "aerie::input::not_a_file",
        "a folder, not a regular file",
    );
    let binary = dir.path().join("binary.repl");
    std::fs::write(&binary, b":plan\n\xff\xfe").unwrap();
    let binary = binary.to_str().unwrap();
    unreadable(
        &["--batch", binary],
        "",
        "aerie::input::not_text",
        "not UTF-8 text (byte 6)",
    );
    let big = dir.path().join("big.repl");
    std::fs::write(&big, ":domain\n".repeat(200)).unwrap();
    let big = big.to_str().unwrap();
    let args = ["--max-input-size", "1K", "repl", "--batch", big];
    let out = Command::cargo_bin("aerie")
        .unwrap()
        .args(args)
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(out.stdout.is_empty());
    assert!(err.starts_with("aerie::input::too_large"), "{err}");
}

#[test]
fn a_script_on_standard_input_that_cannot_be_read_is_an_error() {
    unreadable(
        &[],
        b":plan\n\xff".to_vec(),
        "aerie::input::not_text",
        "standard input: not UTF-8 text (byte 6)",
    );
    let (exit, out, err) = {
        let out = Command::cargo_bin("aerie")
            .unwrap()
            .args(["--max-input-size", "1K", "repl"])
            .write_stdin(":domain\n".repeat(200))
            .output()
            .unwrap();
        let text = |b: Vec<u8>| String::from_utf8(b).unwrap();
        (out.status.code(), text(out.stdout), text(out.stderr))
    };
    assert_eq!(exit, Some(1), "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.starts_with("aerie::repl::stdin_too_large"), "{err}");
    assert!(
        err.contains("standard input: over the input size limit of 1024 bytes"),
        "{err}"
    );
    // A folder as standard input: every read fails (EISDIR).
    let out = std::process::Command::new(assert_cmd::cargo::cargo_bin("aerie"))
        .arg("repl")
        .stdin(std::fs::File::open(Path::new(ROOT)).unwrap())
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.starts_with("aerie::input::io"), "{err}");
    assert!(err.contains("standard input: "), "{err}");
}
