//! The recursive-descent parser over the token stream (`grammar/jshop2.ebnf`).
//!
//! Every `(` the parser opens goes through [`Parser::open`], which bounds the nesting depth, so
//! recursion is never deeper than [`MAX_DEPTH`] lists (a 100,000-deep nesting of `(` is an error,
//! not a stack overflow). An error inside a domain element or a problem part is reported, the
//! rest of that element is skipped (bracket-balanced, iteratively) and parsing goes on, so one
//! file can yield several errors.
//!
//! A missing `)` is found where it was lost, not where the imbalance shows: a `(:operator`,
//! `(:method` or `(:-` met inside an element ends that element (`element_not_closed`) and is
//! read as the next one, and the layout is watched: an item that starts a line left of its
//! list's other items marks that list as the likely place of the missing `)`, and the first
//! bracket error of the element names it.

mod errors;
mod expr;
mod items;

use super::ast::{Atom, File, Name, Span, Var};
use super::diagnostic::Diagnostic;
use super::lexer::{ColonWord, Lexer, Tok, Token};

/// The deepest nesting of lists the reader accepts. JSHOP2's own examples nest less than 15.
pub const MAX_DEPTH: usize = 256;
/// The deepest nesting of lists in the arguments of a task of a problem file, `(defproblem p d
/// () ((task ARGS...)))`, three lists inside the file: so also in the arguments of a plan step,
/// which `aerie validate` reads as such a task (the planner builds no step deeper).
pub const MAX_TERM_DEPTH: usize = MAX_DEPTH - 3;
/// After this many errors the reader stops.
const MAX_ERRORS: usize = 50;

/// Why a parse function gave up: `Recover` after a reported error (the caller skips the rest of
/// the element), `Resync` when the next domain element starts inside this one (the element loop
/// reads it), `Abort` when nothing sensible can follow (end of file, too deep, too many errors).
#[derive(Debug)]
pub(super) enum Stop {
    Recover,
    Resync,
    Abort,
}

pub(super) type PResult<T> = Result<T, Stop>;

/// A list being parsed.
#[derive(Clone, Copy)]
struct Open {
    span: Span,
    /// Byte column of the `(` in its line.
    col: usize,
    /// The column the list's items line up at: the first item's when it starts a line, else
    /// one right of the `(`; `None` before the first item.
    items_col: Option<usize>,
}

/// The layout's hint at a missing `)`: the first item of the element that starts a line left
/// of the items of the list it is read into.
#[derive(Clone, Copy)]
enum Suspect {
    None,
    Found {
        list: Span,
        item: Span,
    },
    /// Named in an error already: the rest of the element is skipped, nothing more to say.
    Used,
}

pub(super) struct Parser<'a> {
    text: &'a str,
    lexer: Lexer<'a>,
    /// Lexed tokens not consumed yet: `ahead[..queued]` (the grammar needs two).
    ahead: [Token; 2],
    queued: usize,
    /// The token lexed last (to notice a number glued to what follows it).
    lexed: Token,
    /// The last number glued to what follows it, up to whitespace or a bracket: one error
    /// for the run, none of the errors inside it.
    glued: Span,
    /// Bracket nesting of the tokens consumed so far.
    nest: usize,
    /// Every list being parsed, innermost last.
    opens: Vec<Open>,
    /// The end of the last token consumed, and where its line starts.
    last_end: usize,
    line_start: usize,
    suspect: Suspect,
    /// While reading a domain: how many lists are open inside its element list, and the
    /// element being read (its `(` and kind).
    element_depth: Option<usize>,
    element: Option<(Span, &'static str)>,
    diags: Vec<Diagnostic>,
    errors: usize,
    /// Where the atoms of initial states go instead of the tree, with the index of their
    /// state in the problem (see [`parse_file_with`]); the states read so far.
    facts: Option<&'a mut dyn FnMut(usize, Atom)>,
    states: usize,
}

/// Parses one file: the first `defdomain` or `defproblem` form.
pub fn parse_file(text: &str) -> (Option<File>, Vec<Diagnostic>) {
    parse_file_with(text, None)
}

/// [`parse_file`], giving every atom of a problem's initial states to `facts` as soon as it is
/// read instead of keeping it in the tree (whose states are then empty), with the index of
/// its state: the tree of an atom is many times the size of its text, so a reader that turns
/// the atoms into its own form keeps one at a time. Atoms given before an error mean nothing.
pub fn parse_file_with<'a>(
    text: &'a str,
    facts: Option<&'a mut dyn FnMut(usize, Atom)>,
) -> (Option<File>, Vec<Diagnostic>) {
    let eof = Token {
        tok: Tok::Eof,
        span: Span::default(),
    };
    let mut p = Parser {
        text,
        lexer: Lexer::new(text),
        ahead: [eof; 2],
        queued: 0,
        lexed: eof,
        glued: Span::default(),
        nest: 0,
        opens: Vec::new(),
        last_end: 0,
        line_start: 0,
        suspect: Suspect::None,
        element_depth: None,
        element: None,
        diags: Vec::new(),
        errors: 0,
        facts,
        states: 0,
    };
    let file = match binary_at(text) {
        None => p.file().ok(),
        Some(at) => {
            // Labelled rather than counted in the message: the REPL moves labels back into
            // the fragment it wrapped, and the header names the line and column.
            let end = at + text[at..].chars().next().map_or(0, char::len_utf8);
            p.report(
                Diagnostic::error(
                    "aerie::syntax::binary_file",
                    "this is not a text file: it holds a NUL or a byte that is not UTF-8",
                )
                .with_label(Span::new(at, end), "not text")
                .with_help("JSHOP2 domains and problems are plain ASCII text"),
            );
            None
        }
    };
    let mut diags = p.diags;
    diags.sort_by_key(|d| d.span().map_or(usize::MAX, |s| s.start));
    let file = file.filter(|_| !diags.iter().any(Diagnostic::is_error));
    (file, diags)
}

/// The offset of a NUL or an undecodable byte (U+FFFD after lossy decoding) in the first 1 KiB,
/// the mark of a binary file.
fn binary_at(text: &str) -> Option<usize> {
    text.char_indices()
        .take_while(|&(i, _)| i < 1024)
        .find(|&(_, c)| c == '\0' || c == '\u{FFFD}')
        .map(|(i, _)| i)
}

impl<'a> Parser<'a> {
    // -----------------------------------------------------------------------------------------
    // Token cursor

    fn fill(&mut self, n: usize) {
        while self.queued < n {
            let t = self.lexer.next_token();
            if let Tok::Error(e) = t.tok {
                self.lex_error(e, t.span);
            }
            if matches!(self.lexed.tok, Tok::Num(_))
                && t.span.start == self.lexed.span.end
                && matches!(
                    t.tok,
                    Tok::Id | Tok::Var | Tok::OpId | Tok::Num(_) | Tok::Dot | Tok::Reserved(_)
                )
                && self.lexed.span.start >= self.glued.end
            {
                self.glued = self.glued_number(self.lexed.span);
            }
            self.lexed = t;
            self.ahead[self.queued] = t;
            self.queued += 1;
        }
    }

    pub(super) fn peek(&mut self) -> Token {
        self.fill(1);
        self.ahead[0]
    }

    pub(super) fn peek2(&mut self) -> Token {
        self.fill(2);
        self.ahead[1]
    }

    pub(super) fn bump(&mut self) -> Token {
        self.fill(1);
        let t = self.ahead[0];
        self.ahead[0] = self.ahead[1];
        self.queued -= 1;
        self.layout(t);
        self.last_end = t.span.end;
        match t.tok {
            Tok::LParen => self.nest += 1,
            Tok::RParen => self.nest = self.nest.saturating_sub(1),
            _ => {}
        }
        t
    }

    /// Follows the layout of a consumed token: where its line starts, and whether it starts a
    /// line left of the items of the list it belongs to (see [`Suspect`]).
    fn layout(&mut self, t: Token) {
        let gap = &self.text.as_bytes()[self.last_end.min(t.span.start)..t.span.start];
        // Bytes, not chars: a line end is one byte in UTF-8, and the gap (blanks, comments) is
        // searched once per token.
        let starts_line = match gap.iter().rposition(|&b| b == b'\n' || b == b'\r') {
            Some(i) => {
                self.line_start = self.last_end + i + 1;
                true
            }
            None => false,
        };
        if matches!(t.tok, Tok::RParen | Tok::Eof) {
            return;
        }
        let col = t.span.start - self.line_start;
        let Some(list) = self.opens.last_mut() else {
            return;
        };
        match list.items_col {
            None => list.items_col = Some(if starts_line { col } else { list.col + 1 }),
            Some(items) if starts_line && col < items => {
                if let Suspect::None = self.suspect {
                    self.suspect = Suspect::Found {
                        list: list.span,
                        item: t.span,
                    };
                }
            }
            Some(_) => {}
        }
    }

    /// True while a list has more items: neither its `)` nor the end of the file is next.
    pub(super) fn more(&mut self) -> bool {
        !matches!(self.peek().tok, Tok::RParen | Tok::Eof)
    }

    pub(super) fn at(&mut self, tok: Tok) -> bool {
        self.peek().tok == tok
    }

    pub(super) fn text(&self, span: Span) -> &'a str {
        &self.text[span.start..span.end]
    }

    /// The lower-cased name of a token.
    pub(super) fn name_of(&self, t: Token) -> Name {
        Name {
            name: self.text(t.span).to_ascii_lowercase(),
            span: t.span,
        }
    }

    // -----------------------------------------------------------------------------------------
    // Lists

    /// Consumes the `(` of a list (the caller has checked it is there). Inside a domain
    /// element, a `(` that starts the next element is not consumed: the element was not closed.
    pub(super) fn open(&mut self) -> PResult<Span> {
        if self.next_is_element() {
            return Err(self.element_not_closed());
        }
        let t = self.bump();
        debug_assert_eq!(t.tok, Tok::LParen);
        if self.opens.len() >= MAX_DEPTH {
            self.report(
                Diagnostic::error(
                    "aerie::syntax::nesting_too_deep",
                    format!("lists nested more than {MAX_DEPTH} deep"),
                )
                .with_label(t.span, "this list is too deep")
                .with_help("JSHOP2 domains and problems nest a few levels; check the brackets"),
            );
            return Err(Stop::Abort);
        }
        self.opens.push(Open {
            span: t.span,
            col: t.span.start - self.line_start,
            items_col: None,
        });
        Ok(t.span)
    }

    /// The `(` of the innermost open list.
    pub(super) fn opener(&self) -> Span {
        self.opens.last().map_or_else(Span::default, |o| o.span)
    }

    /// True when `(:operator`, `(:method` or `(:-` comes next inside a domain element.
    fn next_is_element(&mut self) -> bool {
        self.element_depth.is_some_and(|d| self.opens.len() > d)
            && self.at(Tok::LParen)
            && matches!(
                self.peek2().tok,
                Tok::Colon(ColonWord::Operator | ColonWord::Method | ColonWord::Axiom)
            )
    }

    /// Marks the start of a domain element (`kind`: operator, method, axiom) at `start`.
    pub(super) fn start_element(&mut self, start: Span, kind: &'static str) {
        self.element = Some((start, kind));
    }

    fn element_not_closed(&mut self) -> Stop {
        let next = self.peek();
        let second = self.peek2().span;
        let keyword = self.text(second).to_string();
        let (start, kind) = self.element.unwrap_or((self.opener(), "element"));
        let d = Diagnostic::error(
            "aerie::syntax::element_not_closed",
            format!("the {kind} is not closed before the next element `({keyword}` starts"),
        )
        .with_label(next.span, "the next element starts here")
        .with_label(start, format!("this {kind} is still open"))
        .with_help(format!(
            "a `)` is missing in this {kind}; the next element is read on its own"
        ));
        self.report_bracket_error(d);
        if self.errors >= MAX_ERRORS {
            Stop::Abort
        } else {
            Stop::Resync
        }
    }

    /// Consumes the `)` closing the innermost open list, described as `what` in errors, and
    /// returns the span of the whole list.
    pub(super) fn close(&mut self, what: &str) -> PResult<Span> {
        let opener = self.opener();
        let t = self.peek();
        match t.tok {
            Tok::RParen => {
                self.bump();
                self.opens.pop();
                Ok(Span::new(opener.start, t.span.end))
            }
            Tok::Eof => Err(self.unclosed(opener, what)),
            Tok::Error(_) => Err(Stop::Recover),
            _ if self.next_is_element() => Err(self.element_not_closed()),
            _ => {
                let found = self.describe(t);
                Err(self.error(
                    Diagnostic::error(
                        "aerie::syntax::expected_close",
                        format!("expected `)` to close {what}, found {found}"),
                    )
                    .with_label(t.span, "expected `)` here")
                    .with_label(opener, format!("{what} starts here")),
                ))
            }
        }
    }

    fn unclosed(&mut self, opener: Span, what: &str) -> Stop {
        if self.errors > 0 {
            // An earlier error (a skipped element) is the likely cause of the imbalance.
            return Stop::Abort;
        }
        let end = self.last_end;
        self.report_bracket_error(
            Diagnostic::error(
                "aerie::syntax::unclosed_list",
                format!("unclosed list: {what} is never closed"),
            )
            .with_label(opener, "this `(` has no matching `)`")
            .with_label(Span::new(end, end), "expected `)` here, at the latest"),
        );
        Stop::Abort
    }

    /// Runs `f`; when it fails with a reported error, skips the rest of the list it was in (or
    /// the one offending token) and returns `None`, so the caller can go on with the next item.
    /// Run at the level of a domain's elements, it also takes the next element that started
    /// inside a broken one (`Stop::Resync`).
    pub(super) fn recovering<T>(
        &mut self,
        f: impl FnOnce(&mut Self) -> PResult<T>,
    ) -> PResult<Option<T>> {
        let (nest, opens) = (self.nest, self.opens.len());
        match f(self) {
            Ok(v) => Ok(Some(v)),
            Err(Stop::Abort) => Err(Stop::Abort),
            Err(Stop::Resync) if self.element_depth == Some(opens) => {
                self.opens.truncate(opens);
                self.nest = nest;
                Ok(None)
            }
            Err(Stop::Resync) => Err(Stop::Resync),
            Err(Stop::Recover) => {
                if self.nest == nest && !matches!(self.peek().tok, Tok::RParen | Tok::Eof) {
                    self.bump();
                }
                while self.nest > nest {
                    if self.at(Tok::Eof) || self.errors >= MAX_ERRORS {
                        // The error already reported is the likely cause; the list it left
                        // open adds nothing.
                        return Err(Stop::Abort);
                    }
                    self.bump();
                }
                self.opens.truncate(opens);
                if self.errors >= MAX_ERRORS {
                    return Err(Stop::Abort);
                }
                Ok(None)
            }
        }
    }

    // -----------------------------------------------------------------------------------------
    // Names

    /// An `ID`, lower-cased; `role` says what it names, for errors.
    pub(super) fn id(&mut self, role: &str) -> PResult<Name> {
        let t = self.peek();
        match t.tok {
            Tok::Id => {
                self.bump();
                Ok(self.name_of(t))
            }
            _ => self.unexpected(role),
        }
    }

    pub(super) fn var(&mut self, role: &str) -> PResult<Var> {
        let t = self.peek();
        if t.tok != Tok::Var {
            return self.unexpected(role);
        }
        self.bump();
        let Name { name, span } = self.name_of(t);
        Ok(Var { name, span })
    }

    // -----------------------------------------------------------------------------------------
    // The file

    fn file(&mut self) -> PResult<File> {
        loop {
            let t = self.peek();
            match t.tok {
                Tok::LParen => break,
                Tok::Eof => {
                    self.report(
                        Diagnostic::error(
                            "aerie::syntax::empty_file",
                            "empty file: expected `(defdomain ...)` or `(defproblem ...)`",
                        )
                        .with_label(Span::new(0, 0), "nothing to read")
                        .with_help(
                            "a domain file is (defdomain NAME (ELEMENTS...)), a problem \
                                    file (defproblem NAME DOMAIN STATE TASKS)",
                        ),
                    );
                    return Err(Stop::Abort);
                }
                Tok::RParen => {
                    self.report(
                        Diagnostic::error(
                            "aerie::syntax::stray_close",
                            "stray `)` before the first form",
                        )
                        .with_label(t.span, "this `)` closes nothing"),
                    );
                    self.bump();
                }
                _ => return Err(self.wrong_top_level()),
            }
        }
        let file = match self.peek2().tok {
            Tok::Reserved(super::lexer::Reserved::Defdomain) => {
                self.open()?;
                File::Domain(self.domain()?)
            }
            Tok::Reserved(super::lexer::Reserved::Defproblem) => {
                self.open()?;
                File::Problem(self.problem()?)
            }
            _ => {
                self.open()?;
                return Err(self.wrong_top_level());
            }
        };
        self.trailing();
        Ok(file)
    }

    fn wrong_top_level(&mut self) -> Stop {
        let t = self.peek();
        if matches!(t.tok, Tok::Error(_)) {
            return Stop::Abort;
        }
        let found = self.describe(t);
        self.report(
            Diagnostic::error(
                "aerie::syntax::wrong_top_level",
                format!("expected `(defdomain` or `(defproblem`, found {found}"),
            )
            .with_label(t.span, "a file starts with `(defdomain` or `(defproblem`")
            .with_help(
                "a domain file is (defdomain NAME (ELEMENTS...)), a problem file \
                        (defproblem NAME DOMAIN STATE TASKS)",
            ),
        );
        Stop::Abort
    }

    /// JSHOP2 reads the first form and ignores the rest of the file; say so when there is a rest.
    fn trailing(&mut self) {
        let start = match (self.queued, self.ahead[0]) {
            (0, _) if self.lexer.at_end() => return,
            (0, _) => self.lexer.offset(),
            (_, t) if t.tok == Tok::Eof => return,
            (_, t) => t.span.start,
        };
        let end = self.text[start..]
            .find(['\n', '\r'])
            .map_or(self.text.len(), |i| start + i);
        self.report(
            Diagnostic::warning(
                "aerie::syntax::ignored_trailing_content",
                "text after the first form is ignored",
            )
            .with_label(Span::new(start, end), "ignored, as JSHOP2 ignores it")
            .with_help(
                "a file holds one defdomain or one defproblem; an extra `)` earlier can \
                        end the form too soon",
            ),
        );
    }
}
