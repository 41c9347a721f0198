//! A source text with its name, the unit every diagnostic points into.

use super::diagnostic::Diagnostic;
use std::path::Path;
use std::sync::Arc;

/// One file (or REPL input): its name as shown in diagnostics and its text. Cheap to clone:
/// the text is shared (a domain, a problem and their diagnostics each keep their source, and a
/// generated problem can be a hundred megabytes).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Source {
    pub name: String,
    pub text: Arc<str>,
}

impl Source {
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> Self {
        Source {
            name: name.into(),
            text: text.into().into(),
        }
    }

    /// Reads a file. Bytes that are not UTF-8 are replaced by U+FFFD (the text before the first
    /// one is unchanged, so the reader's error about that character points at the right place).
    pub fn read(path: impl AsRef<Path>) -> Result<Source, Diagnostic> {
        let path = path.as_ref();
        let name = path.display().to_string();
        match crate::input::read(path) {
            Ok(bytes) if crate::input::other_encoding(&bytes).is_some() => {
                // UTF-16 or UTF-32 text: said as such, not as binary data.
                let e = crate::input::text(&name, bytes).expect_err("not UTF-8");
                Err(Diagnostic::error(
                    "aerie::syntax::unreadable_file",
                    format!("cannot read `{name}`: {}", e.reason()),
                ))
            }
            Ok(bytes) => {
                let text = match String::from_utf8(bytes) {
                    Ok(text) => text,
                    Err(e) => String::from_utf8_lossy(e.as_bytes()).into_owned(),
                };
                Ok(Source::new(name, text))
            }
            Err(e) => Err(Diagnostic::error(
                "aerie::syntax::unreadable_file",
                format!("cannot read `{name}`: {}", e.reason()),
            )),
        }
    }

    /// The 1-based line and column (in characters) of a byte offset; offsets past the end give
    /// the position just after the last character. Lines end at LF, CR LF or a lone CR.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        Lines::new(&self.text).line_col(offset)
    }
}

/// The start offset of every line of a text, for turning offsets into lines and columns in
/// O(log lines). A line ends at LF, CR LF or a lone CR (as the reader's whitespace rule has it),
/// so a file with old Mac line endings is numbered as its editor shows it.
pub struct Lines<'a> {
    text: &'a str,
    starts: Vec<usize>,
}

impl<'a> Lines<'a> {
    pub fn new(text: &'a str) -> Self {
        let bytes = text.as_bytes();
        // A byte order mark is not part of the first line (nor of its columns).
        let bom = if text.starts_with('\u{FEFF}') { 3 } else { 0 };
        let mut starts = vec![bom];
        let mut i = 0;
        while i < bytes.len() {
            match bytes[i] {
                b'\n' => starts.push(i + 1),
                b'\r' if bytes.get(i + 1) == Some(&b'\n') => {
                    starts.push(i + 2);
                    i += 1;
                }
                b'\r' => starts.push(i + 1),
                _ => {}
            }
            i += 1;
        }
        Lines { text, starts }
    }

    /// The offset clamped to the text and moved back to a character boundary.
    pub fn clamp(&self, offset: usize) -> usize {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        offset
    }

    /// The 0-based line holding `offset` (clamped).
    pub fn line_of(&self, offset: usize) -> usize {
        let offset = self.clamp(offset);
        self.starts.partition_point(|&s| s <= offset).max(1) - 1
    }

    pub fn count(&self) -> usize {
        self.starts.len()
    }

    /// The text of 0-based line `line`, without its line ending.
    pub fn line(&self, line: usize) -> &'a str {
        let start = self.starts[line];
        let end = self
            .starts
            .get(line + 1)
            .copied()
            .unwrap_or(self.text.len());
        self.text[start..end].trim_end_matches(['\n', '\r'])
    }

    /// The offset where 0-based line `line` starts.
    pub fn start(&self, line: usize) -> usize {
        self.starts[line]
    }

    /// 1-based line and column (in characters) of `offset`.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = self.clamp(offset).max(self.starts[0]);
        let line = self.line_of(offset);
        let col = self.text[self.starts[line]..offset].chars().count() + 1;
        (line + 1, col)
    }
}
