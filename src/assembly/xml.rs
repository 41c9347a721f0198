//! The paper's XML plan format (Listing 3), written and read with quick-xml.
//!
//! ```xml
//! <plans>
//!   <assemblyPlan>
//!     <assemblyOperation action="base">
//!       <effect><at part="Box002"/></effect>
//!     </assemblyOperation>
//!     <assemblyOperation action="connection">
//!       <precondition><at part="Box002"/></precondition>
//!       <effect><at part="Box011"/></effect>
//!     </assemblyOperation>
//!   </assemblyPlan>
//! </plans>
//! ```
//!
//! An operation with several preconditions lists them as `<at>` elements of one
//! `<precondition>`; the reader also accepts one `<precondition>` element per part. A part that
//! goes in sideways (a scene allowing removal directions other than up) has an extra attribute
//! `approach="+y"` (`+x`, `-x`, `+y`, `-y`): the side the UAV brings it from.

use super::error::{AssemblyError, input_error};
use super::sequence::{Action, AssemblyPlan, Operation};
use crate::scene::Direction;
use quick_xml::escape::EscapeError;
use quick_xml::events::attributes::AttrError;
use quick_xml::events::{BytesEnd, BytesStart, BytesText, Event};
use quick_xml::{Reader, Writer, XmlVersion};
use std::collections::HashMap;

/// Whether XML 1.0 can carry `c` at all (escaped or not): no control characters but tab and
/// line ends, no U+FFFE or U+FFFF.
pub(crate) fn xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r') || !(c.is_control() || c == '\u{FFFE}' || c == '\u{FFFF}')
}

/// Writes a plan in the format of Listing 3, names escaped. Plans from [`super::plan`] and
/// [`from_xml`] only have names XML can carry (both reject the others).
pub fn to_xml(plan: &AssemblyPlan) -> String {
    let mut w = Writer::new(Vec::new());
    let mut put = |e: Event| w.write_event(e).expect("writing to a Vec cannot fail");
    let text = |s: &'static str| Event::Text(BytesText::new(s));
    let at = |part: &str| Event::Empty(BytesStart::new("at").with_attributes([("part", part)]));
    put(Event::Start(BytesStart::new("plans")));
    put(text("\n  "));
    put(Event::Start(BytesStart::new("assemblyPlan")));
    for op in &plan.operations {
        put(text("\n    "));
        let mut start =
            BytesStart::new("assemblyOperation").with_attributes([("action", op.action.as_str())]);
        if op.approach != Direction::Up {
            start.push_attribute(("approach", op.approach.name()));
        }
        put(Event::Start(start));
        if !op.preconditions.is_empty() {
            put(text("\n      "));
            put(Event::Start(BytesStart::new("precondition")));
            for p in &op.preconditions {
                put(at(p));
            }
            put(Event::End(BytesEnd::new("precondition")));
        }
        put(text("\n      "));
        put(Event::Start(BytesStart::new("effect")));
        put(at(&op.part));
        put(Event::End(BytesEnd::new("effect")));
        put(text("\n    "));
        put(Event::End(BytesEnd::new("assemblyOperation")));
    }
    put(text("\n  "));
    put(Event::End(BytesEnd::new("assemblyPlan")));
    put(text("\n"));
    put(Event::End(BytesEnd::new("plans")));
    put(text("\n"));
    // Every piece written came from a `&str`: the bytes are UTF-8.
    String::from_utf8_lossy(&w.into_inner()).into_owned()
}

/// Reads and validates a plan. `file` names it in errors; with `parts`, every part must be one
/// of them. Errors: malformed XML, an unexpected element, an unknown part, a part assembled
/// twice, a precondition no operation provides (dangling), cyclic preconditions, or a
/// precondition that comes later than the operation needing it.
pub fn from_xml(
    text: &str,
    file: &str,
    parts: Option<&[String]>,
) -> Result<AssemblyPlan, AssemblyError> {
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let err = |at: u64, m: String| input_error(file, text, at as usize..at as usize + 1, m);
    let mut path: Vec<String> = Vec::new();
    let mut ops: Vec<(Operation, u64, bool)> = Vec::new(); // operation, position, has effect
    let mut seen_root = false;
    loop {
        // Where the next event starts: past the blanks that trimming drops (an element on its
        // own line is at its `<`, not at the end of the line before).
        let at = reader.buffer_position();
        let blanks = text
            .get(at as usize..)
            .map_or(0, |t| t.len() - t.trim_start().len());
        let at = at + blanks as u64;
        let event = reader
            .read_event()
            .map_err(|e| err(reader.error_position(), format!("malformed XML: {e}")))?;
        let (start, empty) = match &event {
            Event::Start(e) => (Some(e.clone()), false),
            Event::Empty(e) => (Some(e.clone()), true),
            Event::End(_) => {
                path.pop();
                continue;
            }
            Event::Text(t) if !AsRef::<str>::as_ref(t).trim().is_empty() => {
                return Err(err(at, "unexpected text".into()));
            }
            Event::Eof if path.is_empty() && seen_root => break,
            Event::Eof => {
                let message = match path.last() {
                    Some(open) => format!("<{open}> is not closed"),
                    None => "no <plans> element: not an assembly plan".to_string(),
                };
                return Err(err(at, message));
            }
            _ => continue,
        };
        let Some(e) = start else { continue };
        let name = e.name().into_inner().to_string();
        let parent = path.last().map(String::as_str).unwrap_or("");
        let expected = match parent {
            "" => "plans",
            "plans" => "assemblyPlan",
            "assemblyPlan" => "assemblyOperation",
            "assemblyOperation" if name == "effect" => "effect",
            "assemblyOperation" => "precondition",
            "precondition" | "effect" => "at",
            _ => "",
        };
        if name != expected {
            let want = if expected.is_empty() {
                format!("nothing inside <{parent}>")
            } else {
                format!("<{expected}>")
            };
            return Err(err(
                at,
                format!("unexpected <{name}> here (expected {want})"),
            ));
        }
        let attr = |key: &str| -> Result<Option<String>, AssemblyError> {
            let a = e.try_get_attribute(key).map_err(|x| {
                let (pos, message) = bad_attribute(x);
                err(at + pos as u64, message)
            })?;
            let Some(a) = a else { return Ok(None) };
            let value = a.normalized_value(XmlVersion::Implicit1_0).map_err(|x| {
                let (pos, message) = bad_value(x);
                err(
                    offset_in(text, &a.value).unwrap_or(at) + pos as u64,
                    message,
                )
            })?;
            Ok(Some(value.into_owned()))
        };
        match name.as_str() {
            "plans" => seen_root = true,
            "assemblyOperation" => {
                let action = match attr("action")?.as_deref() {
                    Some("base") => Action::Base,
                    Some("connection") => Action::Connection,
                    Some(other) => {
                        return Err(err(
                            at,
                            format!("unknown action `{other}` (expected base or connection)"),
                        ));
                    }
                    None => return Err(err(at, "an assemblyOperation needs an `action`".into())),
                };
                let approach = match attr("approach")? {
                    None => Direction::Up,
                    Some(name) => Direction::from_name(&name).ok_or_else(|| {
                        err(
                            at,
                            format!("unknown approach `{name}` (expected up, +x, -x, +y or -y)"),
                        )
                    })?,
                };
                ops.push((
                    Operation {
                        part: String::new(),
                        action,
                        preconditions: Vec::new(),
                        approach,
                    },
                    at,
                    false,
                ));
            }
            "at" => {
                let part = attr("part")?.ok_or_else(|| err(at, "<at> needs a `part`".into()))?;
                let hidden = |c: char| c.is_control() || crate::input::invisible(c);
                if part.trim().is_empty() || part.chars().any(hidden) {
                    return Err(err(
                        at,
                        format!("part name {part:?} must be printable text"),
                    ));
                }
                if parts.is_some_and(|known| !known.contains(&part)) {
                    return Err(err(at, format!("unknown part `{part}` (not in the scene)")));
                }
                let Some((op, _, has_effect)) = ops.last_mut() else {
                    continue;
                };
                if parent == "effect" {
                    if *has_effect {
                        return Err(err(at, "an operation has exactly one effect".into()));
                    }
                    op.part = part;
                    *has_effect = true;
                } else {
                    op.preconditions.push(part);
                }
            }
            _ => {}
        }
        if !empty {
            path.push(name);
        }
    }
    validate(ops, &err)
}

/// Where a tag's attribute went wrong (bytes from the tag's `<`) and what is wrong, in words
/// without quick-xml's own positions (the error's line and column say where).
fn bad_attribute(e: AttrError) -> (usize, String) {
    let (pos, what) = match e {
        AttrError::ExpectedEq(p) => (p, "an attribute's name must be followed by `=`"),
        AttrError::ExpectedValue(p) => (p, "an attribute needs a value after `=`"),
        AttrError::UnquotedValue(p) => (p, "an attribute's value must be in quotes"),
        AttrError::ExpectedQuote(p, _) => (p, "an attribute's value is not closed by its quote"),
        AttrError::Duplicated(p, _) => (p, "an attribute is given twice"),
    };
    (pos + 1, format!("bad attribute: {what}"))
}

/// Where in an attribute's value an entity or character reference went wrong (bytes from the
/// value's start) and what is wrong.
fn bad_value(e: quick_xml::Error) -> (usize, String) {
    match e {
        quick_xml::Error::Escape(EscapeError::UnrecognizedEntity(r, name)) => (
            r.start.saturating_sub(1),
            format!(
                "unknown entity `&{name};`: a plan reads only XML's own five (`&amp;`, `&lt;`, \
                 `&gt;`, `&quot;`, `&apos;`) and character references (`&#38;`), no entity \
                 of a DTD"
            ),
        ),
        quick_xml::Error::Escape(EscapeError::UnterminatedEntity(r)) => (
            r.start,
            "a `&` without its `;` (an ampersand in a name is written `&amp;`)".to_string(),
        ),
        other => (0, format!("bad attribute value: {other}")),
    }
}

/// The byte offset of `part` in `text` when it is a slice of it (a value the reader did not
/// copy).
fn offset_in(text: &str, part: &str) -> Option<u64> {
    let start = (part.as_ptr() as usize).checked_sub(text.as_ptr() as usize)?;
    (start + part.len() <= text.len()).then_some(start as u64)
}

fn validate(
    ops: Vec<(Operation, u64, bool)>,
    err: &dyn Fn(u64, String) -> AssemblyError,
) -> Result<AssemblyPlan, AssemblyError> {
    let mut index: HashMap<&str, usize> = HashMap::new();
    for (k, (op, at, has_effect)) in ops.iter().enumerate() {
        if !has_effect {
            return Err(err(
                *at,
                "this operation has no <effect><at part=\"...\"/></effect>".into(),
            ));
        }
        if index.insert(&op.part, k).is_some() {
            return Err(err(*at, format!("part `{}` is assembled twice", op.part)));
        }
    }
    for (k, (op, at, _)) in ops.iter().enumerate() {
        for p in &op.preconditions {
            match index.get(p.as_str()) {
                None => {
                    return Err(err(
                        *at,
                        format!(
                            "dangling precondition: `{}` needs `{p}`, which no operation assembles",
                            op.part
                        ),
                    ));
                }
                Some(&j) if j >= k => {
                    let message = match cycle(&ops, &index, k) {
                        Some(c) => format!("cyclic preconditions: {}", c.join(" needs ")),
                        None => format!(
                            "`{}` needs `{p}`, which is assembled later: operations must come in a valid order",
                            op.part
                        ),
                    };
                    return Err(err(*at, message));
                }
                Some(_) => {}
            }
        }
    }
    Ok(AssemblyPlan {
        operations: ops.into_iter().map(|o| o.0).collect(),
    })
}

/// A cycle of preconditions through operation `start`, as part names, if there is one.
fn cycle(
    ops: &[(Operation, u64, bool)],
    index: &HashMap<&str, usize>,
    start: usize,
) -> Option<Vec<String>> {
    // Depth-first over preconditions with an explicit stack of (operation, next precondition).
    let mut stack = vec![(start, 0usize)];
    let mut visited = vec![false; ops.len()];
    visited[start] = true;
    while let Some((k, i)) = stack.last_mut() {
        let Some(p) = ops[*k].0.preconditions.get(*i) else {
            stack.pop();
            continue;
        };
        *i += 1;
        let Some(&j) = index.get(p.as_str()) else {
            continue;
        };
        if j == start {
            let mut names: Vec<String> =
                stack.iter().map(|(k, _)| ops[*k].0.part.clone()).collect();
            names.push(ops[start].0.part.clone());
            return Some(names);
        }
        if !visited[j] {
            visited[j] = true;
            stack.push((j, 0));
        }
    }
    None
}
