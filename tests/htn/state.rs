//! The world state (`aerie::htn::State`): atoms in the order JSHOP2 keeps them (a deleted and
//! re-added atom moves to the end), undo back to a mark, and protections counted.

use aerie::htn::{State, Sym, Term};

fn a(x: u32) -> [Term; 1] {
    [Term::Sym(Sym(x))]
}

fn order(s: &State, p: Sym) -> Vec<u32> {
    s.atoms_of(p)
        .map(|args| match args[0] {
            Term::Sym(x) => x.0,
            _ => panic!(),
        })
        .collect()
}

#[test]
fn delete_then_add_moves_to_the_end_and_undo_restores_positions() {
    let p = Sym(0);
    let mut s = State::new();
    for x in [1, 2, 3] {
        assert!(s.add(p, &a(x)));
    }
    assert!(!s.add(p, &a(2)));
    let m = s.mark();
    assert!(s.del(p, &a(2)));
    assert!(s.add(p, &a(2)));
    assert_eq!(order(&s, p), [1, 3, 2]);
    assert!(s.del(p, &a(1)));
    assert!(!s.del(p, &a(9)));
    s.undo(m);
    assert_eq!(order(&s, p), [1, 2, 3]);
}

#[test]
fn protections_count() {
    let p = Sym(0);
    let mut s = State::new();
    s.add_protection(p, &a(1));
    s.add_protection(p, &a(1));
    assert!(s.del_protection(p, &a(1)));
    assert!(s.is_protected(p, &a(1)));
    let m = s.mark();
    assert!(s.del_protection(p, &a(1)));
    assert!(!s.is_protected(p, &a(1)));
    s.undo(m);
    assert!(s.is_protected(p, &a(1)));
}
