//! `AxiomTable`: which axioms are static and which keyed (found when the domain is lowered),
//! and searches that read their answers from the table plan exactly as searches that prove
//! them.

use aerie::htn::{AxiomTable, Domain, PlanCount, Planner, Problem, State, Sym, Term};
use aerie::mission::MissionDomain;
use aerie::syntax::Source;
use std::ops::ControlFlow;
use std::path::Path;

fn domain(text: &str) -> Domain {
    Domain::parse(&Source::new("d", text)).unwrap_or_else(|d| panic!("{}", d.render()))
}

fn problem(domain: &Domain, text: &str) -> Problem {
    Problem::parse(&Source::new("p", text), domain).unwrap_or_else(|d| panic!("{}", d.render()))
}

fn sym(p: &Problem, name: &str) -> Sym {
    p.symbols.get(name).unwrap_or_else(|| panic!("{name}"))
}

/// Those of the axiom predicates `names` that a table with `varying` predicates finds `kind`.
fn kinds(
    d: &Domain,
    names: &[&str],
    varying: &[&str],
    kind: fn(&AxiomTable, Sym) -> bool,
) -> Vec<String> {
    let get = |n: &str| d.symbols.get(n).unwrap_or_else(|| panic!("{n}"));
    let varying: Vec<Sym> = varying.iter().map(|n| get(n)).collect();
    let table = AxiomTable::new(d, &varying);
    names
        .iter()
        .filter(|n| kind(&table, get(n)))
        .map(|n| n.to_string())
        .collect()
}

fn statics(d: &Domain, names: &[&str], varying: &[&str]) -> Vec<String> {
    kinds(d, names, varying, AxiomTable::is_static)
}

fn keyed(d: &Domain, names: &[&str], varying: &[&str]) -> Vec<String> {
    kinds(d, names, varying, AxiomTable::is_keyed)
}

#[test]
fn static_axioms_read_only_facts_that_nothing_changes() {
    let d = domain(
        "(defdomain d (
          (:- (dist ?a ?b ?d) ((pos ?a ?x) (pos ?b ?y) (assign ?d (call - ?y ?x)))) ; static
          (:- (near ?a ?b) ((dist ?a ?b ?d) (call < ?d 5)))                      ; through dist
          (:- (here ?a) ((at ?a)))                                               ; at changes
          (:- (near_here ?b) ((here ?a) (near ?a ?b)))                           ; through here
          (:- (mine ?a) ((owner ?a me)))                                         ; owner varies
          (:- (odd ?a) ((pos ?a ?x) (call f ?x)))                                ; user function
          (:- (any ?a) ((assign ?g (pos ?a)) ?g))                                ; variable atom
          (:- (sorted ?a) (:sort-by ?x cmp ((pos ?a ?x))))                       ; comparator
          (:- (loop ?a) ((loop ?a)))                                             ; recursive, static
          (:operator (!go ?a ?b) ((at ?a) (near ?a ?b)) ((at ?a)) ((at ?b)))))",
    );
    let names = [
        "dist",
        "near",
        "here",
        "near_here",
        "mine",
        "odd",
        "any",
        "sorted",
        "loop",
    ];
    assert_eq!(
        statics(&d, &names, &["owner"]),
        ["dist", "near", "loop"],
        "static"
    );
    assert_eq!(
        statics(&d, &names, &[]),
        ["dist", "near", "mine", "loop"],
        "nothing varies"
    );
    assert_eq!(
        statics(&d, &names, &["pos"]),
        ["mine", "loop"],
        "pos varies"
    );
    // An effect that is a variable may change anything: nothing is static.
    let d = domain(
        "(defdomain d (
          (:- (near ?a ?b) ((road ?a ?b)))
          (:operator (!do ?effects) () () ?effects)))",
    );
    assert!(statics(&d, &["near"], &[]).is_empty());
    // A `forall` effect's atoms are changes too.
    let d = domain(
        "(defdomain d (
          (:- (near ?a ?b) ((road ?a ?b)))
          (:- (far ?a) ((pos ?a ?x)))
          (:operator (!close) () ((forall (?a ?b) ((road ?a ?b)) ((road ?a ?b)))) ())))",
    );
    assert_eq!(statics(&d, &["near", "far"], &[]), ["far"]);
}

/// Every plan of `part` from `state`, in order.
fn all_plans(planner: &Planner, p: &Problem, state: &mut State) -> Vec<String> {
    let mut plans = Vec::new();
    planner
        .solve_in(&p.parts[0], state, |plan| {
            plans.push(plan.jshop2(p.names()));
            ControlFlow::Continue(())
        })
        .unwrap();
    plans
}

/// Every plan of `tabled` and of `plain` from the problem's state with the varying `open`
/// facts `facts` in place of the problem's own `(open OWN)`: the same, in order; how many.
fn plans_agree(
    plain: &Planner,
    tabled: &Planner,
    p: &Problem,
    own: &str,
    facts: &[&str],
    round: usize,
) -> usize {
    let open = sym(p, "open");
    let state = || {
        let mut s = Planner::initial_state(&p.parts[0]);
        s.del(open, &[Term::Sym(sym(p, own))]);
        for f in facts {
            s.add(open, &[Term::Sym(sym(p, f))]);
        }
        s
    };
    let want = all_plans(plain, p, &mut state());
    let got = all_plans(tabled, p, &mut state());
    assert_eq!(got, want, "round {round}, open {facts:?}");
    want.len()
}

/// A static axiom with several answers per query, asked fully unbound, partially bound and
/// ground, under `:first` and `:sort-by`, in `not` and `forall`, through another static axiom;
/// planned in two searches with different facts of the varying `open`: every plan, in order,
/// is that of the search that proves it.
#[test]
fn the_same_static_axiom_in_two_searches_with_different_candidate_facts() {
    let d = domain(
        "(defdomain d (
          (:- (link ?a ?b ?w) first ((road ?a ?b ?w)) second ((road ?b ?a ?w)))
          (:- (link ?a ?b ?w) ((ferry ?a ?b) (assign ?w 9)))
          (:- (hop ?a ?c) ((link ?a ?b ?w) (link ?b ?c ?v) (call != ?a ?c)))
          (:- (exit ?a) (:first ((link ?a ?b ?w) (call > ?w 2))))
          (:method (tour ?a)
            walk ((link ?a ?b ?w) (open ?b)) ((!go ?a ?b ?w))
            hop ((hop ?a ?c) (open ?c) (not (link ?a ?c ?any))) ((!jump ?a ?c))
            cheapest (:sort-by ?w ((link ?x ?y ?w) (open ?y))) ((!go ?x ?y ?w))
            out ((exit ?a) (forall (?b ?w) ((link ?a ?b ?w)) ((call < ?w 10)))) ((!leave ?a)))
          (:operator (!go ?a ?b ?w) () () ())
          (:operator (!jump ?a ?c) () () ())
          (:operator (!leave ?a) () () ())))",
    );
    let p = problem(
        &d,
        "(defproblem p d ((road a b 3) (road b c 1) (road c a 4) (road d a 2) (ferry a e)
          (road e f 1) (open c)) ((tour a) (tour b) (tour e)))",
    );
    let open = sym(&p, "open");
    let table = AxiomTable::new(&d, &[open]);
    for pred in ["link", "hop", "exit"] {
        assert!(table.is_static(sym(&p, pred)), "{pred}");
    }
    let mut tabled = Planner::new(&d);
    tabled.plans(PlanCount::All).axiom_table(&table);
    let mut plain = Planner::new(&d);
    plain.plans(PlanCount::All);
    let mut seen = Vec::new();
    for round in 0..2 {
        for facts in [&["c"][..], &["b", "f"], &["a", "d", "e"], &[]] {
            seen.push(plans_agree(&plain, &tabled, &p, "c", facts, round));
        }
        assert!(!table.is_empty());
    }
    assert!(seen.iter().any(|&n| n > 1), "{seen:?}");
    // The second round asked nothing new.
    let kept = table.len();
    let mut s = Planner::initial_state(&p.parts[0]);
    all_plans(&tabled, &p, &mut s);
    assert_eq!(table.len(), kept);
}

/// The mission domain's static axioms: those that read neither the state the operators change
/// nor a candidate's `assigned` and `priority` facts; and its keyed ones.
#[test]
fn the_mission_domains_static_axioms() {
    let domain = MissionDomain::embedded().unwrap();
    let names = [
        "travel_time",
        "slower",
        "carry",
        "trip_left",
        "all_assembled",
        "next_part_with_priority",
        "next_part_without_dependencies",
        "next_part_with_dependencies_assembled",
        "unlocks",
    ];
    assert_eq!(
        statics(domain.timed(), &names, &["assigned", "priority"]),
        ["travel_time", "slower", "unlocks"]
    );
    // Those that read the parts assembled, which the operators change, but no candidate fact.
    assert_eq!(
        keyed(domain.timed(), &names, &["assigned", "priority"]),
        [
            "all_assembled",
            "next_part_without_dependencies",
            "next_part_with_dependencies_assembled"
        ]
    );
}

/// The five problems of BENCHMARKS.md's search figures, planned twice with one table (nothing
/// varies: the second search reads every answer of the first) and once without: the same
/// plans.
#[test]
fn the_five_benchmark_problems_plan_the_same_with_a_table() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared");
    let Some(ipc) = crate::support::ipc2002::corpus() else {
        return;
    };
    let conformance = root.join("conformance/jshop2/rover");
    let five = [
        (
            ipc.join("blocks/domain.jshop"),
            ipc.join("blocks/p03.jshop"),
        ),
        (
            ipc.join("logistic/domain.jshop"),
            ipc.join("logistic/p097.jshop"),
        ),
        (
            ipc.join("depots/domain.jshop"),
            ipc.join("depots/p22.jshop"),
        ),
        (
            ipc.join("satellite-simpletime/domain.jshop"),
            ipc.join("satellite-simpletime/hard-p13.jshop"),
        ),
        (conformance.join("rover"), conformance.join("problem")),
    ];
    let mut tabled_somewhere = false;
    for (dp, pp) in five {
        let read = |p: &Path| Source::read(p).unwrap_or_else(|_| panic!("{}", p.display()));
        let d = Domain::parse(&read(&dp)).unwrap_or_else(|e| panic!("{}", e.render()));
        let p = Problem::parse(&read(&pp), &d).unwrap_or_else(|e| panic!("{}", e.render()));
        let first = |planner: &Planner| {
            let mut state = Planner::initial_state(&p.parts[0]);
            let mut plan = None;
            planner
                .solve_in(&p.parts[0], &mut state, |found| {
                    plan = Some(found.jshop2(p.names()));
                    ControlFlow::Break(())
                })
                .unwrap();
            plan.unwrap_or_else(|| panic!("{}: a plan", pp.display()))
        };
        let want = first(&Planner::new(&d));
        let table = AxiomTable::new(&d, &[]);
        let mut tabled = Planner::new(&d);
        tabled.axiom_table(&table);
        for round in 0..2 {
            assert_eq!(first(&tabled), want, "{} round {round}", pp.display());
        }
        tabled_somewhere |= !table.is_empty();
    }
    assert!(
        tabled_somewhere,
        "no static axiom asked in the five problems"
    );
}

#[test]
fn keyed_axioms_read_facts_that_operators_change_and_none_that_vary() {
    let d = domain(
        "(defdomain d (
          (:- (dist ?a ?b ?d) ((pos ?a ?x) (pos ?b ?y) (assign ?d (call - ?y ?x)))) ; static
          (:- (here ?a) ((at ?a)))                                               ; at changes
          (:- (near_here ?b) ((here ?a) (dist ?a ?b ?d) (call < ?d 5)))          ; through here
          (:- (mine_here ?a) ((here ?a) (owner ?a me)))                          ; owner varies
          (:- (odd_here ?a) ((at ?a) (call f ?a)))                               ; user function
          (:- (seen ?a) ((at ?a)))                                               ; in a forall
          (:operator (!go ?a ?b) ((at ?a) (near_here ?b)) ((at ?a)) ((at ?b)))
          (:operator (!mark) () () ((forall (?a) ((seen ?a)) ((was ?a)))))))",
    );
    let names = ["dist", "here", "near_here", "mine_here", "odd_here", "seen"];
    assert_eq!(keyed(&d, &names, &["owner"]), ["here", "near_here"]);
    assert_eq!(
        keyed(&d, &names, &[]),
        ["here", "near_here", "mine_here"],
        "nothing varies"
    );
    assert_eq!(
        keyed(&d, &names, &["at"]),
        Vec::<String>::new(),
        "at varies"
    );
}

/// A keyed axiom (it reads `on`, which `!put` adds) asked fully unbound and partly bound, with
/// several answers and through a recursive one, in a search for every plan (it backtracks
/// into states it saw before), in searches with different facts of the varying `open`: every
/// plan, in order, is that of the search that proves it; a second round asks nothing new.
#[test]
fn a_keyed_axiom_in_searches_that_come_back_to_the_same_facts() {
    let d = domain(
        "(defdomain d (
          (:- (free ?x) ((block ?x) (not (on ?y ?x))))
          (:- (height ?x ?n)
            above ((on ?x ?y) (height ?y ?m) (assign ?n (call + ?m 1)))
            ground ((block ?x) (assign ?n 0)))
          (:method (build 0) () ())
          (:method (build ?k)
            ((free ?x) (free ?y) (call != ?x ?y) (open ?y) (height ?y ?h) (call < ?h 2))
            ((!put ?x ?y) (build (call - ?k 1))))
          (:operator (!put ?x ?y) () () ((on ?x ?y)))))",
    );
    let p = problem(
        &d,
        "(defproblem p d ((block a) (block b) (block c) (block d) (open a)) ((build 3)))",
    );
    let open = sym(&p, "open");
    let table = AxiomTable::new(&d, &[open]);
    for pred in ["free", "height"] {
        assert!(table.is_keyed(sym(&p, pred)), "{pred}");
    }
    let mut tabled = Planner::new(&d);
    tabled.plans(PlanCount::All).axiom_table(&table);
    let mut plain = Planner::new(&d);
    plain.plans(PlanCount::All);
    let mut seen = Vec::new();
    let mut kept = Vec::new();
    for round in 0..2 {
        for facts in [&["a", "b", "c", "d"][..], &["b", "c"], &["d"], &[]] {
            seen.push(plans_agree(&plain, &tabled, &p, "a", facts, round));
        }
        kept.push(table.len());
    }
    assert!(seen.iter().any(|&n| n > 10), "{seen:?}");
    assert!(kept[0] > 0 && kept[1] == kept[0], "{kept:?}");
}
