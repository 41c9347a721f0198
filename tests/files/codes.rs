//! Every diagnostic code in `src/` is triggered by a test: some file under `tests/` (a test,
//! a snapshot, a golden transcript) names it. A code is a string literal `"aerie::STAGE::WHAT"`
//! or a miette `code(aerie::STAGE::WHAT)` in `src/`.
//!
//! The test fails on a code no test names (a new code needs a test that triggers it: most are in
//! tests/cli/codes_{plan,scene}.rs, through the binary). `cargo test --release --test files --
//! codes` prints what is missing.

use libtest_mimic::{Failed, Trial};
use std::collections::BTreeSet;
use std::path::PathBuf;

pub fn trials() -> Vec<Trial> {
    vec![Trial::test(
        "codes::every_code_is_triggered_by_a_test",
        every_code,
    )]
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn is_code_char(c: char) -> bool {
    c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'
}

/// The codes `aerie::STAGE::WHAT` in `text`; with `defined`, only those written as a string
/// literal or in `code(...)`.
fn codes_in(text: &str, defined: bool) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (i, _) in text.match_indices("aerie::") {
        let rest = &text[i + "aerie::".len()..];
        let stage = rest.find(|c| !is_code_char(c)).unwrap_or(rest.len());
        if stage == 0 || !rest[stage..].starts_with("::") {
            continue;
        }
        let what = &rest[stage + 2..];
        let len = what.find(|c| !is_code_char(c)).unwrap_or(what.len());
        if len == 0 {
            continue;
        }
        let before = &text[..i];
        let after = what[len..].chars().next();
        let literal = before.ends_with('"') && after == Some('"');
        if !defined || literal || before.ends_with("code(") {
            out.insert(format!("aerie::{}::{}", &rest[..stage], &what[..len]));
        }
    }
    out
}

fn every_code() -> Result<(), Failed> {
    let mut defined = BTreeSet::new();
    for p in crate::support::corpus::walk(&root().join("src")) {
        if p.extension().is_some_and(|e| e == "rs") {
            defined.extend(codes_in(&std::fs::read_to_string(&p).unwrap(), true));
        }
    }
    let this = root().join("tests/files/codes.rs");
    let mut named = BTreeSet::new();
    for p in crate::support::corpus::walk(&root().join("tests")) {
        if p == this {
            continue;
        }
        if let Ok(text) = std::fs::read_to_string(&p) {
            named.extend(codes_in(&text, false));
        }
    }
    let problems: Vec<String> = defined
        .difference(&named)
        .map(|c| format!("  {c}: no test triggers it (add one)"))
        .collect();
    eprintln!(
        "{} diagnostic codes in src/, {} triggered by a test",
        defined.len(),
        defined.intersection(&named).count(),
    );
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!("diagnostic codes and their tests:\n{}", problems.join("\n")).into())
    }
}
