//! One parsed domain planned on several threads at once: `Domain`, `Problem` and `Plan` are
//! `Send + Sync`, so an optimiser can plan candidate problems in parallel from one reading.

use aerie::htn::{Domain, Plan, Planner, Problem};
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

#[test]
fn one_domain_plans_many_problems_on_rayon_threads() {
    let Some(dir) = crate::support::ipc2002::corpus() else {
        return;
    };
    let folder = dir.join("logistic");
    let read = |p: &Path| Source::read(p).unwrap_or_else(|_| panic!("{}", p.display()));
    let domain = Domain::parse(&read(&folder.join("domain.jshop"))).unwrap();
    let mut files: Vec<_> = std::fs::read_dir(&folder)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "jshop") && !p.ends_with("domain.jshop"))
        .collect();
    files.sort();
    files.truncate(16);
    assert!(files.len() >= 8, "logistic problems");
    let problems: Vec<Problem> = files
        .iter()
        .map(|f| Problem::parse(&read(f), &domain).unwrap())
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
    let e = aerie::htn::on_deep_stack("test", || -> usize { panic!("boom") }).unwrap_err();
    let e = aerie::Error::from(e);
    assert_eq!(e.code(), "aerie::htn::thread_panic");
    let shown = e.render(false);
    assert!(shown.contains("the test thread panicked: boom"), "{shown}");
    assert!(shown.contains("a bug in Aerie"), "{shown}");
    assert_eq!(aerie::htn::on_deep_stack("test", || 7).unwrap(), 7);
}
