//! Planning the paper's mission with `domains/uav_assembly.jshop`: the hand-written arcas11
//! problem with the paper's allocation (`tests/fixtures/uav_assembly/arcas11_paper.jshop`),
//! planned clean and after MTP, on the parsed domain and problem (what one candidate of a
//! planner-in-the-loop optimiser costs, issue 14). Run with `cargo bench --bench uav_assembly`.

use aerie::htn::{Domain, Planner, Problem};
use aerie::syntax::Source;
use aerie::temporal::Layout;
use aerie::temporal::read::{domain, problem, schedule};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let dsrc = Source::read("domains/uav_assembly.jshop").expect("run from the crate root");
    let psrc = Source::read("tests/fixtures/uav_assembly/arcas11_paper.jshop").unwrap();
    let clean = Domain::parse(&dsrc).unwrap();
    let clean_problem = Problem::parse(&psrc, &clean).unwrap();
    let (timed, m) = domain(&dsrc, true).unwrap();
    let timed_problem = problem(&psrc, &timed, m.as_ref()).unwrap();
    let solve = |d: &Domain, p: &Problem| Planner::new(d).solve(p).unwrap().plans.remove(0);
    let (a, b) = (solve(&clean, &clean_problem), solve(&timed, &timed_problem));
    assert_eq!(a.steps.len(), b.steps.len());
    eprintln!(
        "{} steps; sequential time {}, makespan with MTP {}",
        a.steps.len(),
        a.cost,
        schedule(&b, &timed_problem, 0, &Layout::default()).makespan
    );

    let mut g = c.benchmark_group("arcas11 paper allocation");
    g.bench_function("clean", |bch| {
        bch.iter(|| solve(black_box(&clean), &clean_problem))
    });
    g.bench_function("mtp", |bch| {
        bch.iter(|| solve(black_box(&timed), &timed_problem))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
