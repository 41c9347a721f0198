//! The JSHOP2 lexer (the tokens of `grammar/jshop2.ebnf`), written with nom 8 over `nom_locate` spans.
//!
//! The lexer is pull-based: [`Lexer::next_token`] returns one token at a time, so reading never
//! holds more than the syntax tree in memory. A lexical error is returned as a token
//! ([`Tok::Error`]) covering the offending text; the lexer then carries on after it, so the parser
//! decides whether to recover.

use super::ast::{Builtin, Span};
use nom::bytes::complete::{take_till, take_while};
use nom::character::complete::{char, digit1, one_of};
use nom::combinator::{cut, opt, recognize};
use nom::sequence::preceded;
use nom::{IResult, Parser};
use nom_locate::LocatedSpan;

/// The lexer's input: the source text with its byte offset.
pub type Input<'a> = LocatedSpan<&'a str>;

/// The value of `word` (matched case-insensitively) in a keyword table.
fn lookup<T: Copy>(table: &[(&'static str, T)], word: &str) -> Option<T> {
    table
        .iter()
        .find(|(w, _)| w.eq_ignore_ascii_case(word))
        .map(|&(_, v)| v)
}

/// The word of a keyword table's value.
fn word_of<T: PartialEq>(table: &[(&'static str, T)], value: T) -> &'static str {
    table
        .iter()
        .find(|(_, v)| *v == value)
        .map_or("", |(w, _)| w)
}

/// Words that cannot be identifiers (`grammar/jshop2.ebnf`), matched case-insensitively.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reserved {
    And,
    Assign,
    Call,
    Defdomain,
    Defproblem,
    DefProblemSet,
    Forall,
    Imply,
    Member,
    Nil,
    Not,
    Or,
    Stdlib,
}

impl Reserved {
    const ALL: [(&'static str, Reserved); 13] = [
        ("and", Reserved::And),
        ("assign", Reserved::Assign),
        ("call", Reserved::Call),
        ("defdomain", Reserved::Defdomain),
        ("defproblem", Reserved::Defproblem),
        ("def-problem-set", Reserved::DefProblemSet),
        ("forall", Reserved::Forall),
        ("imply", Reserved::Imply),
        ("member", Reserved::Member),
        ("nil", Reserved::Nil),
        ("not", Reserved::Not),
        ("or", Reserved::Or),
        ("stdlib", Reserved::Stdlib),
    ];

    fn lookup(word: &str) -> Option<Reserved> {
        lookup(&Self::ALL, word)
    }

    pub fn word(self) -> &'static str {
        word_of(&Self::ALL, self)
    }
}

/// The colon keywords; any other `:word` is a lexical error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColonWord {
    Axiom,
    First,
    Immediate,
    Method,
    Operator,
    Protection,
    SortBy,
    Unordered,
}

impl ColonWord {
    const ALL: [(&'static str, ColonWord); 8] = [
        (":-", ColonWord::Axiom),
        (":first", ColonWord::First),
        (":immediate", ColonWord::Immediate),
        (":method", ColonWord::Method),
        (":operator", ColonWord::Operator),
        (":protection", ColonWord::Protection),
        (":sort-by", ColonWord::SortBy),
        (":unordered", ColonWord::Unordered),
    ];

    fn lookup(word: &str) -> Option<ColonWord> {
        lookup(&Self::ALL, word)
    }

    pub fn word(self) -> &'static str {
        word_of(&Self::ALL, self)
    }
}

/// What went wrong in a lexical error token.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LexError {
    /// A character outside the grammar (`"`, `#`, `,`, non-ASCII, ...).
    Character(char),
    /// `1.` or `1e` not followed by a digit.
    Number,
    /// A `:word` that is not one of the colon keywords.
    ColonWord,
    /// `-` or `+` followed neither by a digit nor by whitespace.
    Sign(char),
}

/// A token kind. Names (`Id`, `OpId`, `Var`) carry no text: it is the token's span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tok {
    LParen,
    RParen,
    Dot,
    Id,
    OpId,
    Var,
    Num(f64),
    Op(Builtin),
    Reserved(Reserved),
    Colon(ColonWord),
    Error(LexError),
    Eof,
}

#[derive(Clone, Copy, Debug)]
pub struct Token {
    pub tok: Tok,
    pub span: Span,
}

fn is_ws(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\x0c' | '\r' | '\n')
}

/// Characters that may continue an `ID`, `OPID` or `VARID`.
pub fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '?' | '!' | '-')
}

/// `[-+]?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?`; a `.` or `e` after the digits commits, so `1.`
/// and `1e` followed by a non-digit fail (`Err::Failure`). Recognisers work on the bare text;
/// the lexer then advances its located input by the length they found.
fn number(i: &str) -> IResult<&str, &str> {
    recognize((
        opt(one_of("+-")),
        digit1,
        opt(preceded(char('.'), cut(digit1))),
        opt(preceded(one_of("eE"), cut((opt(one_of("+-")), digit1)))),
    ))
    .parse(i)
}

/// The length of a name: its first character (a letter, `_`, or the sigil `?`, `!`, `:`,
/// checked by the caller), then name characters.
fn name_len(s: &str) -> usize {
    let first = s.chars().next().map_or(0, char::len_utf8);
    let body: IResult<&str, &str> = take_while(is_name_char).parse(&s[first..]);
    first + body.map_or(0, |(_, body)| body.len())
}

/// A pull lexer over one source text.
pub struct Lexer<'a> {
    input: Input<'a>,
}

impl<'a> Lexer<'a> {
    /// A lexer at the start of `text`, after a UTF-8 byte order mark if there is one (editors
    /// on Windows write it; JSHOP2 would reject it, Aerie reads on).
    pub fn new(text: &'a str) -> Self {
        let mut input = Input::new(text);
        if text.starts_with('\u{FEFF}') {
            input = nom::Input::take_from(&input, '\u{FEFF}'.len_utf8());
        }
        Lexer { input }
    }

    pub fn offset(&self) -> usize {
        self.input.location_offset()
    }

    /// Skips whitespace and comments; true when only trivia is left.
    pub fn at_end(&mut self) -> bool {
        self.skip_trivia();
        self.input.fragment().is_empty()
    }

    /// Skips whitespace and `;` comments (up to, not including, the next CR or LF). The complete
    /// `take_while`/`take_till` parsers cannot fail.
    fn skip_trivia(&mut self) {
        while let Ok((rest, _)) = take_while::<_, _, ()>(is_ws).parse(self.input) {
            self.input = rest;
            if !rest.fragment().starts_with(';') {
                return;
            }
            if let Ok((rest, _)) = take_till::<_, _, ()>(|c| c == '\r' || c == '\n').parse(rest) {
                self.input = rest;
            }
        }
    }

    /// Consumes `len` bytes and returns a token of kind `tok` spanning them.
    fn take(&mut self, len: usize, tok: Tok) -> Token {
        let start = self.offset();
        // `len` is a byte length ending on a character boundary, from this input.
        let (rest, _) = nom::Input::take_split(&self.input, len);
        self.input = rest;
        Token {
            tok,
            span: Span::new(start, start + len),
        }
    }

    /// Consumes a name token and maps its text to a token kind.
    fn name(&mut self, kind: impl FnOnce(&str) -> Tok) -> Token {
        let text = *self.input.fragment();
        let len = name_len(text);
        let tok = kind(&text[..len]);
        self.take(len, tok)
    }

    pub fn next_token(&mut self) -> Token {
        self.skip_trivia();
        let rest = *self.input.fragment();
        let mut chars = rest.chars();
        let Some(c) = chars.next() else {
            let at = self.offset();
            return Token {
                tok: Tok::Eof,
                span: Span::new(at, at),
            };
        };
        let next = chars.next();
        match c {
            '(' => self.take(1, Tok::LParen),
            ')' => self.take(1, Tok::RParen),
            '.' => self.take(1, Tok::Dot),
            '0'..='9' => self.number(),
            '-' | '+' => match next {
                Some('0'..='9') => self.number(),
                // MINUS and PLUS consume the one whitespace character that must follow them.
                Some(w) if is_ws(w) => {
                    let op = if c == '-' {
                        Builtin::Minus
                    } else {
                        Builtin::Plus
                    };
                    let mut t = self.take(2, Tok::Op(op));
                    t.span.end = t.span.start + 1;
                    t
                }
                _ => self.take(1, Tok::Error(LexError::Sign(c))),
            },
            '?' => self.name(|_| Tok::Var),
            '!' if next == Some('=') => self.take(2, Tok::Op(Builtin::NotEqual)),
            '!' => self.name(|_| Tok::OpId),
            ':' => self
                .name(|w| ColonWord::lookup(w).map_or(Tok::Error(LexError::ColonWord), Tok::Colon)),
            'a'..='z' | 'A'..='Z' | '_' => {
                self.name(|w| Reserved::lookup(w).map_or(Tok::Id, Tok::Reserved))
            }
            '<' | '>' => {
                let eq = next == Some('=');
                let op = match (c, eq) {
                    ('<', false) => Builtin::Less,
                    ('<', true) => Builtin::LessEq,
                    ('>', false) => Builtin::More,
                    _ => Builtin::MoreEq,
                };
                self.take(1 + eq as usize, Tok::Op(op))
            }
            '=' => self.take(1, Tok::Op(Builtin::Equal)),
            '*' => self.take(1, Tok::Op(Builtin::Mul)),
            '/' => self.take(1, Tok::Op(Builtin::Div)),
            '^' => self.take(1, Tok::Op(Builtin::Pow)),
            other => self.take(other.len_utf8(), Tok::Error(LexError::Character(other))),
        }
    }

    fn number(&mut self) -> Token {
        match number(self.input.fragment()) {
            Ok((_, text)) => {
                // The lexer's syntax is a subset of what `f64::from_str` accepts.
                let value = text.parse::<f64>().unwrap_or(f64::NAN);
                self.take(text.len(), Tok::Num(value))
            }
            Err(_) => {
                // Cover the digits and the `.`/`e` that committed, up to the offending character.
                let len = bad_number_len(self.input.fragment());
                self.take(len, Tok::Error(LexError::Number))
            }
        }
    }
}

/// How many lists are still open at the end of `text`, counted on real tokens (so a `(` in a
/// `;` comment does not count): what a REPL needs to know whether the input is complete.
/// A stray `)` counts as closing nothing.
///
/// ```
/// use aerie::syntax::lexer::open_lists;
/// assert_eq!(open_lists("(defdomain d ( ; (((\n"), 2);
/// assert_eq!(open_lists("(a (b)) )"), 0);
/// ```
pub fn open_lists(text: &str) -> usize {
    let mut lexer = Lexer::new(text);
    let mut open = 0usize;
    loop {
        match lexer.next_token().tok {
            Tok::LParen => open += 1,
            Tok::RParen => open = open.saturating_sub(1),
            Tok::Eof => return open,
            _ => {}
        }
    }
}

/// The length of a malformed number: sign, digits, `.` or exponent marker and what follows up to
/// the first character that makes it wrong.
fn bad_number_len(s: &str) -> usize {
    let b = s.as_bytes();
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    if i < b.len() && b[i] == b'.' {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
    }
    if i < b.len() && matches!(b[i], b'e' | b'E') {
        i += 1;
        if i < b.len() && matches!(b[i], b'+' | b'-') {
            i += 1;
        }
    }
    i.max(1)
}
