//! Whole-process assembly planning (read the scene, analyse, search, simulate, preconditions)
//! on the paper's 11 parts, our ~30-part wall and tower, the 91-part pyramid, random stacks, an
//! aligned column of 16 cubes and a flat layer of 1,000 cubes side by side (issue 16: it took
//! 114 s). Goals on the 2-core machine: 11 parts < 50 ms, 30 parts < 0.5 s, 100 parts < 5 s.
//! Before timing, each case prints its number of stability checks and their median cost.

use aerie::assembly::{self, generate};
use aerie::scene;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn read(name: &str) -> (String, String) {
    let path = format!(
        "{}/../problems/{name}/scene.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("scene file");
    (name.to_string(), text)
}

/// 0.1 m cubes of 0.5 kg at the given centres.
fn cubes(centres: impl Iterator<Item = [f64; 3]>) -> String {
    centres
        .enumerate()
        .map(|(k, [x, y, z])| {
            format!("[[part]]\nname = \"c{k}\"\nshape = {{ box = [0.1, 0.1, 0.1] }}\nposition = [{x}, {y}, {z}]\nmass = 0.5\n")
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let column = cubes((0..16).map(|k| [0.0, 0.0, 0.05 + 0.1 * k as f64]));
    let flat = cubes((0..1000).map(|k| [0.1 * (k % 40) as f64, 0.1 * (k / 40) as f64, 0.05]));
    let cases = vec![
        ("arcas11".to_string(), scene::ARCAS11.to_string()),
        read("wall32"),
        read("tower30"),
        ("random30".to_string(), generate::random_stack(7, 30)),
        read("pyramid91"),
        ("random100".to_string(), generate::random_stack(7, 100)),
        ("column16".to_string(), column),
        ("flat1000".to_string(), flat),
    ];
    let mut group = c.benchmark_group("assemble");
    group.sample_size(10);
    for (name, text) in &cases {
        let plan = || {
            assembly::plan(&scene::parse(text, name, ".".as_ref()).expect("scene")).expect("plan")
        };
        let s = plan().stats;
        eprintln!(
            "{name}: {} parts, {} stability checks, median check {:.2} ms, one run {:.3} s",
            s.parts,
            s.checks,
            s.median_check * 1e3,
            s.seconds
        );
        group.bench_function(name.as_str(), |b| b.iter(|| black_box(plan())));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
