//! `:sort-by` gives every satisfier of its conjunction, stably sorted on the sort variable,
//! whichever way the prover gets there (the first conjunct's satisfiers sorted and the rest
//! proven for one at a time, or every satisfier collected first): on random states, for `<`
//! and `>`, a sort variable bound by the first conjunct or by a later one, and first
//! satisfiers whose value is not a number but which the rest refutes; against the sort
//! written here from the definition (nested loops in state order, then a stable sort).

use crate::support::candidates::Rng;
use aerie::htn::{Domain, PlanCount, Planner, Problem};
use aerie::syntax::Source;

/// The preconditions tried, each with the `(!see ?x ?y ?n)` it plans for every satisfier:
/// the sort variable `?n` bound by the first conjunct (then the rest filters and binds `?y`),
/// or by a later one (`?m` copied into it).
const SORTS: [&str; 4] = [
    "(:sort-by ?n ((w ?x ?n) (ok ?x ?y)))",
    "(:sort-by ?n > ((w ?x ?n) (ok ?x ?y) (not (bad ?y))))",
    "(:sort-by ?n ((w ?x ?m) (ok ?x ?y) (assign ?n ?m)))",
    "(:sort-by ?n > ((w ?x ?m) (not (bad ?x)) (ok ?x ?y) (assign ?n ?m)))",
];

/// A state: `(w X N)` facts (`None`: `(w q none)`, whose value is no number: no `ok` fact
/// names `q`), `(ok X Y)` facts and `(bad Y)` facts, each in the state's order.
struct Facts {
    w: Vec<(String, Option<i64>)>,
    ok: Vec<(String, String)>,
    bad: Vec<String>,
}

/// A random state: some X in two `w` facts, values with ties, sometimes `(w q none)`; none,
/// one or several `ok` facts per X.
fn facts(rng: &mut Rng) -> Facts {
    let xs = ["a", "b", "c", "d", "e"];
    let ys = ["y1", "y2", "y3", "a", "b"];
    let mut w = Vec::new();
    for _ in 0..rng.below(8) {
        let x = xs[rng.below(5)].to_string();
        let n = rng.below(4) as i64;
        if !w.contains(&(x.clone(), Some(n))) {
            w.push((x, Some(n)));
        }
    }
    if rng.below(2) == 0 {
        let at = rng.below(w.len() + 1);
        w.insert(at, ("q".to_string(), None));
    }
    let mut ok = Vec::new();
    for _ in 0..rng.below(10) {
        let pair = (xs[rng.below(5)].to_string(), ys[rng.below(5)].to_string());
        if !ok.contains(&pair) {
            ok.push(pair);
        }
    }
    let bad = ys
        .iter()
        .filter(|_| rng.below(4) == 0)
        .map(|y| y.to_string())
        .collect();
    Facts { w, ok, bad }
}

/// The plans the definition gives for sort `k` of [`SORTS`]: `(x y n)` for each `w` fact in
/// order, each `ok` fact of its `x` in order (the sort's filters applied), stably sorted on
/// `n`.
fn expected(k: usize, f: &Facts) -> Vec<String> {
    let mut found = Vec::new();
    for (x, n) in &f.w {
        if k == 3 && f.bad.contains(x) {
            continue;
        }
        for (ox, y) in &f.ok {
            if ox != x || (k == 1 && f.bad.contains(y)) {
                continue;
            }
            let n = n.expect("only q's value is no number, and no ok fact names q");
            found.push((x.clone(), y.clone(), n));
        }
    }
    let descending = k % 2 == 1;
    found.sort_by(|a, b| {
        if descending {
            b.2.cmp(&a.2)
        } else {
            a.2.cmp(&b.2)
        }
    });
    found
        .iter()
        .map(|(x, y, n)| format!("(!see {x} {y} {n}.0)"))
        .collect()
}

/// Every plan of `(m)` with the method `(:method (m) SORT ((!see ?x ?y ?n)))` in state `f`.
fn plans(sort: &str, f: &Facts) -> Vec<String> {
    let text = format!(
        "(defdomain d ((:operator (!see ?x ?y ?n) () () ()) (:method (m) {sort} ((!see ?x ?y ?n)))))"
    );
    let domain = Domain::parse(&Source::new("d.jshop", text.as_str()))
        .unwrap_or_else(|d| panic!("{}", d.render()));
    let mut facts = String::new();
    for (x, n) in &f.w {
        match n {
            Some(n) => facts += &format!("(w {x} {n}) "),
            None => facts += &format!("(w {x} none) "),
        }
    }
    for (x, y) in &f.ok {
        facts += &format!("(ok {x} {y}) ");
    }
    for y in &f.bad {
        facts += &format!("(bad {y}) ");
    }
    let text = format!("(defproblem p d ({facts}) ((m)))");
    let problem = Problem::parse(&Source::new("p.jshop", text.as_str()), &domain)
        .unwrap_or_else(|d| panic!("{}", d.render()));
    let solution = Planner::new(&domain)
        .plans(PlanCount::All)
        .solve(&problem)
        .unwrap_or_else(|e| panic!("{sort}: {e:?}"));
    solution
        .plans
        .iter()
        .map(|p| p.steps[0].text(problem.names()))
        .collect()
}

#[test]
fn sort_by_gives_every_satisfier_stably_sorted() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for case in 0..200 {
        let f = facts(&mut rng);
        for (k, sort) in SORTS.iter().enumerate() {
            assert_eq!(
                plans(sort, &f),
                expected(k, &f),
                "case {case}, {sort}: w {:?}, ok {:?}, bad {:?}",
                f.w,
                f.ok,
                f.bad
            );
        }
    }
}

/// A sort value that is no number, in a satisfier of the first conjunct that the rest does
/// not refute, is an error, as when every satisfier is collected first.
#[test]
fn a_sort_value_that_is_no_number_is_an_error() {
    let text = "(defdomain d ((:operator (!see ?x) () () ())
        (:method (m) (:sort-by ?n ((w ?x ?n) (ok ?x))) ((!see ?x)))))";
    let domain = Domain::parse(&Source::new("d.jshop", text)).unwrap();
    let text = "(defproblem p d ((w a 1) (w q none) (ok a) (ok q)) ((m)))";
    let problem = Problem::parse(&Source::new("p.jshop", text), &domain).unwrap();
    let Err(e) = Planner::new(&domain).solve(&problem) else {
        panic!("planned");
    };
    assert_eq!(
        e.diagnostic(None, "").code,
        "aerie::htn::sort_by_not_a_number"
    );
}
