//! Every JSHOP2 example under `../shared/conformance/jshop2/` and every benchmark domain and
//! problem under `../shared/benchmarks/ipc2002/` reads without a diagnostic; our own domains,
//! problems and valid fixtures read without an error.

use aerie::syntax::{self, Source, ast::File};
use std::path::PathBuf;

/// Reads every file, asserting there is no error; returns the number of domains and problems
/// and the diagnostics (warnings) found, or `None` when the corpus is absent.
fn read_all(files: Option<Vec<PathBuf>>) -> Option<(usize, usize, usize)> {
    let files = files?;
    let (mut domains, mut problems, mut warnings) = (0, 0, 0);
    for path in &files {
        let src = Source::read(path).unwrap();
        let parsed = syntax::parse(&src);
        let shown = syntax::render(&src, &parsed.diagnostics, false);
        assert!(!parsed.has_errors(), "{shown}");
        warnings += parsed.diagnostics.len();
        match parsed.file.expect("no error, so a tree") {
            File::Domain(_) => domains += 1,
            File::Problem(_) => problems += 1,
        }
    }
    Some((domains, problems, warnings))
}

#[test]
fn conformance_files_read_cleanly() {
    if let Some(counts) = read_all(crate::support::corpus::conformance()) {
        assert_eq!(counts, (11, 12, 0));
    }
}

#[test]
fn benchmark_files_read_cleanly() {
    if let Some(counts) = read_all(crate::support::corpus::benchmarks()) {
        assert_eq!(counts, (7, 289, 0));
    }
}

#[test]
fn own_files_read_cleanly() {
    for dir in ["domains", "problems", "tests/fixtures/valid"] {
        read_all(Some(crate::support::corpus::own(dir)));
    }
}
