//! Every file under `tests/fixtures/valid` and `tests/fixtures/invalid` is a test case: valid
//! ones must read without error (snapshot: a summary and the canonical form), invalid ones must
//! give diagnostics (snapshot: the rendered diagnostics). A fixture whose first line is
//! `; domain: PATH` is checked against that domain, as `aerie check DOMAIN FILE` would.

mod syntax_support;

use aerie::syntax::{ast::*, files, print};
use std::path::{Path, PathBuf};

/// The fixture checked (with its domain, if it names one), by its path relative to the crate
/// (the tests run there), so that snapshots do not depend on where the crate is.
fn check(path: &Path) -> files::Checked {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let path = path
        .strip_prefix(env!("CARGO_MANIFEST_DIR"))
        .unwrap_or(path);
    let mut paths: Vec<PathBuf> = Vec::new();
    if let Some(domain) = text
        .lines()
        .next()
        .and_then(|l| l.strip_prefix("; domain: "))
    {
        paths.push(normalize(&path.parent().unwrap().join(domain.trim())));
    }
    paths.push(path.to_path_buf());
    files::check_files(&paths).pop().unwrap()
}

/// `a/b/../c` as `a/c`.
fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            std::path::Component::ParentDir => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}

fn summary(f: &File) -> String {
    match f {
        File::Domain(d) => {
            let count = |k: fn(&Element) -> bool| d.elements.iter().filter(|e| k(e)).count();
            format!(
                "domain {}: {} operator(s), {} method(s), {} axiom(s)",
                d.name.name,
                count(|e| matches!(e, Element::Operator(_))),
                count(|e| matches!(e, Element::Method(_))),
                count(|e| matches!(e, Element::Axiom(_))),
            )
        }
        File::Problem(p) => format!(
            "problem {} for domain {}: {} state/task-list pair(s), {} fact(s)",
            p.name.name,
            p.domain.name,
            p.pairs.len(),
            p.pairs.iter().map(|q| q.state.len()).sum::<usize>()
        ),
    }
}

fn stem(path: &Path) -> String {
    path.file_stem().unwrap().to_string_lossy().into_owned()
}

#[test]
fn valid_fixtures() {
    let fixtures = syntax_support::own("tests/fixtures/valid");
    assert!(fixtures.len() >= 6);
    for path in &fixtures {
        let c = check(path);
        assert_eq!(c.errors(), 0, "{}", c.render(false));
        let tree = c.file.as_ref().expect("no error, so a tree");
        let shown = format!(
            "{}\n\n{}\n{}",
            summary(tree),
            print::file(tree),
            c.render(false)
        );
        insta::assert_snapshot!(format!("valid__{}", stem(path)), shown);
    }
}

#[test]
fn invalid_fixtures() {
    let fixtures = syntax_support::own("tests/fixtures/invalid");
    assert!(fixtures.len() >= 40);
    for path in &fixtures {
        let c = check(path);
        assert!(
            !c.diagnostics.is_empty(),
            "{} gives no diagnostic",
            path.display()
        );
        insta::assert_snapshot!(format!("invalid__{}", stem(path)), c.render(false));
    }
}
