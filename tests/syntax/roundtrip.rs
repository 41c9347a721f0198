//! parse → print → parse gives a tree of the same structure, every span of both trees covers
//! whole tokens of the text it was read from, and printing is stable, on the JSHOP2 examples,
//! the benchmark corpus and our own domains, problems and valid fixtures.

use aerie::syntax::ast::File;
use aerie::syntax::lexer::{Lexer, Tok};
use aerie::syntax::{self, Source, print};
use std::collections::HashSet;
use std::path::PathBuf;

/// Round-trips every file; returns how many, or `None` when the corpus is absent.
fn round_trip(files: Option<Vec<PathBuf>>) -> Option<usize> {
    let files = files?;
    for path in &files {
        let src = Source::read(path).unwrap();
        let first = syntax::parse(&src);
        let Some(tree) = first.file else {
            panic!("{}", syntax::render(&src, &first.diagnostics, false))
        };
        spans_fit(&tree, &src.text, &path.display().to_string());
        let text = print::file(&tree);
        let again = Source::new(format!("{} (printed)", path.display()), text.clone());
        let second = syntax::parse(&again);
        assert!(
            second.diagnostics.is_empty(),
            "{}\n{text}",
            syntax::render(&again, &second.diagnostics, false)
        );
        let reread = second.file.unwrap();
        spans_fit(&reread, &text, &again.name);
        assert!(
            structure(&reread) == structure(&tree),
            "{} changed in the round trip",
            path.display()
        );
        assert_eq!(
            print::file(&reread),
            text,
            "printing {} is not stable",
            path.display()
        );
        let third = syntax::parse(&Source::new("printed twice", print::file(&reread)));
        assert!(
            third.file.as_ref() == Some(&reread),
            "{}: the same text gave another tree (or other spans)",
            path.display()
        );
    }
    Some(files.len())
}

/// The spans of a tree in the order its `Debug` form lists them (`Span` shows as `START..END`;
/// nothing else in a tree's `Debug` form does outside quotes), and that form with them masked.
fn spans_and_structure(tree: &File) -> (Vec<(usize, usize)>, String) {
    let debug = format!("{tree:?}");
    let bytes = debug.as_bytes();
    let (mut spans, mut masked) = (Vec::new(), String::with_capacity(debug.len()));
    let mut i = 0;
    let mut quoted = false;
    let number = |mut j: usize| {
        let from = j;
        while j < bytes.len() && bytes[j].is_ascii_digit() {
            j += 1;
        }
        (j > from).then(|| (debug[from..j].parse::<usize>().unwrap(), j))
    };
    while i < bytes.len() {
        let c = bytes[i];
        if quoted {
            masked.push(c as char);
            i += if c == b'\\' { 2 } else { 1 };
            if c == b'\\' {
                masked.push(bytes[i - 1] as char);
            }
            quoted = c != b'"';
            continue;
        }
        let at_word_start = i == 0 || !bytes[i - 1].is_ascii_alphanumeric();
        if let Some((start, j)) = number(i).filter(|_| at_word_start)
            && debug[j..].starts_with("..")
            && let Some((end, k)) = number(j + 2)
        {
            spans.push((start, end));
            masked.push_str("_.._");
            i = k;
            continue;
        }
        quoted = c == b'"';
        masked.push(c as char);
        i += 1;
    }
    (spans, masked)
}

/// The tree without its spans.
fn structure(tree: &File) -> String {
    spans_and_structure(tree).1
}

/// Every span of the tree lies in the text it was read from, starts where one of its tokens
/// starts and ends where one ends: a span that drifted by a character would not.
#[track_caller]
fn spans_fit(tree: &File, text: &str, name: &str) {
    let mut lexer = Lexer::new(text);
    let (mut starts, mut ends) = (HashSet::new(), HashSet::new());
    loop {
        let t = lexer.next_token();
        if t.tok == Tok::Eof {
            break;
        }
        starts.insert(t.span.start);
        ends.insert(t.span.end);
    }
    let (spans, _) = spans_and_structure(tree);
    assert!(!spans.is_empty(), "{name}: a tree without spans");
    for (start, end) in spans {
        let shown = text.get(start..end).unwrap_or("(not in the text)");
        assert!(
            start < end && starts.contains(&start) && ends.contains(&end),
            "{name}: span {start}..{end} is not a run of whole tokens: `{shown}`"
        );
    }
}

#[test]
fn conformance_files_round_trip() {
    if let Some(n) = round_trip(crate::support::corpus::conformance()) {
        assert_eq!(n, 23);
    }
}

#[test]
fn benchmark_files_round_trip() {
    if let Some(n) = round_trip(crate::support::corpus::benchmarks()) {
        assert_eq!(n, 296);
    }
}

#[test]
fn our_files_round_trip() {
    for dir in ["domains", "problems", "tests/fixtures/valid"] {
        round_trip(Some(crate::support::corpus::own(dir)));
    }
}

#[test]
fn numbers_print_so_they_read_back() {
    for v in [
        0.0,
        -0.0,
        1.0,
        -3.5,
        0.1,
        1e-7,
        1.5e300,
        1e15,
        123456789012345.0,
        f64::INFINITY,
    ] {
        let text = format!("(defproblem p d ((n {})) nil)", print::number(v));
        let p = syntax::parse_problem(&Source::new("n", text)).unwrap();
        let syntax::ast::Atom::Pred(a) = &p.pairs[0].state[0] else {
            panic!()
        };
        let syntax::ast::TermAst::Num { value, .. } = a.args[0] else {
            panic!()
        };
        assert_eq!(value.to_bits(), v.to_bits(), "{v}");
    }
}

#[test]
fn nodes_display_as_printed() {
    let text = "(defdomain d ((:method (M ?X) () ((:immediate !Go (a . ?X) 2.5) (call-me)))))";
    let d = syntax::parse_domain(&Source::new("d", text)).unwrap();
    let syntax::ast::Element::Method(m) = &d.elements[0] else {
        panic!()
    };
    assert_eq!(
        m.branches[0].tasks.to_string(),
        "((:immediate !go (a . ?x) 2.5) (call-me))"
    );
    assert_eq!(m.head.args[0].to_string(), "?x");
    assert_eq!(d.to_string(), print::domain(&d));
}

#[test]
fn a_drifted_span_is_seen() {
    let text = "(defdomain d ((:operator (!go ?x) () () ((at ?x)))))";
    let File::Domain(mut d) = syntax::parse(&Source::new("d", text)).file.unwrap() else {
        panic!()
    };
    let read = File::Domain(d.clone());
    spans_fit(&read, text, "d");
    d.name.span.start += 1;
    let drifted = File::Domain(d);
    assert!(drifted != read, "trees compare their spans");
    assert_eq!(structure(&drifted), structure(&read));
    let caught = std::panic::catch_unwind(|| spans_fit(&drifted, text, "d"));
    assert!(
        caught.is_err(),
        "a span one character off is not a run of tokens"
    );
}
