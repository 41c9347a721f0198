//! Feeds arbitrary bytes to the reader: parsing, checking, rendering the diagnostics and
//! re-reading the printed tree must never panic, and a printed tree must read back equal.
#![no_main]

use aerie::syntax::{self, Source, ast::File, check, print};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let src = Source::new("fuzz", String::from_utf8_lossy(data).into_owned());
    let parsed = syntax::parse(&src);
    let _ = syntax::render(&src, &parsed.diagnostics, false);
    let Some(tree) = parsed.file else { return };
    match &tree {
        File::Domain(d) => drop(check::check_domain(d, check::DomainContext::default())),
        File::Problem(p) => drop(check::check_problem(p, None)),
    }
    let again = syntax::parse(&Source::new("printed", print::file(&tree)));
    assert!(again.file.as_ref() == Some(&tree), "the printed tree reads back differently");
});
