//! parse → print → parse gives an equal tree, and printing is stable, on the JSHOP2 examples,
//! the benchmark corpus and our own domains, problems and valid fixtures.

mod syntax_support;

use aerie::syntax::{self, Source, print};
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
        let text = print::file(&tree);
        let again = Source::new(format!("{} (printed)", path.display()), text.clone());
        let second = syntax::parse(&again);
        assert!(
            second.diagnostics.is_empty(),
            "{}\n{text}",
            syntax::render(&again, &second.diagnostics, false)
        );
        let reread = second.file.unwrap();
        assert!(
            reread == tree,
            "{} changed in the round trip",
            path.display()
        );
        assert_eq!(
            print::file(&reread),
            text,
            "printing {} is not stable",
            path.display()
        );
    }
    Some(files.len())
}

#[test]
fn conformance_files_round_trip() {
    if let Some(n) = round_trip(syntax_support::conformance()) {
        assert_eq!(n, 23);
    }
}

#[test]
fn benchmark_files_round_trip() {
    if let Some(n) = round_trip(syntax_support::benchmarks()) {
        assert_eq!(n, 296);
    }
}

#[test]
fn our_files_round_trip() {
    for dir in ["domains", "problems", "tests/fixtures/valid"] {
        round_trip(Some(syntax_support::own(dir)));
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
        let syntax::ast::Term::Num { value, .. } = a.args[0] else {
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
