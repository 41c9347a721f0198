//! Every JSHOP2 example under `../shared/conformance/jshop2/` and every benchmark domain and
//! problem under `../shared/benchmarks/ipc2002/` reads without a diagnostic.

use aerie::syntax::{self, Source, ast::File};
use std::path::{Path, PathBuf};

/// The files of the shared corpus folder `dir` (relative to the crate root), or `None` (with a
/// message) when the folder is absent.
fn corpus(dir: &str) -> Option<Vec<PathBuf>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    if !root.is_dir() {
        eprintln!("skipped: {} is absent", root.display());
        return None;
    }
    let mut files = Vec::new();
    let mut stack = vec![root];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if path.is_dir() {
                if name != "expected" {
                    stack.push(path);
                }
            } else if !name.contains('.') || name.ends_with(".jshop") {
                files.push(path);
            }
        }
    }
    files.sort();
    Some(files)
}

fn read_all(dir: &str) -> Option<(usize, usize)> {
    let files = corpus(dir)?;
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
    if let Some((d, p)) = read_all("../shared/conformance/jshop2") {
        assert_eq!((d, p), (11, 12));
    }
}

#[test]
fn benchmark_files_read_cleanly() {
    if let Some((d, p)) = read_all("../shared/benchmarks/ipc2002") {
        assert_eq!((d, p), (7, 289));
    }
}
