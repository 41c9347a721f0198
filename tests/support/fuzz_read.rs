//! What the reader's fuzz target checks on one input (`fuzz/fuzz_targets/read.rs` includes this
//! file; `tests/syntax/limits.rs` runs it on every crash the fuzzer found, kept in
//! `tests/fixtures/fuzz/`): parsing, checking, rendering the diagnostics, printing and
//! formatting never panic; the rendered diagnostics stay bounded whatever the input; a tree
//! prints (and formats) to a text that reads back to the same structure, and formatting twice
//! changes nothing.
//!
//! An input whose first byte is 0xFF is a pattern: `0xFF HEAD 0xFF BODY 0xFF TAIL` stands for
//! HEAD, BODY repeated to about 300 KB, then TAIL (without the other two 0xFF bytes, the whole
//! rest is repeated), so that long lines (spans past column 65,535) and big files are tried
//! without waiting for the fuzzer to grow an input that long.

use aerie::syntax::{self, Source, ast::File, check, print};

/// The most a rendering may take: 20 diagnostics drawn, each a few windows of 100 columns.
const MAX_RENDERED: usize = 200_000;

/// The text an input stands for.
pub fn text_of(data: &[u8]) -> String {
    let Some((0xFF, rest)) = data.split_first() else {
        return String::from_utf8_lossy(data).into_owned();
    };
    let parts: Vec<&[u8]> = rest.splitn(3, |&b| b == 0xFF).collect();
    let (head, body, tail) = match parts[..] {
        [head, body, tail] => (head, body, tail),
        _ => (&[][..], rest, &[][..]),
    };
    if body.is_empty() {
        return String::from_utf8_lossy(data).into_owned();
    }
    let mut bytes = head.to_vec();
    bytes.extend(body.repeat(300_000 / body.len() + 1));
    bytes.extend_from_slice(tail);
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Runs the reader on `data` and panics on anything wrong.
pub fn check(data: &[u8]) {
    let src = Source::new("fuzz", text_of(data));
    let parsed = syntax::parse(&src);
    let shown = syntax::render(&src, &parsed.diagnostics, false);
    assert!(
        shown.len() < MAX_RENDERED,
        "{} bytes of diagnostics",
        shown.len()
    );
    assert_eq!(parsed.file.is_some(), !parsed.has_errors());
    let Some(tree) = parsed.file else { return };
    let found = match &tree {
        File::Domain(d) => check::check_domain(d, check::DomainContext::default()),
        File::Problem(p) => check::check_problem(p, None),
    };
    let shown = syntax::render(&src, &found, false);
    assert!(
        shown.len() < MAX_RENDERED,
        "{} bytes of diagnostics",
        shown.len()
    );
    let printed = print::file(&tree);
    let again = syntax::parse(&Source::new("printed", printed.as_str()));
    let again = again.file.expect("the printed tree reads back");
    assert_eq!(
        print::file(&again),
        printed,
        "the printed tree reads back differently"
    );
    let formatted = print::formatted(&tree, &src.text);
    let reread = syntax::parse(&Source::new("formatted", formatted.as_str()));
    let reread = reread.file.expect("the formatted text reads back");
    assert_eq!(
        print::file(&reread),
        printed,
        "the formatted text reads differently"
    );
    assert_eq!(
        print::formatted(&reread, &formatted),
        formatted,
        "formatting twice differs"
    );
}
