//! Helpers shared by the test binaries (each includes this module with `#[path]` and uses a
//! part of it).
#![allow(dead_code)]

pub mod candidates;
pub mod corpus;
pub mod fuzz_gantt;
pub mod fuzz_plan;
pub mod fuzz_read;
pub mod fuzz_repl;
pub mod ipc2002;
pub mod shared;
pub mod svg;
pub mod uav_assembly;

use std::path::Path;

/// The repository's root, where `problems/`, `tests/` and `../shared` are found from: the
/// manifest's folder, or its parent for the benchmarks' crate (`benches/Cargo.toml`), which
/// includes these helpers too.
pub fn root() -> &'static Path {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    if env!("CARGO_PKG_NAME") == "aerie-bench" {
        manifest.parent().expect("benches/ is in the repository")
    } else {
        manifest
    }
}

/// A timed step of a schedule, written by hand: `d` seconds from `start`, on `rows`.
pub fn timed_step(
    index: usize,
    op: &str,
    args: &[&str],
    start: f64,
    d: f64,
    rows: &[&str],
) -> aerie::temporal::TimedStep {
    aerie::temporal::TimedStep {
        index,
        operator: op.into(),
        args: args.iter().map(|s| s.to_string()).collect(),
        start,
        duration: d,
        end: start + d,
        rows: rows.iter().map(|s| s.to_string()).collect(),
        label: None,
        group: None,
    }
}

/// A closed ring (torus, radii 0.3 and 0.1 m) lying flat, centred on the origin, of `n` x `n / 2`
/// quads, as an OBJ file.
pub fn ring_obj(n: usize) -> String {
    let m = n / 2;
    let tau = std::f64::consts::TAU;
    let mut text = String::new();
    for k in 0..n * m {
        let (a, b) = (
            tau * (k / m) as f64 / n as f64,
            tau * (k % m) as f64 / m as f64,
        );
        let r = 0.3 + 0.1 * b.cos();
        text.push_str(&format!(
            "v {} {} {}\n",
            r * a.cos(),
            r * a.sin(),
            0.1 * b.sin()
        ));
    }
    let at = |i: usize, j: usize| (i % n) * m + j % m + 1;
    for k in 0..n * m {
        let (i, j) = (k / m, k % m);
        text.push_str(&format!(
            "f {} {} {}\nf {} {} {}\n",
            at(i, j),
            at(i + 1, j),
            at(i + 1, j + 1),
            at(i, j),
            at(i + 1, j + 1),
            at(i, j + 1)
        ));
    }
    text
}
