//! Seeded random stable stacks, for tests and benchmarks: boxes of random sizes in columns on a
//! grid, each box on the ground or on top of a column, no wider than the box below, shifted
//! sideways by at most a fifth of the column's narrowest half size, columns at most twice as
//! tall as their base is narrow (slender stacks creep in the solver). The result is scene TOML
//! text, so it goes through the same reader as any scene.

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

/// Rounds a size to 0.1 mm: sizes written with 4 decimals are then exact, and the heights
/// computed from them (written with 6) leave no gap or overlap between stacked boxes.
fn tenth_mm(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

struct Column {
    x: f64,
    y: f64,
    top: f64,
    /// Sizes of its top box, and the narrowest half size of any of its boxes.
    size: (f64, f64),
    min_half: f64,
    /// The narrowest side of its base box: columns stay at most twice as tall.
    base: f64,
}

/// Density of the boxes (kg/m³): smaller boxes higher up are lighter.
const DENSITY: f64 = 500.0;

/// A scene of `parts` boxes in random stable columns (`seed` picks the scene).
pub fn random_stack(seed: u64, parts: usize) -> String {
    let mut rng = Rng(seed);
    let target = parts.div_ceil(3).max(1);
    let side = (parts as f64).sqrt().ceil() as usize;
    let mut columns: Vec<Column> = Vec::new();
    let mut out =
        format!("name = \"random stack {seed} ({parts} parts)\"\n\n[ground]\nfriction = 0.8\n");
    for k in 0..parts {
        let sz = tenth_mm(rng.range(0.05, 0.15));
        let open: Vec<usize> = (0..columns.len())
            .filter(|&c| columns[c].top + sz <= 2.0 * columns[c].base)
            .collect();
        let must_open = parts - k <= target.saturating_sub(columns.len());
        let new_column = open.is_empty()
            || (columns.len() < target && (must_open || rng.next().is_multiple_of(3)));
        let (x, y, z, sx, sy) = if new_column {
            let c = columns.len();
            let (x, y) = ((c % side) as f64 * 0.7, (c / side) as f64 * 0.7);
            let (sx, sy) = (
                tenth_mm(rng.range(0.15, 0.3)),
                tenth_mm(rng.range(0.15, 0.3)),
            );
            columns.push(Column {
                x,
                y,
                top: sz,
                size: (sx, sy),
                min_half: sx.min(sy) / 2.0,
                base: sx.min(sy),
            });
            (x, y, sz / 2.0, sx, sy)
        } else {
            let c = open[(rng.next() % open.len() as u64) as usize];
            let col = &mut columns[c];
            // Each box is no wider than the one below and shifted by at most a fifth of the
            // column's narrowest half size, so the weight above any box stays over it.
            let (sx, sy) = (
                tenth_mm(col.size.0 * rng.range(0.6, 1.0)),
                tenth_mm(col.size.1 * rng.range(0.6, 1.0)),
            );
            col.min_half = col.min_half.min(sx.min(sy) / 2.0);
            let (x, y) = (
                col.x + rng.range(-0.2, 0.2) * col.min_half,
                col.y + rng.range(-0.2, 0.2) * col.min_half,
            );
            let z = col.top + sz / 2.0;
            (col.x, col.y, col.top, col.size) = (x, y, col.top + sz, (sx, sy));
            (x, y, z, sx, sy)
        };
        let mass = DENSITY * sx * sy * sz;
        let _ = write!(
            out,
            "\n[[part]]\nname = \"P{k:03}\"\nshape = {{ box = [{sx:.4}, {sy:.4}, {sz:.4}] }}\nposition = [{x:.6}, {y:.6}, {z:.6}]\nmass = {mass:.3}\n"
        );
    }
    out
}
