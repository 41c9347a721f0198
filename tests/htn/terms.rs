//! Terms (`aerie::htn::Term`) as JSHOP2 has them: numbers printed as Java prints doubles, lists
//! normalised (a list's tail spliced into it) and compared by structure, unbound variables equal
//! to nothing, and terms printed as JSHOP2 prints them.

use aerie::htn::{Names, Show, Symbols, Term, java_double};

#[test]
fn java_doubles() {
    let cases = [
        (2.0, "2.0"),
        (-5.0, "-5.0"),
        (0.4, "0.4"),
        (67.5, "67.5"),
        (0.001, "0.001"),
        (1e-4, "1.0E-4"),
        (1e7, "1.0E7"),
        (12345678.9, "1.23456789E7"),
        (1e6, "1000000.0"),
        (0.0, "0.0"),
        (-0.0, "-0.0"),
        (1.0 / 3.0, "0.3333333333333333"),
        (f64::INFINITY, "Infinity"),
        (f64::NAN, "NaN"),
    ];
    for (d, s) in cases {
        assert_eq!(java_double(d), s, "{d}");
    }
}

#[test]
fn lists_are_normalised_and_compare_structurally() {
    let mut s = Symbols::default();
    let (a, b, c) = (s.intern("a"), s.intern("b"), s.intern("c"));
    let bc = Term::list(vec![Term::Sym(b), Term::Sym(c)], Term::Nil);
    let abc = Term::list(vec![Term::Sym(a)], bc);
    let flat = Term::list(vec![Term::Sym(a), Term::Sym(b), Term::Sym(c)], Term::Nil);
    assert_eq!(abc, flat);
    assert!(Term::Num(1.0) == Term::Num(1.0));
    assert!(Term::Var(0) != Term::Var(0));
    let names = Names {
        symbols: &s,
        functions: &[],
        domain: "d",
    };
    let dotted = Term::list(vec![Term::Sym(a), Term::Sym(b)], Term::Sym(c));
    assert_eq!(Show(&dotted, names).to_string(), "(a b . c)");
    assert_eq!(Show(&Term::Nil, names).to_string(), "NIL");
}
