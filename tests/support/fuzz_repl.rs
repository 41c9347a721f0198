// The body of the `repl` fuzz target (`fuzz/fuzz_targets/repl.rs` includes this file), also
// run by `tests/repl/fuzz.rs` on every input kept in `tests/fixtures/fuzz_repl/`: any text read
// as a REPL script is split into entries, coloured (keeping the text) and evaluated by one
// session, never panicking or hanging. Entries that touch files (`:load`, `:reload`, `:save`,
// `:gantt`) are left out; searches run under small limits.

use aerie::repl::{Flow, Session, input};

/// Evaluates `data` as a script.
pub fn run(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let mut session = Session::new();
    for (_, entry) in input::split(&text).entries {
        // The line as drawn: the text, its control characters as their pictures (`␀`, `␛`)
        // and its invisible ones left out (`input::highlight`'s rules), between colours.
        let drawn: String = input::pictured(&entry)
            .chars()
            .filter(|&c| !aerie::input::invisible(c))
            .collect();
        assert_eq!(
            strip(&input::highlight(&entry)),
            drawn,
            "colouring changed the text"
        );
        let _ = input::open_lists(&entry);
        let t = entry.trim_start();
        let files = [":load", ":reload", ":save", ":gantt"];
        if files.iter().any(|c| t.starts_with(c)) {
            continue;
        }
        let limits = " --max-nodes 2000 --time-limit 0.5";
        let entry = if t.starts_with(":plan") {
            format!("{entry}{limits}")
        } else if t.starts_with(":timed") {
            let _ = session.eval(&format!(":plan{limits}"));
            entry
        } else {
            entry
        };
        if let Flow::Quit = session.eval(&entry) {
            break;
        }
    }
}

/// `s` without its ANSI colour sequences.
pub fn strip(s: &str) -> String {
    let mut out = String::new();
    let mut esc = false;
    for c in s.chars() {
        match (esc, c) {
            (false, '\x1b') => esc = true,
            (true, 'm') => esc = false,
            (true, _) => {}
            (false, c) => out.push(c),
        }
    }
    out
}
