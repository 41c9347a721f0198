//! The recursive-descent parser over the token stream (SPEC §3, `grammar/jshop2.ebnf`).
//!
//! Every `(` the parser opens goes through [`Parser::open`], which bounds the nesting depth, so
//! recursion is never deeper than [`MAX_DEPTH`] lists (a 100,000-deep nesting of `(` is an error,
//! not a stack overflow). An error inside a domain element or a problem part is reported, the
//! rest of that element is skipped (bracket-balanced, iteratively) and parsing goes on, so one
//! file can yield several errors.

mod expr;
mod items;

use super::ast::{File, Name, Span, Var};
use super::diagnostic::Diagnostic;
use super::lexer::{LexError, Lexer, Tok, Token};

/// The deepest nesting of lists the reader accepts. JSHOP2's own examples nest less than 15.
pub const MAX_DEPTH: usize = 256;
/// After this many errors the reader stops.
const MAX_ERRORS: usize = 50;

/// Why a parse function gave up: `Recover` after a reported error (the caller skips the rest of
/// the element), `Abort` when nothing sensible can follow (end of file, too deep, too many errors).
#[derive(Debug)]
pub(super) enum Stop {
    Recover,
    Abort,
}

pub(super) type PResult<T> = Result<T, Stop>;

pub(super) struct Parser<'a> {
    text: &'a str,
    lexer: Lexer<'a>,
    /// Lexed tokens not consumed yet: `ahead[..queued]` (the grammar needs two).
    ahead: [Token; 2],
    queued: usize,
    /// Bracket nesting of the tokens consumed so far.
    nest: usize,
    /// The `(` of every list being parsed, innermost last.
    opens: Vec<Span>,
    /// The end of the last token consumed.
    last_end: usize,
    diags: Vec<Diagnostic>,
    errors: usize,
}

/// Parses one file: the first `defdomain` or `defproblem` form.
pub fn parse_file(text: &str) -> (Option<File>, Vec<Diagnostic>) {
    let mut p = Parser {
        text,
        lexer: Lexer::new(text),
        ahead: [Token {
            tok: Tok::Eof,
            span: Span::default(),
        }; 2],
        queued: 0,
        nest: 0,
        opens: Vec::new(),
        last_end: 0,
        diags: Vec::new(),
        errors: 0,
    };
    let file = match binary_at(text) {
        None => p.file().ok(),
        Some(at) => {
            p.report(
                Diagnostic::error(
                    "aerie::syntax::binary_file",
                    format!("this is not a text file: byte {at} is NUL or not UTF-8"),
                )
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
        self.last_end = t.span.end;
        match t.tok {
            Tok::LParen => self.nest += 1,
            Tok::RParen => self.nest = self.nest.saturating_sub(1),
            _ => {}
        }
        t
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

    /// Consumes the `(` of a list (the caller has checked it is there).
    pub(super) fn open(&mut self) -> PResult<Span> {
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
        self.opens.push(t.span);
        Ok(t.span)
    }

    /// Consumes the `)` closing the innermost open list, described as `what` in errors, and
    /// returns the span of the whole list.
    pub(super) fn close(&mut self, what: &str) -> PResult<Span> {
        let opener = *self.opens.last().expect("close without open");
        let t = self.peek();
        match t.tok {
            Tok::RParen => {
                self.bump();
                self.opens.pop();
                Ok(Span::new(opener.start, t.span.end))
            }
            Tok::Eof => Err(self.unclosed(opener, what)),
            Tok::Error(_) => Err(Stop::Recover),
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
        self.report(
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
    pub(super) fn recovering<T>(
        &mut self,
        f: impl FnOnce(&mut Self) -> PResult<T>,
    ) -> PResult<Option<T>> {
        let (nest, opens) = (self.nest, self.opens.len());
        match f(self) {
            Ok(v) => Ok(Some(v)),
            Err(Stop::Abort) => Err(Stop::Abort),
            Err(Stop::Recover) => {
                if self.nest == nest && !matches!(self.peek().tok, Tok::RParen | Tok::Eof) {
                    self.bump();
                }
                while self.nest > nest {
                    if self.at(Tok::Eof) {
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
    // Errors

    pub(super) fn report(&mut self, d: Diagnostic) {
        if d.is_error() {
            self.errors += 1;
        }
        self.diags.push(d);
    }

    /// Reports an error and says how to go on.
    pub(super) fn error(&mut self, d: Diagnostic) -> Stop {
        self.report(d);
        if self.errors >= MAX_ERRORS {
            self.report(Diagnostic::error(
                "aerie::syntax::too_many_errors",
                format!("stopped after {MAX_ERRORS} errors"),
            ));
            Stop::Abort
        } else {
            Stop::Recover
        }
    }

    fn lex_error(&mut self, e: LexError, span: Span) {
        let text = self.text(span);
        let d = match e {
            LexError::Character(c) => {
                let d = Diagnostic::error(
                    "aerie::syntax::invalid_character",
                    format!(
                        "the character {c:?} (U+{:04X}) is not allowed here",
                        c as u32
                    ),
                )
                .with_label(span, "not part of the JSHOP2 language");
                match c {
                    '"' => d.with_help("JSHOP2 has no strings; use a symbol such as `my-name`"),
                    '#' => d.with_help("comments start with `;` and run to the end of the line"),
                    ',' | '\'' | '`' => d.with_help("JSHOP2 has no Lisp quoting or commas"),
                    _ => d,
                }
            }
            LexError::Number => Diagnostic::error(
                "aerie::syntax::bad_number",
                format!("malformed number `{text}`"),
            )
            .with_label(span, "a digit must follow `.` or the exponent")
            .with_help("numbers are written 12, -3.5, 1.5e-3; `1.` and `1e` are incomplete"),
            LexError::ColonWord => Diagnostic::error(
                "aerie::syntax::unknown_keyword",
                format!("unknown keyword `{text}`"),
            )
            .with_label(span, "not a JSHOP2 keyword")
            .with_help(if text.eq_ignore_ascii_case(":ordered") {
                "task lists are ordered unless marked `:unordered`; drop `:ordered`"
            } else {
                "the keywords are :operator :method :- :first :sort-by :immediate :unordered \
                 :protection"
            }),
            LexError::Sign(c) => Diagnostic::error(
                "aerie::syntax::lone_sign",
                format!("`{c}` must be followed by a digit or by whitespace"),
            )
            .with_label(span, "write `(call - ?x 1)`, with a space after the sign")
            .with_help(format!(
                "`{c}` is the function `{c}` only when one whitespace character follows it"
            )),
        };
        self.report(d);
    }

    /// A short description of a token for "expected X, found Y".
    pub(super) fn describe(&self, t: Token) -> String {
        let text = self.text(t.span);
        match t.tok {
            Tok::LParen | Tok::RParen | Tok::Dot | Tok::Op(_) | Tok::Colon(_) => {
                format!("`{text}`")
            }
            Tok::Id => format!("the name `{text}`"),
            Tok::OpId => format!("the operator name `{text}`"),
            Tok::Var => format!("the variable `{text}`"),
            Tok::Num(_) => format!("the number `{text}`"),
            Tok::Reserved(_) => format!("the reserved word `{text}`"),
            Tok::Error(_) => format!("`{text}`"),
            Tok::Eof => "the end of the file".to_string(),
        }
    }

    /// Reports "expected `expected`, found <next token>".
    pub(super) fn unexpected<T>(&mut self, expected: &str) -> PResult<T> {
        Err(self.unexpected_with(expected, None))
    }

    pub(super) fn unexpected_with(&mut self, expected: &str, help: Option<&str>) -> Stop {
        let t = self.peek();
        match t.tok {
            Tok::Error(_) => Stop::Recover,
            Tok::Eof => {
                let opener = self.opens.last().copied().unwrap_or_default();
                self.unclosed(opener, "the list opened here")
            }
            Tok::Reserved(r) => {
                let d = Diagnostic::error(
                    "aerie::syntax::reserved_word",
                    format!(
                        "expected {expected}, found the reserved word `{}`",
                        r.word()
                    ),
                )
                .with_label(t.span, "reserved: cannot be used as a name")
                .with_help(help.unwrap_or(
                    "the reserved words are and assign call defdomain defproblem \
                     def-problem-set forall imply member nil not or stdlib",
                ));
                self.error(d)
            }
            _ => {
                let found = self.describe(t);
                let mut d = Diagnostic::error(
                    "aerie::syntax::unexpected_token",
                    format!("expected {expected}, found {found}"),
                )
                .with_label(t.span, format!("expected {expected}"));
                if let Some(h) = help {
                    d = d.with_help(h);
                }
                self.error(d)
            }
        }
    }

    /// Reports a mandatory part that is missing (the list closes too early).
    pub(super) fn missing<T>(&mut self, what: &str, help: &str) -> PResult<T> {
        let t = self.peek();
        if t.tok != Tok::RParen {
            return self.unexpected(what);
        }
        let opener = self.opens.last().copied().unwrap_or_default();
        Err(self.error(
            Diagnostic::error(
                "aerie::syntax::missing_part",
                format!("missing {what}: the list closes here"),
            )
            .with_label(t.span, format!("expected {what} before this `)`"))
            .with_label(opener, "in the list that starts here")
            .with_help(help),
        ))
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
