//! Every file under `tests/fixtures/valid` and `tests/fixtures/invalid` is a test case: valid
//! ones must read without error (snapshot: a summary and the canonical form), invalid ones must
//! give diagnostics (snapshot: the rendered diagnostics). A fixture whose first line is
//! `; domain: PATH` is checked against that domain, as `aerie check DOMAIN FILE` would.

use aerie::syntax::{ast::*, files, print};
use libtest_mimic::Trial;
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

/// One test per fixture: `syntax::valid::NAME` reads without error (snapshot: a summary and
/// the canonical form), `syntax::invalid::NAME` gives diagnostics (snapshot: them, rendered).
/// The snapshots are `tests/snapshots/syntax_fixtures__{valid,invalid}__NAME.snap`.
pub fn trials() -> Vec<Trial> {
    let valid = crate::support::corpus::own("tests/fixtures/valid");
    let invalid = crate::support::corpus::own("tests/fixtures/invalid");
    assert!(
        valid.len() >= 6 && invalid.len() >= 40,
        "the fixture folders"
    );
    let trial = |kind: &'static str, path: PathBuf| {
        Trial::test(format!("syntax::{kind}::{}", stem(&path)), move || {
            fixture(kind, &path);
            Ok(())
        })
    };
    let mut trials: Vec<Trial> = valid.into_iter().map(|p| trial("valid", p)).collect();
    trials.extend(invalid.into_iter().map(|p| trial("invalid", p)));
    trials
}

fn fixture(kind: &str, path: &Path) {
    let c = check(path);
    let shown = if kind == "valid" {
        assert_eq!(c.errors(), 0, "{}", c.render(false));
        let tree = c.file.as_ref().expect("no error, so a tree");
        format!(
            "{}\n\n{}\n{}",
            summary(tree),
            print::file(tree),
            c.render(false)
        )
    } else {
        assert!(
            !c.diagnostics.is_empty(),
            "{} gives no diagnostic",
            path.display()
        );
        c.render(false)
    };
    insta::with_settings!({snapshot_path => "../snapshots", prepend_module_to_snapshot => false}, {
        insta::assert_snapshot!(format!("syntax_fixtures__{kind}__{}", stem(path)), shown);
    });
}
