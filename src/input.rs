//! Reading input files: only regular files, and only up to a size limit, so that a device
//! (`/dev/zero`), a FIFO, a folder or a file of many gigabytes named as an input is an error
//! naming the path, never a read that blocks or fills the memory.
//!
//! Every stage reads its files through [`read`] or [`read_to_string`]. The limit is
//! [`DEFAULT_MAX_SIZE`] unless a program sets another with [`set_max_size`] (the `aerie`
//! binary: `--max-input-size` or `AERIE_MAX_INPUT_SIZE`).

use crate::error::InputError;
use miette::Diagnostic;
use std::io::Read;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use thiserror::Error;

/// The default size limit of one input file: 256 MiB.
pub const DEFAULT_MAX_SIZE: u64 = 256 << 20;

static MAX_SIZE: AtomicU64 = AtomicU64::new(DEFAULT_MAX_SIZE);

/// Sets the size limit of every input file read from now on (bytes).
pub fn set_max_size(bytes: u64) {
    MAX_SIZE.store(bytes, Ordering::Relaxed);
}

/// The size limit of one input file (bytes).
pub fn max_size() -> u64 {
    MAX_SIZE.load(Ordering::Relaxed)
}

/// Why an input file cannot be read.
#[derive(Debug, Error, Diagnostic, Clone, PartialEq, Eq)]
pub enum ReadError {
    /// Nothing at the path.
    #[error("{path}: no such file")]
    #[diagnostic(code(aerie::input::missing), help("check the path"))]
    Missing { path: String },

    /// A folder, a device, a FIFO or a socket.
    #[error("{path}: {kind}, not a regular file")]
    #[diagnostic(
        code(aerie::input::not_a_file),
        help("Aerie reads its inputs only from regular files")
    )]
    NotAFile { path: String, kind: &'static str },

    /// Larger than [`max_size`].
    #[error(
        "{path}: {size} bytes, over the input size limit of {max} bytes \
         (`--max-input-size`, AERIE_MAX_INPUT_SIZE)"
    )]
    #[diagnostic(
        code(aerie::input::too_large),
        help("raise the limit with `--max-input-size SIZE` or AERIE_MAX_INPUT_SIZE (e.g. 2G)")
    )]
    TooLarge { path: String, size: u64, max: u64 },

    /// Not UTF-8 where text is required.
    #[error(
        "{path}: not UTF-8 text (byte {offset}){}",
        .encoding.map(|e| format!(": it is {e} text, which Aerie does not read; save it as UTF-8")).unwrap_or_default()
    )]
    #[diagnostic(code(aerie::input::not_text))]
    NotText {
        path: String,
        offset: usize,
        /// The encoding the bytes are in, when it is recognised ([`other_encoding`]).
        encoding: Option<&'static str>,
    },

    /// The operating system refused (permissions, I/O error).
    #[error("{path}: {message}")]
    #[diagnostic(code(aerie::input::io))]
    Io { path: String, message: String },
}

impl ReadError {
    /// The message without the path (for errors that name the path themselves).
    pub fn reason(&self) -> String {
        let text = self.to_string();
        let path = match self {
            ReadError::Missing { path }
            | ReadError::NotAFile { path, .. }
            | ReadError::TooLarge { path, .. }
            | ReadError::NotText { path, .. }
            | ReadError::Io { path, .. } => path,
        };
        text.strip_prefix(path.as_str())
            .and_then(|t| t.strip_prefix(": "))
            .unwrap_or(&text)
            .to_string()
    }
}

fn kind(t: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_dir() {
        "a folder"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a file"
    }
}

/// Checks that `path` is a regular file (after following links) no larger than [`max_size`],
/// without opening it: a FIFO is never opened (opening one blocks until a writer comes).
pub fn check(path: &Path) -> Result<u64, ReadError> {
    let shown = path.display().to_string();
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(ReadError::Missing { path: shown });
        }
        Err(e) => {
            return Err(ReadError::Io {
                path: shown,
                message: e.to_string(),
            });
        }
    };
    if !meta.file_type().is_file() {
        return Err(ReadError::NotAFile {
            path: shown,
            kind: kind(meta.file_type()),
        });
    }
    let max = max_size();
    if meta.len() > max {
        return Err(ReadError::TooLarge {
            path: shown,
            size: meta.len(),
            max,
        });
    }
    Ok(meta.len())
}

/// Reads a whole input file ([`check`] first; a file that grows past the limit while it is
/// read is refused too).
pub fn read(path: &Path) -> Result<Vec<u8>, ReadError> {
    let size = check(path)?;
    let shown = || path.display().to_string();
    let io = |e: std::io::Error| ReadError::Io {
        path: shown(),
        message: e.to_string(),
    };
    let max = max_size();
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(size as usize);
    file.take(max.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > max {
        return Err(ReadError::TooLarge {
            path: shown(),
            size: bytes.len() as u64,
            max,
        });
    }
    Ok(bytes)
}

/// Whether `c` takes no column and shows nothing, yet reorders or hides the text around it:
/// the bidirectional marks, embeddings, overrides and isolates (U+061C, U+200E/F,
/// U+202A-202E, U+2066-2069), the zero-width characters (U+180E, U+200B-200D, the word joiner
/// and invisible operators U+2060-2064, the byte order mark U+FEFF) and the tag characters
/// (U+E0000-E007F, which can spell text no one sees). Diagnostics escape them
/// ([`crate::syntax::hidden`]), the REPL's line marks them, and names that go into Aerie's
/// files and summaries (a scene's, its parts', UAVs' and areas') may not hold them.
pub fn invisible(c: char) -> bool {
    matches!(c, '\u{061C}' | '\u{180E}' | '\u{200B}'..='\u{200F}' | '\u{202A}'..='\u{202E}'
        | '\u{2060}'..='\u{2064}' | '\u{2066}'..='\u{2069}' | '\u{FEFF}' | '\u{E0000}'..='\u{E007F}')
}

/// Reads a whole input file that must be UTF-8 text ([`text`]).
pub fn read_to_string(path: &Path) -> Result<String, ReadError> {
    text(&path.display().to_string(), read(path)?)
}

/// `bytes` (of the input `path`) as UTF-8 text, or the error naming the first byte that is not,
/// and their encoding when they are UTF-16 or UTF-32 text ([`other_encoding`]: looked for
/// first, since the UTF-16 of ASCII text without a byte order mark is valid UTF-8, full of
/// NULs).
pub fn text(path: &str, bytes: Vec<u8>) -> Result<String, ReadError> {
    if let Some(encoding) = other_encoding(&bytes) {
        return Err(ReadError::NotText {
            path: path.into(),
            offset: bytes.iter().position(|&b| b == 0 || b >= 0x80).unwrap_or(0),
            encoding: Some(encoding),
        });
    }
    String::from_utf8(bytes).map_err(|e| ReadError::NotText {
        path: path.into(),
        offset: e.utf8_error().valid_up_to(),
        encoding: None,
    })
}

/// The encoding of text that is not UTF-8 but UTF-16 or UTF-32, as some editors save
/// "Unicode" text: a byte order mark, or, in the first 64 bytes, ASCII with every other byte
/// zero. `None` for anything else (binary data, Latin-1, ...).
pub fn other_encoding(bytes: &[u8]) -> Option<&'static str> {
    let marks: [(&[u8], &str); 4] = [
        (&[0xFF, 0xFE, 0, 0], "UTF-32 (little-endian)"),
        (&[0, 0, 0xFE, 0xFF], "UTF-32 (big-endian)"),
        (&[0xFF, 0xFE], "UTF-16 (little-endian)"),
        (&[0xFE, 0xFF], "UTF-16 (big-endian)"),
    ];
    if let Some((_, name)) = marks.iter().find(|(m, _)| bytes.starts_with(m)) {
        return Some(name);
    }
    let head = &bytes[..bytes.len().min(64) & !1];
    let ascii_at = |first: usize| {
        head.chunks(2)
            .all(|p| p[1 - first] == 0 && (1..0x80).contains(&p[first]))
    };
    match head.len() >= 4 {
        true if ascii_at(0) => Some("UTF-16 (little-endian)"),
        true if ascii_at(1) => Some("UTF-16 (big-endian)"),
        _ => None,
    }
}

/// The deepest nesting of arrays and objects [`json`] reads. What Aerie writes fits: a plan's
/// step arguments nest at most [`crate::syntax::MAX_TERM_DEPTH`] lists, two JSON levels each at
/// worst (a dotted list is `{"list": [...], "tail": t}`), inside a handful of document levels;
/// a `--tree` adds two levels per decomposition level.
pub const MAX_JSON_DEPTH: usize = 4096;

/// Reads a JSON document (a plan, a schedule) nested up to [`MAX_JSON_DEPTH`] deep: serde_json
/// alone stops at 128 levels, less than the plans Aerie writes. Deeper text is refused before it
/// is parsed, so the parser's recursion stays bounded (a few hundred KB of stack at the limit).
/// The decomposition trees of `aerie plan --format json --tree` (a `"tree"` member) are not
/// read (`without_trees`): they nest two levels per level of the tree, as deep as the
/// planner went, and no reader uses them.
pub fn json(text: &str) -> Result<serde_json::Value, BadJson> {
    let text = without_trees(text);
    let text = text.as_ref();
    if let Some(offset) = too_deep(text) {
        return Err(BadJson::TooDeep { offset });
    }
    let syntax = |e: serde_json::Error| {
        let (offset, message) = serde_error(text, &e);
        BadJson::Syntax { offset, message }
    };
    let mut de = serde_json::Deserializer::from_str(text);
    de.disable_recursion_limit();
    let value = serde::Deserialize::deserialize(&mut de).map_err(syntax)?;
    de.end().map_err(syntax)?;
    Ok(value)
}

/// Why a text is not a JSON document [`json`] reads, and where: the byte offset in the text
/// (the file's line and column are the reader's to give: [`BadJson::input_error`]).
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum BadJson {
    /// Not JSON: serde_json's own words (`expected `,` or `}``, `EOF while parsing a string`,
    /// ...), at the place it stopped.
    #[error("not JSON: {message}")]
    Syntax { offset: usize, message: String },
    /// Nested deeper than [`MAX_JSON_DEPTH`]: `offset` is the bracket one level too deep.
    #[error("not read: arrays and objects nested more than {MAX_JSON_DEPTH} deep")]
    TooDeep { offset: usize },
}

impl BadJson {
    /// The byte offset where the text stops being a document [`json`] reads.
    pub fn offset(&self) -> usize {
        match self {
            BadJson::Syntax { offset, .. } | BadJson::TooDeep { offset } => *offset,
        }
    }

    /// The error at its place in `file` (`text`, the file's text) with a reader's `code`:
    /// file:line:column, the line drawn with a caret.
    pub fn input_error(&self, code: &'static str, file: &str, text: &str) -> InputError {
        let at = self.offset();
        InputError::new(code, file, text, at..at + 1, self.to_string())
    }
}

/// Where serde_json's error `e` on `text` is (a byte offset) and what it says there (its
/// message without the trailing " at line L column C").
pub(crate) fn serde_error(text: &str, e: &serde_json::Error) -> (usize, String) {
    // `line` is 1-based; `column` is of the last character read, 0 at a line's start.
    let start: usize = text
        .split_inclusive('\n')
        .take(e.line().saturating_sub(1))
        .map(str::len)
        .sum();
    let offset = (start + e.column().saturating_sub(1)).min(text.len());
    let full = e.to_string();
    let at = format!(" at line {} column {}", e.line(), e.column());
    (offset, full.strip_suffix(&at).unwrap_or(&full).to_string())
}

/// `text` with the array or object value of every `"tree"` member blanked out: `null` and
/// spaces, its line breaks kept, so that every other place keeps its line and column (a value
/// shorter than `null` stays). One pass, no recursion: the tree may be nested without bound.
fn without_trees(text: &str) -> std::borrow::Cow<'_, str> {
    let b = text.as_bytes();
    let skip_space = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        i
    };
    // The end of the string starting at `i` (one past its closing quote).
    let string_end = |mut i: usize| {
        i += 1;
        while i < b.len() {
            match b[i] {
                b'\\' => i += 2,
                b'"' => return i + 1,
                _ => i += 1,
            }
        }
        b.len()
    };
    let mut blanks: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] != b'"' {
            i += 1;
            continue;
        }
        let end = string_end(i);
        let colon = skip_space(end);
        let value = skip_space(colon + 1);
        let is_tree = &b[i..end] == b"\"tree\"" && b.get(colon) == Some(&b':');
        i = end;
        if !(is_tree && matches!(b.get(value), Some(b'[' | b'{'))) {
            continue;
        }
        // The value's end: where its brackets close, strings skipped.
        let (mut depth, mut j) = (0usize, value);
        while j < b.len() {
            match b[j] {
                b'"' => {
                    j = string_end(j);
                    continue;
                }
                b'[' | b'{' => depth += 1,
                b']' | b'}' => {
                    depth -= 1;
                    if depth == 0 {
                        j += 1;
                        break;
                    }
                }
                _ => {}
            }
            j += 1;
        }
        if j - value >= 4 {
            blanks.push((value, j));
        }
        i = j;
    }
    if blanks.is_empty() {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = b.to_vec();
    for (from, to) in blanks {
        // `null` first; a line break it covers moves just after it.
        let mut moved = out[from..from + 4].iter().filter(|c| **c == b'\n').count();
        out[from..from + 4].copy_from_slice(b"null");
        for c in &mut out[from + 4..to] {
            if *c != b'\n' {
                *c = if moved > 0 { b'\n' } else { b' ' };
                moved = moved.saturating_sub(1);
            }
        }
    }
    // Only ASCII replaced whole runs of bytes from a quote or bracket on: still UTF-8.
    std::borrow::Cow::Owned(String::from_utf8(out).unwrap_or_default())
}

/// Where `text` first nests `[` and `{` (outside strings) more than [`MAX_JSON_DEPTH`] deep:
/// the offset of that bracket. Below it, serde_json's recursion on `text`, valid or not, stays
/// within the limit.
fn too_deep(text: &str) -> Option<usize> {
    deeper_than(text, MAX_JSON_DEPTH)
}

fn deeper_than(text: &str, max: usize) -> Option<usize> {
    let mut depth = 0usize;
    let (mut in_string, mut escaped) = (false, false);
    for (i, b) in text.bytes().enumerate() {
        if in_string {
            match b {
                _ if escaped => escaped = false,
                b'\\' => escaped = true,
                b'"' => in_string = false,
                _ => {}
            }
            continue;
        }
        match b {
            b'"' => in_string = true,
            b'[' | b'{' => {
                depth += 1;
                if depth > max {
                    return Some(i);
                }
            }
            b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    None
}

/// The largest input size limit: 1T (a file that large would not fit in any machine's memory
/// as text; a larger limit is the same as none).
pub const LARGEST_MAX_SIZE: u64 = 1 << 40;

/// An input size limit that does not read ([`parse_size`]), with the text given. An option's
/// value, not an input's: the `aerie` binary reads `--max-input-size` with it and shows it as
/// a bad command line (exit 2), never as an [`crate::Error`].
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum SizeError {
    /// Not a whole number of bytes with an optional unit.
    #[error("`{text}` is not a size (bytes, or a number with K, M, G or T)")]
    NotASize { text: String },
    /// 0 bytes.
    #[error(
        "`{text}` is too small a size limit: the smallest is 1 byte (0 would refuse every input \
         but an empty one)"
    )]
    TooSmall { text: String },
    /// More than [`LARGEST_MAX_SIZE`].
    #[error("`{text}` is too large a size limit: the largest is 1T ({LARGEST_MAX_SIZE} bytes)")]
    TooLarge { text: String },
}

/// A number of seconds that does not read ([`parse_seconds`]), with the text given: as
/// [`SizeError`], an option's value (`--time-limit`, `:plan --time-limit`).
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum SecondsError {
    /// Not a number from 0 (negative, NaN, not a number at all).
    #[error("`{text}` is not a number of seconds (a number from 0, such as 2.5 or 1e3)")]
    NotSeconds { text: String },
    /// More than [`MAX_SECONDS`] (infinity too).
    #[error(
        "`{text}` s is longer than the longest time limit, {MAX_SECONDS:e} s (about 31 years, \
         as good as none)"
    )]
    TooLong { text: String },
}

/// Reads an input size limit such as `1048576`, `512K`, `256M` or `2G` (powers of 1024; `B`,
/// `KB`, `KiB`, ... are the same): from 1 byte (0 would refuse every input but an empty one)
/// to [`LARGEST_MAX_SIZE`].
pub fn parse_size(text: &str) -> Result<u64, SizeError> {
    let t = text.trim();
    let (digits, unit) = match t.char_indices().find(|(_, c)| !c.is_ascii_digit()) {
        Some((i, _)) => t.split_at(i),
        None => (t, ""),
    };
    let unit = unit.to_ascii_uppercase();
    let prefix = unit
        .strip_suffix("IB")
        .or_else(|| unit.strip_suffix('B'))
        .filter(|p| !p.is_empty())
        .unwrap_or(&unit);
    let not_a_size = || SizeError::NotASize { text: text.into() };
    let shift = match (prefix, unit.as_str()) {
        (_, "" | "B") => 0,
        ("K", _) => 10,
        ("M", _) => 20,
        ("G", _) => 30,
        ("T", _) => 40,
        _ => return Err(not_a_size()),
    };
    if digits.is_empty() {
        return Err(not_a_size());
    }
    // All digits: a number that does not parse is beyond u64.
    match digits
        .parse::<u64>()
        .ok()
        .and_then(|n| n.checked_mul(1 << shift))
    {
        Some(0) => Err(SizeError::TooSmall { text: text.into() }),
        Some(n) if n <= LARGEST_MAX_SIZE => Ok(n),
        _ => Err(SizeError::TooLarge { text: text.into() }),
    }
}

/// The longest time limit: 1e9 s, about 31 years (a longer one is the same as none).
pub const MAX_SECONDS: f64 = 1e9;

/// Reads a time limit in seconds, such as `2.5` or `1e3`: a number from 0 to [`MAX_SECONDS`].
pub fn parse_seconds(text: &str) -> Result<std::time::Duration, SecondsError> {
    match text.trim().parse::<f64>() {
        Ok(x) if x > MAX_SECONDS => Err(SecondsError::TooLong { text: text.into() }),
        Ok(x) if x >= 0.0 => Ok(std::time::Duration::from_secs_f64(x)),
        _ => Err(SecondsError::NotSeconds { text: text.into() }),
    }
}
