//! SVG and HTML documents as tests look at them: parsed as XML (so a test fails on a document
//! that is not well-formed), and outlined for snapshots: the tree of elements with their
//! classes, ids, `data-*` attributes and text, without coordinates, repeated siblings counted.

use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

/// Attributes an outline keeps: what an element is, not where it is drawn.
fn kept(name: &str) -> bool {
    matches!(
        name,
        "class" | "id" | "marker-mid" | "stroke-dasharray" | "text-anchor"
    ) || (name.starts_with("data-") && name != "data-world")
}

fn describe(e: &BytesStart<'_>) -> String {
    let mut s = e.name().as_ref().to_string();
    for a in e.attributes() {
        let a = a.expect("well-formed attribute");
        let key = a.key.as_ref().to_string();
        if kept(&key) {
            let value = a
                .normalized_value(XmlVersion::Implicit1_0)
                .expect("well-formed value");
            s.push_str(&format!(" {key}={value:?}"));
        }
    }
    s
}

/// Parses `text` as XML (every element closed, names matched, entities known) and returns its
/// outline; panics naming the position of the first error.
pub fn outline(text: &str) -> String {
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut lines: Vec<(usize, String)> = Vec::new();
    let mut depth = 0usize;
    loop {
        let at = reader.buffer_position();
        match reader.read_event() {
            Err(e) => panic!("not well-formed XML at byte {at}: {e}"),
            Ok(Event::Eof) => break,
            Ok(Event::Start(e)) => {
                lines.push((depth, describe(&e)));
                depth += 1;
            }
            Ok(Event::Empty(e)) => lines.push((depth, describe(&e))),
            Ok(Event::End(_)) => depth -= 1,
            Ok(Event::Text(t)) => {
                let t = t.xml10_content();
                if let Some((_, last)) = lines.last_mut() {
                    last.push_str(&format!(" {:?}", t.trim()));
                }
            }
            Ok(Event::GeneralRef(r)) => {
                let name = r.as_ref().to_string();
                assert!(
                    matches!(name.as_str(), "amp" | "lt" | "gt" | "quot" | "apos")
                        || name.starts_with('#'),
                    "unknown entity &{name}; at byte {at}"
                );
                if let Some((_, last)) = lines.last_mut() {
                    last.push_str(&format!(" &{name};"));
                }
            }
            Ok(_) => {}
        }
    }
    assert_eq!(depth, 0, "elements left open");
    // Count runs of identical siblings (same depth, same line, nothing deeper between).
    let mut out = String::new();
    let mut i = 0;
    while i < lines.len() {
        let (d, line) = &lines[i];
        let mut j = i + 1;
        while j < lines.len() && lines[j] == lines[i] {
            j += 1;
        }
        let n = j - i;
        out.push_str(&"  ".repeat(*d));
        out.push_str(line);
        if n > 1 {
            out.push_str(&format!(" x{n}"));
        }
        out.push('\n');
        i = j;
    }
    out
}

/// The number of elements of `text` whose start tag contains `needle`.
pub fn count(text: &str, needle: &str) -> usize {
    text.split('<')
        .skip(1)
        .filter(|t| t.split('>').next().is_some_and(|tag| tag.contains(needle)))
        .count()
}

/// The value of attribute `name` in `tag`, the text of one start tag after its `<` (as a test
/// splitting a document at `<` sees it): `attr(r#"rect x="1" y="2""#, "y")` is `Some("2")`.
pub fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let rest = tag.split(&format!(r#" {name}=""#)).nth(1)?;
    rest.split('"').next()
}
