//! Planner benchmarks (figures in `BENCHMARKS.md`):
//! - `conformance/*`: the JSHOP2 examples in the library (parse both files, plan, print);
//! - `process/*`: whole `aerie plan ... --format jshop2` processes on the examples;
//! - `blocks/N`: blocks-world problems generated here for the JSHOP2 `blocks` domain;
//! - `logistics/N`: logistics problems with N packages for the JSHOP2 `logistics` domain.
//!
//! The JSHOP2 domains are read from `../shared/conformance/jshop2`; without that folder the
//! benchmarks say so and do nothing.

use aerie::htn::{Domain, Planner, Problem};
use aerie::syntax::Source;
use criterion::{BenchmarkId, Criterion, criterion_group};
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

#[path = "../tests/support/mod.rs"]
mod support;

/// A small deterministic generator (64-bit LCG), so every run plans the same problems.
struct Lcg(u64);

impl Lcg {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % n
    }
    fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            v.swap(i, self.below(i + 1));
        }
    }
}

/// Random towers of 1..=30 blocks (the JSHOP2 example has towers of 2 to 28).
fn towers(rng: &mut Lcg, n: usize) -> String {
    let mut blocks: Vec<usize> = (1..=n).collect();
    rng.shuffle(&mut blocks);
    let mut out = String::new();
    let mut i = 0;
    while i < n {
        let h = (1 + rng.below(30)).min(n - i);
        let t = &blocks[i..i + h];
        let _ = write!(out, "  (on-table b{})", t[0]);
        for w in t.windows(2) {
            let _ = write!(out, " (on b{} b{})", w[1], w[0]);
        }
        let _ = writeln!(out, " (clear b{})", t[h - 1]);
        i += h;
    }
    out
}

/// A blocks-world problem with `n` blocks, in the form of the JSHOP2 example.
fn blocks_problem(n: usize) -> String {
    let mut rng = Lcg(n as u64);
    let mut s = String::from("(defproblem problem blocks\n (\n");
    for b in 1..=n {
        let _ = writeln!(s, "  (block b{b})");
    }
    s += &towers(&mut rng, n);
    s += " )\n ((achieve-goals (\n";
    s += &towers(&mut rng, n);
    s += " ))))\n";
    s
}

/// A logistics problem with `p` packages over `2 + p/4` cities of three locations each.
fn logistics_problem(p: usize) -> String {
    let mut rng = Lcg(p as u64 + 7);
    let cities = 2 + p / 4;
    let planes = 1 + p / 10;
    let mut s = String::from("(defproblem problem logistics\n (\n");
    for k in 1..=planes {
        let _ = writeln!(s, "  (airplane-at plane{k} loc{}-1)", 1 + rng.below(cities));
    }
    for c in 1..=cities {
        let _ = writeln!(s, "  (airport loc{c}-1)\n  (truck truck{c}-1 city{c})");
        let _ = writeln!(s, "  (truck-at truck{c}-1 loc{c}-1)");
        for l in 1..=3 {
            let _ = writeln!(s, "  (in-city loc{c}-{l} city{c})");
        }
    }
    let loc = |rng: &mut Lcg| format!("loc{}-{}", 1 + rng.below(cities), 1 + rng.below(3));
    for k in 1..=p {
        let _ = writeln!(s, "  (obj-at package{k} {})", loc(&mut rng));
    }
    s += " )\n (:unordered\n";
    for k in 1..=p {
        let _ = writeln!(s, "  (obj-at package{k} {})", loc(&mut rng));
    }
    s += " ))\n";
    s
}

/// Parse, plan (first plan) and print, all in the library.
fn plan_text(domain: &str, problem: &str) -> String {
    let d = Domain::parse(&Source::new("domain", domain)).unwrap();
    let p = Problem::parse(&Source::new("problem", problem), &d).unwrap();
    let sol = Planner::new(&d).solve(&p).unwrap();
    sol.plans.iter().map(|pl| pl.jshop2(p.names())).collect()
}

fn read(dir: &Path, f: &str) -> String {
    std::fs::read_to_string(dir.join(f)).unwrap()
}

const EXAMPLES: &[(&str, &str, &str)] = &[
    ("basic", "basic/basic", "basic/problem"),
    ("blocks", "blocks/blocks", "blocks/problem"),
    ("forall", "forall/forall", "forall/problem"),
    ("logistics", "logistics/logistics", "logistics/problem"),
    ("madrts", "madrts/madrts", "madrts/problem"),
    ("oldblocks", "oldblocks/oldblocks", "oldblocks/problem"),
    (
        "propagation",
        "propagation/propagation",
        "propagation/problem",
    ),
    ("rover", "rover/rover", "rover/problem"),
];

fn conformance(c: &mut Criterion) {
    let Some(dir) = support::corpus::conformance_dir() else {
        return;
    };
    let mut g = c.benchmark_group("conformance");
    for &(name, dom, prob) in EXAMPLES {
        let (d, p) = (read(&dir, dom), read(&dir, prob));
        g.bench_function(name, |b| b.iter(|| plan_text(&d, &p)));
    }
    g.finish();
    let bin = aerie_binary();
    let mut g = c.benchmark_group("process");
    g.sample_size(20);
    for &(name, dom, prob) in EXAMPLES {
        g.bench_function(name, |b| {
            b.iter(|| {
                let out = Command::new(&bin)
                    .arg("plan")
                    .arg(dir.join(dom))
                    .arg(dir.join(prob))
                    .args(["--format", "jshop2"])
                    .output()
                    .unwrap();
                assert!(out.status.success());
            })
        });
    }
    g.finish();
}

/// The `aerie` binary that `process/*` runs, built first as `cargo build --release --bin aerie`
/// does, into the target folder of this benchmark (`target/release/deps/plan-HASH`): Cargo builds
/// the binaries of a crate for its own benchmarks only, and these are the workspace's other crate.
fn aerie_binary() -> PathBuf {
    let exe = std::env::current_exe().expect("the benchmark's path");
    let release = exe
        .parent()
        .and_then(Path::parent)
        .expect("in target/release/deps");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .args([
            "build",
            "--release",
            "--quiet",
            "--bin",
            "aerie",
            "--manifest-path",
        ])
        .arg(support::root().join("Cargo.toml"))
        .arg("--target-dir")
        .arg(release.parent().expect("a target folder"))
        .status()
        .expect("cargo runs");
    assert!(status.success(), "cargo build --release --bin aerie failed");
    release.join("aerie")
}

fn scaled(c: &mut Criterion) {
    let Some(dir) = support::corpus::conformance_dir() else {
        return;
    };
    let blocks = read(&dir, "blocks/blocks");
    let mut g = c.benchmark_group("blocks");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for n in [100, 300, 1000, 3000] {
        let p = blocks_problem(n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &p, |b, p| {
            b.iter(|| plan_text(&blocks, p))
        });
    }
    g.finish();
    let logistics = read(&dir, "logistics/logistics");
    let mut g = c.benchmark_group("logistics");
    g.sample_size(10);
    for n in [10, 50, 100, 200, 500] {
        let p = logistics_problem(n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &p, |b, p| {
            b.iter(|| plan_text(&logistics, p))
        });
    }
    g.finish();
}

criterion_group!(benches, conformance, scaled);

/// With `AERIE_BENCH_DUMP=DIR`, writes the generated problems (`blocks-N.jshop`,
/// `logistics-N.jshop`) to DIR instead of benchmarking, for whole-process measurements.
fn main() {
    if let Ok(dir) = std::env::var("AERIE_BENCH_DUMP") {
        let dir = Path::new(&dir);
        std::fs::create_dir_all(dir).unwrap();
        for n in [100, 300, 1000, 3000] {
            std::fs::write(dir.join(format!("blocks-{n}.jshop")), blocks_problem(n)).unwrap();
        }
        for n in [10, 50, 100, 200, 500] {
            let p = logistics_problem(n);
            std::fs::write(dir.join(format!("logistics-{n}.jshop")), p).unwrap();
        }
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
