//! The JSHOP2 lexer (`aerie::syntax::lexer`) token by token, as JSHOP2's lexer splits the same
//! text: numbers, signs, names, keywords, comments, and the characters it refuses.

use aerie::syntax::ast::Builtin;
use aerie::syntax::lexer::{ColonWord, LexError, Lexer, Reserved, Tok};

fn kinds(s: &str) -> Vec<Tok> {
    let mut lx = Lexer::new(s);
    let mut out = Vec::new();
    loop {
        let t = lx.next_token();
        if t.tok == Tok::Eof {
            return out;
        }
        out.push(t.tok);
    }
}

#[test]
fn numbers_lex_as_jshop2_does() {
    assert_eq!(kinds("1abc"), [Tok::Num(1.0), Tok::Id]);
    assert_eq!(kinds("1e5x"), [Tok::Num(100000.0), Tok::Id]);
    assert_eq!(kinds("1.5.3"), [Tok::Num(1.5), Tok::Dot, Tok::Num(3.0)]);
    assert_eq!(kinds(".5"), [Tok::Dot, Tok::Num(5.0)]);
    assert_eq!(kinds("+1 -2.5E-1"), [Tok::Num(1.0), Tok::Num(-0.25)]);
    assert_eq!(kinds("1."), [Tok::Error(LexError::Number)]);
    assert_eq!(kinds("1else")[0], Tok::Error(LexError::Number));
    assert_eq!(kinds("1e+")[0], Tok::Error(LexError::Number));
}

#[test]
fn signs_need_one_whitespace() {
    assert_eq!(
        kinds("- ?x + 1"),
        [
            Tok::Op(Builtin::Minus),
            Tok::Var,
            Tok::Op(Builtin::Plus),
            Tok::Num(1.0)
        ]
    );
    assert_eq!(kinds("-?x")[0], Tok::Error(LexError::Sign('-')));
    assert_eq!(kinds("-)")[0], Tok::Error(LexError::Sign('-')));
}

#[test]
fn names_keywords_and_comments() {
    assert_eq!(
        kinds("? ! !!a != a-?b! ; comment (\n Member NIL :SORT-BY :-"),
        [
            Tok::Var,
            Tok::OpId,
            Tok::OpId,
            Tok::Op(Builtin::NotEqual),
            Tok::Id,
            Tok::Reserved(Reserved::Member),
            Tok::Reserved(Reserved::Nil),
            Tok::Colon(ColonWord::SortBy),
            Tok::Colon(ColonWord::Axiom),
        ]
    );
    assert_eq!(kinds(":ordered"), [Tok::Error(LexError::ColonWord)]);
    assert_eq!(
        kinds("\"x"),
        [Tok::Error(LexError::Character('"')), Tok::Id]
    );
    assert_eq!(kinds("é"), [Tok::Error(LexError::Character('é'))]);
    assert_eq!(kinds("\u{FEFF}(a)"), [Tok::LParen, Tok::Id, Tok::RParen]);
    assert_eq!(
        kinds("(\u{FEFF}")[1],
        Tok::Error(LexError::Character('\u{FEFF}'))
    );
    assert_eq!(kinds("<= < >= > = * / ^").len(), 8);
}
