//! The magnified insets under the map: which areas get one, how large, and where they go.

use super::CROWDED;
use super::merge::{places, spacing};
use super::{Area, INSET_MAX_W, INSET_PAD, INSET_SPACING, MARGIN, area_bounds};
use crate::scene::Location;
use std::collections::HashMap;

/// A magnified inset: its area, the area's world box, its scale and its size in the picture.
pub struct Inset<'a> {
    pub area: &'a Area,
    pub lo: [f64; 2],
    pub hi: [f64; 2],
    pub scale: f64,
    pub size: [f64; 2],
}

/// The areas whose locations are too close together at scale `s` to number on the map, each
/// drawn at most `max_h` high.
pub fn insets<'a>(
    index: &HashMap<u32, &Location>,
    areas: &'a [Area],
    feet: &[(String, Vec<[f64; 2]>)],
    s: f64,
    max_h: f64,
) -> Vec<Inset<'a>> {
    let mut out = Vec::new();
    for area in areas {
        if spacing(&places(index, &area.ids, s, 0.5)) * s >= CROWDED {
            continue;
        }
        let (lo, hi) = area_bounds(index, area, feet);
        let span = [(hi[0] - lo[0]).max(1e-3), (hi[1] - lo[1]).max(1e-3)];
        let fine = places(index, &area.ids, 1e6, 0.5);
        let want = INSET_SPACING / spacing(&fine).max(1e-6);
        let scale = want.min(INSET_MAX_W / span[0]).min(max_h / span[1]);
        let size = [
            span[0] * scale + 2.0 * INSET_PAD,
            span[1] * scale + 2.0 * INSET_PAD,
        ];
        out.push(Inset {
            area,
            lo,
            hi,
            scale,
            size,
        });
    }
    out
}

/// Where the insets go under the map (rows from the left margin, each inset's top-left
/// relative to the first row's top), the width of the first row and the height of them all.
pub fn inset_rows(insets: &[Inset], width: f64) -> (Vec<[f64; 2]>, f64, f64) {
    let (mut x, mut y, mut row_h, mut first_w) = (MARGIN, 0.0, 0.0f64, 0.0f64);
    let mut at = Vec::new();
    for inset in insets {
        let [iw, ih] = inset.size;
        if x + iw > width - MARGIN && x > MARGIN {
            x = MARGIN;
            y += row_h + 16.0;
            row_h = 0.0;
        }
        if y == 0.0 {
            first_w = x + iw - MARGIN;
        }
        at.push([x, y]);
        x += iw + 24.0;
        row_h = row_h.max(ih + 18.0);
    }
    (at, first_w, y + row_h)
}
