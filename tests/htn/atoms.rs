//! A precondition atom whose arguments are lists with variables, some bound earlier in the
//! precondition, against the state's ground facts: it holds exactly when the fact matches the
//! template's instance (the prover matches the fact against the template and the bindings in
//! place, without making the instance). Checked through plans on every value, template and
//! binding of a small universe, against a matcher written here from the definition.

use aerie::htn::{Domain, Planner, Problem};
use aerie::syntax::Source;
use std::collections::HashMap;

/// A term as the test's matcher sees it: lists as pairs.
#[derive(Clone, Debug, PartialEq)]
enum T {
    Nil,
    Sym(String),
    Var(String),
    Pair(Box<T>, Box<T>),
}

/// Reads one term: `a`, `nil`, `?x`, `(a b . c)`, `((a) b)`.
fn read(text: &str) -> T {
    let spaced = text.replace('(', " ( ").replace(')', " ) ");
    let mut words = spaced.split_whitespace().peekable();
    fn term<'a>(w: &mut std::iter::Peekable<impl Iterator<Item = &'a str>>) -> T {
        match w.next().unwrap() {
            "(" => list(w),
            "nil" => T::Nil,
            v if v.starts_with('?') => T::Var(v.to_string()),
            s => T::Sym(s.to_string()),
        }
    }
    fn list<'a>(w: &mut std::iter::Peekable<impl Iterator<Item = &'a str>>) -> T {
        match *w.peek().unwrap() {
            ")" => {
                w.next();
                T::Nil
            }
            "." => {
                w.next();
                let tail = term(w);
                assert_eq!(w.next(), Some(")"));
                tail
            }
            _ => {
                let head = term(w);
                T::Pair(Box::new(head), Box::new(list(w)))
            }
        }
    }
    term(&mut words)
}

/// Whether the ground `value` matches `pattern` under `bound` (binding its free variables).
fn matches(value: &T, pattern: &T, bound: &mut HashMap<String, T>) -> bool {
    match pattern {
        T::Var(v) => match bound.get(v).cloned() {
            Some(b) => matches(value, &b, bound),
            None => {
                bound.insert(v.clone(), value.clone());
                true
            }
        },
        T::Pair(h, t) => match value {
            T::Pair(vh, vt) => matches(vh, h, bound) && matches(vt, t, bound),
            _ => false,
        },
        _ => value == pattern,
    }
}

#[test]
fn a_ground_value_matches_a_template_as_its_instance() {
    let values = [
        "(a b c)",
        "(a b)",
        "(a)",
        "(b c)",
        "(a b . x)",
        "((a) b)",
        "nil",
        "a",
    ];
    let templates = [
        "(?d . ?r)",
        "(?d ?e)",
        "(?d b . ?r)",
        "(a ?e)",
        "(?d . x)",
        "(?d ?e c)",
        // an item that is a list itself
        "((?d))",
    ];
    let ds = [None, Some("a"), Some("b"), Some("(a)")];
    let rs = [
        None,
        Some("(b c)"),
        Some("(c)"),
        Some("(b . ?z)"),
        Some("nil"),
        Some("x"),
    ];
    let es = [None, Some("b")];
    let mut methods = String::new();
    let mut cases = Vec::new();
    for t in templates {
        for d in ds {
            for r in rs {
                for e in es {
                    for (k, v) in values.iter().enumerate() {
                        let assign = |var: &str, value: Option<&str>| {
                            value.map_or(String::new(), |x| format!("(assign {var} {x}) "))
                        };
                        let i = cases.len();
                        methods.push_str(&format!(
                            "(:method (m{i}) ({}{}{}(v{k} {t})) ((!yes)))\n",
                            assign("?d", d),
                            assign("?r", r),
                            assign("?e", e)
                        ));
                        cases.push((t, d, r, e, *v));
                    }
                }
            }
        }
    }
    let text = format!("(defdomain d ((:operator (!yes) () () ())\n{methods}))");
    let domain = Domain::parse(&Source::new("d.jshop", text.as_str()))
        .unwrap_or_else(|d| panic!("{}", d.render()));
    let facts: String = values
        .iter()
        .enumerate()
        .map(|(k, v)| format!("(v{k} {v}) "))
        .collect();
    let (mut checked, mut held) = (0, 0);
    for (i, &(t, d, r, e, v)) in cases.iter().enumerate() {
        let mut bound = HashMap::new();
        for (var, value) in [("?d", d), ("?r", r), ("?e", e)] {
            if let Some(x) = value {
                bound.insert(var.to_string(), read(x));
            }
        }
        let want = matches(&read(v), &read(t), &mut bound);
        let problem = Problem::parse(
            &Source::new(
                "p.jshop",
                format!("(defproblem p d ({facts}) ((m{i})))").as_str(),
            ),
            &domain,
        )
        .unwrap_or_else(|d| panic!("{}", d.render()));
        let solution = Planner::new(&domain).solve(&problem).unwrap();
        let got = !solution.plans.is_empty();
        assert_eq!(
            got, want,
            "{v} against {t} with ?d = {d:?}, ?r = {r:?}, ?e = {e:?}"
        );
        checked += 1;
        held += usize::from(got);
    }
    assert_eq!(checked, 7 * 4 * 6 * 2 * 8);
    // 216 of the 2,688 hold.
    assert!(
        held > checked / 20 && held < checked / 2,
        "{held} of {checked}"
    );
}
