//! Painting one solid of the structure's picture: the faces the viewer sees, shaded by the
//! light, in the part's colour or its two UAVs' stripes. A piece of a decomposed mesh is
//! painted as the mesh's own surface inside it (its skin): its triangles seen, farthest first,
//! without outlines, and the mesh's edges that show (creases, open borders, the outline) as
//! lines, so that the mesh looks like itself and not like its convex pieces.

use super::projection::Camera;
use super::solid::{Face, Solid};
use super::svg::{hex, num, points, shade};
use std::fmt::Write as _;

/// A part's colour: one RGB, or two (stripes, the pattern `id`) for a part two UAVs carry.
#[derive(Clone)]
pub(super) enum Paint {
    Plain([u8; 3]),
    Pair(String, [u8; 3], [u8; 3]),
}

/// Writes what the camera sees of `s`, each point placed on the picture by `screen`.
pub(super) fn solid(
    w: &mut String,
    s: &Solid,
    cam: &Camera,
    screen: &dyn Fn(&nalgebra::Vector3<f64>) -> [f64; 2],
    colour: &Paint,
) {
    let Some(skin) = &s.skin else {
        for f in s.faces.iter().filter(|f| cam.faces_viewer(&f.normal)) {
            face(w, &s.points, f, cam, screen, colour);
        }
        return;
    };
    let depth = |f: &Face| {
        let sum = f
            .corners
            .iter()
            .fold(nalgebra::Vector3::zeros(), |a, &c| a + skin.points[c]);
        cam.depth(&(sum / f.corners.len().max(1) as f64))
    };
    let mut seen: Vec<(f64, &Face)> = skin
        .triangles
        .iter()
        .filter(|f| cam.faces_viewer(&f.normal))
        .map(|f| (depth(f), f))
        .collect();
    seen.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (_, f) in seen {
        face(w, &skin.points, f, cam, screen, colour);
    }
    let mut d = String::new();
    for e in skin
        .edges
        .iter()
        .filter(|e| e.shows(|n| cam.faces_viewer(n)))
    {
        let [a, b] = e.ends.map(|i| screen(&skin.points[i]));
        let _ = write!(
            d,
            "M{} {}L{} {}",
            num(a[0]),
            num(a[1]),
            num(b[0]),
            num(b[1])
        );
    }
    if !d.is_empty() {
        let stroke = match colour {
            Paint::Plain(c) => hex(shade(*c, 0.45)),
            Paint::Pair(..) => "#333".into(),
        };
        let _ = write!(
            w,
            r#"<path class="edges" d="{d}" fill="none" stroke="{stroke}" stroke-width="0.7" stroke-linecap="round"/>"#
        );
    }
}

/// One face, its corners among `pts`: filled with the light it gets, outlined unless smooth.
fn face(
    w: &mut String,
    pts: &[nalgebra::Vector3<f64>],
    f: &Face,
    cam: &Camera,
    screen: &dyn Fn(&nalgebra::Vector3<f64>) -> [f64; 2],
    colour: &Paint,
) {
    let corners: Vec<[f64; 2]> = f.corners.iter().map(|&c| screen(&pts[c])).collect();
    let light = cam.light(&f.normal);
    let pts = points(&corners);
    match colour {
        Paint::Plain(c) => {
            let fill = hex(shade(*c, light));
            let (stroke, sw) = if f.smooth {
                (fill.clone(), 0.5)
            } else {
                (hex(shade(*c, 0.45)), 0.7)
            };
            let _ = write!(
                w,
                r#"<polygon points="{pts}" fill="{fill}" stroke="{stroke}" stroke-width="{sw}" stroke-linejoin="round"/>"#
            );
        }
        Paint::Pair(id, ..) => {
            let (tone, opacity) = if light < 1.0 {
                ("#000", 1.0 - light)
            } else {
                ("#fff", light - 1.0)
            };
            let stroke = if f.smooth { "none" } else { "#333" };
            let _ = write!(
                w,
                r#"<polygon points="{pts}" fill="url(#{id})"/><polygon points="{pts}" fill="{tone}" fill-opacity="{:.2}" stroke="{stroke}" stroke-width="0.7" stroke-linejoin="round"/>"#,
                opacity
            );
        }
    }
}
