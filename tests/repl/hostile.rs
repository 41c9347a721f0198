//! What a script may hold that a terminal must not see raw or whole: control characters
//! (shown escaped, `\0`, `\u{1b}`) and megabyte lines (echoed and quoted in 200 bytes).

use assert_cmd::Command;

/// Runs `script` (bytes) with `aerie repl --batch`: its exit code and standard output.
fn run(script: &[u8]) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("script.repl");
    std::fs::write(&path, script).unwrap();
    let out = Command::cargo_bin("aerie")
        .unwrap()
        .arg("repl")
        .arg("--batch")
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.code(), String::from_utf8(out.stdout).unwrap())
}

#[test]
fn control_characters_typed_are_shown_escaped() {
    // A NUL was echoed and quoted raw (a terminal shows nothing or a space), an escape
    // sequence reached the terminal (`\u{1b}[2J` clears it).
    let script = "(defdomain d ((:operator (!go ?x) () () ((at ?x))))) ; \u{7}\n\
                  :frob\0x\n\
                  \u{1b}[2Jhello\n\
                  (have a\0b)\n\
                  (at\u{1b}[31m here)\n";
    let (code, out) = run(script.as_bytes());
    assert_eq!(code, Some(1));
    let raw: Vec<char> = out
        .chars()
        .filter(|&c| c.is_control() && c != '\n')
        .collect();
    assert!(raw.is_empty(), "{raw:?} in {out:?}");
    for shown in [
        r"aerie> (defdomain d ((:operator (!go ?x) () () ((at ?x))))) ; \u{7}",
        r"aerie> :frob\0x",
        "aerie::repl::unknown_command\n",
        r"× unknown command `:frob\0x`",
        "aerie::repl::not_an_entry\n",
        r"× `\u{1b}[2Jhello` is neither a command nor a form",
        r"aerie> (have a\0b)",
        // The NUL is the typed entry's 8th character (not of the text the REPL wraps it in).
        "this is not a text file",
        "input#4:1:8]",
        r"1 │ (have a\0b)",
        // The escape is drawn where the ESC is, the header counts the typed characters.
        r"the character '\u{1b}' (U+001B) is not allowed here",
        "input#5:1:4]",
        r"1 │ (at\u{1b}[31m here)",
    ] {
        assert!(out.contains(shown), "{shown:?} not in:\n{out}");
    }
}

#[test]
fn a_megabyte_line_is_echoed_and_quoted_in_200_bytes() {
    // Each echo and each error quoted the whole line: 1 MB in, several MB out.
    let big = "a".repeat(1_000_000);
    let atoms: Vec<String> = (0..150_000).map(|i| format!("x{i}")).collect();
    let ops: Vec<String> = (0..30)
        .map(|i| format!("(:operator (!o{i}) () () ())"))
        .collect();
    let script = format!(
        ":{big}\n{big}\n(defdomain d ((:operator (!go) () () ())))\n\
         (have {atoms} 1.)\n(have {atoms})\n:undo\n(defdomain e (\n{ops}))\n",
        atoms = atoms.join(" "),
        ops = ops.join("\n"),
    );
    let (code, out) = run(script.as_bytes());
    assert_eq!(code, Some(1));
    assert!(out.len() < 12_000, "{} bytes out", out.len());
    let a200 = "a".repeat(199);
    for shown in [
        format!("aerie> :{a200}… (999801 more bytes)\n"),
        // (the quoted excerpt wraps at 80 columns, as every error's message)
        "× unknown command\n  │ `:aaaa".to_string(),
        "a… (999801 more\n  │ bytes)`\n  help: `:help` lists the commands".to_string(),
        format!("aerie> a{a200}… (999800 more bytes)\n"),
        // The diagnostic shows a window around its span, with the file's column.
        "input#4:1:1088897]".to_string(),
        "… x149994 x149995 x149996 x149997 x149998 x149999 1.)".to_string(),
        "(1088696 more bytes)\nnote: the domain never mentions `have`\nadded (have x0 x1"
            .to_string(),
        "undone: added (have x0 x1".to_string(),
        // An entry of many lines: its first 20, then how many more.
        "...... (:operator (!o18) () () ())\n...... (11 more lines)\ndomain e: 30 operators"
            .to_string(),
    ] {
        assert!(
            out.contains(&shown),
            "{shown:?} not in:\n{}",
            &out[..out.len().min(6000)]
        );
    }
}
