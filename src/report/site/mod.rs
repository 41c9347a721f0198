//! Fig. 1: the site from above, to scale: the stock areas and their locations, the assembly
//! area (with the structure's footprint), the homes, every location numbered as in the problem;
//! each UAV's route from the plan in its colour (cooperative legs dashed), a legend and a scale
//! bar. An area whose locations lie too close together to number on the map (the assembly
//! locations above a structure) is drawn again, magnified, under the map. The map leaves room
//! for its insets (and the legend beside them when it fits) so that the whole picture is at
//! most [`HEIGHT_PER_WIDTH`] times as high as it is wide: it fits a window of about that shape
//! without scrolling. No label covers another label or a marker (`labels`).
//!
//! The root element carries `data-world="A B S"`: a point (x, y) of the site is drawn at
//! (A + S x, B - S y) in the picture (the HTML replay places its UAVs with it).
//!
//! ```
//! let scene = aerie::scene::arcas11();
//! let solids = aerie::report::Solids::of(&scene).unwrap();
//! let svg = aerie::report::site::svg(&scene, &solids, &Default::default(), &Default::default());
//! assert!(svg.contains(r#"data-kind="home""#) && svg.contains("stock area A"));
//! ```

mod insets;
mod marks;
mod merge;

use super::Solids;
use super::labels::{self, Boxed, Layout, text_height, text_width};
use super::projection::outline;
use super::svg::{escape, nice, num, points, short, uav_colour};
use super::track::{Track, tracks};
use crate::scene::{Location, LocationKind, Scene};
use crate::temporal::Schedule;
use insets::{Inset, inset_rows, insets};
use marks::{Homes, Place, legend, legend_lines, location, scale_bar};
use merge::places;
use std::collections::HashMap;
use std::fmt::Write as _;

/// How to draw the site.
#[derive(Debug, Clone)]
pub struct SiteOptions {
    /// Width of the picture in pixels.
    pub width: f64,
    /// Prefix of every `id` in the picture, so that several can share one HTML page.
    pub id_prefix: String,
}

impl Default for SiteOptions {
    fn default() -> Self {
        SiteOptions {
            width: 1000.0,
            id_prefix: "site-".into(),
        }
    }
}

const MARGIN: f64 = 28.0;
const TOP: f64 = 44.0;
const MAP_MAX_H: f64 = 620.0;
const MAP_MIN_H: f64 = 380.0;
/// The picture's height at most, per pixel of its width (when the map can shrink to
/// `MAP_MIN_H` for it).
pub const HEIGHT_PER_WIDTH: f64 = 0.8;
/// Under the map: the scale bar's height.
const SCALE_BAR_H: f64 = 36.0;
/// Locations closer than this on the map (pixels) are numbered in a magnified inset.
const CROWDED: f64 = 18.0;
const INSET_MAX_W: f64 = 560.0;
const INSET_MAX_H: f64 = 420.0;
/// An inset may be this high (its drawing) even when the picture then grows past
/// [`HEIGHT_PER_WIDTH`]: a large crowded area stays legible.
const INSET_MIN_H: f64 = 300.0;
/// Around an inset's drawing, inside its frame.
const INSET_PAD: f64 = 45.0;
/// The legend's column width.
const LEGEND_COL: f64 = 270.0;
/// The smallest distance (pixels) between two numbered places in an inset.
const INSET_SPACING: f64 = 34.0;

/// World (x, y) to picture coordinates: `(a + s x, b - s y)`.
#[derive(Debug, Clone, Copy)]
struct Frame {
    a: f64,
    b: f64,
    s: f64,
}

impl Frame {
    /// The frame that draws the world box `lo..hi` at scale `s` with its top-left at `at`.
    fn new(lo: [f64; 2], hi: [f64; 2], s: f64, at: [f64; 2]) -> Frame {
        Frame {
            a: at[0] - lo[0] * s,
            b: at[1] + hi[1] * s,
            s,
        }
    }

    fn xy(&self, x: f64, y: f64) -> [f64; 2] {
        [self.a + self.s * x, self.b - self.s * y]
    }
}

/// A group of locations drawn as one area: its kind and name, and the location ids.
struct Area {
    kind: LocationKind,
    name: String,
    ids: Vec<u32>,
}

fn kind_name(kind: LocationKind) -> &'static str {
    match kind {
        LocationKind::Stock => "stock",
        LocationKind::Assembly => "assembly",
        LocationKind::Home => "home",
    }
}

fn areas(scene: &Scene) -> Vec<Area> {
    let mut out: Vec<Area> = Vec::new();
    let mut locs: Vec<_> = scene.locations.iter().collect();
    locs.sort_by_key(|l| l.id);
    for l in locs {
        let name = match (l.kind, &l.area) {
            (LocationKind::Stock, Some(a)) if a != "stock" => format!("stock area {a}"),
            (LocationKind::Stock, _) => "stock area".to_string(),
            (LocationKind::Assembly, _) => "assembly area".to_string(),
            (LocationKind::Home, _) => "homes".to_string(),
        };
        match out.iter_mut().find(|a| a.kind == l.kind && a.name == name) {
            Some(a) => a.ids.push(l.id),
            None => out.push(Area {
                kind: l.kind,
                name,
                ids: vec![l.id],
            }),
        }
    }
    out
}

/// The structure's outline from above: per part, the convex outline of its points.
fn footprints(scene: &Scene, solids: &Solids) -> Vec<(String, Vec<[f64; 2]>)> {
    solids
        .0
        .iter()
        .map(|s| {
            let name = scene.parts[s.part].name.clone();
            (name, outline(s.points.iter().map(|p| [p.x, p.y])))
        })
        .collect()
}

/// Where location `id` is on the ground (`index`: the scene's [`Scene::location_index`]).
fn position(index: &HashMap<u32, &Location>, id: u32) -> [f64; 2] {
    index
        .get(&id)
        .map_or([0.0, 0.0], |l| [l.position.x, l.position.y])
}

fn bounds(pts: impl Iterator<Item = [f64; 2]>) -> ([f64; 2], [f64; 2]) {
    pts.fold(([f64::MAX; 2], [f64::MIN; 2]), |(lo, hi), p| {
        (
            [lo[0].min(p[0]), lo[1].min(p[1])],
            [hi[0].max(p[0]), hi[1].max(p[1])],
        )
    })
}

/// The world box of an area: its locations, and the structure's footprint for the assembly
/// area.
fn area_bounds(
    index: &HashMap<u32, &Location>,
    area: &Area,
    feet: &[(String, Vec<[f64; 2]>)],
) -> ([f64; 2], [f64; 2]) {
    let mut pts: Vec<[f64; 2]> = area.ids.iter().map(|&id| position(index, id)).collect();
    if area.kind == LocationKind::Assembly {
        pts.extend(feet.iter().flat_map(|(_, o)| o.iter().copied()));
    }
    bounds(pts.into_iter())
}

/// The site of `scene` (its parts drawn as `solids`) with the routes of `schedule` as an SVG
/// document.
pub fn svg(scene: &Scene, solids: &Solids, schedule: &Schedule, options: &SiteOptions) -> String {
    let width = options.width.max(480.0);
    let tracks = tracks(scene, schedule);
    let index = scene.location_index();
    let homes = Homes::of(scene);
    let feet = footprints(scene, solids);
    let areas = areas(scene);
    let all = scene
        .locations
        .iter()
        .map(|l| [l.position.x, l.position.y])
        .chain(feet.iter().flat_map(|(_, o)| o.iter().copied()));
    let (mut lo, mut hi) = bounds(all);
    if lo[0] > hi[0] {
        (lo, hi) = ([0.0, 0.0], [1.0, 1.0]);
    }
    let pad = 0.06 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1.0);
    let (lo, hi) = ([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad]);
    let map_w = width - 2.0 * MARGIN;
    let scale = |map_h: f64| (map_w / (hi[0] - lo[0])).min(map_h / (hi[1] - lo[1]));

    // What goes under the map decides how high the map may be: the insets, with the legend
    // beside them when there is room for a column of it, else under them.
    let bottom = |insets: &[Inset]| {
        let (corners, first_w, rows_h) = inset_rows(insets, width);
        // Beside the insets only when they stand in one row: a second row would run into it.
        let one_row = corners.iter().all(|c| c[1] == 0.0);
        let beside = !insets.is_empty() && one_row && first_w + 24.0 + LEGEND_COL <= map_w;
        let legend_h =
            |cols: usize| 10.0 + legend_lines(scene.uavs.len()).div_ceil(cols) as f64 * 18.0;
        let cols = ((map_w / LEGEND_COL).floor() as usize).max(1);
        let h = if beside {
            let cols = (((map_w - first_w - 24.0) / LEGEND_COL).floor() as usize).max(1);
            rows_h.max(legend_h(cols))
        } else {
            rows_h + legend_h(cols)
        };
        (beside, h + 20.0)
    };
    let room =
        |insets: &[Inset]| HEIGHT_PER_WIDTH * width - TOP - SCALE_BAR_H - bottom(insets).1 - 10.0;
    // The insets may take what the map at its largest leaves (between their bounds).
    let largest = scale(MAP_MAX_H);
    let inset_h = HEIGHT_PER_WIDTH * width
        - TOP
        - SCALE_BAR_H
        - (hi[1] - lo[1]) * largest
        - 2.0 * INSET_PAD
        - 50.0;
    let inset_h = inset_h.clamp(INSET_MIN_H, INSET_MAX_H);
    let first = insets(&index, &areas, &feet, largest, inset_h);
    let s = scale(room(&first).clamp(MAP_MIN_H, MAP_MAX_H));
    let insets = insets(&index, &areas, &feet, s, inset_h);
    let (dw, dh) = ((hi[0] - lo[0]) * s, (hi[1] - lo[1]) * s);
    let at = [MARGIN + (map_w - dw) / 2.0, TOP];
    let frame = Frame::new(lo, hi, s, at);
    let p = &options.id_prefix;

    let mut w = String::new();
    let _ = writeln!(
        w,
        r##"<svg xmlns="http://www.w3.org/2000/svg" class="site" width="{{W}}" height="{{H}}" viewBox="0 0 {{W}} {{H}}" font-family="Helvetica, Arial, sans-serif" font-size="11" data-world="{} {} {}">"##,
        frame.a, frame.b, frame.s
    );
    let _ = writeln!(w, "<defs>");
    for (k, _) in tracks.iter().enumerate() {
        let _ = writeln!(
            w,
            r#"<marker id="{p}arrow-{k}" viewBox="0 0 10 10" refX="5" refY="5" markerWidth="7" markerHeight="7" markerUnits="userSpaceOnUse" orient="auto"><path d="M0,1 L9,5 L0,9 z" fill="{}"/></marker>"#,
            uav_colour(k)
        );
    }
    let _ = writeln!(w, "</defs>");
    let _ = writeln!(w, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        w,
        r#"<text class="title" x="{MARGIN}" y="26" font-size="15" font-weight="bold">{}: the site from above, {} locations, {} UAVs and their routes</text>"#,
        escape(&scene.name),
        scene.locations.len(),
        scene.uavs.len()
    );
    let _ = writeln!(
        w,
        r##"<rect class="map-frame" x="{}" y="{}" width="{}" height="{}" fill="#fbfcfd" stroke="#aab3bd"/>"##,
        num(at[0]),
        num(at[1]),
        num(dw),
        num(dh)
    );
    grid(&mut w, lo, hi, &frame);

    // The markers and the labels: markers first, then the area names (above their area's
    // top-left corner, else its top-right, bottom-left or bottom-right), the UAV names and
    // the numbers, each where it covers nothing placed before.
    let crowded: Vec<u32> = insets
        .iter()
        .flat_map(|i| i.area.ids.iter().copied())
        .collect();
    let map_places: Vec<Place> = areas
        .iter()
        .flat_map(|area| {
            let numbered = !crowded.contains(&area.ids[0]);
            places(&index, &area.ids, s, 3.0)
                .into_iter()
                .map(move |(pos, ids)| Place {
                    kind: area.kind,
                    at: frame.xy(pos[0], pos[1]),
                    ids,
                    numbered,
                })
        })
        .collect();
    // Labels stay within the map's height and the picture's width (over the frame's edge
    // if need be, as a name beside a home at the map's edge).
    let mut layout = Layout::new(Boxed {
        x0: MARGIN / 2.0,
        y0: at[1],
        x1: width - MARGIN / 2.0,
        y1: at[1] + dh,
    });
    let rects: Vec<Boxed> = areas
        .iter()
        .map(|area| {
            let (alo, ahi) = area_bounds(&index, area, &feet);
            let (a, b) = (frame.xy(alo[0], ahi[1]), frame.xy(ahi[0], alo[1]));
            Boxed {
                x0: a[0] - 12.0,
                y0: a[1] - 12.0,
                x1: b[0] + 12.0,
                y1: b[1] + 12.0,
            }
        })
        .collect();
    let mut names: Vec<(String, Option<labels::Placed>)> = Vec::new();
    marks::block(&map_places, &mut layout);
    for (area, r) in areas.iter().zip(&rects) {
        let (tw, th) = (
            text_width(&area.name, 11.0, true),
            text_height(1, 11.0, 0.0),
        );
        let above = r.y0 - 4.0 - th;
        let below = r.y1 + 3.0;
        let spots = [
            [r.x0, above],
            [r.x1 - tw, above],
            [r.x0, below],
            [r.x1 - tw, below],
        ]
        .map(|[x, y]| Boxed {
            x0: x,
            y0: y,
            x1: x + tw,
            y1: y + th,
        });
        names.push((escape(&area.name), layout.preferring(&spots, [r.x0, r.y0])));
    }
    let map_labels = marks::place(&homes, &map_places, &mut layout);

    // Areas, then the structure's footprint, routes, locations.
    let _ = writeln!(w, r#"<g class="areas">"#);
    let mut names_svg = String::new();
    for ((area, r), (name, placed)) in areas.iter().zip(&rects).zip(&names) {
        let fill = match area.kind {
            LocationKind::Stock => "#fdf3e1",
            LocationKind::Assembly => "#e6f0fa",
            LocationKind::Home => "#eef6ea",
        };
        let _ = writeln!(
            w,
            r##"<g class="area" data-kind="{}"><rect x="{}" y="{}" width="{}" height="{}" rx="6" fill="{fill}" stroke="#9aa5b1" stroke-dasharray="4 3"/></g>"##,
            kind_name(area.kind),
            num(r.x0),
            num(r.y0),
            num(r.x1 - r.x0),
            num(r.y1 - r.y0),
        );
        let Some(placed) = placed else {
            continue;
        };
        let [tx, ty] = placed.baseline(11.0, 0.0, 0);
        let _ = write!(
            names_svg,
            r##"{}<text class="label" x="{}" y="{}"{} font-size="11" font-weight="bold" fill="#44505c" stroke="#fff" stroke-width="2.5" paint-order="stroke">{name}</text>"##,
            placed.leader_svg(),
            num(tx),
            num(ty),
            placed.bounds.attribute(),
        );
    }
    let _ = writeln!(w, "</g>");
    footprint(&mut w, &feet, &frame);
    routes(&mut w, &index, &tracks, &frame, p);
    // The area names over the routes.
    let _ = writeln!(w, r#"<g class="area-names">{names_svg}</g>"#);
    let _ = writeln!(w, r#"<g class="locations">"#);
    for (place, labels) in map_places.iter().zip(&map_labels) {
        location(&mut w, &homes, place, labels);
    }
    let _ = writeln!(w, "</g>");
    let top = scale_bar(&mut w, s, [at[0], at[1] + dh + 22.0], "m") + 6.0;
    if layout.left_out() > 0 {
        let _ = writeln!(
            w,
            r##"<text class="left-out" x="{}" y="{}" font-size="10" text-anchor="end" fill="#44505c">{}</text>"##,
            num(at[0] + dw),
            num(at[1] - 4.0),
            left_out(layout.left_out())
        );
    }

    // Insets for crowded areas, side by side under the map; the legend beside them or under.
    let (corners, first_w, rows_h) = inset_rows(&insets, width);
    for (inset, corner) in insets.iter().zip(&corners) {
        let [iw, ih] = inset.size;
        let box_at = [corner[0], top + corner[1] + 18.0];
        let (alo, ahi) = (inset.lo, inset.hi);
        let is = inset.scale;
        let inner = Frame::new(alo, ahi, is, [box_at[0] + INSET_PAD, box_at[1] + INSET_PAD]);
        let (ma, mb) = (frame.xy(alo[0], alo[1]), frame.xy(ahi[0], alo[1]));
        let here: Vec<Place> = places(&index, &inset.area.ids, is, 3.0)
            .into_iter()
            .map(|(pos, ids)| Place {
                kind: inset.area.kind,
                at: inner.xy(pos[0], pos[1]),
                ids,
                numbered: true,
            })
            .collect();
        let mut layout = Layout::new(Boxed {
            x0: box_at[0],
            y0: box_at[1],
            x1: box_at[0] + iw,
            y1: box_at[1] + ih - 26.0,
        });
        marks::block(&here, &mut layout);
        let labels = marks::place(&homes, &here, &mut layout);
        let note = match layout.left_out() {
            0 => String::new(),
            n => format!(
                r#"<tspan class="left-out" font-weight="normal">: {}</tspan>"#,
                left_out(n)
            ),
        };
        let _ = writeln!(
            w,
            r##"<g class="inset" data-kind="{}"><line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#9aa5b1" stroke-dasharray="3 3"/><line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#9aa5b1" stroke-dasharray="3 3"/><rect x="{}" y="{}" width="{}" height="{}" fill="#fbfcfd" stroke="#9aa5b1"/><text x="{}" y="{}" font-weight="bold" fill="#44505c">{}, magnified {}x{note}</text>"##,
            kind_name(inset.area.kind),
            num(ma[0] - 12.0),
            num(ma[1] + 12.0),
            num(box_at[0]),
            num(box_at[1]),
            num(mb[0] + 12.0),
            num(mb[1] + 12.0),
            num(box_at[0] + iw),
            num(box_at[1]),
            num(box_at[0]),
            num(box_at[1]),
            num(iw),
            num(ih),
            num(box_at[0]),
            num(box_at[1] - 5.0),
            escape(&inset.area.name),
            short((is / s).round())
        );
        // The structure stands in the assembly area: drawn in its inset only (in another
        // it would fall outside the frame).
        if inset.area.kind == LocationKind::Assembly {
            footprint(&mut w, &feet, &inner);
        }
        for (place, labels) in here.iter().zip(&labels) {
            location(&mut w, &homes, place, labels);
        }
        scale_bar(&mut w, is, [box_at[0] + 10.0, box_at[1] + ih - 12.0], "m");
        let _ = writeln!(w, "</g>");
    }
    let (beside, _) = bottom(&insets);
    let y = if beside {
        let x = MARGIN + first_w + 24.0;
        legend(&mut w, scene, &tracks, x, width - MARGIN - x, top + 8.0).max(top + rows_h)
    } else {
        legend(&mut w, scene, &tracks, MARGIN, map_w, top + rows_h + 10.0)
    };
    let height = y + 10.0;
    w.push_str("</svg>\n");
    w.replace("{W}", &num(width)).replace("{H}", &num(height))
}

/// The note over the map or beside an inset's caption when its labels did not all fit.
fn left_out(n: usize) -> String {
    let s = if n == 1 { "" } else { "s" };
    format!("{n} label{s} left out: no room for them")
}

fn grid(w: &mut String, lo: [f64; 2], hi: [f64; 2], frame: &Frame) {
    let step = nice((hi[0] - lo[0]).max(hi[1] - lo[1]) / 12.0);
    let _ = writeln!(w, r##"<g class="grid" stroke="#eceff2" stroke-width="1">"##);
    // Vertical lines (axis 0), then horizontal ones (axis 1), at multiples of the step.
    for axis in 0..2 {
        let mut at = (lo[axis] / step).ceil() * step;
        while at <= hi[axis] {
            let (a, b) = if axis == 0 {
                (frame.xy(at, lo[1]), frame.xy(at, hi[1]))
            } else {
                (frame.xy(lo[0], at), frame.xy(hi[0], at))
            };
            let _ = writeln!(
                w,
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
                num(a[0]),
                num(a[1]),
                num(b[0]),
                num(b[1])
            );
            at += step;
        }
    }
    let _ = writeln!(w, "</g>");
}

fn footprint(w: &mut String, feet: &[(String, Vec<[f64; 2]>)], frame: &Frame) {
    let _ = writeln!(
        w,
        r##"<g class="footprint" fill="#c9d1da" stroke="#7d8894" stroke-width="0.6" fill-opacity="0.7">"##
    );
    for (name, o) in feet {
        let pts: Vec<[f64; 2]> = o.iter().map(|p| frame.xy(p[0], p[1])).collect();
        let _ = writeln!(
            w,
            r#"<polygon data-part="{}" points="{}"/>"#,
            escape(name),
            points(&pts)
        );
    }
    let _ = writeln!(w, "</g>");
}

/// Each UAV's legs, offset sideways by UAV so that shared legs stay apart (within a band of
/// 16 pixels whatever the fleet: a leg of a fleet of a thousand stays where it flies).
fn routes(
    w: &mut String,
    index: &HashMap<u32, &Location>,
    tracks: &[Track],
    frame: &Frame,
    prefix: &str,
) {
    let n = tracks.len() as f64;
    // 2.2 pixels apart, closer in a large fleet: the routes' offsets span 16 pixels at most.
    let apart = if n > 1.0 {
        2.2f64.min(16.0 / (n - 1.0))
    } else {
        2.2
    };
    let _ = writeln!(
        w,
        r#"<g class="routes" fill="none" stroke-width="1.6" stroke-linecap="round">"#
    );
    for (k, t) in tracks.iter().enumerate() {
        let off = (k as f64 - (n - 1.0) / 2.0) * apart;
        let _ = writeln!(
            w,
            r#"<g class="route" data-uav="{}" stroke="{}" stroke-opacity="0.8">"#,
            escape(&t.uav),
            uav_colour(k)
        );
        for leg in &t.legs {
            let (a, b) = (position(index, leg.from), position(index, leg.to));
            let (a, b) = (frame.xy(a[0], a[1]), frame.xy(b[0], b[1]));
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = (dx * dx + dy * dy).sqrt();
            if len < 1e-6 {
                continue;
            }
            let (ox, oy) = (-dy / len * off, dx / len * off);
            let (a, b) = ([a[0] + ox, a[1] + oy], [b[0] + ox, b[1] + oy]);
            let m = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            let (class, dash) = if leg.cooperative {
                ("leg cooperative", r#" stroke-dasharray="7 4""#)
            } else {
                ("leg", "")
            };
            let _ = writeln!(
                w,
                r#"<path class="{class}" data-step="{}" d="M{} {} L{} {} L{} {}" marker-mid="url(#{prefix}arrow-{k})"{dash}/>"#,
                leg.step,
                num(a[0]),
                num(a[1]),
                num(m[0]),
                num(m[1]),
                num(b[0]),
                num(b[1])
            );
        }
        let _ = writeln!(w, "</g>");
    }
    let _ = writeln!(w, "</g>");
}
