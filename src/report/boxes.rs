//! Screen boxes filed in a grid, so that a figure of thousands of shapes asks which shapes may
//! meet a box or cover a point without comparing it with every other shape: the structure's
//! painting order and what each part shows of itself.

use std::collections::HashMap;

/// An axis-aligned box on screen: `[x0, y0, x1, y1]`.
pub type Extent = [f64; 4];

/// The box around `points` (empty: an inverted box that meets nothing).
pub fn extent(points: &[[f64; 2]]) -> Extent {
    points.iter().fold(
        [f64::MAX, f64::MAX, f64::MIN, f64::MIN],
        |[x0, y0, x1, y1], p| [x0.min(p[0]), y0.min(p[1]), x1.max(p[0]), y1.max(p[1])],
    )
}

/// Boxes by the square cells they reach into.
pub struct Grid {
    side: f64,
    cells: HashMap<(i64, i64), Vec<usize>>,
}

impl Grid {
    /// The grid of `boxes` (each under its index), cells as large as the boxes on average.
    pub fn of(boxes: &[Extent]) -> Grid {
        let sized: Vec<f64> = (boxes.iter())
            .filter(|b| b[0] <= b[2] && b[1] <= b[3])
            .map(|b| (b[2] - b[0]).max(b[3] - b[1]))
            .collect();
        let mean = sized.iter().sum::<f64>() / sized.len().max(1) as f64;
        let mut grid = Grid {
            side: if mean.is_finite() && mean > 0.0 {
                mean
            } else {
                1.0
            },
            cells: HashMap::new(),
        };
        for (k, b) in boxes.iter().enumerate() {
            if let Some((xs, ys)) = grid.range(b) {
                for x in xs {
                    for y in ys.clone() {
                        grid.cells.entry((x, y)).or_default().push(k);
                    }
                }
            }
        }
        grid
    }

    /// The cells `b` reaches into (none for an empty box).
    fn range(
        &self,
        b: &Extent,
    ) -> Option<(std::ops::RangeInclusive<i64>, std::ops::RangeInclusive<i64>)> {
        if !(b[0] <= b[2] && b[1] <= b[3]) {
            return None;
        }
        let at = |v: f64| (v / self.side).floor() as i64;
        Some((at(b[0])..=at(b[2]), at(b[1])..=at(b[3])))
    }

    /// The boxes filed in a cell `b` reaches into, each once, in increasing index: every box
    /// that meets `b` (touching included) is among them.
    pub fn near(&self, b: &Extent) -> Vec<usize> {
        let mut out: Vec<usize> = Vec::new();
        if let Some((xs, ys)) = self.range(b) {
            for x in xs {
                for y in ys.clone() {
                    if let Some(v) = self.cells.get(&(x, y)) {
                        out.extend_from_slice(v);
                    }
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

/// Whether two boxes meet, each grown by `margin` (touching counts).
pub fn meet(a: &Extent, b: &Extent, margin: f64) -> bool {
    a[0] - margin <= b[2] && b[0] - margin <= a[2] && a[1] - margin <= b[3] && b[1] - margin <= a[3]
}
