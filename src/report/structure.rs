//! Fig. 2: the structure in 3D, drawn from the scene's real part geometry (boxes, cylinders,
//! hulls, meshes) in a parallel projection from a chosen angle, nearer faces hiding farther
//! ones (`report::projection`); each part named where it can be seen, coloured by assembly
//! level or by the UAVs that carry it; under it a strip of small frames, the structure after
//! each level of the assembly plan (that level's parts in colour, the earlier ones grey).
//!
//! ```
//! let scene = aerie::scene::arcas11();
//! let plan = aerie::assembly::plan(&scene).unwrap().plan;
//! let solids = aerie::report::Solids::of(&scene).unwrap();
//! let svg = aerie::report::structure::svg(&scene, &solids, &plan, None, &Default::default());
//! assert!(svg.contains(r#"data-part="Box003""#) && svg.contains("after level 2"));
//! ```

use super::Solids;
use super::labels::{Boxed, Layout, text_height, text_width};
use super::paint::{self, Paint};
use super::projection::{Camera, painter_order, visible_points};
use super::solid::Solid;
use super::svg::{escape, hex, ink, level_colour, num, points, rgb, uav_colour};
use crate::allocation::Allocation;
use crate::assembly::AssemblyPlan;
use crate::scene::Scene;
use std::collections::HashMap;
use std::fmt::Write as _;

/// What the parts' colours say.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colouring {
    /// The level of the part in the assembly plan (0: needs no other part).
    #[default]
    Level,
    /// The UAV that carries it (two colours in stripes for a part two UAVs carry).
    Uav,
}

/// How to draw the structure.
#[derive(Debug, Clone)]
pub struct StructureOptions {
    pub colour: Colouring,
    /// Where the viewer stands: degrees counter-clockwise from +x, seen from above ...
    pub azimuth: f64,
    /// ... and degrees above the horizon.
    pub elevation: f64,
    /// Width of the picture in pixels.
    pub width: f64,
    /// Draw the strip of frames after each level.
    pub strip: bool,
    /// Prefix of every `id` in the picture, so that several can share one HTML page.
    pub id_prefix: String,
}

impl Default for StructureOptions {
    fn default() -> Self {
        StructureOptions {
            colour: Colouring::Level,
            azimuth: -58.0,
            elevation: 28.0,
            width: 960.0,
            strip: true,
            id_prefix: "structure-".into(),
        }
    }
}

const MARGIN: f64 = 24.0;
const MAIN_MAX_H: f64 = 560.0;
const FRAME_W: f64 = 190.0;
const GREY: [u8; 3] = [200, 204, 210];

/// The scene, projected: solids in painting order and the screen box.
struct View<'a> {
    cam: Camera,
    solids: &'a [Solid],
    order: Vec<usize>,
    lo: [f64; 2],
    hi: [f64; 2],
    ground: Vec<[f64; 2]>,
}

impl View<'_> {
    fn new<'a>(scene: &Scene, solids: &'a Solids, options: &StructureOptions) -> View<'a> {
        let cam = Camera::new(options.azimuth, options.elevation);
        let solids = solids.0.as_slice();
        let order = painter_order(solids, &cam);
        // The ground under the structure: its footprint and a margin, at the ground's height.
        let (mut glo, mut ghi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for p in solids.iter().flat_map(|s| &s.points) {
            glo = [glo[0].min(p.x), glo[1].min(p.y)];
            ghi = [ghi[0].max(p.x), ghi[1].max(p.y)];
        }
        let pad = 0.12 * (ghi[0] - glo[0]).max(ghi[1] - glo[1]).max(0.1);
        let h = scene.ground.height;
        let ground: Vec<[f64; 2]> = [
            (glo[0] - pad, glo[1] - pad),
            (ghi[0] + pad, glo[1] - pad),
            (ghi[0] + pad, ghi[1] + pad),
            (glo[0] - pad, ghi[1] + pad),
        ]
        .iter()
        .map(|(x, y)| cam.project(&nalgebra::Vector3::new(*x, *y, h)))
        .collect();
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        let all = solids
            .iter()
            .flat_map(|s| s.points.iter().map(|p| cam.project(p)));
        for p in all.chain(ground.iter().copied()) {
            lo = [lo[0].min(p[0]), lo[1].min(p[1])];
            hi = [hi[0].max(p[0]), hi[1].max(p[1])];
        }
        View {
            cam,
            solids,
            order,
            lo,
            hi,
            ground,
        }
    }

    /// Scale (pixels per metre) to fit `w` x `h` pixels.
    fn scale(&self, w: f64, h: f64) -> f64 {
        let sw = (self.hi[0] - self.lo[0]).max(1e-6);
        let sh = (self.hi[1] - self.lo[1]).max(1e-6);
        (w / sw).min(h / sh)
    }
}

/// The levels of the plan's parts, by scene part index (parts the plan lacks: level 0).
fn part_levels(scene: &Scene, plan: &AssemblyPlan) -> (Vec<usize>, usize) {
    let levels = plan.levels();
    let of: HashMap<&str, usize> = levels
        .iter()
        .enumerate()
        .flat_map(|(k, parts)| parts.iter().map(move |p| (*p, k)))
        .collect();
    let per_part = scene
        .parts
        .iter()
        .map(|p| of.get(p.name.as_str()).copied().unwrap_or(0))
        .collect();
    (per_part, levels.len().max(1))
}

fn paints(
    scene: &Scene,
    levels: &[usize],
    count: usize,
    allocation: Option<&Allocation>,
    options: &StructureOptions,
) -> Vec<Paint> {
    let uav_index: HashMap<&str, usize> = scene
        .uavs
        .iter()
        .enumerate()
        .map(|(i, u)| (u.name.as_str(), i))
        .collect();
    let carriers: HashMap<&str, Vec<usize>> = allocation
        .map(|a| {
            a.parts
                .iter()
                .map(|p| {
                    let uavs = p
                        .uavs
                        .iter()
                        .filter_map(|u| uav_index.get(u.as_str()).copied());
                    (p.part.as_str(), uavs.collect())
                })
                .collect()
        })
        .unwrap_or_default();
    scene
        .parts
        .iter()
        .zip(levels)
        .map(|(p, &level)| match options.colour {
            Colouring::Level => Paint::Plain(level_colour(level, count)),
            Colouring::Uav => match carriers.get(p.name.as_str()).map(Vec::as_slice) {
                Some([u]) => Paint::Plain(rgb(&uav_colour(*u))),
                Some([u, v, ..]) => Paint::Pair(
                    format!("{}pair-{u}-{v}", options.id_prefix),
                    rgb(&uav_colour(*u)),
                    rgb(&uav_colour(*v)),
                ),
                _ => Paint::Plain(GREY),
            },
        })
        .collect()
}

/// Draws the solids at `scale` pixels per metre, offset by `at`; `colour_of` gives each part's
/// colour, or `None` for a part not drawn.
fn draw_parts(
    w: &mut String,
    view: &View,
    scene: &Scene,
    levels: &[usize],
    (at, scale): ([f64; 2], f64),
    colour_of: &dyn Fn(usize) -> Option<Paint>,
    detail: bool,
) {
    let screen = |p: [f64; 2]| {
        [
            at[0] + (p[0] - view.lo[0]) * scale,
            at[1] + (p[1] - view.lo[1]) * scale,
        ]
    };
    let ground: Vec<[f64; 2]> = view.ground.iter().map(|p| screen(*p)).collect();
    let _ = writeln!(
        w,
        r##"<polygon class="ground" points="{}" fill="#eef1f4" stroke="#c5ccd3" stroke-width="1"/>"##,
        points(&ground)
    );
    for &si in &view.order {
        let s = &view.solids[si];
        let Some(colour) = colour_of(s.part) else {
            continue;
        };
        let name = escape(&scene.parts[s.part].name);
        let level = levels[s.part];
        let _ = write!(
            w,
            r#"<g class="part" data-part="{name}" data-level="{level}">"#
        );
        if detail {
            let _ = write!(w, "<title>{name} (level {level})</title>");
        }
        let place = |p: &nalgebra::Vector3<f64>| screen(view.cam.project(p));
        paint::solid(w, s, &view.cam, &place, &colour);
        let _ = writeln!(w, "</g>");
    }
}

/// `head` and then `names` separated by commas, in lines of at most `width` pixels of 11 px
/// text (each line but the last ends with its comma).
fn wrap(head: &str, names: &[String], width: f64) -> Vec<String> {
    let fits = ((width / 6.2) as usize).max(20);
    let mut lines = vec![head.to_string()];
    for (k, name) in names.iter().enumerate() {
        let item = if k + 1 < names.len() {
            format!("{name},")
        } else {
            name.clone()
        };
        let line = lines.last_mut().expect("one line at least");
        if line.len() + 1 + item.len() > fits && line.len() > head.len() {
            lines.push(item);
        } else {
            if line.len() > head.len() {
                line.push(' ');
            }
            line.push_str(&item);
        }
    }
    lines
}

/// The structure (its parts drawn as `solids`) as an SVG document; `allocation` gives the UAVs
/// of each part (needed for [`Colouring::Uav`]).
pub fn svg(
    scene: &Scene,
    solids: &Solids,
    plan: &AssemblyPlan,
    allocation: Option<&Allocation>,
    options: &StructureOptions,
) -> String {
    let view = View::new(scene, solids, options);
    let (levels, count) = part_levels(scene, plan);
    let all_paints = paints(scene, &levels, count, allocation, options);
    let width = options.width.max(320.0);
    let inner = width - 2.0 * MARGIN;
    let scale = view.scale(inner, MAIN_MAX_H);
    let main_w = (view.hi[0] - view.lo[0]) * scale;
    let main_h = (view.hi[1] - view.lo[1]) * scale;
    let top = 52.0;
    let at = [MARGIN + (inner - main_w) / 2.0, top];
    let mut body = String::new();
    let w = &mut body;
    let _ = writeln!(w, r#"<g class="view">"#);
    draw_parts(
        w,
        &view,
        scene,
        &levels,
        (at, scale),
        &|p| Some(all_paints[p].clone()),
        true,
    );
    let _ = writeln!(w, "</g>");

    // Labels where each part can be seen: on its largest visible face, nearest its centre.
    let seen = visible_points(view.solids, &view.order, &view.cam);
    let mut hidden = Vec::new();
    let _ = writeln!(
        w,
        r#"<g class="labels" font-size="11" text-anchor="middle">"#
    );
    let mut of_part: Vec<Vec<usize>> = vec![Vec::new(); scene.parts.len()];
    for (si, s) in view.solids.iter().enumerate() {
        if let Some(v) = of_part.get_mut(s.part) {
            v.push(si);
        }
    }
    // Names that would cover a name drawn before are left out (the part's tooltip still
    // names it): a crowded structure stays legible.
    let mut layout = Layout::new(Boxed {
        x0: 0.0,
        y0: 0.0,
        x1: width,
        y1: top + main_h,
    });
    for (pi, part) in scene.parts.iter().enumerate() {
        let mut best: Option<([f64; 2], f64)> = None;
        for &si in &of_part[pi] {
            let s = &view.solids[si];
            for (fi, f) in s.faces.iter().enumerate() {
                let on: Vec<[f64; 2]> = seen[si]
                    .iter()
                    .filter(|(k, _)| *k == fi)
                    .map(|(_, p)| *p)
                    .collect();
                let Some(first) = on.first() else { continue };
                let face_pts: Vec<[f64; 2]> = f
                    .corners
                    .iter()
                    .map(|&c| view.cam.project(&s.points[c]))
                    .collect();
                let area = polygon_area(&face_pts) * on.len() as f64;
                if best.is_none_or(|(_, a)| area > a) {
                    best = Some((*first, area));
                }
            }
        }
        let name = escape(&part.name);
        match best {
            Some((p, _)) => {
                let [x, y] = [
                    at[0] + (p[0] - view.lo[0]) * scale,
                    at[1] + (p[1] - view.lo[1]) * scale,
                ];
                let tw = text_width(&part.name, 11.0, false);
                let y0 = y + 4.0 - 0.9 * 11.0;
                let b = Boxed {
                    x0: x - tw / 2.0,
                    y0,
                    x1: x + tw / 2.0,
                    y1: y0 + text_height(1, 11.0, 0.0),
                };
                if !layout.take(b) {
                    continue;
                }
                let fill = match &all_paints[pi] {
                    Paint::Plain(c) => ink(*c),
                    Paint::Pair(..) => "#111",
                };
                let halo = if fill == "#fff" { "#222" } else { "#fff" };
                let _ = writeln!(
                    w,
                    r#"<text class="label" data-part="{name}" x="{}" y="{}" fill="{fill}" stroke="{halo}" stroke-width="2.5" stroke-opacity="0.8" paint-order="stroke">{name}</text>"#,
                    num(x),
                    num(y + 4.0)
                );
            }
            None => hidden.push(part.name.clone()),
        }
    }
    let _ = writeln!(w, "</g>");
    let mut y = top + main_h + 18.0;
    if layout.left_out() > 0 {
        let n = layout.left_out();
        let s = if n == 1 { "" } else { "s" };
        let _ = writeln!(
            w,
            r##"<text class="left-out" x="{MARGIN}" y="{}" font-size="11" fill="#555">{n} part name{s} left out: no room for them (a part's tooltip names it)</text>"##,
            num(y)
        );
        y += 18.0;
    }
    if !hidden.is_empty() {
        let lines = wrap("Hidden from this angle: ", &hidden, inner);
        let _ = write!(
            w,
            r##"<text class="hidden-parts" x="{MARGIN}" y="{}" font-size="11" fill="#555">"##,
            num(y)
        );
        for (k, line) in lines.iter().enumerate() {
            let dy = if k == 0 { 0.0 } else { 14.0 };
            let _ = write!(
                w,
                r#"<tspan x="{MARGIN}" dy="{dy}">{}</tspan>"#,
                escape(line)
            );
        }
        let _ = writeln!(w, "</text>");
        y += 18.0 + 14.0 * (lines.len() - 1) as f64;
    }
    y = legend(w, scene, &levels, count, &all_paints, options, y);

    if options.strip {
        y = strip(
            w,
            &view,
            scene,
            &levels,
            count,
            &all_paints,
            width,
            y + 10.0,
        );
    }
    let height = y + 12.0;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" font-family="Helvetica, Arial, sans-serif" font-size="11" class="structure">"##,
        num(width),
        num(height),
        num(width),
        num(height)
    );
    let pairs: Vec<&Paint> = {
        let mut seen_ids: Vec<&str> = Vec::new();
        all_paints
            .iter()
            .filter(|p| match p {
                Paint::Pair(id, ..) if !seen_ids.contains(&id.as_str()) => {
                    seen_ids.push(id);
                    true
                }
                _ => false,
            })
            .collect()
    };
    if !pairs.is_empty() {
        let _ = writeln!(out, "<defs>");
        for p in pairs {
            if let Paint::Pair(id, a, b) = p {
                let _ = writeln!(
                    out,
                    r#"<pattern id="{id}" patternUnits="userSpaceOnUse" width="10" height="10" patternTransform="rotate(45)"><rect width="5" height="10" fill="{}"/><rect x="5" width="5" height="10" fill="{}"/></pattern>"#,
                    hex(*a),
                    hex(*b)
                );
            }
        }
        let _ = writeln!(out, "</defs>");
    }
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let what = match options.colour {
        Colouring::Level => "coloured by assembly level",
        Colouring::Uav => "coloured by the UAVs that carry them",
    };
    let _ = writeln!(
        out,
        r#"<text class="title" x="{MARGIN}" y="26" font-size="15" font-weight="bold">{}: the structure, {} {what}</text>"#,
        escape(&scene.name),
        crate::output::count(scene.parts.len(), "part")
    );
    out.push_str(&body);
    out.push_str("</svg>\n");
    out
}

fn polygon_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1])
        .sum::<f64>()
        .abs()
        / 2.0
}

/// The colour key; returns the y under it.
fn legend(
    w: &mut String,
    scene: &Scene,
    levels: &[usize],
    count: usize,
    paints: &[Paint],
    options: &StructureOptions,
    y: f64,
) -> f64 {
    let mut items: Vec<(String, String)> = Vec::new(); // (fill, text)
    match options.colour {
        Colouring::Level => {
            for k in 0..count {
                let n = levels.iter().filter(|l| **l == k).count();
                let what = if k == 0 { " (needs no part)" } else { "" };
                items.push((
                    hex(level_colour(k, count)),
                    format!("level {k}: {}{what}", crate::output::count(n, "part")),
                ));
            }
        }
        Colouring::Uav => {
            for (i, u) in scene.uavs.iter().enumerate() {
                items.push((uav_colour(i), u.name.clone()));
            }
            let mut pairs: Vec<(&str, String)> = Vec::new();
            for (p, part) in paints.iter().zip(&scene.parts) {
                if let Paint::Pair(id, ..) = p {
                    match pairs.iter_mut().find(|(i, _)| i == id) {
                        Some((_, names)) => {
                            names.push_str(", ");
                            names.push_str(&part.name);
                        }
                        None => pairs.push((id, part.name.clone())),
                    }
                }
            }
            for (id, names) in pairs {
                items.push((format!("url(#{id})"), format!("two UAVs: {names}")));
            }
        }
    }
    let _ = writeln!(w, r#"<g class="legend">"#);
    let col_w = 230.0;
    let cols = ((options.width - 2.0 * MARGIN) / col_w).floor().max(1.0) as usize;
    for (i, (fill, text)) in items.iter().enumerate() {
        let x = MARGIN + (i % cols) as f64 * col_w;
        let ly = y + (i / cols) as f64 * 18.0;
        let _ = writeln!(
            w,
            r##"<rect x="{}" y="{}" width="14" height="12" fill="{fill}" stroke="#333" stroke-width="0.5"/><text x="{}" y="{}">{}</text>"##,
            num(x),
            num(ly),
            num(x + 19.0),
            num(ly + 10.0),
            escape(text)
        );
    }
    let _ = writeln!(w, "</g>");
    y + items.len().div_ceil(cols) as f64 * 18.0 + 4.0
}

/// The frames after each level; returns the y under them.
#[allow(clippy::too_many_arguments)]
fn strip(
    w: &mut String,
    view: &View,
    scene: &Scene,
    levels: &[usize],
    count: usize,
    paints: &[Paint],
    width: f64,
    y: f64,
) -> f64 {
    let cols = ((width - 2.0 * MARGIN) / FRAME_W).floor().max(1.0) as usize;
    let frame_w = ((width - 2.0 * MARGIN) / cols as f64).min(FRAME_W * 1.4);
    let pad = 8.0;
    let scale = view.scale(frame_w - 2.0 * pad, frame_w * 0.7);
    let frame_h = (view.hi[1] - view.lo[1]) * scale + 2.0 * pad + 30.0;
    let _ = writeln!(
        w,
        r#"<text class="strip-title" x="{MARGIN}" y="{}" font-size="13" font-weight="bold">The structure after each level of the assembly plan</text>"#,
        num(y + 12.0)
    );
    let top = y + 22.0;
    let _ = writeln!(w, r#"<g class="strip">"#);
    for k in 0..count {
        let fx = MARGIN + (k % cols) as f64 * frame_w;
        let fy = top + (k / cols) as f64 * (frame_h + 8.0);
        let added = levels.iter().filter(|l| **l == k).count();
        let total = levels.iter().filter(|l| **l <= k).count();
        let _ = writeln!(
            w,
            r##"<g class="frame" data-level="{k}"><rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#d5dae0"/><text x="{}" y="{}" font-size="11" font-weight="bold">after level {k}</text><text x="{}" y="{}" font-size="10" fill="#555">+{added}, {total} of {}</text>"##,
            num(fx + 2.0),
            num(fy),
            num(frame_w - 4.0),
            num(frame_h),
            num(fx + pad),
            num(fy + 14.0),
            num(fx + pad),
            num(fy + 26.0),
            crate::output::count(scene.parts.len(), "part")
        );
        let content_w = (view.hi[0] - view.lo[0]) * scale;
        let at = [fx + (frame_w - content_w) / 2.0, fy + 30.0 + pad];
        let paint = |p: usize| match levels[p].cmp(&k) {
            std::cmp::Ordering::Less => Some(Paint::Plain(GREY)),
            std::cmp::Ordering::Equal => Some(paints[p].clone()),
            std::cmp::Ordering::Greater => None,
        };
        draw_parts(w, view, scene, levels, (at, scale), &paint, false);
        let _ = writeln!(w, "</g>");
    }
    let _ = writeln!(w, "</g>");
    top + count.div_ceil(cols) as f64 * (frame_h + 8.0)
}
