//! Reading what the user types with the real lexer: whether an entry is complete (brackets
//! balanced, `;` comments and their brackets ignored), syntax colours, splitting a script into
//! entries, and parsing a fragment (an operator, atoms, a query) with diagnostics that point
//! into the fragment as typed.

use crate::input::invisible;
use crate::syntax::ast::{self, Span};
use crate::syntax::lexer::{Lexer, Tok};
use crate::syntax::{Diagnostics, Source, parse_domain, parse_problem};
use std::borrow::Cow;

/// The most bytes of one line that a script's echo or an error quotes ([`excerpt`]).
pub const ECHO_BYTES: usize = 200;
/// The most lines of one entry that a script's echo shows.
pub const ECHO_LINES: usize = 20;

/// A line of what was typed as the session echoes or quotes it: its first [`ECHO_BYTES`] bytes
/// (at a character boundary), then `… (N more bytes)` when there are more. Diagnostics show
/// their own window around the error; a generated megabyte-long line is quoted in 200 bytes.
pub fn excerpt(line: &str) -> Cow<'_, str> {
    if line.len() <= ECHO_BYTES {
        return Cow::Borrowed(line);
    }
    let mut end = ECHO_BYTES;
    while !line.is_char_boundary(end) {
        end -= 1;
    }
    Cow::Owned(format!(
        "{}… ({} more bytes)",
        &line[..end],
        line.len() - end
    ))
}

/// How many lists are still open at the end of `text` (0 when balanced or over-closed).
pub fn open_lists(text: &str) -> usize {
    let mut lexer = Lexer::new(text);
    let mut depth: usize = 0;
    loop {
        match lexer.next_token().tok {
            Tok::LParen => depth += 1,
            Tok::RParen => depth = depth.saturating_sub(1),
            Tok::Eof => return depth,
            _ => {}
        }
    }
}

/// A script split into entries ([`split`]).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Split {
    /// The complete entries, each with its first line number (1-based).
    pub entries: Vec<(usize, String)>,
    /// The last entry, when the script ends with lists of it still open: it has taken in every
    /// line after its start, so it is not an entry to run.
    pub unclosed: Option<Unclosed>,
}

/// An entry whose lists are never closed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unclosed {
    /// Its first line (1-based) and the script's last line.
    pub line: usize,
    pub last: usize,
    /// How many lists are open at the end of the script.
    pub open: usize,
    /// Its first line's text.
    pub text: String,
}

/// Splits a script into entries: a line starts an entry, which goes on over the next lines
/// while lists are open. Blank and comment-only entries are dropped.
pub fn split(script: &str) -> Split {
    let mut out = Split::default();
    let mut cur = String::new();
    let mut first = 0;
    let mut last = 0;
    for (i, line) in script.lines().enumerate() {
        if cur.is_empty() {
            first = i + 1;
        } else {
            cur.push('\n');
        }
        last = i + 1;
        cur.push_str(line);
        if open_lists(&cur) == 0 {
            if !Lexer::new(&cur).at_end() {
                out.entries.push((first, std::mem::take(&mut cur)));
            }
            cur.clear();
        }
    }
    if !Lexer::new(&cur).at_end() {
        out.unclosed = Some(Unclosed {
            line: first,
            last,
            open: open_lists(&cur),
            text: cur.lines().next().unwrap_or("").to_string(),
        });
    }
    out
}

const RESET: &str = "\x1b[0m";

/// The ANSI colour of a token kind.
fn colour(tok: Tok) -> Option<&'static str> {
    Some(match tok {
        Tok::OpId => "\x1b[36m",                          // cyan: !operators
        Tok::Var => "\x1b[33m",                           // yellow: ?variables
        Tok::Num(_) => "\x1b[35m",                        // magenta
        Tok::Reserved(_) | Tok::Colon(_) => "\x1b[1;34m", // bold blue: keywords
        Tok::Op(_) => "\x1b[34m",
        Tok::Error(_) => "\x1b[1;31m", // bold red
        _ => return None,
    })
}

/// Whether the terminal would act on `c` instead of showing it: a C0 control character but a
/// line break or a tab, DEL, or a C1 control character.
fn control(c: char) -> bool {
    c.is_control() && c != '\n' && c != '\t'
}

/// What the input line shows for a control character: its Unicode control picture (`␛` for
/// ESC, `␇` for BEL, `␡` for DEL; `�` for a C1 control), one column wide as rustyline counts
/// the character itself by Unicode's widths (the REPL's editor uses them).
fn picture(c: char) -> char {
    match c as u32 {
        n @ 0..=0x1f => char::from_u32(0x2400 + n).unwrap_or('\u{fffd}'),
        0x7f => '\u{2421}',
        _ => '\u{fffd}',
    }
}

/// The input line as it goes to the terminal: text and this module's colours only.
///
/// A control character is drawn as its [`picture`] in reverse video, one column as rustyline
/// counts it. An [`invisible`] one (bidi controls, zero-width characters: rustyline counts
/// them as no column, so a picture in their place would put the cursor off) is left out, so it
/// can neither reorder nor join the text around it; the character after it is drawn in reverse
/// video to mark the place, and [`invisible_note`] names it.
struct Shown {
    out: String,
    /// An invisible character was left out just before.
    mark: bool,
}

impl Shown {
    fn push(&mut self, s: &str) {
        for c in s.chars() {
            if invisible(c) {
                self.mark = true;
            } else if control(c) {
                self.out.push_str("\x1b[7m");
                self.out.push(picture(c));
                self.out.push_str("\x1b[27m");
            } else if self.mark && c != '\n' && c != '\t' {
                self.mark = false;
                self.out.push_str("\x1b[7m");
                self.out.push(c);
                self.out.push_str("\x1b[27m");
            } else {
                self.out.push(c);
            }
        }
    }
}

/// `entry` with its control characters replaced by their control pictures (`picture`): how a history entry
/// from an older session is recalled (rustyline counts an ESC in the line as the start of an
/// escape sequence, zero columns wide, so none may stay in it).
pub fn pictured(entry: &str) -> Cow<'_, str> {
    if !entry.chars().any(control) {
        return Cow::Borrowed(entry);
    }
    let swap = |c: char| if control(c) { picture(c) } else { c };
    Cow::Owned(entry.chars().map(swap).collect())
}

/// The most invisible characters [`invisible_note`] names one by one.
const NOTED: usize = 4;

/// What the input line says after the entry when it holds [`invisible`] characters: each
/// written as the diagnostics write it (`\u{202e}`) with its place (`col 4`, `line 2 col 1`
/// in an entry of several lines), the first four of them, then how many more.
pub fn invisible_note(entry: &str) -> Option<String> {
    let several = entry.contains('\n');
    let mut found = Vec::new();
    let mut count = 0;
    for (l, line) in entry.split('\n').enumerate() {
        for (col, c) in line.chars().enumerate().filter(|(_, c)| invisible(*c)) {
            count += 1;
            if found.len() < NOTED {
                let place = match several {
                    true => format!("line {} col {}", l + 1, col + 1),
                    false => format!("col {}", col + 1),
                };
                found.push(format!("{} at {place}", c.escape_unicode()));
            }
        }
    }
    if count == 0 {
        return None;
    }
    let more = match count - found.len() {
        0 => String::new(),
        n => format!(" and {n} more"),
    };
    Some(format!("  (invisible: {}{more})", found.join(", ")))
}

/// `text` with ANSI colours from the lexer: keywords, operators, variables, numbers, comments
/// (grey) and lexical errors (red); a leading command word (`:plan`, `?-`) in green. Control
/// and invisible characters (typed or pasted) are drawn as `Shown` says, never sent to the
/// terminal.
pub fn highlight(text: &str) -> String {
    let (cmd, rest) = match command_word(text) {
        Some(w) => text.split_at(w),
        None => ("", text),
    };
    let mut out = Shown {
        out: String::with_capacity(text.len() * 2),
        mark: false,
    };
    if !cmd.is_empty() {
        out.out.push_str("\x1b[32m");
        out.push(cmd);
        out.out.push_str(RESET);
    }
    let mut lexer = Lexer::new(rest);
    let mut at = 0;
    loop {
        let t = lexer.next_token();
        // Between tokens: whitespace and comments.
        trivia(&rest[at..t.span.start], &mut out);
        if t.tok == Tok::Eof {
            break;
        }
        let s = &rest[t.span.start..t.span.end];
        match colour(t.tok) {
            Some(c) => {
                out.out.push_str(c);
                out.push(s);
                out.out.push_str(RESET);
            }
            None => out.push(s),
        }
        at = t.span.end;
    }
    out.out
}

fn trivia(s: &str, out: &mut Shown) {
    let mut first = true;
    for line in s.split('\n') {
        if !first {
            out.push("\n");
        }
        first = false;
        match line.find(';') {
            Some(i) => {
                out.push(&line[..i]);
                out.out.push_str("\x1b[90m");
                out.push(&line[i..]);
                out.out.push_str(RESET);
            }
            None => out.push(line),
        }
    }
}

/// The length of a leading `:command` or `?-`, if the entry starts with one.
pub fn command_word(text: &str) -> Option<usize> {
    let t = text.trim_start();
    let lead = text.len() - t.len();
    if t.starts_with("?-") {
        return Some(lead + 2);
    }
    if t.starts_with(':') {
        let n = t.find(char::is_whitespace).unwrap_or(t.len());
        return Some(lead + n);
    }
    None
}

/// A fragment parsed inside a wrapper, with the spans of its diagnostics moved back into the
/// fragment (`name` is how diagnostics call it, e.g. `input:3`).
fn wrapped<T>(
    name: &str,
    text: &str,
    before: &str,
    after: &str,
    parse: impl Fn(&Source) -> Result<T, Diagnostics>,
) -> Result<T, Diagnostics> {
    let src = Source::new(name, format!("{before}{text}{after}"));
    parse(&src).map_err(|mut d| {
        let (lo, len) = (before.len(), text.len());
        let shift = |s: Span| {
            Span::new(
                s.start.saturating_sub(lo).min(len),
                s.end.saturating_sub(lo).min(len),
            )
        };
        for item in &mut d.items {
            // A label wholly inside the wrapper points at nothing the user wrote.
            let outside = |s: Span| s.end <= lo && s.start < lo || s.start > lo + len;
            if item.labels.iter().any(|l| !outside(l.span)) {
                item.labels.retain(|l| !outside(l.span));
            }
            for l in &mut item.labels {
                l.span = shift(l.span);
            }
        }
        d.source = Source::new(name, text);
        d
    })
}

/// Domain elements (`(:operator ...)`, `(:method ...)`, `(:- ...)`), one or more.
pub fn elements(name: &str, text: &str) -> Result<Vec<ast::Element>, Diagnostics> {
    wrapped(name, text, "(defdomain repl (", "\n))", parse_domain).map(|d| d.elements)
}

/// Atoms for the state, `(have kiwi) (at r1 l2)`, read as an initial state of `domain`.
pub fn atoms(name: &str, text: &str, domain: &str) -> Result<Vec<ast::Atom>, Diagnostics> {
    let before = format!("(defproblem repl {domain} (");
    wrapped(name, text, &before, "\n) ())", parse_problem)
        .map(|mut p| p.pairs.pop().map(|p| p.state).unwrap_or_default())
}

/// One task `(!op args)` (for `:apply`).
pub fn task(name: &str, text: &str, domain: &str) -> Result<Option<ast::TaskAtom>, Diagnostics> {
    let before = format!("(defproblem repl {domain} () (");
    wrapped(name, text, &before, "\n))", parse_problem).map(|mut p| {
        let tasks = p.pairs.pop().map(|p| p.tasks);
        match tasks {
            Some(ast::TaskList::List { items, .. }) if items.len() == 1 => {
                match items.into_iter().next() {
                    Some(ast::TaskItem::Task(t)) => Some(t),
                    _ => None,
                }
            }
            _ => None,
        }
    })
}

/// A query: one or more logical expressions, read as their conjunction.
pub fn query(name: &str, text: &str) -> Result<ast::ExprAst, Diagnostics> {
    let before = "(defdomain repl ((:method (repl) ((and ";
    let parsed = wrapped(name, text, before, "\n)) ())))", parse_domain)?;
    let pre = match parsed.elements.into_iter().next() {
        Some(ast::Element::Method(m)) => m.branches.into_iter().next().map(|b| b.precondition),
        _ => None,
    };
    match pre {
        Some(ast::Precondition::Plain(ast::ExprAst::And { mut items, .. })) if items.len() == 1 => {
            Ok(items.pop().expect("one conjunct"))
        }
        Some(ast::Precondition::Plain(e)) => Ok(e),
        _ => unreachable!("the wrapper is one method with a plain precondition"),
    }
}
