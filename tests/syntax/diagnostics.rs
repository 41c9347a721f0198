//! Drawing diagnostics (`syntax::render`): long lines as a window around the span, a bounded
//! output whatever the input, line numbers for every line ending, labels in other files.

use aerie::syntax::{self, Diagnostic, Source, ast::Span, files, render};
use std::sync::Arc;

fn rendered(name: &str, text: String) -> (syntax::Parsed, String) {
    let src = Source::new(name, text);
    let parsed = syntax::parse(&src);
    let out = render(&src, &parsed.diagnostics, false);
    (parsed, out)
}

/// The longest line of a rendering, in characters.
fn widest(out: &str) -> usize {
    out.lines().map(|l| l.chars().count()).max().unwrap_or(0)
}

#[test]
fn an_error_past_column_65535_is_drawn_as_a_window() {
    // One generated line of 8,000 facts, the bad number at its end (column 133,804): miette
    // alone panics there ("Formatting argument out of range").
    let facts: Vec<String> = (0..8000).map(|i| format!("(at p{i} l{i})")).collect();
    let text = format!("(defproblem p d ({} (at x 1.)) nil)", facts.join(" "));
    let (_, out) = rendered("long.jshop", text);
    insta::assert_snapshot!("long_line_error", out);
    assert!(widest(&out) < 120, "{out}");
}

#[test]
fn a_warning_on_a_long_line_and_labels_far_apart_are_windows_too() {
    // An error and a warning at columns ~72,000, and an error whose two labels lie 72,000
    // columns apart.
    let pad = "(p a) ".repeat(12_000);
    let text = format!("(defproblem p d ({pad}(q 12abc)) nil) extra");
    let col = text.find("12abc").unwrap() + 1;
    let extra = text.find("extra").unwrap() + 1;
    let (parsed, out) = rendered("warn.jshop", text);
    let codes: Vec<_> = parsed.diagnostics.iter().map(|d| d.code).collect();
    assert_eq!(
        codes,
        [
            "aerie::syntax::number_then_name",
            "aerie::syntax::ignored_trailing_content"
        ],
        "{out}"
    );
    assert!(out.contains(&format!("warn.jshop:1:{col}]")), "{out}");
    assert!(out.contains(&format!("warn.jshop:1:{extra}]")), "{out}");
    assert!(widest(&out) < 120, "{out}");
    let text = format!("(defdomain d ((:operator (!a) ({pad}) () () 5 6)))");
    let col = text.find(" 6)").unwrap() + 2;
    let (parsed, out) = rendered("apart.jshop", text);
    assert_eq!(
        parsed.diagnostics[0].code, "aerie::syntax::expected_close",
        "{out}"
    );
    assert!(out.contains(&format!("apart.jshop:1:{col}]")), "{out}");
    assert!(out.contains("apart.jshop:1:15]"), "{out}");
    assert!(widest(&out) < 120, "{out}");
}

#[test]
fn deep_unknown_keyword_nesting_is_capped() {
    // 100,000 nested `(:ordered` lists on one line: each is an error, the reader stops at 50
    // and draws 20.
    let text = format!(
        "(defdomain d ((:method (m) () {})))",
        "(:ordered ".repeat(100_000)
    );
    let (parsed, out) = rendered("deep.jshop", text);
    let errors = parsed.diagnostics.iter().filter(|d| d.is_error()).count();
    assert_eq!(errors, 50);
    assert!(
        parsed
            .diagnostics
            .iter()
            .any(|d| d.code == "aerie::syntax::too_many_errors")
    );
    assert!(
        out.contains("… and 31 more not shown: 30 errors, 1 note"),
        "{out}"
    );
    assert!(out.len() < 20_000, "{} bytes", out.len());
}

#[test]
fn ten_kilobytes_of_bad_characters_give_a_few_kilobytes_of_errors() {
    // Each `"` is an error; drawn whole, 10 KB of them once gave 203 MB.
    let text = format!("(defproblem p d ((a {})) nil)", "\"".repeat(10_200));
    let (parsed, out) = rendered("quotes.jshop", text);
    assert_eq!(parsed.diagnostics.len(), 51);
    assert!(out.len() < 20_000, "{} bytes", out.len());
    assert!(
        out.ends_with("… and 31 more not shown: 30 errors, 1 note\n"),
        "{out}"
    );
}

#[test]
fn errors_are_drawn_before_warnings_when_there_are_too_many() {
    let src = Source::new("many", "(p)");
    let mut ds: Vec<Diagnostic> = (0..30)
        .map(|i| Diagnostic::warning("aerie::test::w", format!("warning {i}")))
        .collect();
    ds.push(Diagnostic::error("aerie::test::e", "the error").with_label(Span::new(1, 2), "x"));
    let out = render(&src, &ds, false);
    assert!(out.contains("the error"), "{out}");
    assert!(out.contains("warning 18"), "{out}");
    assert!(!out.contains("warning 19"), "{out}");
    assert!(out.ends_with("… and 11 more not shown: 11 warnings\n"));
}

#[test]
fn cr_only_line_endings_number_the_lines() {
    let text = "(defdomain d\r  ((:operator (!a) ((p 1.)) () ())\r   (:method (m) () ((!a)))))\r";
    let (_, out) = rendered("mac.jshop", text.to_string());
    insta::assert_snapshot!("cr_line_endings", out);
    assert!(out.contains("mac.jshop:2:24"), "{out}");
    let crlf = text.replace('\r', "\r\n");
    let (_, out) = rendered("dos.jshop", crlf);
    assert!(out.contains("dos.jshop:2:24"), "{out}");
    assert!(!out.contains('\r'), "{out:?}");
}

#[test]
fn a_byte_order_mark_is_skipped() {
    let text = "\u{FEFF}(defdomain d ((:operator (!a) () () ())))";
    let (parsed, out) = rendered("bom.jshop", text.to_string());
    assert!(parsed.file.is_some(), "{out}");
    let text = "\u{FEFF}(defdomain d ((:operator (!a) ((p 1.)) () ())))";
    let (_, out) = rendered("bom.jshop", text.to_string());
    assert!(out.contains("bom.jshop:1:35]"), "{out}");
    assert!(!out.contains('\u{FEFF}'), "{out}");
}

#[test]
fn control_characters_of_the_input_never_reach_the_terminal() {
    let text = "(defdomain d ((:operator (!a) ((p 1.)) () ()))) ; \u{1b}[2J\u{7}";
    let (_, out) = rendered("esc.jshop", text.to_string());
    assert!(!out.contains('\u{1b}') && !out.contains('\u{7}'), "{out:?}");
    assert!(out.contains(r"; \u{1b}[2J\u{7}"), "{out}");
}

#[test]
fn a_number_glued_to_what_follows_is_an_error() {
    // JSHOP2 reads each of these as two tokens without a word; the author meant one.
    let (parsed, out) = rendered(
        "glued.jshop",
        "(defproblem p d ((a 12abc) (b 0x10) (c 1_000) (d 1e5x) (e 1.5.3) (f 1-2-3) (g 2nil) \
         (h 7?x) (i 12 abc) (k -0.5)) nil)"
            .into(),
    );
    let shown: Vec<String> = parsed
        .diagnostics
        .iter()
        .map(|d| format!("{} {}", d.code, d.message))
        .collect();
    assert_eq!(
        shown,
        [
            "aerie::syntax::number_then_name `12abc` is not a number",
            "aerie::syntax::number_then_name `0x10` is not a number",
            "aerie::syntax::number_then_name `1_000` is not a number",
            "aerie::syntax::number_then_name `1e5x` is not a number",
            "aerie::syntax::number_then_name `1.5.3` is not a number",
            "aerie::syntax::number_then_name `1-2-3` is not a number",
            "aerie::syntax::number_then_name `2nil` is not a number",
            "aerie::syntax::number_then_name `7?x` is not a number",
        ],
        "{out}"
    );
    assert!(parsed.has_errors());
    assert!(out.contains("JSHOP2 has no hexadecimal numbers"), "{out}");
    assert!(out.contains("no `_` digit separators"), "{out}");
    assert!(
        out.contains("JSHOP2 would read this as `0` followed by `x10`"),
        "{out}"
    );
}

#[test]
fn a_label_in_another_file_is_drawn_against_that_file() {
    // The problem's task has the wrong argument count; the label on the method's head is in
    // the domain file (it was drawn against the problem's text: OutOfBounds).
    let dir = tempfile::tempdir().unwrap();
    let domain = dir.path().join("d.jshop");
    let problem = dir.path().join("p.jshop");
    let mut body = String::from("(defdomain d (\n");
    for i in 0..40 {
        body.push_str(&format!("  (:operator (!op{i} ?x) () () ())\n"));
    }
    body.push_str("  (:method (get ?x)\n    ()\n    ((!op1 ?x)))))\n");
    std::fs::write(&domain, body).unwrap();
    std::fs::write(&problem, "(defproblem p d () ((get a b)))\n").unwrap();
    let checked = files::check_files(&[&domain, &problem]);
    let out = checked[1].render(false);
    assert!(!out.contains("OutOfBounds"), "{out}");
    assert!(out.contains("p.jshop:1:21]"), "{out}");
    assert!(out.contains("d.jshop:42:12]"), "{out}");
    assert!(out.contains("(:method (get ?x)"), "{out}");
    // The same through the library types directly.
    let src = Arc::new(Source::new("other.jshop", "line one\nline two"));
    let d = Diagnostic::error("aerie::test::e", "two files")
        .with_label(Span::new(0, 1), "here")
        .with_label_in(&src, Span::new(14, 17), "there");
    let out = render(&Source::new("main.jshop", "(x)"), &[d], false);
    assert!(
        out.contains("main.jshop:1:1]") && out.contains("other.jshop:2:6]"),
        "{out}"
    );
}

#[test]
fn a_missing_paren_is_found_where_it_was_lost() {
    let text = "(defdomain d
  ((:operator (!take ?x)
     ((robot-at ?x)
     ()
     ((have ?x)))
   (:operator (!drop ?x)
     ((have ?x))
     ((have ?x))
     ())
   (:method (get ?x)
     ((robot-at ?x))
     ((!take ?x) (!drop 1.)))))
";
    let (parsed, out) = rendered("lost.jshop", text.to_string());
    insta::assert_snapshot!("missing_paren_in_the_middle", out);
    let codes: Vec<&str> = parsed.diagnostics.iter().map(|d| d.code).collect();
    assert_eq!(
        codes,
        [
            "aerie::syntax::element_not_closed",
            "aerie::syntax::bad_number"
        ]
    );
    let first = &parsed.diagnostics[0];
    let shown: Vec<(usize, usize)> = first
        .labels
        .iter()
        .map(|l| Source::new("", text).line_col(l.span.start))
        .collect();
    // The next element, the element left open, the list that lacks its `)`, the line after it.
    assert_eq!(shown, [(6, 4), (2, 4), (3, 6), (4, 6)]);
}
