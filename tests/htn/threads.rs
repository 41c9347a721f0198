//! One parsed domain planned on several threads at once: `Domain`, `Problem` and `Plan` are
//! `Send + Sync`, so an optimiser can plan candidate problems in parallel from one reading.

use aerie::htn::{Domain, Plan, Planner, Problem, Sym, Term};
use aerie::syntax::Source;
use rayon::prelude::*;
use std::path::Path;

fn send_sync<T: Send + Sync>() {}

#[test]
fn domains_problems_and_plans_cross_threads() {
    send_sync::<Domain>();
    send_sync::<Problem>();
    send_sync::<Plan>();
}

/// `Term::unshared`, a thread's own copy of shared terms: equal, and no list at any level
/// (nor the suffix a list shares with the list it was cut from) is the original's storage.
#[test]
fn an_unshared_term_is_equal_and_shares_no_list() {
    let inner = Term::list(vec![Term::Num(1.0), Term::Nil], Term::Sym(Sym(3)));
    let whole = Term::list(vec![Term::Sym(Sym(1)), inner, Term::Num(-0.5)], Term::Nil);
    let Term::List(l) = &whole else {
        panic!("a list")
    };
    // The list's suffix from its second item, sharing the whole list's items.
    let suffix = l.skip(1);
    for t in [&whole, &suffix] {
        let copy = t.unshared();
        assert_eq!(&copy, t);
        let (mut a, mut b) = (vec![t], vec![&copy]);
        let mut lists = 0;
        while let (Some(x), Some(y)) = (a.pop(), b.pop()) {
            if let (Term::List(x), Term::List(y)) = (x, y) {
                lists += 1;
                assert!(!std::ptr::eq(x.items(), y.items()), "{x:?} shared");
                assert_eq!(x.items().len(), y.items().len());
                a.extend(x.items());
                b.extend(y.items());
            }
        }
        assert_eq!(lists, 2, "both levels compared");
    }
}

#[test]
fn one_domain_plans_many_problems_on_rayon_threads() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let read = |p: &Path| Source::read(p).unwrap_or_else(|_| panic!("{}", p.display()));
    let domain = Domain::parse(&read(&root.join("domains/delivery.jshop"))).unwrap();
    // Fifteen problems of the repo's delivery domain: every non-empty subset of
    // problems/delivery.jshop's deliveries, in its order (each truck fetches or finds its
    // next package one road away, as the domain's methods need).
    let deliveries = [
        "(deliver p1 t1 b)",
        "(deliver p2 t2 d)",
        "(deliver p3 t1 c)",
        "(deliver p4 t2 a)",
    ];
    let problems: Vec<Problem> = (1..16)
        .map(|i: usize| {
            let tasks: Vec<&str> = (0..4)
                .filter(|k| i & (1 << k) != 0)
                .map(|k| deliveries[k])
                .collect();
            let text = format!(
                "(defproblem p{i} delivery\n\
                 ((truck t1) (truck t2) (package p1) (package p2) (package p3) (package p4)\n\
                 (at t1 a) (at t2 c) (at p1 a) (at p2 c) (at p3 b) (at p4 d)\n\
                 (road a b 10) (road b a 10) (road c d 5) (road d c 5)\n\
                 (road b c 7) (road c b 7) (road d a 6) (road a d 6))\n\
                 ({}))",
                tasks.join(" ")
            );
            Problem::parse(&Source::new(format!("p{i}.jshop"), text), &domain)
                .unwrap_or_else(|d| panic!("{}", d.render()))
        })
        .collect();
    let plan = |p: &Problem| {
        let plans = Planner::new(&domain).tree(true).solve(p).unwrap().plans;
        plans.into_iter().next().expect("a plan")
    };
    let alone: Vec<Plan> = problems.iter().map(plan).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap();
    let together: Vec<Plan> = pool.install(|| problems.par_iter().map(plan).collect());
    for ((a, b), p) in alone.iter().zip(&together).zip(&problems) {
        assert_eq!(a.jshop2(p.names()), b.jshop2(p.names()), "{}", p.name);
        assert_eq!(a.tree, b.tree, "{}", p.name);
    }
    // Plans made on other threads come back to this one.
    let texts: Vec<String> = pool.install(|| {
        together
            .par_iter()
            .zip(&problems)
            .map(|(plan, p)| plan.tree_text(&domain, p.names()).unwrap())
            .collect()
    });
    assert!(texts.iter().all(|t| t.contains("  = step 1")));
}

#[test]
fn a_panic_on_the_deep_stack_is_an_error_not_a_crash() {
    use aerie::htn::{DeepThread, ThreadError, on_deep_stack};
    let e = on_deep_stack(DeepThread::Planner, || -> usize { panic!("boom") }).unwrap_err();
    assert!(
        matches!(&e, ThreadError::Panicked { thread: DeepThread::Planner, details: Some(d) } if d == "boom"),
        "{e:?}"
    );
    let e = aerie::Error::from(e);
    assert_eq!(e.code(), "aerie::htn::thread_panic");
    let shown = e.render(false);
    assert!(
        shown.contains("the planner thread stopped on a bug in Aerie (it panicked: boom)"),
        "{shown}"
    );
    assert!(shown.contains("please report it"), "{shown}");
    // a formatted message is a `String`; a payload that is not text has no details
    let e = on_deep_stack(DeepThread::Repl, || panic!("step {}", 3)).unwrap_err();
    assert!(
        matches!(&e, ThreadError::Panicked { thread: DeepThread::Repl, details: Some(d) } if d == "step 3"),
        "{e:?}"
    );
    let e = on_deep_stack(DeepThread::Validation, || std::panic::panic_any(7_u8)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "the validation thread stopped on a bug in Aerie (it panicked)"
    );
    // the thread is named as the error names it
    let name = on_deep_stack(DeepThread::Repl, || {
        std::thread::current().name().map(str::to_string)
    });
    assert_eq!(name.unwrap().as_deref(), Some("REPL"));
    assert_eq!(on_deep_stack(DeepThread::Planner, || 7).unwrap(), 7);
}
