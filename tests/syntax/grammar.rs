//! Every example snippet in `grammar/jshop2.ebnf` reads as the grammar says: `(* example KIND:
//! ... *)` without error, `(* example rejected KIND: ... *)` with an error.

use aerie::syntax::{self, Source};

/// A snippet made a whole file.
fn wrap(kind: &str, body: &str) -> String {
    match kind {
        "domain" | "problem" => body.to_string(),
        "element" => format!("(defdomain d ({body}))"),
        "precondition" => format!("(defdomain d ((:operator (!o) {body} () ())))"),
        "tasks" => format!("(defdomain d ((:method (m) () {body})))"),
        "term" => format!("(defproblem p d ((f {body})) nil)"),
        other => panic!("unknown example kind `{other}`"),
    }
}

#[test]
fn grammar_examples_read_as_documented() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/grammar/jshop2.ebnf");
    let grammar = std::fs::read_to_string(path).unwrap();
    let mut count = 0;
    for chunk in grammar.split("(* example ").skip(1) {
        let (header, rest) = chunk.split_once(':').unwrap();
        let body = &rest[..rest.find("*)").expect("example ends with *)")];
        let (rejected, kind) = match header.strip_prefix("rejected ") {
            Some(kind) => (true, kind),
            None => (false, header),
        };
        let src = Source::new(format!("example {count}"), wrap(kind, body));
        let parsed = syntax::parse(&src);
        let shown = syntax::render(&src, &parsed.diagnostics, false);
        assert_eq!(
            parsed.has_errors(),
            rejected,
            "{kind} example:{body}\n{shown}"
        );
        count += 1;
    }
    assert!(count >= 20, "only {count} examples");
}
