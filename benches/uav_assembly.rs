//! Planning with `domains/uav_assembly.jshop`, clean and after MTP, on the parsed domain and
//! problem (what one candidate of a planner-in-the-loop optimiser costs, issue 14):
//!
//! * the paper's mission with the paper's allocation
//!   (`tests/fixtures/uav_assembly/arcas11_paper.jshop`);
//! * a layered structure of 300 parts and 16 UAVs (`layered_problem` of
//!   `tests/support/uav_assembly.rs`).
//!
//! Run with `cargo bench --bench uav_assembly`.

use aerie::htn::{Domain, Planner, Problem};
use aerie::syntax::Source;
use aerie::temporal::read::{Layout, domain, problem, schedule};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

#[path = "../tests/support/uav_assembly.rs"]
#[allow(dead_code)]
mod uav_assembly_support;
use uav_assembly_support::layered_problem;

fn group(c: &mut Criterion, name: &str, psrc: &Source, samples: usize) {
    let dsrc = Source::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../domains/uav_assembly.jshop"
    ))
    .expect("domains/uav_assembly.jshop");
    let clean = Domain::parse(&dsrc).unwrap();
    let clean_problem = Problem::parse(psrc, &clean).unwrap();
    let (timed, m) = domain(&dsrc, true).unwrap();
    let timed_problem = problem(psrc, &timed, m.as_ref()).unwrap();
    let solve = |d: &Domain, p: &Problem| Planner::new(d).solve(p).unwrap().plans.remove(0);
    let (a, b) = (solve(&clean, &clean_problem), solve(&timed, &timed_problem));
    assert_eq!(a.steps.len(), b.steps.len());
    eprintln!(
        "{name}: {} steps; sequential time {}, makespan with MTP {}",
        a.steps.len(),
        a.cost,
        schedule(&b, &timed_problem, 0, &Layout::default()).makespan
    );
    let mut g = c.benchmark_group(name);
    g.sample_size(samples);
    g.bench_function("clean", |bch| {
        bch.iter(|| solve(black_box(&clean), &clean_problem))
    });
    g.bench_function("mtp", |bch| {
        bch.iter(|| solve(black_box(&timed), &timed_problem))
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    let arcas11 = Source::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/uav_assembly/arcas11_paper.jshop"
    ))
    .unwrap();
    group(c, "arcas11 paper allocation", &arcas11, 100);
    let layered = Source::new("layered", layered_problem(300, 16));
    group(c, "layered 300 parts 16 UAVs", &layered, 10);
}

criterion_group!(benches, bench);
criterion_main!(benches);
