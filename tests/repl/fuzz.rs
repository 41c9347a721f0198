//! Every input the `repl` fuzz target kept (a crash, a hang or an interesting case) in
//! `tests/fixtures/fuzz_repl/`, run again through the target's own body; colouring keeps the text.

use aerie::repl::input;
use std::path::Path;

use crate::support::fuzz_repl::strip;

#[test]
fn kept_repl_fuzz_inputs_stay_fixed() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fuzz_repl");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        crate::support::fuzz_repl::run(&std::fs::read(&path).unwrap());
        n += 1;
    }
    assert!(n > 0, "no inputs in {}", dir.display());
}

#[test]
fn highlight_keeps_the_text() {
    let s = "(:method (m ?x) ; c (\n ((have ?x)) ((!drop ?x)))";
    let h = input::highlight(s);
    assert_eq!(strip(&h), s);
    assert!(h.contains("\x1b[33m?x"));
}
