//! Labels that overlap nothing: each label goes at the first of its candidate places whose box
//! meets no box already taken (the markers, the labels placed before it), trying the places
//! next to its mark first and then farther out, where a leader line ties it to its mark. A
//! label larger than the area takes the first place outside it that covers nothing (a name
//! wider than the picture); when no place is free, the label is left out (and counted:
//! [`Layout::left_out`]) rather than drawn over another. Each label tries a fixed
//! number of places, and each place is compared only with the boxes filed under the cells it
//! reaches into, which hold a bounded number of boxes (placed labels never overlap, and the
//! markers stand at least 3 pixels apart): the layout's work is linear in the labels.
//!
//! There are no font metrics here: a text's box is estimated from its font size, generously
//! (wider than Helvetica, Arial or DejaVu Sans draw it), so that what a browser draws stays
//! inside the box. The boxes are written into the picture (`data-box="x0 y0 x1 y1"`), for the
//! tests and for the HTML replay, which places its moving UAV labels around them.

use crate::report::svg::num;
use std::collections::HashMap;
use std::ops::RangeInclusive;

/// A box in picture coordinates, `x0 < x1`, `y0 < y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boxed {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Boxed {
    /// The box of half sizes `hw`, `hh` around `c`.
    pub fn around(c: [f64; 2], hw: f64, hh: f64) -> Boxed {
        Boxed {
            x0: c[0] - hw,
            y0: c[1] - hh,
            x1: c[0] + hw,
            y1: c[1] + hh,
        }
    }

    /// Whether the two boxes share more than an edge.
    pub fn overlaps(&self, o: &Boxed) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    fn contains(&self, o: &Boxed) -> bool {
        self.x0 <= o.x0 && o.x1 <= self.x1 && self.y0 <= o.y0 && o.y1 <= self.y1
    }

    /// The `data-box` attribute of an element drawn in this box.
    pub fn attribute(&self) -> String {
        format!(
            r#" data-box="{} {} {} {}""#,
            num(self.x0),
            num(self.y0),
            num(self.x1),
            num(self.y1)
        )
    }
}

/// The estimated width of `text` at `size` pixels: wide enough for the usual sans-serif fonts
/// (DejaVu Sans, the widest of them, measured in a browser: its bold `m` is 1.04 em).
pub fn text_width(text: &str, size: f64, bold: bool) -> f64 {
    let em: f64 = text
        .chars()
        .map(|c| match (c, bold) {
            ('m' | 'w' | 'M' | 'W' | '@', _) => 1.1,
            (c, false) if c.is_uppercase() => 0.8,
            (c, true) if c.is_uppercase() => 0.86,
            (_, false) => 0.66,
            (_, true) => 0.74,
        })
        .sum();
    em * size + 2.0
}

/// Lines of text at `size` pixels, one under the other: their box's height.
pub fn text_height(lines: usize, size: f64, line: f64) -> f64 {
    size * 1.15 + line * lines.saturating_sub(1) as f64
}

/// Where a label went: its box, and the point of its mark a leader line starts from when it
/// stands away from it.
#[derive(Debug, Clone, Copy)]
pub struct Placed {
    pub bounds: Boxed,
    pub leader: Option<[f64; 2]>,
}

impl Placed {
    /// Where a text line starts (left end, baseline) for font `size`, `line` pixels apart.
    pub fn baseline(&self, size: f64, line: f64, k: usize) -> [f64; 2] {
        [
            self.bounds.x0 + 1.0,
            self.bounds.y0 + 0.9 * size + line * k as f64,
        ]
    }

    /// The leader line (none when the label stands next to its mark), as SVG.
    pub fn leader_svg(&self) -> String {
        let Some(from) = self.leader else {
            return String::new();
        };
        let b = &self.bounds;
        let to = [from[0].clamp(b.x0, b.x1), from[1].clamp(b.y0, b.y1)];
        format!(
            r##"<line class="leader" x1="{}" y1="{}" x2="{}" y2="{}" stroke="#667" stroke-width="0.7"/>"##,
            num(from[0]),
            num(from[1]),
            num(to[0]),
            num(to[1])
        )
    }
}

/// Gap between a mark and its label.
const GAP: f64 = 2.0;
/// How far out (pixels) the places go, in rings this far apart.
const RINGS: [f64; 8] = [0.0, 6.0, 12.0, 20.0, 30.0, 44.0, 60.0, 80.0];

/// The side (pixels) of the square cells the taken boxes are filed under.
const CELL: f64 = 40.0;

/// The boxes taken so far, inside an area labels must stay in.
pub struct Layout {
    area: Boxed,
    taken: Vec<Boxed>,
    /// The indices in `taken` of the boxes that reach into each cell (of [`CELL`] pixels, from
    /// the area's top-left corner; beyond a ring of cells around the area, a box is filed
    /// under the ring), so that a box is compared only with the boxes near it, not with every
    /// one taken (which made a site of thousands of labels quadratic).
    cells: HashMap<(i32, i32), Vec<usize>>,
    /// The labels left out: no place for them covered nothing.
    left_out: usize,
}

impl Layout {
    /// Labels placed within `area`.
    pub fn new(area: Boxed) -> Layout {
        Layout {
            area,
            taken: Vec::new(),
            cells: HashMap::new(),
            left_out: 0,
        }
    }

    /// How many labels were left out so far (no place for them covered nothing).
    pub fn left_out(&self) -> usize {
        self.left_out
    }

    /// A box no label may overlap (a marker, or a label placed).
    pub fn block(&mut self, b: Boxed) {
        let k = self.taken.len();
        self.taken.push(b);
        let (xs, ys) = self.cell_range(&b);
        for x in xs {
            for y in ys.clone() {
                self.cells.entry((x, y)).or_default().push(k);
            }
        }
    }

    /// The cells `b` reaches into.
    fn cell_range(&self, b: &Boxed) -> (RangeInclusive<i32>, RangeInclusive<i32>) {
        let a = &self.area;
        let at =
            |v: f64, lo: f64, hi: f64| ((v.clamp(lo - CELL, hi + CELL) - lo) / CELL).floor() as i32;
        (
            at(b.x0, a.x0, a.x1)..=at(b.x1, a.x0, a.x1),
            at(b.y0, a.y0, a.y1)..=at(b.y1, a.y0, a.y1),
        )
    }

    /// The taken boxes filed under the cells `b` reaches into (every one that overlaps it, some
    /// more than once).
    fn nearby<'a>(&'a self, b: &Boxed) -> impl Iterator<Item = usize> + 'a {
        let (xs, ys) = self.cell_range(b);
        xs.flat_map(move |x| ys.clone().map(move |y| (x, y)))
            .filter_map(|c| self.cells.get(&c))
            .flatten()
            .copied()
    }

    /// Places a `w` x `h` label next to the mark `mark`: above right of it, right, below
    /// right, above left, left, below left, above, below; then the same farther out. `None`:
    /// left out.
    pub fn near(&mut self, mark: Boxed, w: f64, h: f64) -> Option<Placed> {
        let cy = (mark.y0 + mark.y1) / 2.0 - h / 2.0;
        let cx = (mark.x0 + mark.x1) / 2.0 - w / 2.0;
        let places = RINGS.iter().flat_map(|&d| {
            let (r, l) = (mark.x1 + GAP + d, mark.x0 - GAP - d - w);
            let (a, b) = (mark.y0 - GAP - d - h, mark.y1 + GAP + d);
            [
                (r, a + h / 2.0),
                (r, cy),
                (r, b - h / 2.0),
                (l, a + h / 2.0),
                (l, cy),
                (l, b - h / 2.0),
                (cx, a),
                (cx, b),
            ]
            .map(|(x, y)| {
                (
                    Boxed {
                        x0: x,
                        y0: y,
                        x1: x + w,
                        y1: y + h,
                    },
                    d > 0.0,
                )
            })
        });
        self.first_free(places, mark)
    }

    /// Places a label at the first free box of `preferred`, else next to the first of them
    /// (as [`Layout::near`] does around it), with a leader line from `anchor` (the point it
    /// labels) when it goes farther out. `None`: left out.
    pub fn preferring(&mut self, preferred: &[Boxed], anchor: [f64; 2]) -> Option<Placed> {
        let first = preferred[0];
        let (w, h) = (first.x1 - first.x0, first.y1 - first.y0);
        if let Some(&b) = preferred.iter().find(|b| self.free(b)) {
            self.block(b);
            return Some(Placed {
                bounds: b,
                leader: None,
            });
        }
        let mark = Boxed::around(
            [(first.x0 + first.x1) / 2.0, (first.y0 + first.y1) / 2.0],
            0.5,
            0.5,
        );
        let placed = self.near(mark, w, h)?;
        Some(Placed {
            leader: placed.leader.map(|_| anchor),
            ..placed
        })
    }

    /// Takes `b` for a label that stays where it is (a part's name on the part) when it covers
    /// no box taken; else leaves the label out (counted) and says so.
    pub fn take(&mut self, b: Boxed) -> bool {
        if self.clear(&b) {
            self.block(b);
            true
        } else {
            self.left_out += 1;
            false
        }
    }

    /// Whether `b` is inside the area and covers no box taken.
    fn free(&self, b: &Boxed) -> bool {
        self.area.contains(b) && self.clear(b)
    }

    /// Whether a box of `b`'s size fits inside the area.
    fn fits(&self, b: &Boxed) -> bool {
        let a = &self.area;
        b.x1 - b.x0 <= a.x1 - a.x0 && b.y1 - b.y0 <= a.y1 - a.y0
    }

    /// Whether `b` covers no box taken.
    fn clear(&self, b: &Boxed) -> bool {
        !self.nearby(b).any(|t| self.taken[t].overlaps(b))
    }

    /// The first free place, else (for a label larger than the area) the first outside the
    /// area that covers nothing, else none (the label is left out).
    fn first_free(
        &mut self,
        places: impl Iterator<Item = (Boxed, bool)>,
        mark: Boxed,
    ) -> Option<Placed> {
        let mut outside: Option<(Boxed, bool)> = None;
        let mut found = None;
        for (b, far) in places {
            if self.area.contains(&b) {
                if self.clear(&b) {
                    found = Some((b, far));
                    break;
                }
            } else if outside.is_none() && !self.fits(&b) && self.clear(&b) {
                outside = Some((b, far));
            }
        }
        let Some((bounds, far)) = found.or(outside) else {
            self.left_out += 1;
            return None;
        };
        self.block(bounds);
        let centre = [(mark.x0 + mark.x1) / 2.0, (mark.y0 + mark.y1) / 2.0];
        Some(Placed {
            bounds,
            leader: far.then_some(centre),
        })
    }
}
