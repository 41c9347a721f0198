//! Every diagnostic code in `src/` is triggered by a test: some file under `tests/` (a test,
//! a snapshot, a golden transcript) names it. A code is a string literal `"aerie::STAGE::WHAT"`
//! or a miette `code(aerie::STAGE::WHAT)` in `src/`.
//!
//! `NOT_YET_TRIGGERED` lists, by owner, the codes no test triggered when this test was
//! written. The test fails on a code that is neither triggered nor listed (a new code needs a
//! test), and on a listed code that a test now triggers (take it off the list), so the list only
//! shrinks. `cargo test --release --test files -- codes` prints what is missing.

use libtest_mimic::{Failed, Trial};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Codes without a test yet, with who owns them. Cover one, then delete its line.
const NOT_YET_TRIGGERED: &[(&str, &str)] = &[
    ("aerie::allocation::io", "allocation"),
    ("aerie::assembly::below_ground", "physics"),
    ("aerie::assembly::name", "physics"),
    ("aerie::assembly::no_sequence", "physics"),
    ("aerie::assembly::overlap", "physics"),
    ("aerie::assembly::plan_input", "physics"),
    ("aerie::assembly::replay", "physics"),
    ("aerie::assembly::shape", "physics"),
    ("aerie::assembly::unknown_part", "physics"),
    ("aerie::assembly::unstable", "physics"),
    ("aerie::htn::arity", "htn"),
    ("aerie::htn::axiom_depth", "htn"),
    ("aerie::htn::bad_comparator", "htn"),
    ("aerie::htn::not_a_list", "htn"),
    ("aerie::htn::not_an_atom_list", "htn"),
    ("aerie::htn::sort_by_not_a_number", "htn"),
    ("aerie::htn::unknown_comparator", "htn"),
    ("aerie::htn::user_function", "htn"),
    (
        "aerie::input::io",
        "cli (needs a file the OS refuses to read: root reads everything)",
    ),
    ("aerie::mission::allocation_mismatch", "mission"),
    ("aerie::mission::no_plan", "mission"),
    ("aerie::mission::option", "mission"),
    ("aerie::mission::plan_mismatch", "mission"),
    ("aerie::mtp::not_stamped", "temporal"),
    ("aerie::scene::bad_name", "mission (scene)"),
    ("aerie::scene::bad_reference", "mission (scene)"),
    ("aerie::scene::input", "arch (scene)"),
    ("aerie::scene::io", "arch (scene)"),
    ("aerie::scene::mission", "mission (scene)"),
    ("aerie::scene::name_collision", "mission (scene)"),
    ("aerie::scene::no_durations", "mission (scene)"),
    ("aerie::scene::no_location", "mission (scene)"),
    ("aerie::scene::no_parts", "arch (scene)"),
    ("aerie::scene::no_uavs", "mission (scene)"),
];

pub fn trials() -> Vec<Trial> {
    vec![Trial::test(
        "codes::every_code_is_triggered_by_a_test",
        every_code,
    )]
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every file under `dir`, recursively, sorted.
fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out.sort();
    out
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
    for p in walk(&root().join("src")) {
        if p.extension().is_some_and(|e| e == "rs") {
            defined.extend(codes_in(&std::fs::read_to_string(&p).unwrap(), true));
        }
    }
    let this = root().join("tests/files/codes.rs");
    let mut named = BTreeSet::new();
    for p in walk(&root().join("tests")) {
        if p == this {
            continue;
        }
        if let Ok(text) = std::fs::read_to_string(&p) {
            named.extend(codes_in(&text, false));
        }
    }
    let listed: BTreeSet<String> = NOT_YET_TRIGGERED
        .iter()
        .map(|(c, _)| c.to_string())
        .collect();
    let mut problems = Vec::new();
    for c in defined.difference(&named) {
        if !listed.contains(c) {
            problems.push(format!("  {c}: no test triggers it (add one)"));
        }
    }
    for (c, owner) in NOT_YET_TRIGGERED {
        if named.contains(*c) {
            problems.push(format!(
                "  {c}: a test triggers it now: take it off NOT_YET_TRIGGERED ({owner})"
            ));
        } else if !defined.contains(*c) {
            problems.push(format!(
                "  {c}: no longer in src/: take it off NOT_YET_TRIGGERED ({owner})"
            ));
        }
    }
    eprintln!(
        "{} diagnostic codes in src/, {} triggered by a test, {} not yet: {}",
        defined.len(),
        defined.intersection(&named).count(),
        NOT_YET_TRIGGERED.len(),
        NOT_YET_TRIGGERED
            .iter()
            .map(|(c, o)| format!("{c} ({o})"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!("diagnostic codes and their tests:\n{}", problems.join("\n")).into())
    }
}
