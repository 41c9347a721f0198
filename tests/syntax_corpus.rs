//! Every JSHOP2 example under `../shared/conformance/jshop2/` and every benchmark domain and
//! problem under `../shared/benchmarks/ipc2002/` reads without a diagnostic.

use aerie::syntax::{self, Source, ast::File};
mod syntax_support;
use std::path::PathBuf;

fn read_all(files: Option<Vec<PathBuf>>) -> Option<(usize, usize)> {
    let files = files?;
    let (mut domains, mut problems) = (0, 0);
    for path in &files {
        let src = Source::read(path).unwrap();
        let parsed = syntax::parse(&src);
        assert!(
            parsed.diagnostics.is_empty(),
            "{}",
            syntax::render(&src, &parsed.diagnostics, false)
        );
        match parsed.file.expect("no error, so a tree") {
            File::Domain(_) => domains += 1,
            File::Problem(_) => problems += 1,
        }
    }
    Some((domains, problems))
}

#[test]
fn conformance_files_read_cleanly() {
    if let Some((d, p)) = read_all(syntax_support::conformance()) {
        assert_eq!((d, p), (11, 12));
    }
}

#[test]
fn benchmark_files_read_cleanly() {
    if let Some((d, p)) = read_all(syntax_support::benchmarks()) {
        assert_eq!((d, p), (7, 289));
    }
}

#[test]
fn own_files_read_cleanly() {
    for dir in ["domains", "problems", "tests/fixtures/valid"] {
        read_all(Some(syntax_support::own(dir)));
    }
}
