//! The printer's output stream: tokens with their spacing, line breaks with their indentation,
//! and, when formatting a file, that file's comments and blank lines put back among the tokens.
//!
//! Every token is written with the offset it had in the source. Before a token, the comments
//! that came before it in the source are written: a comment that had a line of its own gets
//! one again, at the indentation of the next line-level item (or of the current line, inside an
//! expression); a comment that followed code on its line follows the output line. After a
//! comment, the next token starts a new line. A blank line before a line-level item or an
//! own-line comment is kept (one, however many there were).

use crate::syntax::ast::Span;
use crate::syntax::lexer::{Lexer, Tok};

/// The comments and the text of the file being formatted.
pub struct Trivia<'t> {
    text: &'t str,
    comments: Vec<Span>,
    /// Every token of the form, in order (to place the brackets the tree has no span for).
    tokens: Vec<Span>,
    next: usize,
    /// The source end of what was written last (token or comment).
    prev_end: usize,
}

impl<'t> Trivia<'t> {
    /// The comments of `text`, up to offset `end` (where the form read from it ends).
    pub fn of(text: &'t str, end: usize) -> Self {
        let mut comments = Vec::new();
        let mut tokens = Vec::new();
        let mut lexer = Lexer::new(text);
        let mut gap_start = 0;
        loop {
            let t = lexer.next_token();
            let gap_end = t.span.start.min(end);
            let mut gap = &text[gap_start.min(gap_end)..gap_end];
            let mut at = gap_start.min(gap_end);
            while let Some(i) = gap.find(';') {
                let len = gap[i..].find(['\n', '\r']).unwrap_or(gap.len() - i);
                comments.push(Span::new(at + i, at + i + len));
                at += i + len;
                gap = &gap[i + len..];
            }
            if t.tok == Tok::Eof || t.span.start >= end {
                break;
            }
            tokens.push(t.span);
            gap_start = t.span.end;
        }
        Trivia {
            text,
            comments,
            tokens,
            next: 0,
            prev_end: 0,
        }
    }

    /// Whether the source has a blank line between `from` and `to`.
    fn blank_between(&self, from: usize, to: usize) -> bool {
        let gap = self.text.get(from.min(to)..to).unwrap_or("");
        let breaks = gap.replace("\r\n", "\n");
        breaks.matches(['\n', '\r']).count() >= 2
    }

    /// Whether only whitespace precedes `at` on its line.
    fn starts_line(&self, at: usize) -> bool {
        let before = &self.text[..at];
        let line = before
            .rfind(['\n', '\r'])
            .map_or(before, |i| &before[i + 1..]);
        line.trim().is_empty()
    }
}

pub struct Writer<'t> {
    pub out: String,
    trivia: Option<Trivia<'t>>,
    /// A space goes before the next token.
    space: bool,
    /// The current line ends with a comment: the next token starts a new line, at `resume`.
    comment: bool,
    resume: usize,
    /// The indentation of the current line.
    indent: usize,
    /// For each open list, the indentation of the line its `(` is on (where its `)` goes when a
    /// comment pushes it to a line of its own).
    opens: Vec<usize>,
}

impl<'t> Writer<'t> {
    pub fn new(trivia: Option<Trivia<'t>>) -> Self {
        Writer {
            out: String::new(),
            trivia,
            space: false,
            comment: false,
            resume: 0,
            indent: 0,
            opens: Vec::new(),
        }
    }

    /// The text of the current output line.
    fn line(&self) -> &str {
        self.out
            .rfind('\n')
            .map_or(&self.out, |i| &self.out[i + 1..])
    }

    fn at_line_start(&self) -> bool {
        self.line().trim().is_empty()
    }

    /// Ends the line (without trailing spaces) and starts one indented by `indent`.
    pub fn newline(&mut self, indent: usize) {
        let trimmed = self.out.trim_end_matches(' ').len();
        self.out.truncate(trimmed);
        self.out.push('\n');
        self.out.extend(std::iter::repeat_n(' ', indent));
        self.indent = indent;
        self.space = false;
        self.comment = false;
    }

    /// Makes the line before the current (empty) one blank.
    fn blank(&mut self) {
        if !self.at_line_start() || self.out.trim().is_empty() {
            return;
        }
        let indent = self.indent;
        let trimmed = self.out.trim_end_matches(' ').len();
        self.out.truncate(trimmed);
        if !self.out.ends_with("\n\n") {
            self.out.push('\n');
        }
        self.out.extend(std::iter::repeat_n(' ', indent));
    }

    /// A line break before a line-level item starting at `at`: a blank line when the source has
    /// one there (or when `blank`), the comments before the item, each on its line, at `indent`.
    pub fn item(&mut self, at: usize, indent: usize, blank: bool) {
        self.trailing_comments(at);
        self.newline(indent);
        let source_blank = self.trivia.as_ref().is_some_and(|t| {
            let next = t.comments.get(t.next).map_or(at, |c| c.start.min(at));
            t.blank_between(t.prev_end, next)
        });
        if blank || source_blank {
            self.blank();
        }
        self.comments_before(at, indent);
    }

    /// Writes the comments before `at` that followed code on their source line, after the
    /// current output line.
    fn trailing_comments(&mut self, at: usize) {
        loop {
            let Some(t) = &self.trivia else { return };
            match t.comments.get(t.next) {
                Some(&c) if c.start < at && !t.starts_line(c.start) => {
                    self.comments_before(c.end, self.indent)
                }
                _ => return,
            }
        }
    }

    /// Writes the comments that come before `at`; `indent` is where own-line ones go when the
    /// output line already has text.
    fn comments_before(&mut self, at: usize, indent: usize) {
        loop {
            let Some(t) = &self.trivia else { return };
            let Some(&c) = t.comments.get(t.next) else {
                return;
            };
            if c.start >= at {
                return;
            }
            let own_line = t.starts_line(c.start);
            let blank = own_line && t.blank_between(t.prev_end, c.start);
            let text = t.text[c.start..c.end].trim_end().to_string();
            if own_line {
                if !self.at_line_start() {
                    self.newline(indent);
                } else {
                    self.resume_at(indent);
                }
                if blank {
                    self.blank();
                }
            }
            let continues = !own_line && !self.at_line_start();
            if continues {
                self.out.push(' ');
            }
            self.out.push_str(&text);
            self.comment = true;
            self.resume = if continues { self.indent + 1 } else { indent };
            if let Some(t) = &mut self.trivia {
                t.next += 1;
                t.prev_end = c.end;
            }
        }
    }

    /// Re-indents an empty current line to `indent`.
    fn resume_at(&mut self, indent: usize) {
        let trimmed = self.out.trim_end_matches(' ').len();
        self.out.truncate(trimmed);
        self.out.extend(std::iter::repeat_n(' ', indent));
        self.indent = indent;
    }

    /// Before a token at `at`: its comments, then the line break a comment forces (keeping a
    /// blank line of the source), then the space.
    fn before(&mut self, at: usize) {
        self.comments_before(at, self.indent);
        if self.comment {
            let blank = self
                .trivia
                .as_ref()
                .is_some_and(|t| t.blank_between(t.prev_end, at));
            self.newline(self.resume);
            if blank {
                self.blank();
            }
        } else if self.space {
            self.out.push(' ');
        }
    }

    fn wrote(&mut self, end: usize) {
        if let Some(t) = &mut self.trivia {
            t.prev_end = t.prev_end.max(end);
        }
    }

    /// A token from source offset `at` (`s` is how it prints).
    pub fn word(&mut self, at: usize, s: &str) {
        self.before(at);
        self.out.push_str(s);
        self.space = true;
        self.wrote(at + s.len());
    }

    /// The `(` of a list at `at`.
    pub fn open(&mut self, at: usize) {
        self.before(at);
        self.out.push('(');
        self.opens.push(self.indent);
        self.space = false;
        self.wrote(at + 1);
    }

    /// Where the first token at or after `at` starts (`at` itself when not formatting).
    pub fn token_from(&self, at: usize) -> usize {
        self.trivia.as_ref().map_or(at, |t| {
            let i = t.tokens.partition_point(|s| s.start < at);
            t.tokens.get(i).map_or(at, |s| s.start)
        })
    }

    /// Where the last token ending at or before `at` ends (`at` itself when not formatting).
    pub fn token_until(&self, at: usize) -> usize {
        self.trivia.as_ref().map_or(at, |t| {
            let i = t.tokens.partition_point(|s| s.end <= at);
            i.checked_sub(1).map_or(at, |i| t.tokens[i].end)
        })
    }

    /// The comments before `at`, on lines of their own at `indent`, if there are any.
    pub fn comment_lines(&mut self, at: usize, indent: usize) {
        self.trailing_comments(at);
        let pending = self
            .trivia
            .as_ref()
            .is_some_and(|t| t.comments.get(t.next).is_some_and(|c| c.start < at));
        if pending {
            self.item(at, indent, false);
        }
    }

    /// The `)` of a list ending at `end`.
    pub fn close(&mut self, end: usize) {
        let at = end.saturating_sub(1);
        self.comments_before(at, self.indent);
        let indent = self.opens.pop().unwrap_or(0);
        if self.comment {
            self.newline(indent);
        }
        self.out.push(')');
        self.space = true;
        self.wrote(end);
    }

    /// Text written as it is, with no comment or space handling (a space that a token needs).
    pub fn raw(&mut self, s: &str) {
        self.out.push_str(s);
    }

    /// The comments left (after the last token) and the end of the output.
    pub fn finish(mut self, end: usize) -> String {
        self.comments_before(end, 0);
        if self.comment {
            self.newline(0);
        }
        self.out
    }
}
