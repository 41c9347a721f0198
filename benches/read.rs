//! Reading speed: the JSHOP2 `blocks` domain and problem (from ../shared/conformance), each
//! read from text to a syntax tree. Target: under 2 ms for both (JSHOP2 needs ~1.1 s to turn
//! them into Java, plus ~3 s of javac).
//!
//! `cargo bench --bench read`

use aerie::syntax::{self, Source};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

fn read(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/conformance/jshop2/blocks");
    let (Ok(domain), Ok(problem)) = (
        Source::read(dir.join("blocks")),
        Source::read(dir.join("problem")),
    ) else {
        eprintln!("skipped: {} is absent", dir.display());
        return;
    };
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

criterion_group!(benches, read);
criterion_main!(benches);
