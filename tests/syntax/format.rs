//! `print::formatted` (what `aerie fmt` writes): the canonical layout with the file's comments
//! and blank lines. On every file we have and on random comments and blank lines put into
//! them: the output reads back to a tree of the same structure, holds every comment in order,
//! and formatting it again changes nothing.

use aerie::syntax::lexer::{Lexer, Tok};
use aerie::syntax::{self, Source, print};
use proptest::prelude::*;

/// The comments of `text`, in order (the text of each, trailing spaces cut).
fn comments(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut lexer = Lexer::new(text);
    let mut from = 0;
    loop {
        let t = lexer.next_token();
        let mut gap = &text[from..t.span.start];
        while let Some(i) = gap.find(';') {
            let len = gap[i..].find(['\n', '\r']).unwrap_or(gap.len() - i);
            out.push(gap[i..i + len].trim_end().to_string());
            gap = &gap[i + len..];
        }
        if t.tok == Tok::Eof {
            return out;
        }
        from = t.span.end;
    }
}

/// Formats `text` and checks the three properties; returns the formatted text.
#[track_caller]
fn format_checked(name: &str, text: &str) -> String {
    let parsed = syntax::parse(&Source::new(name, text));
    let tree = parsed.file.expect("a file that reads");
    let out = print::formatted(&tree, text);
    let again = syntax::parse(&Source::new(name, out.as_str()));
    let reread = again
        .file
        .unwrap_or_else(|| panic!("{name}: formatted text does not read:\n{out}"));
    assert_eq!(
        print::file(&reread),
        print::file(&tree),
        "{name}: the formatted text reads as another tree:\n{out}"
    );
    assert_eq!(
        comments(&out),
        comments(text),
        "{name}: comments lost:\n{out}"
    );
    assert_eq!(
        print::formatted(&reread, &out),
        out,
        "{name}: formatting twice changes the text"
    );
    out
}

#[test]
fn comments_and_blank_lines_are_kept() {
    for name in ["commented", "commented_problem"] {
        let path = format!(
            "{}/tests/fixtures/format/{name}.jshop",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(path).unwrap();
        insta::assert_snapshot!(format!("formatted_{name}"), format_checked(name, &text));
    }
}

#[test]
fn a_file_in_canonical_layout_is_left_as_it_is() {
    let text = "; a domain\n(defdomain d\n  (\n    (:operator (!a ?x)\n      ((p ?x)) ; why\n      nil\n      nil)\n  ))\n";
    assert_eq!(format_checked("canonical", text), text);
}

#[test]
fn every_file_we_have_formats_cleanly() {
    let mut paths = crate::support::corpus::conformance().unwrap_or_default();
    paths.extend(crate::support::corpus::benchmarks().unwrap_or_default());
    for dir in [
        "domains",
        "problems",
        "tests/fixtures/valid",
        "tests/domains",
    ] {
        paths.extend(crate::support::corpus::own(dir));
    }
    assert!(paths.len() > 30, "the corpus");
    let mut with_comments = 0;
    for p in &paths {
        let text = std::fs::read_to_string(p).unwrap();
        let out = format_checked(&p.display().to_string(), &text);
        with_comments += usize::from(!comments(&out).is_empty());
    }
    assert!(with_comments > 10, "{with_comments} files with comments");
}

/// The valid fixtures and the JSHOP2 examples, read once.
fn texts() -> &'static [String] {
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

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 300,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Comments (own-line and after code, some with brackets in them) and blank lines put
    /// before random tokens of a valid file.
    #[test]
    fn formatting_is_idempotent_and_keeps_meaning_and_comments(
        pick in any::<prop::sample::Index>(),
        edits in proptest::collection::vec((any::<prop::sample::Index>(), 0u8..4), 1..12)
    ) {
        let files = texts();
        let text = &files[pick.index(files.len())];
        let mut starts = Vec::new();
        let mut lexer = Lexer::new(text);
        loop {
            let t = lexer.next_token();
            if t.tok == Tok::Eof {
                break;
            }
            starts.push(t.span.start);
        }
        let mut cuts: Vec<(usize, &str)> = edits
            .iter()
            .map(|(at, kind)| {
                let insert = match kind {
                    0 => "\n; own line (\n",
                    1 => " ; after code )\n",
                    2 => "\n\n",
                    _ => "\n  ;; indented\n\n",
                };
                (starts[at.index(starts.len())], insert)
            })
            .collect();
        cuts.sort_by_key(|c| std::cmp::Reverse(c.0));
        let mut edited = text.clone();
        for (at, insert) in cuts {
            edited.insert_str(at, insert);
        }
        format_checked("edited", &edited);
    }
}
