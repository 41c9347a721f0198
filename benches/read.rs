//! Reading speed and the planner's memory per fact (figures in `BENCHMARKS.md`):
//! - `read/*`: the JSHOP2 `blocks` domain and problem (from ../shared/conformance), each read
//!   from text to a syntax tree. Target: under 2 ms for both (JSHOP2 needs ~1.1 s to turn them
//!   into Java, plus ~3 s of javac).
//! - `big state/*`: a logistics problem with a large initial state ([`big_state_problem`]) read
//!   and lowered (`Problem::parse`), and read, lowered and planned.
//!
//! `cargo bench --bench read`. With `AERIE_BENCH_DUMP=DIR`, writes the big-state problem with
//! `AERIE_BENCH_FACTS` facts (default 3,300,000: about 100 MB) to `DIR/big-state-N.jshop`
//! instead of benchmarking, for whole-process measurements (`/usr/bin/time -v aerie plan`).

use aerie::htn::{Domain, Planner, Problem};
use aerie::syntax::{self, Source};
use criterion::{BenchmarkId, Criterion, criterion_group};
use std::fmt::Write;
use std::hint::black_box;
use std::path::Path;

#[path = "../tests/support/mod.rs"]
mod support;

fn read(c: &mut Criterion) {
    let Some(dir) = support::corpus::conformance_dir() else {
        return;
    };
    let dir = dir.join("blocks");
    let (domain, problem) = (
        Source::read(dir.join("blocks")).unwrap(),
        Source::read(dir.join("problem")).unwrap(),
    );
    let mut group = c.benchmark_group("read");
    group.bench_function("blocks domain", |b| {
        b.iter(|| syntax::parse_domain(black_box(&domain)).unwrap())
    });
    group.bench_function("blocks problem", |b| {
        b.iter(|| syntax::parse_problem(black_box(&problem)).unwrap())
    });
    group.bench_function("blocks domain + problem", |b| {
        b.iter(|| {
            let d = syntax::parse_domain(black_box(&domain)).unwrap();
            let p = syntax::parse_problem(black_box(&problem)).unwrap();
            (d, p)
        })
    });
    group.finish();
}

/// A problem for JSHOP2's `logistics` domain whose initial state has about `facts` facts, all
/// of predicates the domain uses (so none is dropped), 36 bytes each on average: `facts / 160`
/// cities of three locations (one an airport) with a truck each, a plane per 50 cities, and
/// packages (`(obj-at package7 loc12-3)`) for the rest. The task list delivers 20 packages,
/// spread over the whole state, to a location of another city (`:unordered`, as JSHOP2's
/// example): 184 steps, each query indexed, so reading and lowering dominate.
pub fn big_state_problem(facts: usize) -> String {
    let cities = (facts / 160).max(2);
    let planes = 1 + cities / 50;
    let packages = facts.saturating_sub(6 * cities + planes).max(20);
    let loc = |k: usize| format!("loc{}-{}", 1 + k % cities, 1 + (k / cities) % 3);
    let mut s = String::with_capacity(36 * facts + 4096);
    s += "(defproblem big-state logistics\n (\n";
    for k in 0..planes {
        let _ = writeln!(s, "  (airplane-at plane{} loc{}-1)", k + 1, 1 + 50 * k);
    }
    for c in 1..=cities {
        let _ = writeln!(s, "  (airport loc{c}-1)\n  (truck truck{c} city{c})");
        let _ = writeln!(s, "  (truck-at truck{c} loc{c}-1)");
        for l in 1..=3 {
            let _ = writeln!(s, "  (in-city loc{c}-{l} city{c})");
        }
    }
    for k in 0..packages {
        let _ = writeln!(s, "  (obj-at package{} {})", k + 1, loc(k * 7919));
    }
    s += " )\n (:unordered\n";
    for g in 0..20 {
        let k = g * (packages / 20);
        let _ = writeln!(s, "  (obj-at package{} {})", k + 1, loc(k * 7919 + 1));
    }
    s += " ))\n";
    s
}

fn big_state(c: &mut Criterion) {
    let Some(dir) = support::corpus::conformance_dir() else {
        return;
    };
    let domain = Source::read(dir.join("logistics/logistics")).unwrap();
    let d = Domain::parse(&domain).unwrap();
    let mut g = c.benchmark_group("big state");
    g.sample_size(10);
    for facts in [10_000, 100_000] {
        let problem = Source::new("big-state", big_state_problem(facts));
        g.bench_with_input(BenchmarkId::new("read", facts), &problem, |b, p| {
            b.iter(|| Problem::parse(black_box(p), &d).unwrap())
        });
        g.bench_with_input(
            BenchmarkId::new("read and plan", facts),
            &problem,
            |b, p| {
                b.iter(|| {
                    let p = Problem::parse(black_box(p), &d).unwrap();
                    let sol = Planner::new(&d).solve(&p).unwrap();
                    assert_eq!(sol.plans[0].steps.len(), 184);
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, read, big_state);

fn main() {
    if let Ok(dir) = std::env::var("AERIE_BENCH_DUMP") {
        let facts = std::env::var("AERIE_BENCH_FACTS").map_or(3_300_000, |n| {
            n.parse().expect("AERIE_BENCH_FACTS: a number")
        });
        let dir = Path::new(&dir);
        std::fs::create_dir_all(dir).unwrap();
        let path = dir.join(format!("big-state-{facts}.jshop"));
        std::fs::write(&path, big_state_problem(facts)).unwrap();
        eprintln!("wrote {}", path.display());
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
