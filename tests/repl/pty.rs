//! The REPL driven through a real pseudo-terminal (rexpect): rustyline reads the keys, the
//! terminal sends SIGINT on Ctrl-C during a search, the history file is written and read back.
//! Each test points XDG_DATA_HOME and HOME at its own temporary folder.

use rexpect::process::WaitStatus;
use rexpect::session::{PtySession, spawn_command};
use std::path::Path;
use std::process::Command;

const BASIC: &str = "../shared/conformance/jshop2/basic";

/// `cmd` started on a pseudo-terminal, as a person runs it: in the repository's root, with
/// `TERM=xterm` unless `cmd` sets its own, each expectation waiting at most `seconds` (the
/// REPL's tests, `aerie plan`'s in tests/cli/interrupt.rs and `aerie allocate`'s progress bar).
pub fn on_terminal(mut cmd: Command, seconds: u64) -> PtySession {
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    if !cmd.get_envs().any(|(name, _)| name == "TERM") {
        cmd.env("TERM", "xterm");
    }
    spawn_command(cmd, Some(seconds * 1000)).expect("spawn in a pty")
}

/// `aerie repl ARGS` in a pseudo-terminal, its data folder `data`, at its first prompt.
fn repl(data: &Path, args: &[&str]) -> PtySession {
    let mut p = on_terminal(command(data, args), 20);
    p.exp_string("aerie> ").expect("first prompt");
    p
}

fn command(data: &Path, args: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_aerie"));
    cmd.arg("repl")
        .args(args)
        .env("XDG_DATA_HOME", data)
        .env("HOME", data);
    cmd
}

/// Sends a line and waits for `want` in what follows.
fn says(p: &mut PtySession, line: &str, want: &str) {
    p.send_line(line).expect("send");
    if let Err(e) = p.exp_string(want) {
        panic!("after `{line}`, expected `{want}`: {e}");
    }
}

#[test]
fn basic_example_plan_query_edit_step_why() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(BASIC);
    if crate::support::shared::require(dir).is_none() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let (d, pr) = (format!("{BASIC}/basic"), format!("{BASIC}/problem"));
    let mut p = repl(tmp.path(), &[&d, &pr]);
    says(&mut p, ":plan", "(!pickup banjo)");
    says(&mut p, "?- (have ?x)", "?x = kiwi");
    // A method typed over three lines; the `(` in the comment does not keep the entry open
    // and the `((` on the second line is only a comment.
    p.send_line("(:method (give ?x) ; hand over (").unwrap();
    p.send_line("  ((have ?x)) ; ((").unwrap();
    says(&mut p, "  ((!drop ?x)))", "added the method (give ?x)");
    says(
        &mut p,
        "(defproblem handover basic ((have kiwi)) ((give kiwi)))",
        "problem handover",
    );
    says(
        &mut p,
        ":step",
        "1. (give kiwi) by method give branch Method1Branch0",
    );
    says(&mut p, ":step 1", "1. (!drop kiwi) by operator !drop");
    says(&mut p, ":step 1", "the decomposition is complete");
    says(&mut p, ":state", "0 atoms");
    says(
        &mut p,
        "(defproblem stuck basic () ((swap banjo kiwi)))",
        "problem stuck",
    );
    says(&mut p, ":plan", "no plan");
    says(
        &mut p,
        ":why",
        "branch Method0Branch0 (with ?x = banjo, ?y = kiwi): fails at (have ?x)",
    );
    p.send_control('d').unwrap();
    p.exp_eof().unwrap();
}

#[test]
fn ctrl_c_stops_a_long_search_and_cancels_input() {
    let tmp = tempfile::tempdir().unwrap();
    let mut p = repl(
        tmp.path(),
        &[
            "tests/repl/endless.jshop",
            "tests/repl/endless_problem.jshop",
        ],
    );
    p.send_line(":plan").unwrap();
    std::thread::sleep(std::time::Duration::from_millis(800));
    p.send_control('c').unwrap();
    p.exp_string("search stopped by Ctrl-C after").unwrap();
    p.exp_string("aerie> ").unwrap();
    // Ctrl-C at the prompt drops a half-typed entry, open list and all.
    p.send("(digit").unwrap();
    p.flush().unwrap();
    p.send_control('c').unwrap();
    p.exp_string("(cancelled").unwrap();
    says(&mut p, ":state digit", "10 atoms");
    p.send_control('d').unwrap();
    p.exp_eof().unwrap();
}

#[test]
fn history_is_recalled_in_a_new_session() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "tests/repl/endless.jshop",
        "tests/repl/endless_problem.jshop",
    ];
    let mut p = repl(tmp.path(), &args);
    says(&mut p, "?- (digit ?d) (call > ?d 7)", "?d = 9");
    p.send_control('d').unwrap();
    p.exp_eof().unwrap();
    assert!(tmp.path().join("aerie/history").exists());

    let mut p = repl(tmp.path(), &args);
    // Ctrl-P (previous entry, as the up arrow): the last entry of the previous session.
    p.send_control('p').unwrap();
    p.send_line("").unwrap();
    p.exp_string("?d = 8").unwrap();
    p.exp_string("2 answers").unwrap();
    p.send_control('d').unwrap();
    p.exp_eof().unwrap();
}

/// Control characters pasted into the input line, or typed after Ctrl-V (quoted insert, off),
/// reach the terminal only as control pictures: no bell, no backspace, no screen clear, no
/// terminal reset (ESC c) from what the user pasted or typed.
#[test]
fn control_characters_in_the_input_line_are_shown_not_sent() {
    let tmp = tempfile::tempdir().unwrap();
    let mut p = repl(tmp.path(), &[]);
    // A bracketed paste (rustyline asks the terminal for them), then Ctrl-V ESC c, then Enter.
    p.send("\x1b[200~(a\x07b\x08c\x1b[2J)\x1b[201~").unwrap();
    p.send("\x16\x1bc").unwrap();
    p.send_line("").unwrap();
    // Everything the REPL wrote from the first prompt on: the line as edited, its answer
    // (rexpect reads bytes as Latin-1). `:quit` only once the entry is answered: sent earlier,
    // under load it can reach rustyline while it still reads the entry's keys.
    let answer = "aerie::repl::no_domain";
    let mut shown = p.exp_string(answer).expect("the entry's answer");
    shown.push_str(answer);
    p.send_line(":quit").unwrap();
    shown.push_str(&p.exp_eof().unwrap());
    let latin1 = |s: &str| s.bytes().map(char::from).collect::<String>();
    for picture in ["\u{2407}", "\u{2408}"] {
        let reversed = latin1(&format!("\x1b[7m{picture}\x1b[27m"));
        assert!(shown.contains(&reversed), "{picture} not shown: {shown:?}");
    }
    for raw in ["\x07", "\x08", "\x1b[2J", "\x1bc"] {
        assert!(
            !shown.contains(raw),
            "{raw:?} went to the terminal: {shown:?}"
        );
    }
}

/// A history that cannot be read or written is a warning on standard error (from `aerie repl`,
/// not the library), said once; the session goes on.
#[test]
fn an_unusable_history_is_a_warning_and_the_session_goes_on() {
    // A folder where the history file should be: it does not read, and is not written.
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(tmp.path().join("aerie/history")).unwrap();
    let mut p = on_terminal(command(tmp.path(), &[]), 20);
    let before = p.exp_string("aerie> ").expect("first prompt");
    assert!(
        before.contains("warning: cannot read the history ") && before.contains("aerie/history: "),
        "{before:?}"
    );
    says(&mut p, ":state", "cannot write the history ");
    p.exp_string("(this session's entries are not kept)")
        .unwrap();
    // Up to the help's last line, then the prompt after it: a Ctrl-D sent before the REPL
    // reads again is discarded when it sets the terminal up for the next line.
    p.send_line(":help").unwrap();
    let after = p.exp_string("add atoms to the current state").unwrap();
    assert!(!after.contains("warning"), "said once: {after:?}");
    p.exp_string("aerie> ").unwrap();
    p.send_control('d').unwrap();
    p.exp_eof().unwrap();
    assert!(matches!(p.process().wait(), Ok(WaitStatus::Exited(_, 0))));

    // The data folder is a file: no folder for the history can be made.
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data");
    std::fs::write(&data, "").unwrap();
    let mut p = repl(&data, &[]);
    says(&mut p, ":state", "warning: cannot write the history ");
    p.send_control('d').unwrap();
    p.exp_eof().unwrap();
}

/// A terminal that fails under the session (here its output, /dev/full, takes nothing) ends
/// it with an error and its code, exit 1.
#[test]
fn a_failing_terminal_ends_the_session_with_an_error() {
    let tmp = tempfile::tempdir().unwrap();
    let repl = command(tmp.path(), &[]);
    // Standard input the pty (a terminal), standard output /dev/full; TERM=dumb: rustyline
    // writes the prompt to standard output.
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg("exec \"$0\" repl >/dev/full")
        .arg(repl.get_program())
        .env("XDG_DATA_HOME", tmp.path())
        .env("HOME", tmp.path())
        .env("TERM", "dumb");
    let mut p = on_terminal(cmd, 20);
    let said = p.exp_eof().unwrap();
    assert!(
        said.contains("the terminal failed: No space left on device")
            && said.contains("aerie::repl::terminal"),
        "{said:?}"
    );
    assert!(
        matches!(p.process().wait(), Ok(WaitStatus::Exited(_, 1))),
        "exit 1"
    );
}

/// Bidi controls and zero-width characters pasted into the input line never reach the
/// terminal (they would reorder or hide what the user sees): each is left out, the character
/// after it drawn in reverse video, and a note after the entry names them as the diagnostics
/// write them.
#[test]
fn bidi_and_zero_width_characters_in_the_input_line_are_named_not_sent() {
    let tmp = tempfile::tempdir().unwrap();
    let mut p = repl(tmp.path(), &[]);
    p.send("\x1b[200~(a\u{202e}b) ; c\u{200b}d\u{2066}\x1b[201~")
        .unwrap();
    p.flush().unwrap();
    let note = "(invisible: \\u{202e} at col 3, \\u{200b} at col 10, \\u{2066} at col 12)";
    let mut shown = p.exp_string(note).expect("the note after the entry");
    shown.push_str(note);
    p.send_line("").unwrap();
    let answer = "aerie::repl::no_domain";
    shown.push_str(&p.exp_string(answer).expect("the entry's answer"));
    p.send_line(":quit").unwrap();
    shown.push_str(&p.exp_eof().unwrap());
    // rexpect reads bytes as Latin-1.
    let latin1 = |s: &str| s.bytes().map(char::from).collect::<String>();
    for marked in ["b", "d"] {
        let reversed = latin1(&format!("\x1b[7m{marked}"));
        assert!(shown.contains(&reversed), "{marked} not marked: {shown:?}");
    }
    for raw in ["\u{202e}", "\u{200b}", "\u{2066}"] {
        assert!(
            !shown.contains(&latin1(raw)),
            "{raw:?} went to the terminal: {shown:?}"
        );
    }
}

#[test]
fn the_invisible_character_note_stays_while_only_the_cursor_moves() {
    // rustyline redraws a line whose cursor moved without its hint (the note), so the note
    // vanished on Left or Home although the line still held the characters.
    let tmp = tempfile::tempdir().unwrap();
    let mut p = repl(tmp.path(), &[]);
    p.send("\x1b[200~(a\u{202e}b)\x1b[201~").unwrap();
    p.flush().unwrap();
    p.exp_string("(invisible: \\u{202e} at col 3)")
        .expect("the note after the entry");
    for key in ["\x1b[D", "\x1b[D", "\x1b[H", "\x1b[C"] {
        p.send(key).unwrap();
    }
    p.flush().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(500));
    let mut moved = String::new();
    while let Some(c) = p.try_read() {
        moved.push(c);
    }
    assert!(
        !moved.contains("aerie> "),
        "the line was redrawn (without its note) for a cursor move: {moved:?}"
    );
    p.send_line("").unwrap();
    p.exp_string("aerie::repl::no_domain")
        .expect("the entry's answer");
    p.send_line(":quit").unwrap();
    p.exp_eof().unwrap();
}
