//! Reporting: lexical errors, "expected X, found Y", missing parts, the error cap.

use super::{MAX_ERRORS, PResult, Parser, Stop, Suspect};
use crate::syntax::ast::Span;
use crate::syntax::diagnostic::Diagnostic;
use crate::syntax::lexer::{LexError, Tok, Token, is_name_char};

impl Parser<'_> {
    /// Records a diagnostic. Past [`MAX_ERRORS`] errors, further errors are dropped (the
    /// reader stops at the next chance) and one `too_many_errors` says so.
    pub(super) fn report(&mut self, d: Diagnostic) {
        if d.span()
            .is_some_and(|s| s.start > self.glued.start && s.start < self.glued.end)
        {
            return;
        }
        if d.is_error() {
            if self.errors >= MAX_ERRORS {
                return;
            }
            self.errors += 1;
        }
        let at = d.span();
        self.diags.push(d);
        if self.errors == MAX_ERRORS && self.diags.last().is_some_and(Diagnostic::is_error) {
            let mut stop = Diagnostic::advice(
                "aerie::syntax::too_many_errors",
                format!("stopped reading after {MAX_ERRORS} errors"),
            );
            if let Some(at) = at {
                stop = stop.with_label(at, "the last error read");
            }
            self.diags.push(stop);
        }
    }

    /// Reports an error and says how to go on.
    pub(super) fn error(&mut self, d: Diagnostic) -> Stop {
        self.report_bracket_error(d);
        if self.errors >= MAX_ERRORS {
            Stop::Abort
        } else {
            Stop::Recover
        }
    }

    /// Reports an error of the structure, naming the list the layout suspects of lacking its
    /// `)` when there is one before the error.
    pub(super) fn report_bracket_error(&mut self, mut d: Diagnostic) {
        let at = d.span().map_or(usize::MAX, |s| s.start);
        if let Suspect::Found { list, item } = self.suspect
            && item.start <= at
        {
            self.suspect = Suspect::Used;
            d = d
                .with_label(list, "this list may be missing its `)`")
                .with_label(item, "this line is indented as if the list had ended");
            if d.help.is_none() {
                d = d.with_help("a `)` at the end of the line before may be missing");
            }
        }
        self.report(d);
    }

    /// Forgets the layout's hint: a new element or problem part starts.
    pub(super) fn forget_suspect(&mut self) {
        self.suspect = Suspect::None;
    }

    /// A number glued to what follows it (`12abc`, `0x10`, `1_000`, `1.5.3`, `1-2`): an
    /// error, although JSHOP2 silently reads two tokens there (`12` then `abc`), because that
    /// reading is almost never what the author meant. Returns the glued run (the name
    /// characters, `.` and `+` after the number).
    pub(super) fn glued_number(&mut self, num: Span) -> Span {
        let end = self.text[num.end..]
            .find(|c: char| !(is_name_char(c) || matches!(c, '.' | '+')))
            .map_or(self.text.len(), |i| num.end + i);
        let (n, rest) = (self.text(num), &self.text[num.end..end]);
        let why = if rest.starts_with(['x', 'X']) && n.trim_start_matches(['+', '-']) == "0" {
            "JSHOP2 has no hexadecimal numbers"
        } else if rest.starts_with('_') {
            "JSHOP2 numbers have no `_` digit separators"
        } else {
            "a JSHOP2 number ends at the first character that cannot continue it"
        };
        self.report(
            Diagnostic::error(
                "aerie::syntax::number_then_name",
                format!("`{n}{rest}` is not a number"),
            )
            .with_label(
                Span::new(num.start, end),
                format!("JSHOP2 would read this as `{n}` followed by `{rest}`"),
            )
            .with_help(format!(
                "{why}: write the number alone (`{n}`), separate two tokens (`{n} {rest}`), \
                 or start a name with a letter"
            )),
        );
        Span::new(num.start, end)
    }

    pub(super) fn lex_error(&mut self, e: LexError, span: Span) {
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
                let opener = self.opener();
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
        let opener = self.opener();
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
}
