//! Seeded random stable stacks, for tests and benchmarks: boxes of random sizes and masses in
//! columns on a grid, each box on the ground or on top of a column, shifted sideways by at most
//! a fifth of the box below so that every column stands. The result is scene TOML text, so
//! it goes through the same reader as any scene.

use std::fmt::Write;

/// SplitMix64: a tiny, well-known generator; a seed always gives the same scene.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `lo..hi`.
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

struct Column {
    x: f64,
    y: f64,
    top: f64,
    count: usize,
    min_half: f64,
}

const MAX_HEIGHT: usize = 5;

/// A scene of `parts` boxes in random stable columns (`seed` picks the scene).
pub fn random_stack(seed: u64, parts: usize) -> String {
    let mut rng = Rng(seed);
    let columns = parts.div_ceil(4).max(1);
    let side = (columns as f64).sqrt().ceil() as usize;
    let mut stacks: Vec<Column> = Vec::new();
    let mut out =
        format!("name = \"random stack {seed} ({parts} parts)\"\n\n[ground]\nfriction = 0.8\n");
    for k in 0..parts {
        let (sx, sy, sz) = (
            rng.range(0.1, 0.3),
            rng.range(0.1, 0.3),
            rng.range(0.05, 0.2),
        );
        let open: Vec<usize> = (0..stacks.len())
            .filter(|&c| stacks[c].count < MAX_HEIGHT)
            .collect();
        let must_open = parts - k <= columns - stacks.len();
        let new_column = stacks.len() < columns
            && (open.is_empty() || must_open || rng.next().is_multiple_of(3));
        let (x, y, z) = if new_column {
            let c = stacks.len();
            let (x, y) = ((c % side) as f64 * 0.7, (c / side) as f64 * 0.7);
            stacks.push(Column {
                x,
                y,
                top: sz,
                count: 1,
                min_half: sx.min(sy) / 2.0,
            });
            (x, y, sz / 2.0)
        } else {
            let c = open[(rng.next() % open.len() as u64) as usize];
            let col = &mut stacks[c];
            col.min_half = col.min_half.min(sx.min(sy) / 2.0);
            // Each shift is at most a fifth of the column's narrowest half size, and a column
            // holds at most MAX_HEIGHT boxes, so the weight above any box stays over it.
            let (x, y) = (
                col.x + rng.range(-0.2, 0.2) * col.min_half,
                col.y + rng.range(-0.2, 0.2) * col.min_half,
            );
            let z = col.top + sz / 2.0;
            (col.x, col.y, col.top, col.count) = (x, y, col.top + sz, col.count + 1);
            (x, y, z)
        };
        let mass = rng.range(0.1, 1.0);
        let _ = write!(
            out,
            "\n[[part]]\nname = \"P{k:03}\"\nshape = {{ box = [{sx:.4}, {sy:.4}, {sz:.4}] }}\nposition = [{x:.4}, {y:.4}, {z:.4}]\nmass = {mass:.3}\n"
        );
    }
    out
}
