//! What the REPL reads (`aerie::repl::input`): control and invisible characters shown, never
//! sent to the terminal; comments that do not open lists; a script split into entries; and a
//! fragment's errors pointing into the fragment.

use aerie::input::invisible;
use aerie::repl::input::{elements, highlight, invisible_note, open_lists, pictured, split};
use std::borrow::Cow;

#[test]
fn control_characters_are_shown_as_pictures_never_sent() {
    let line = "(a\u{1b}[2J b\u{7}\u{8}) ; c\u{1b}c\u{7f}\u{9b}\n\td";
    let shown = highlight(line);
    // Take out the highlighter's own colours: what is left is text, line breaks and tabs.
    let mut text = String::new();
    let mut rest = shown.as_str();
    while let Some(i) = rest.find('\u{1b}') {
        text.push_str(&rest[..i]);
        let end = rest[i..].find('m').expect("an SGR sequence") + i;
        assert!(
            rest[i + 1..end].starts_with('[')
                && rest[i + 2..end]
                    .chars()
                    .all(|c| c.is_ascii_digit() || c == ';'),
            "not a colour: {:?}",
            &rest[i..=end]
        );
        rest = &rest[end + 1..];
    }
    text.push_str(rest);
    assert_eq!(
        text,
        "(a\u{241b}[2J b\u{2407}\u{2408}) ; c\u{241b}c\u{2421}\u{fffd}\n\td"
    );
    assert!(
        shown.contains("\x1b[7m\u{241b}\x1b[27m"),
        "in reverse video: {shown:?}"
    );
    assert_eq!(pictured(line), text.as_str());
    assert!(matches!(pictured("(plain)"), Cow::Borrowed(_)));
}

#[test]
fn invisible_characters_are_left_out_marked_and_named() {
    let line = "(a\u{202e}b c\u{200d}) ; \u{2066}x\u{e0041}\u{feff}";
    let shown = highlight(line);
    for c in line.chars().filter(|c| invisible(*c)) {
        assert!(!shown.contains(c), "{c:?} sent: {shown:?}");
    }
    // The character after each is in reverse video (`b`, `)`, `x`); a last one marks none.
    for marked in ["\x1b[7mb\x1b[27m", "\x1b[7m)\x1b[27m", "\x1b[7mx\x1b[27m"] {
        assert!(shown.contains(marked), "{marked:?} not in {shown:?}");
    }
    assert_eq!(
        invisible_note(line).unwrap(),
        "  (invisible: \\u{202e} at col 3, \\u{200d} at col 7, \\u{2066} at col 12, \\u{e0041} at \
         col 14 and 1 more)"
    );
    assert_eq!(
        invisible_note("(a\n b\u{200e})").unwrap(),
        "  (invisible: \\u{200e} at line 2 col 3)"
    );
    assert_eq!(invisible_note("(plain ␛ é)"), None);
}

#[test]
fn comments_do_not_open_lists() {
    assert_eq!(open_lists("(:method (swap ?x) ; (((\n"), 1);
    assert_eq!(open_lists("(a (b) ; )))\n"), 1);
    assert_eq!(open_lists("(a (b))"), 0);
    assert_eq!(open_lists("a))"), 0);
}

#[test]
fn script_entries_span_open_lists() {
    let s = split(":load x\n(:method (m)\n  ; ) not a closer\n  () ())\n\n; note\n:plan");
    let firsts: Vec<usize> = s.entries.iter().map(|(l, _)| *l).collect();
    assert_eq!(firsts, [1, 2, 7]);
    assert!(s.entries[1].1.ends_with("() ())"));
    assert_eq!(s.unclosed, None);
}

#[test]
fn an_unclosed_list_is_not_an_entry() {
    let s = split(":plan\n(:method (m)\n  () ((!a))\n:plan\n:quit\n");
    assert_eq!(s.entries, [(1, ":plan".to_string())]);
    let u = s.unclosed.unwrap();
    assert_eq!((u.line, u.last, u.open), (2, 5, 1));
    assert_eq!(u.text, "(:method (m)");
}

#[test]
fn fragment_errors_point_into_the_fragment() {
    let err = elements("input:1", "(:operator (!a ?x) () ()").unwrap_err();
    assert_eq!(&*err.source.text, "(:operator (!a ?x) () ()");
    let text = err.render();
    assert!(text.contains("input:1:1"), "{text}");
}
