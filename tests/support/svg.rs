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

/// A piece of an XML document, as the reader meets it.
enum Piece<'a> {
    Start(BytesStart<'a>),
    Empty(BytesStart<'a>),
    End,
    /// Text, its character data unescaped.
    Text(String),
    /// An entity or character reference: its name as written (`amp`, `#38`) and the text it
    /// stands for.
    Entity {
        name: String,
        text: String,
    },
}

/// Reads `text` as XML, handing `each` its pieces in document order (text trimmed by the
/// reader when `trim`); panics naming the byte of the first error: a document that is not
/// well-formed, or an entity XML does not define.
fn read(text: &str, trim: bool, mut each: impl FnMut(Piece<'_>)) {
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(trim);
    loop {
        let at = reader.buffer_position();
        match reader.read_event() {
            Err(e) => panic!("not well-formed XML at byte {at}: {e}"),
            Ok(Event::Eof) => break,
            Ok(Event::Start(e)) => each(Piece::Start(e)),
            Ok(Event::Empty(e)) => each(Piece::Empty(e)),
            Ok(Event::End(_)) => each(Piece::End),
            Ok(Event::Text(t)) => each(Piece::Text(t.xml10_content().to_string())),
            Ok(Event::GeneralRef(r)) => {
                let name = r.as_ref().to_string();
                let text = match name.as_str() {
                    "amp" => Some('&'),
                    "lt" => Some('<'),
                    "gt" => Some('>'),
                    "quot" => Some('"'),
                    "apos" => Some('\''),
                    _ => name
                        .strip_prefix('#')
                        .and_then(|n| match n.strip_prefix('x') {
                            Some(hex) => u32::from_str_radix(hex, 16).ok(),
                            None => n.parse().ok(),
                        })
                        .and_then(char::from_u32),
                };
                let text = text.unwrap_or_else(|| panic!("unknown entity &{name}; at byte {at}"));
                each(Piece::Entity {
                    name,
                    text: text.to_string(),
                })
            }
            Ok(_) => {}
        }
    }
}

/// Parses `text` as XML (every element closed, names matched, entities known) and returns its
/// outline; panics naming the position of the first error.
pub fn outline(text: &str) -> String {
    let mut lines: Vec<(usize, String)> = Vec::new();
    let mut depth = 0usize;
    read(text, true, |piece| match piece {
        Piece::Start(e) => {
            lines.push((depth, describe(&e)));
            depth += 1;
        }
        Piece::Empty(e) => lines.push((depth, describe(&e))),
        Piece::End => depth -= 1,
        Piece::Text(t) => {
            if let Some((_, last)) = lines.last_mut() {
                last.push_str(&format!(" {:?}", t.trim()));
            }
        }
        Piece::Entity { name, .. } => {
            if let Some((_, last)) = lines.last_mut() {
                last.push_str(&format!(" &{name};"));
            }
        }
    });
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

/// One element of a document as [`elements`] reads it: its name, its attributes (values
/// unescaped), its own text (unescaped, trimmed; the text of the elements inside it left out) and the `class` of each element it is inside,
/// outermost first.
#[derive(Debug, Clone)]
pub struct Element {
    pub name: String,
    pub attributes: Vec<(String, String)>,
    pub text: String,
    pub inside: Vec<String>,
}

impl Element {
    /// The value of attribute `name`.
    pub fn get(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// Whether the element is inside one whose `class` is `class`.
    pub fn within(&self, class: &str) -> bool {
        self.inside.iter().any(|c| c == class)
    }

    /// The numbers of attribute `name` (a list such as `points`, `d` or `data-box`: every
    /// run of digits, `-` and `.` in it).
    pub fn numbers(&self, name: &str) -> Vec<f64> {
        self.get(name).map_or(Vec::new(), |v| {
            number_tokens(v)
                .map(|t| t.parse().unwrap_or_else(|_| panic!("{t} in {name}={v:?}")))
                .collect()
        })
    }

    /// The corners of a `points` attribute.
    pub fn corners(&self) -> Vec<[f64; 2]> {
        self.numbers("points")
            .chunks(2)
            .map(|c| [c[0], c[1]])
            .collect()
    }
}

/// The runs of digits, `-` and `.` in an attribute's value, as written.
pub fn number_tokens(value: &str) -> impl Iterator<Item = &str> {
    value
        .split(|c: char| !(c.is_ascii_digit() || c == '-' || c == '.'))
        .filter(|t| !t.is_empty())
}

/// Every element of `text`, in document order (parsed as XML: panics where it is not
/// well-formed).
pub fn elements(text: &str) -> Vec<Element> {
    let mut out: Vec<Element> = Vec::new();
    // The open elements: their index in `out`.
    let mut open: Vec<usize> = Vec::new();
    let push = |e: &BytesStart<'_>, open: &[usize], out: &mut Vec<Element>| {
        let attributes = e
            .attributes()
            .map(|a| {
                let a = a.expect("well-formed attribute");
                let value = a
                    .normalized_value(XmlVersion::Implicit1_0)
                    .expect("well-formed value");
                (a.key.as_ref().to_string(), value.to_string())
            })
            .collect();
        let inside = open
            .iter()
            .filter_map(|&i| out[i].get("class").map(str::to_string))
            .collect();
        out.push(Element {
            name: e.name().as_ref().to_string(),
            attributes,
            text: String::new(),
            inside,
        });
    };
    read(text, false, |piece| match piece {
        Piece::Start(e) => {
            push(&e, &open, &mut out);
            open.push(out.len() - 1);
        }
        Piece::Empty(e) => push(&e, &open, &mut out),
        Piece::End => {
            if let Some(i) = open.pop() {
                out[i].text = out[i].text.trim().to_string();
            }
        }
        Piece::Text(t) | Piece::Entity { text: t, .. } => {
            if let Some(&i) = open.last() {
                out[i].text.push_str(&t);
            }
        }
    });
    out
}

/// The polygons drawn for `part` in structure.svg's main view (not its strip), as corners.
pub fn part_polygons(svg: &[Element], part: &str) -> Vec<Vec<[f64; 2]>> {
    let mut current: Option<&str> = None;
    let mut out = Vec::new();
    for e in svg.iter().filter(|e| e.within("view")) {
        if e.get("class") == Some("part") {
            current = e.get("data-part");
        } else if e.name == "polygon" && e.within("part") && current == Some(part) {
            out.push(e.corners());
        }
    }
    out
}

/// Twice the signed area of a polygon (the shoelace formula): positive when its corners turn
/// counter-clockwise with y up, negative with y down (as in SVG).
pub fn signed_area(p: &[[f64; 2]]) -> f64 {
    (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

/// Whether two convex polygons overlap by more than `eps` (pixels) along every axis that
/// could separate them (their edges' normals): touching edges do not overlap.
pub fn convex_overlap(a: &[[f64; 2]], b: &[[f64; 2]], eps: f64) -> bool {
    [a, b].iter().all(|poly| {
        (0..poly.len()).all(|i| {
            let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
            let n = [q[1] - p[1], p[0] - q[0]];
            let len = n[0].hypot(n[1]);
            if len == 0.0 {
                return true;
            }
            let span = |s: &[[f64; 2]]| {
                s.iter().fold((f64::MAX, f64::MIN), |(lo, hi), v| {
                    let d = (v[0] * n[0] + v[1] * n[1]) / len;
                    (lo.min(d), hi.max(d))
                })
            };
            let ((alo, ahi), (blo, bhi)) = (span(a), span(b));
            ahi > blo + eps && bhi > alo + eps
        })
    })
}

/// The site map's frame, its root's `data-world="A B S"`: a point (x, y) of the site is drawn
/// at (A + S x, B - S y).
pub fn world(svg: &[Element]) -> [f64; 3] {
    let v: Vec<f64> = (svg[0].get("data-world").expect("a site map").split(' '))
        .map(|t| t.parse().unwrap())
        .collect();
    [v[0], v[1], v[2]]
}
