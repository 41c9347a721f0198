//! Feeds arbitrary bytes to the reader: parsing, checking, rendering the diagnostics, printing
//! and formatting must never panic; the rendered diagnostics stay bounded whatever the input;
//! a tree prints (and formats) to a text that reads back to the same structure, and formatting
//! twice changes nothing.
//!
//! An input whose first byte is 0xFF stands for its rest repeated to about 300 KB, so that long
//! lines (spans past column 65,535) and big files are tried without waiting for the fuzzer to
//! grow an input that long (run with `-max_len=1048576` for long inputs of its own too).
#![no_main]

use aerie::syntax::{self, Source, ast::File, check, print};
use libfuzzer_sys::fuzz_target;

/// The most a rendering may take: 20 diagnostics shown, each a few windows of 100 columns.
const MAX_RENDERED: usize = 200_000;

fn text_of(data: &[u8]) -> String {
    match data.split_first() {
        Some((0xFF, rest)) if !rest.is_empty() => {
            let rest = String::from_utf8_lossy(rest);
            rest.repeat(300_000 / rest.len() + 1)
        }
        _ => String::from_utf8_lossy(data).into_owned(),
    }
}

fuzz_target!(|data: &[u8]| {
    let src = Source::new("fuzz", text_of(data));
    let parsed = syntax::parse(&src);
    let shown = syntax::render(&src, &parsed.diagnostics, false);
    assert!(shown.len() < MAX_RENDERED, "{} bytes of diagnostics", shown.len());
    assert_eq!(parsed.file.is_some(), !parsed.has_errors());
    let Some(tree) = parsed.file else { return };
    let found = match &tree {
        File::Domain(d) => check::check_domain(d, check::DomainContext::default()),
        File::Problem(p) => check::check_problem(p, None),
    };
    let shown = syntax::render(&src, &found, false);
    assert!(shown.len() < MAX_RENDERED, "{} bytes of diagnostics", shown.len());
    let printed = print::file(&tree);
    let again = syntax::parse(&Source::new("printed", printed.as_str()));
    let again = again.file.expect("the printed tree reads back");
    assert_eq!(print::file(&again), printed, "the printed tree reads back differently");
    let formatted = print::formatted(&tree, &src.text);
    let reread = syntax::parse(&Source::new("formatted", formatted.as_str()));
    let reread = reread.file.expect("the formatted text reads back");
    assert_eq!(print::file(&reread), printed, "the formatted text reads differently");
    assert_eq!(print::formatted(&reread, &formatted), formatted, "formatting twice differs");
});
