//! Hostile inputs: deep nesting, a 50 MB file, random bytes and random mutations of valid files.
//! The reader must return (an error, not a panic, a stack overflow or a hang) on each.
//! Times are printed (run with `--nocapture`), never asserted.

use aerie::syntax::{self, Source};
use proptest::prelude::*;
use std::time::Instant;

/// Reads `text`; returns one line per diagnostic, `code at line:col: message` (the source lines
/// of these inputs are too long to render in a snapshot).
fn read(name: &str, text: String) -> String {
    let src = Source::new(name, text);
    let start = Instant::now();
    let parsed = syntax::parse(&src);
    eprintln!(
        "{name}: {} bytes read in {:?}",
        src.text.len(),
        start.elapsed()
    );
    let mut out = String::new();
    for d in &parsed.diagnostics {
        let (line, col) = d.span().map_or((0, 0), |s| src.line_col(s.start));
        out.push_str(&format!("{} at {line}:{col}: {}\n", d.code, d.message));
        for l in d.labels.iter().skip(1) {
            let (line, col) = src.line_col(l.span.start);
            out.push_str(&format!("  and at {line}:{col}: {}\n", l.message));
        }
    }
    out
}

#[test]
fn nesting_100000_deep_is_an_error() {
    let open = "(".repeat(100_000);
    let text = format!("(defdomain d ((:operator (!a) ((p {open}");
    insta::assert_snapshot!("deep_domain", read("deep-domain", text));
    let text = format!("(defproblem p d ((a {open}{})) nil)", ")".repeat(100_000));
    insta::assert_snapshot!("deep_problem", read("deep-problem", text));
}

#[test]
fn nesting_up_to_the_limit_reads() {
    // (defproblem p d ((a X)) nil) with X a list nested to the limit, 3 lists deep already.
    let depth = syntax::MAX_DEPTH - 3;
    let text = format!(
        "(defproblem p d ((a {}x{})) nil)",
        "(".repeat(depth),
        ")".repeat(depth)
    );
    assert_eq!(read("at-limit", text), "");
}

#[test]
fn a_50_mb_file_reads_linearly() {
    // 324,676 commented facts (50 MB), and the state list never closed.
    let mut text = String::from("; generated\n(defproblem big d\n  (\n");
    let pad = "; ".to_string() + &"padding ".repeat(14);
    let mut i = 0;
    while text.len() < 50_000_000 {
        text.push_str(&format!(
            "   (at package-{i:07} location-{:05}) {pad}\n",
            i % 977
        ));
        i += 1;
    }
    insta::assert_snapshot!("fifty_megabytes", read("big", text));
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 2000,
        failure_persistence: Some(Box::new(proptest::test_runner::FileFailurePersistence::Off)),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_bytes_never_crash(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let _ = syntax::parse(&Source::new("random", text));
    }

    #[test]
    fn random_token_soup_never_crashes(
        words in proptest::collection::vec(
            prop::sample::select(&[
                "(", ")", "(", ")", ".", "nil", "?x", "!op", "pred", "1.5", "-", "+", "- ",
                ":operator", ":method", ":-", ":first", ":sort-by", ":unordered", ":immediate",
                ":protection", "and", "or", "not", "imply", "forall", "assign", "call", "member",
                "defdomain", "defproblem", "<", "=", ";c\n", "1e", "\"",
            ][..]),
            0..200,
        )
    ) {
        let _ = syntax::parse(&Source::new("soup", words.join(" ")));
    }

    #[test]
    fn mutated_valid_files_never_crash(
        pick in any::<prop::sample::Index>(),
        edits in proptest::collection::vec((any::<prop::sample::Index>(), 0u8..4, any::<u8>()), 1..8)
    ) {
        let files = valid_texts();
        let mut bytes = files[pick.index(files.len())].clone().into_bytes();
        for (at, op, byte) in edits {
            let i = at.index(bytes.len().max(1)).min(bytes.len());
            match op {
                0 if i < bytes.len() => { bytes.remove(i); }
                1 => bytes.insert(i, byte),
                2 => bytes.insert(i, b"()"[usize::from(byte % 2)]),
                _ if i < bytes.len() => bytes[i] = byte,
                _ => {}
            }
        }
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let src = Source::new("mutated", text);
        let parsed = syntax::parse(&src);
        // Whatever comes out renders, and a tree means no error.
        let _ = syntax::render(&src, &parsed.diagnostics, false);
        prop_assert_eq!(parsed.file.is_some(), !parsed.has_errors());
    }
}

/// The texts of the valid fixtures and, when present, the JSHOP2 examples.
fn valid_texts() -> &'static [String] {
    static TEXTS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    TEXTS.get_or_init(|| {
        let mut paths = crate::support::corpus::own("tests/fixtures/valid");
        paths.extend(crate::support::corpus::conformance().unwrap_or_default());
        paths
            .iter()
            .map(|p| std::fs::read_to_string(p).unwrap())
            .collect()
    })
}

#[test]
fn expressions_and_task_lists_nested_to_the_limit_read() {
    // Each `(not` and each nested task list is one list; the operator and domain take 4 more.
    let depth = syntax::MAX_DEPTH - 5;
    let expr = format!("{}(p){}", "(not ".repeat(depth), ")".repeat(depth));
    let text = format!("(defdomain d ((:operator (!a) {expr} () ())))");
    assert_eq!(read("deep-not", text), "");
    let tasks = format!("{}(!a){}", "(".repeat(depth), ")".repeat(depth));
    let text = format!("(defdomain d ((:method (m) () {tasks})))");
    assert_eq!(read("deep-tasks", text), "");
}

#[test]
fn every_input_the_fuzzer_broke_reads() {
    // Each file of tests/fixtures/fuzz is an input that once made the fuzz target fail; it must
    // pass the fuzz target's checks now.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fuzz");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        let result = std::panic::catch_unwind(|| crate::support::fuzz_read::check(&bytes));
        assert!(result.is_ok(), "{} fails again", path.display());
        n += 1;
    }
    eprintln!("{n} fuzzer finds read");
}
