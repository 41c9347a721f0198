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

/// `aerie check` of each domain with all its problems: the codes of the warnings, counted, per
/// domain file. The checks must stay quiet on these correct files but for their real flaws.
fn checked_codes(groups: Vec<Vec<PathBuf>>) -> Vec<String> {
    let mut out = Vec::new();
    for paths in groups {
        let name = paths[0]
            .strip_prefix(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/"))
            .unwrap_or(&paths[0])
            .display()
            .to_string();
        let mut counts = std::collections::BTreeMap::new();
        for c in syntax::files::check_files(&paths) {
            assert_eq!(c.errors(), 0, "{}", c.render(false));
            for d in c
                .diagnostics
                .iter()
                .filter(|d| d.severity == syntax::Severity::Warning)
            {
                *counts.entry(d.code).or_insert(0) += 1;
            }
        }
        for (code, n) in counts {
            out.push(format!("{name}: {n} {code}"));
        }
    }
    out.sort();
    out
}

#[test]
fn checks_on_our_examples_report_nothing() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let pair = |name: &str| {
        vec![
            root.join(format!("domains/{name}.jshop")),
            root.join(format!("problems/{name}.jshop")),
        ]
    };
    // (their problems' names are Java identifiers, as JSHOP2 compiles them into classes)
    let none: [&str; 0] = [];
    assert_eq!(checked_codes(vec![pair("delivery"), pair("airlift")]), none);
}

#[test]
fn checks_on_the_jshop2_examples_report_only_their_flaws() {
    let Some(files) = crate::support::corpus::conformance() else {
        return;
    };
    // Each domain with the problems of its folder.
    let mut groups: Vec<Vec<PathBuf>> = Vec::new();
    for f in files {
        let dir = f.parent().unwrap().to_path_buf();
        match groups.iter_mut().find(|g| g[0].parent().unwrap() == dir) {
            Some(g) => g.push(f),
            None => groups.push(vec![f]),
        }
    }
    for g in &mut groups {
        // The domain first: its file is named after the folder (or is `forall`).
        g.sort_by_key(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().contains("problem"))
        });
    }
    // freecell deletes what its forall iterates (as JSHOP2 runs it, every other atom); freecell
    // and test call user functions `aerie plan` does not register; test's methods name a task
    // nothing defines.
    assert_eq!(
        checked_codes(groups),
        [
            "conformance/jshop2/freecell/freecell: 1 aerie::check::unregistered_function",
            "conformance/jshop2/freecell/freecell: 4 aerie::check::forall_deletes_iterated",
            "conformance/jshop2/test/test: 1 aerie::check::undefined_task",
            "conformance/jshop2/test/test: 2 aerie::check::unregistered_function",
        ]
    );
}

#[test]
fn checks_on_the_benchmarks_report_only_their_flaws() {
    let Some(files) = crate::support::corpus::benchmarks() else {
        return;
    };
    let mut groups: Vec<Vec<PathBuf>> = Vec::new();
    for f in files {
        let dir = f.parent().unwrap().to_path_buf();
        if !groups.iter().any(|g| g[0].parent().unwrap() == dir) {
            let mut g = vec![dir.join("domain.jshop")];
            g.extend(
                std::fs::read_dir(&dir)
                    .unwrap()
                    .map(|e| e.unwrap().path())
                    .filter(|p| {
                        p.extension().is_some_and(|e| e == "jshop") && !p.ends_with("domain.jshop")
                    }),
            );
            g[1..].sort();
            groups.push(g);
        }
    }
    // The depots and satellite domains delete what their forall iterates (satellite's
    // `!!retract-node-task` relies on it deleting all, see the corpus README).
    assert_eq!(
        checked_codes(groups),
        [
            "benchmarks/ipc2002/depots-simpletime-dropfix/domain.jshop: 2 aerie::check::forall_deletes_iterated",
            "benchmarks/ipc2002/depots-simpletime/domain.jshop: 2 aerie::check::forall_deletes_iterated",
            "benchmarks/ipc2002/depots/domain.jshop: 2 aerie::check::forall_deletes_iterated",
            "benchmarks/ipc2002/satellite-simpletime/domain.jshop: 2 aerie::check::forall_deletes_iterated",
        ]
    );
}
