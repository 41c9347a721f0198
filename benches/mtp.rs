//! What Multi-Timeline Preprocessing costs: the two-truck delivery domain
//! (`domains/delivery.jshop`) scaled to 100 trucks and 1,000 deliveries, planned clean and
//! planned after MTP (goal: at most 2x), each on its parsed domain and problem and each
//! including reading them. Run with `cargo bench --bench mtp`.

use aerie::htn::{Domain, Planner, Problem};
use aerie::syntax::Source;
use aerie::temporal::Layout;
use aerie::temporal::read::{domain, problem, schedule};
use criterion::{Criterion, criterion_group, criterion_main};
use std::fmt::Write;
use std::hint::black_box;

/// Each truck has a region of three places joined by roads; package `j` goes, with truck
/// `j % trucks`, from one place of that region to the next.
pub fn delivery_problem(trucks: usize, packages: usize) -> String {
    let mut s = String::from("(defproblem delivery-scaled delivery\n  (");
    for t in 0..trucks {
        write!(s, "(truck t{t}) (at t{t} r{t}-0) ").unwrap();
        for (a, b, d) in [(0, 1, 10), (1, 2, 7), (2, 0, 5)] {
            write!(
                s,
                "(road r{t}-{a} r{t}-{b} {d}) (road r{t}-{b} r{t}-{a} {d}) "
            )
            .unwrap();
        }
        s.push('\n');
    }
    for p in 0..packages {
        let (t, from) = (p % trucks, (p / trucks) % 3);
        write!(s, "(package p{p}) (at p{p} r{t}-{from}) ").unwrap();
    }
    s.push_str(")\n  (");
    for p in 0..packages {
        let (t, from) = (p % trucks, (p / trucks) % 3);
        write!(s, "(deliver p{p} t{t} r{t}-{}) ", (from + 1) % 3).unwrap();
    }
    s.push_str("))\n");
    s
}

fn bench(c: &mut Criterion) {
    let dsrc = Source::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../domains/delivery.jshop"
    ))
    .expect("domains/delivery.jshop");
    let psrc = Source::new("delivery-scaled", delivery_problem(100, 1000));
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

    let mut g = c.benchmark_group("delivery 100 trucks 1000 deliveries");
    g.sample_size(10);
    g.bench_function("clean", |bch| {
        bch.iter(|| solve(black_box(&clean), &clean_problem))
    });
    g.bench_function("mtp", |bch| {
        bch.iter(|| solve(black_box(&timed), &timed_problem))
    });
    // the same as "mtp with preprocessing" without MTP: reading the domain and the problem
    g.bench_function("clean with reading", |bch| {
        bch.iter(|| {
            let d = Domain::parse(&dsrc).unwrap();
            let p = Problem::parse(&psrc, &d).unwrap();
            solve(&d, &p)
        })
    });
    g.bench_function("mtp with preprocessing", |bch| {
        bch.iter(|| {
            let (d, m) = domain(&dsrc, true).unwrap();
            let p = problem(&psrc, &d, m.as_ref()).unwrap();
            solve(&d, &p)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
