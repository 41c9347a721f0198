//! A precondition's query on the state finds every atom that matches it, in the state's order,
//! whatever the predicate's size (a few atoms are scanned, a few more compared in place, more
//! indexed by their constants): on random atoms of constants, numbers (`0` and `-0` equal),
//! NIL, variables and lists, some deleted, against matching written here from the definition.

use crate::support::candidates::Rng;
use aerie::htn::{Domain, PlanCount, Planner, Problem};
use aerie::syntax::Source;

/// A domain whose operator `!make` adds the atoms `added` (an initial state holds no
/// variables) and `!remove` deletes `removed`, with `!see ?t` and `methods`.
fn domain(added: &str, removed: &str, methods: &str) -> Domain {
    let text = format!(
        "(defdomain d ((:operator (!see ?t) () () ())
          (:operator (!make) () () ({added}))
          (:operator (!remove) () ({removed}) ())
          {methods}))"
    );
    Domain::parse(&Source::new("d.jshop", text.as_str()))
        .unwrap_or_else(|d| panic!("{}", d.render()))
}

/// The step `task` adds to each plan of `(!make) (!remove) (task)`, all plans in order.
fn found(domain: &Domain, task: &str) -> Vec<String> {
    let text = format!("(defproblem p d () ((!make) (!remove) ({task})))");
    let problem = Problem::parse(&Source::new("p.jshop", text.as_str()), domain)
        .unwrap_or_else(|d| panic!("{}", d.render()));
    let solution = Planner::new(domain)
        .plans(PlanCount::All)
        .solve(&problem)
        .unwrap();
    solution
        .plans
        .iter()
        .map(|p| p.steps[2].text(problem.names()))
        .collect()
}

/// Value `k` of the universe: four constants, `0`, `-0`, `1`, NIL, a variable (a fresh one in
/// each atom), a list with a variable.
fn value(k: usize, atom: usize) -> String {
    match k {
        0..=3 => format!("s{k}"),
        4 => "0".into(),
        5 => "-0".into(),
        6 => "1".into(),
        7 => "nil".into(),
        8 => format!("?v{atom}"),
        _ => format!("(s0 ?w{atom})"),
    }
}

/// Whether an atom's argument (value `fact` of the universe) can be the query's constant
/// (value `query`, a constant, a number or NIL) there: the same constant, an equal number, or a
/// variable.
fn matches(query: usize, fact: usize) -> bool {
    let number = |k: usize| match k {
        4 | 5 => Some(0.0),
        6 => Some(1.0),
        _ => None,
    };
    match fact {
        8 => true,
        9 => false,
        _ => match (number(query), number(fact)) {
            (Some(a), Some(b)) => a == b,
            (None, None) => query == fact,
            _ => false,
        },
    }
}

#[test]
fn every_matching_atom_is_a_candidate_in_order() {
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let mut compared = 0;
    for round in 0..400usize {
        // The atoms `(p X Y tK)`, added in this order by `!make` (an initial state holds no
        // variables), then a quarter of the ground ones deleted by `!remove`.
        let n = round % 80;
        let mut atoms: Vec<(usize, usize, usize)> =
            (0..n).map(|k| (k, rng.below(10), rng.below(10))).collect();
        let text = |&(k, x, y): &(usize, usize, usize)| {
            format!("(p {} {} t{k})", value(x, k), value(y, k))
        };
        let added: String = atoms.iter().map(text).collect();
        let mut removed = String::new();
        for _ in 0..n / 4 {
            let at = rng.below(n + 1);
            if let Some(atom) = atoms.get(at).copied()
                && atom.1 < 8
                && atom.2 < 8
            {
                removed.push_str(&text(&atom));
                atoms.remove(at);
            }
        }
        // Eight queries `(p A B ?t)`: each of A, B a constant of the universe or a variable.
        let queries: Vec<[Option<usize>; 2]> = (0..8)
            .map(|_| [0, 1].map(|_| Some(rng.below(10)).filter(|&k| k < 8)))
            .collect();
        let methods: String = queries
            .iter()
            .enumerate()
            .map(|(j, q)| {
                let [a, b] = [(q[0], "?x"), (q[1], "?y")]
                    .map(|(k, var)| k.map_or(var.to_string(), |k| value(k, 0)));
                format!("(:method (q{j}) ((p {a} {b} ?t)) ((!see ?t)))\n")
            })
            .collect();
        let domain = domain(&added, &removed, &methods);
        for (j, query) in queries.iter().enumerate() {
            let got = found(&domain, &format!("q{j}"));
            let want: Vec<String> = atoms
                .iter()
                .filter(|&&(_, x, y)| {
                    [(query[0], x), (query[1], y)]
                        .iter()
                        .all(|&(q, f)| q.is_none_or(|q| matches(q, f)))
                })
                .map(|(k, _, _)| format!("(!see t{k})"))
                .collect();
            assert_eq!(got, want, "query {query:?} on {} atoms", atoms.len());
            compared += 1;
        }
    }
    assert_eq!(compared, 400 * 8);
}

#[test]
fn list_items_are_indexed_and_variables_stay_candidates() {
    // Matches of `(goal (on ?z 20))`: two lists, then a variable item, a shorter list with a
    // variable tail, a variable argument. A shorter proper list cannot match; nor can the
    // atoms after them, enough for the predicate to be indexed.
    let mut added: String = [(10, 20), (11, 21), (12, 20), (14, 22), (15, 23), (16, 24)]
        .iter()
        .map(|(x, y)| format!("(goal (on {x} {y}) a{x})"))
        .collect();
    added.push_str("(goal (on 13 ?a) b) (goal (on . ?b) c) (goal ?c d) (goal (on) e)");
    for x in 0..40 {
        added.push_str(&format!("(goal (off {} {}) f{x})", 100 + x, 200 + x));
    }
    let domain = domain(
        &added,
        "",
        "(:method (q) ((goal (on ?z 20) ?t)) ((!see ?t)))",
    );
    let seen = found(&domain, "q");
    assert_eq!(
        seen,
        [
            "(!see a10)",
            "(!see a12)",
            "(!see b)",
            "(!see c)",
            "(!see d)"
        ]
    );
}

#[test]
fn an_indexed_query_skips_non_matching_atoms_in_order() {
    // 60 atoms, a third of them with `k1` first: `(p k1 ?y)` finds those, in order.
    let added: String = (0..60)
        .map(|y| format!("(p k{} v{})", 1 + y % 3, 100 + y))
        .collect();
    let domain = domain(&added, "", "(:method (q) ((p k1 ?y)) ((!see ?y)))");
    let seen = found(&domain, "q");
    let want: Vec<String> = (0..60)
        .filter(|y| y % 3 == 0)
        .map(|y| format!("(!see v{})", 100 + y))
        .collect();
    assert_eq!(seen, want);
}
