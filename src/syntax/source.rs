//! A source text with its name, the unit every diagnostic points into.

use super::diagnostic::Diagnostic;
use std::path::Path;

/// One file (or REPL input): its name as shown in diagnostics and its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Source {
    pub name: String,
    pub text: String,
}

impl Source {
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> Self {
        Source {
            name: name.into(),
            text: text.into(),
        }
    }

    /// Reads a file. Bytes that are not UTF-8 are replaced by U+FFFD (the text before the first
    /// one is unchanged, so the reader's error about that character points at the right place).
    pub fn read(path: impl AsRef<Path>) -> Result<Source, Diagnostic> {
        let path = path.as_ref();
        let name = path.display().to_string();
        match crate::input::read(path) {
            Ok(bytes) => {
                let text = match String::from_utf8(bytes) {
                    Ok(text) => text,
                    Err(e) => String::from_utf8_lossy(e.as_bytes()).into_owned(),
                };
                Ok(Source { name, text })
            }
            Err(e) => Err(Diagnostic::error(
                "aerie::syntax::unreadable_file",
                format!("cannot read `{name}`: {}", e.reason()),
            )),
        }
    }

    /// The 1-based line and column (in characters) of a byte offset; offsets past the end give
    /// the position just after the last character.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &self.text[..offset];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
        let col = before[line_start..].chars().count() + 1;
        (line, col)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_is_one_based() {
        let s = Source::new("t", "ab\ncdé\nf");
        assert_eq!(s.line_col(0), (1, 1));
        assert_eq!(s.line_col(3), (2, 1));
        assert_eq!(s.line_col(8), (3, 1));
        assert_eq!(s.line_col(100), (3, 2));
    }
}
