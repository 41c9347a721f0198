//! Drawing solids in 3D: a camera at an azimuth and elevation (parallel projection), the order
//! in which to paint the solids so that nearer faces hide farther ones, and which points of a
//! solid stay visible (where its label goes).
//!
//! Hidden faces: a convex solid shows only its faces that turn towards the viewer, and those
//! never overlap each other; between two solids whose outlines overlap on screen, a plane that
//! separates them (found along a face normal of either, or a cross product of their edges: the
//! separating axis test) tells which one is nearer: the one on the viewer's side of the plane.
//! Painting in a topological order of "is behind" draws every such pair right. Parts do not
//! interpenetrate (the scene reader rejects overlaps), so a separating plane exists; the only
//! order no painter can draw, a cycle of three or more solids each partly hiding the next, is
//! broken at its farthest solid.

use super::boxes::{Extent, Grid, extent, meet};
use super::solid::Solid;
use nalgebra::Vector3;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A parallel projection: screen x to the right, y down, both in metres.
#[derive(Debug, Clone, Copy)]
pub struct Camera {
    right: Vector3<f64>,
    up: Vector3<f64>,
    /// Unit vector from the scene towards the viewer.
    view: Vector3<f64>,
}

impl Camera {
    /// A viewer at `azimuth` degrees (counter-clockwise from +x, seen from above) and
    /// `elevation` degrees above the horizon, looking at the scene.
    pub fn new(azimuth: f64, elevation: f64) -> Camera {
        let (az, el) = (
            azimuth.to_radians(),
            elevation.clamp(-89.0, 89.0).to_radians(),
        );
        let view = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        let right = Vector3::z().cross(&view).normalize();
        let up = view.cross(&right);
        Camera { right, up, view }
    }

    pub fn project(&self, p: &Vector3<f64>) -> [f64; 2] {
        [p.dot(&self.right), -p.dot(&self.up)]
    }

    /// Larger is nearer the viewer.
    pub fn depth(&self, p: &Vector3<f64>) -> f64 {
        p.dot(&self.view)
    }

    pub fn faces_viewer(&self, normal: &Vector3<f64>) -> bool {
        normal.dot(&self.view) > 1e-9
    }

    /// Lambert light of a face, from a light above the viewer's left shoulder: 0.55 to 1.15.
    pub fn light(&self, normal: &Vector3<f64>) -> f64 {
        let light = (self.view * 0.6 + self.up * 0.7 - self.right * 0.4).normalize();
        0.55 + 0.6 * normal.dot(&light).max(0.0)
    }
}

/// The convex outline of points on screen (counter-clockwise in screen coordinates), by the
/// monotone chain.
pub fn outline(points: impl IntoIterator<Item = [f64; 2]>) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = points.into_iter().collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

/// Do two convex polygons overlap by more than `eps` (in their units)?
pub fn overlap(a: &[[f64; 2]], b: &[[f64; 2]], eps: f64) -> bool {
    if a.len() < 3 || b.len() < 3 {
        return false;
    }
    for poly in [a, b] {
        for i in 0..poly.len() {
            let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
            let n = [q[1] - p[1], p[0] - q[0]];
            let len = (n[0] * n[0] + n[1] * n[1]).sqrt();
            if len == 0.0 {
                continue;
            }
            let span = |s: &[[f64; 2]]| {
                s.iter().fold((f64::MAX, f64::MIN), |(lo, hi), v| {
                    let d = (v[0] * n[0] + v[1] * n[1]) / len;
                    (lo.min(d), hi.max(d))
                })
            };
            let (alo, ahi) = span(a);
            let (blo, bhi) = span(b);
            if ahi <= blo + eps || bhi <= alo + eps {
                return false;
            }
        }
    }
    true
}

/// Is the screen point inside the convex polygon (counter-clockwise, from [`outline`]) by
/// more than `eps`?
pub fn inside(poly: &[[f64; 2]], p: [f64; 2], eps: f64) -> bool {
    poly.len() >= 3
        && (0..poly.len()).all(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let len = (ex * ex + ey * ey).sqrt().max(1e-12);
            (ex * (p[1] - a[1]) - ey * (p[0] - a[0])) / len > eps
        })
}

/// Distinct directions of a solid's edges (up to sign).
fn edge_directions(s: &Solid) -> Vec<Vector3<f64>> {
    let mut dirs: Vec<Vector3<f64>> = Vec::new();
    for f in &s.faces {
        for k in 0..f.corners.len() {
            let e = s.points[f.corners[(k + 1) % f.corners.len()]] - s.points[f.corners[k]];
            let Some(e) = e.try_normalize(1e-12) else {
                continue;
            };
            if !dirs.iter().any(|d| d.cross(&e).norm() < 1e-6) {
                dirs.push(e);
            }
        }
    }
    dirs
}

/// Whether `b` is nearer the viewer than `a` where they overlap (so `a` is painted first),
/// from the plane that best separates them; `None` when no separating plane is found or the
/// best one is parallel to the line of sight (their outlines then do not overlap).
fn b_in_front(a: &Solid, b: &Solid, cam: &Camera, tol: f64) -> Option<bool> {
    let mut axes: Vec<Vector3<f64>> = a.faces.iter().chain(&b.faces).map(|f| f.normal).collect();
    let (ea, eb) = (edge_directions(a), edge_directions(b));
    if ea.len() * eb.len() <= 4096 {
        for x in &ea {
            axes.extend(eb.iter().filter_map(|y| x.cross(y).try_normalize(1e-9)));
        }
    }
    let span = |s: &Solid, n: &Vector3<f64>| {
        s.points.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(n.dot(p)), hi.max(n.dot(p)))
        })
    };
    let mut best: Option<(f64, Vector3<f64>)> = None;
    for n in axes {
        let (alo, ahi) = span(a, &n);
        let (blo, bhi) = span(b, &n);
        // Oriented from a to b: b on the positive side.
        let (gap, n) = if blo - ahi >= alo - bhi {
            (blo - ahi, n)
        } else {
            (alo - bhi, -n)
        };
        if gap >= -tol && best.is_none_or(|(g, _)| gap > g) {
            best = Some((gap, n));
        }
    }
    let (_, n) = best?;
    let side = n.dot(&cam.view);
    (side.abs() > 1e-9).then_some(side > 0.0)
}

/// The order to paint `solids` in (indices, farthest first) so that nearer faces hide
/// farther ones.
pub fn painter_order(solids: &[Solid], cam: &Camera) -> Vec<usize> {
    let n = solids.len();
    let outlines: Vec<Vec<[f64; 2]>> = solids
        .iter()
        .map(|s| outline(s.points.iter().map(|p| cam.project(p))))
        .collect();
    let size = outlines
        .iter()
        .flatten()
        .fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p[0]).min(p[1]), hi.max(p[0]).max(p[1]))
        });
    let eps = 1e-6 * (size.1 - size.0).abs().max(1e-9);
    let tol = 2e-3;
    let depth: Vec<f64> = solids.iter().map(|s| cam.depth(&s.centroid())).collect();
    let mut before: Vec<Vec<usize>> = vec![Vec::new(); n]; // i -> solids painted after i
    let mut pending = vec![0usize; n];
    // Only outlines whose boxes meet can overlap: each is compared with those near it.
    let boxes: Vec<Extent> = outlines.iter().map(|o| extent(o)).collect();
    let grid = Grid::of(&boxes);
    for i in 0..n {
        let b = boxes[i];
        let grown = [b[0] - eps, b[1] - eps, b[2] + eps, b[3] + eps];
        for j in grid.near(&grown) {
            if j <= i || !meet(&b, &boxes[j], eps) || !overlap(&outlines[i], &outlines[j], eps) {
                continue;
            }
            let j_front =
                b_in_front(&solids[i], &solids[j], cam, tol).unwrap_or(depth[j] > depth[i]);
            let (first, then) = if j_front { (i, j) } else { (j, i) };
            before[first].push(then);
            pending[then] += 1;
        }
    }
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    // The solids nothing unpainted hides, farthest (then first) on top: a depth as an integer
    // in f64's total order, and the index.
    let key = |i: usize| {
        let b = depth[i].to_bits() as i64;
        Reverse((b ^ (((b >> 63) as u64) >> 1) as i64, i))
    };
    let mut ready: BinaryHeap<Reverse<(i64, usize)>> =
        (0..n).filter(|&i| pending[i] == 0).map(key).collect();
    while order.len() < n {
        // The farthest solid that nothing unpainted hides, or (a cycle) the farthest left.
        let free = std::iter::from_fn(|| ready.pop())
            .map(|Reverse((_, i))| i)
            .find(|&i| !done[i]);
        let pick = free
            .or_else(|| {
                (0..n)
                    .filter(|&i| !done[i])
                    .min_by(|&a, &b| depth[a].total_cmp(&depth[b]))
            })
            .expect("a solid is left");
        done[pick] = true;
        order.push(pick);
        for &k in &before[pick] {
            if pending[k] == 1 && !done[k] {
                ready.push(key(k));
            }
            pending[k] = pending[k].saturating_sub(1);
        }
    }
    order
}

/// Where each solid can still be seen once all are painted in `order`: per solid, its
/// visible sample points on screen, each with the index of the face it lies on.
pub fn visible_points(
    solids: &[Solid],
    order: &[usize],
    cam: &Camera,
) -> Vec<Vec<(usize, [f64; 2])>> {
    let outlines: Vec<Vec<[f64; 2]>> = solids
        .iter()
        .map(|s| outline(s.points.iter().map(|p| cam.project(p))))
        .collect();
    let mut rank = vec![0; solids.len()];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r;
    }
    // A point can be inside only an outline whose box holds it: each point is tested against
    // the outlines filed near it (a margin for rounding), not every one painted later.
    let boxes: Vec<Extent> = outlines.iter().map(|o| extent(o)).collect();
    let grid = Grid::of(&boxes);
    let size = (boxes.iter())
        .filter(|b| b[0] <= b[2])
        .fold(0.0f64, |m, b| {
            m.max(b[2].abs())
                .max(b[0].abs())
                .max(b[1].abs())
                .max(b[3].abs())
        });
    let margin = 1e-9 * size.max(1e-9);
    solids
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut seen = Vec::new();
            for (fi, f) in s.faces.iter().enumerate() {
                if !cam.faces_viewer(&f.normal) {
                    continue;
                }
                let centre = s.face_centre(f);
                let samples = std::iter::once(centre)
                    .chain(f.corners.iter().map(|&c| (centre + s.points[c]) / 2.0))
                    .map(|p| cam.project(&p));
                for p in samples {
                    let at = [p[0] - margin, p[1] - margin, p[0] + margin, p[1] + margin];
                    let hidden = grid.near(&at).into_iter().any(|j| {
                        rank[j] > rank[i]
                            && meet(&boxes[j], &[p[0], p[1], p[0], p[1]], margin)
                            && inside(&outlines[j], p, 0.0)
                    });
                    if !hidden {
                        seen.push((fi, p));
                    }
                }
            }
            seen
        })
        .collect()
}
