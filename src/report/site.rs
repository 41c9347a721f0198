//! Fig. 1: the site from above, to scale: the stock areas and their locations, the assembly
//! area (with the structure's footprint), the homes, every location numbered as in the problem;
//! each UAV's route from the plan in its colour (cooperative legs dashed), a legend and a scale
//! bar. An area whose locations lie too close together to number on the map (the assembly
//! locations above a structure) is drawn again, magnified, under the map.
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

use super::Solids;
use super::projection::outline;
use super::svg::{escape, nice, num, points, short, uav_colour};
use super::track::{Track, tracks};
use crate::scene::{LocationKind, Scene};
use crate::temporal::Schedule;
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
/// Locations closer than this on the map (pixels) are numbered in a magnified inset.
const CROWDED: f64 = 18.0;
const INSET_MAX_W: f64 = 560.0;
const INSET_MAX_H: f64 = 420.0;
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

fn position(scene: &Scene, id: u32) -> [f64; 2] {
    scene
        .location(id)
        .map_or([0.0, 0.0], |l| [l.position.x, l.position.y])
}

/// Places of an area: positions with the ids there (ids closer than `merge` pixels at scale
/// `s` share one place).
fn places(scene: &Scene, ids: &[u32], s: f64, merge: f64) -> Vec<([f64; 2], Vec<u32>)> {
    let mut out: Vec<([f64; 2], Vec<u32>)> = Vec::new();
    for &id in ids {
        let p = position(scene, id);
        match out
            .iter_mut()
            .find(|(q, _)| ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt() * s < merge)
        {
            Some((_, v)) => v.push(id),
            None => out.push((p, vec![id])),
        }
    }
    out
}

/// The smallest distance between two places, in metres (infinite for one place).
fn spacing(places: &[([f64; 2], Vec<u32>)]) -> f64 {
    let mut best = f64::INFINITY;
    for (i, (p, _)) in places.iter().enumerate() {
        for (q, _) in &places[i + 1..] {
            best = best.min(((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt());
        }
    }
    best
}

fn bounds(pts: impl Iterator<Item = [f64; 2]>) -> ([f64; 2], [f64; 2]) {
    pts.fold(([f64::MAX; 2], [f64::MIN; 2]), |(lo, hi), p| {
        (
            [lo[0].min(p[0]), lo[1].min(p[1])],
            [hi[0].max(p[0]), hi[1].max(p[1])],
        )
    })
}

/// The site of `scene` (its parts drawn as `solids`) with the routes of `schedule` as an SVG
/// document.
pub fn svg(scene: &Scene, solids: &Solids, schedule: &Schedule, options: &SiteOptions) -> String {
    let width = options.width.max(480.0);
    let tracks = tracks(scene, schedule);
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
    let s = (map_w / (hi[0] - lo[0])).min(MAP_MAX_H / (hi[1] - lo[1]));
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

    // Areas, then the structure's footprint, routes, locations.
    let mut insets: Vec<(&Area, [f64; 2], [f64; 2])> = Vec::new();
    let _ = writeln!(w, r#"<g class="areas">"#);
    for area in &areas {
        let mut pts: Vec<[f64; 2]> = area.ids.iter().map(|&id| position(scene, id)).collect();
        if area.kind == LocationKind::Assembly {
            pts.extend(feet.iter().flat_map(|(_, o)| o.iter().copied()));
        }
        let (alo, ahi) = bounds(pts.into_iter());
        let (a, b) = (frame.xy(alo[0], ahi[1]), frame.xy(ahi[0], alo[1]));
        let fill = match area.kind {
            LocationKind::Stock => "#fdf3e1",
            LocationKind::Assembly => "#e6f0fa",
            LocationKind::Home => "#eef6ea",
        };
        let _ = writeln!(
            w,
            r##"<g class="area" data-kind="{}"><rect x="{}" y="{}" width="{}" height="{}" rx="6" fill="{fill}" stroke="#9aa5b1" stroke-dasharray="4 3"/><text x="{}" y="{}" font-size="11" font-weight="bold" fill="#44505c">{}</text></g>"##,
            kind_name(area.kind),
            num(a[0] - 12.0),
            num(a[1] - 12.0),
            num(b[0] - a[0] + 24.0),
            num(b[1] - a[1] + 24.0),
            num(a[0] - 12.0),
            num(a[1] - 16.0),
            escape(&area.name)
        );
        let here = places(scene, &area.ids, s, 0.5);
        if spacing(&here) * s < CROWDED {
            insets.push((area, alo, ahi));
        }
    }
    let _ = writeln!(w, "</g>");
    footprint(&mut w, &feet, &frame);
    routes(&mut w, scene, &tracks, &frame, p);
    let crowded: Vec<u32> = insets
        .iter()
        .flat_map(|(a, ..)| a.ids.iter().copied())
        .collect();
    let _ = writeln!(w, r#"<g class="locations">"#);
    for area in &areas {
        let numbered = !crowded.contains(&area.ids[0]);
        for (pos, ids) in places(scene, &area.ids, s, 3.0) {
            location(
                &mut w,
                scene,
                area.kind,
                frame.xy(pos[0], pos[1]),
                &ids,
                numbered,
            );
        }
    }
    let _ = writeln!(w, "</g>");
    let mut y = at[1] + dh + 8.0;
    y = scale_bar(&mut w, s, [at[0], y + 14.0], "m") + 6.0;

    // Insets for crowded areas, side by side under the map.
    let mut x = MARGIN;
    let mut row_h: f64 = 0.0;
    for (area, alo, ahi) in &insets {
        let span = [(ahi[0] - alo[0]).max(1e-3), (ahi[1] - alo[1]).max(1e-3)];
        let fine = places(scene, &area.ids, 1e6, 0.5);
        let want = INSET_SPACING / spacing(&fine).max(1e-6);
        let is = want.min(INSET_MAX_W / span[0]).min(INSET_MAX_H / span[1]);
        let (iw, ih) = (span[0] * is + 90.0, span[1] * is + 90.0);
        if x + iw > width - MARGIN && x > MARGIN {
            x = MARGIN;
            y += row_h + 16.0;
            row_h = 0.0;
        }
        let box_at = [x, y + 18.0];
        let inner = Frame::new(*alo, *ahi, is, [box_at[0] + 45.0, box_at[1] + 45.0]);
        let (ma, mb) = (frame.xy(alo[0], alo[1]), frame.xy(ahi[0], alo[1]));
        let _ = writeln!(
            w,
            r##"<g class="inset" data-kind="{}"><line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#9aa5b1" stroke-dasharray="3 3"/><line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#9aa5b1" stroke-dasharray="3 3"/><rect x="{}" y="{}" width="{}" height="{}" fill="#fbfcfd" stroke="#9aa5b1"/><text x="{}" y="{}" font-weight="bold" fill="#44505c">{}, magnified {}x</text>"##,
            kind_name(area.kind),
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
            escape(&area.name),
            short((is / s).round())
        );
        footprint(&mut w, &feet, &inner);
        for (pos, ids) in places(scene, &area.ids, is, 3.0) {
            location(
                &mut w,
                scene,
                area.kind,
                inner.xy(pos[0], pos[1]),
                &ids,
                true,
            );
        }
        scale_bar(&mut w, is, [box_at[0] + 10.0, box_at[1] + ih - 12.0], "m");
        let _ = writeln!(w, "</g>");
        x += iw + 24.0;
        row_h = row_h.max(ih + 18.0);
    }
    y += row_h + 10.0;
    y = legend(&mut w, scene, &tracks, width, y);
    let height = y + 10.0;
    w.push_str("</svg>\n");
    w.replace("{W}", &num(width)).replace("{H}", &num(height))
}

fn grid(w: &mut String, lo: [f64; 2], hi: [f64; 2], frame: &Frame) {
    let step = nice((hi[0] - lo[0]).max(hi[1] - lo[1]) / 12.0);
    let _ = writeln!(w, r##"<g class="grid" stroke="#eceff2" stroke-width="1">"##);
    let mut gx = (lo[0] / step).ceil() * step;
    while gx <= hi[0] {
        let (a, b) = (frame.xy(gx, lo[1]), frame.xy(gx, hi[1]));
        let _ = writeln!(
            w,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
            num(a[0]),
            num(a[1]),
            num(b[0]),
            num(b[1])
        );
        gx += step;
    }
    let mut gy = (lo[1] / step).ceil() * step;
    while gy <= hi[1] {
        let (a, b) = (frame.xy(lo[0], gy), frame.xy(hi[0], gy));
        let _ = writeln!(
            w,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
            num(a[0]),
            num(a[1]),
            num(b[0]),
            num(b[1])
        );
        gy += step;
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

/// Each UAV's legs, offset sideways by UAV so that shared legs stay apart.
fn routes(w: &mut String, scene: &Scene, tracks: &[Track], frame: &Frame, prefix: &str) {
    let n = tracks.len() as f64;
    let _ = writeln!(
        w,
        r#"<g class="routes" fill="none" stroke-width="1.6" stroke-linecap="round">"#
    );
    for (k, t) in tracks.iter().enumerate() {
        let off = (k as f64 - (n - 1.0) / 2.0) * 2.2;
        let _ = writeln!(
            w,
            r#"<g class="route" data-uav="{}" stroke="{}" stroke-opacity="0.8">"#,
            escape(&t.uav),
            uav_colour(k)
        );
        for leg in &t.legs {
            let (a, b) = (position(scene, leg.from), position(scene, leg.to));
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

/// One location marker (several ids at one place share it), numbered or not.
fn location(
    w: &mut String,
    scene: &Scene,
    kind: LocationKind,
    at: [f64; 2],
    ids: &[u32],
    numbered: bool,
) {
    let [x, y] = at;
    let label = ids.iter().map(u32::to_string).collect::<Vec<_>>().join("/");
    let _ = write!(
        w,
        r#"<g class="location" data-id="{label}" data-kind="{}">"#,
        kind_name(kind)
    );
    match kind {
        LocationKind::Stock => {
            let _ = write!(
                w,
                r##"<rect x="{}" y="{}" width="9" height="9" fill="#fff" stroke="#8a5a00" stroke-width="1.2"/>"##,
                num(x - 4.5),
                num(y - 4.5)
            );
        }
        LocationKind::Assembly if !numbered => {
            let _ = write!(
                w,
                r##"<circle cx="{}" cy="{}" r="1.8" fill="#1d4f80"/>"##,
                num(x),
                num(y)
            );
        }
        LocationKind::Assembly => {
            let _ = write!(
                w,
                r##"<circle cx="{}" cy="{}" r="4" fill="#fff" stroke="#1d4f80" stroke-width="1.2"/>"##,
                num(x),
                num(y)
            );
        }
        LocationKind::Home => {
            let _ = write!(
                w,
                r##"<rect x="{}" y="{}" width="14" height="14" rx="3" fill="#fff" stroke="#2f6b2f" stroke-width="1.4"/><text x="{}" y="{}" font-size="9" font-weight="bold" text-anchor="middle" fill="#2f6b2f">H</text>"##,
                num(x - 7.0),
                num(y - 7.0),
                num(x),
                num(y + 3.2)
            );
            let uavs: Vec<(usize, &str)> = scene
                .uavs
                .iter()
                .enumerate()
                .filter(|(_, u)| ids.contains(&u.home))
                .map(|(i, u)| (i, u.name.as_str()))
                .collect();
            for (j, (i, name)) in uavs.iter().enumerate() {
                let _ = write!(
                    w,
                    r#"<text class="uav-name" x="{}" y="{}" font-size="10" font-weight="bold" fill="{}">{}</text>"#,
                    num(x + 10.0),
                    num(y + 13.0 + 10.0 * j as f64),
                    uav_colour(*i),
                    escape(name)
                );
            }
        }
    }
    if numbered {
        let dx = if kind == LocationKind::Home {
            10.0
        } else {
            6.0
        };
        let _ = write!(
            w,
            r##"<text x="{}" y="{}" font-size="9" fill="#222" stroke="#fff" stroke-width="2.2" paint-order="stroke">{}</text>"##,
            num(x + dx),
            num(y - 4.0),
            escape(&label)
        );
    }
    let _ = writeln!(w, "</g>");
}

/// A scale bar of a round length; returns the y under it.
fn scale_bar(w: &mut String, s: f64, at: [f64; 2], unit: &str) -> f64 {
    let len = nice(110.0 / s);
    let px = len * s;
    let [x, y] = at;
    let _ = writeln!(
        w,
        r##"<g class="scale-bar"><rect x="{}" y="{}" width="{}" height="5" fill="#333"/><rect x="{}" y="{}" width="{}" height="5" fill="#fff" stroke="#333"/><text x="{}" y="{}" font-size="10">0</text><text x="{}" y="{}" font-size="10" text-anchor="end">{} {unit}</text></g>"##,
        num(x),
        num(y),
        num(px / 2.0),
        num(x + px / 2.0),
        num(y),
        num(px / 2.0),
        num(x),
        num(y - 3.0),
        num(x + px),
        num(y - 3.0),
        short(len)
    );
    y + 8.0
}

/// The key: one line per UAV, the kinds of leg and of location; returns the y under it.
fn legend(w: &mut String, scene: &Scene, tracks: &[Track], width: f64, y: f64) -> f64 {
    let _ = writeln!(w, r#"<g class="legend">"#);
    let col_w = 270.0;
    let cols = ((width - 2.0 * MARGIN) / col_w).floor().max(1.0) as usize;
    let mut items: Vec<(String, String)> = Vec::new(); // (swatch markup at 0,0, text)
    for (k, (t, u)) in tracks.iter().zip(&scene.uavs).enumerate() {
        let c = uav_colour(k);
        let coop = t.legs.iter().filter(|l| l.cooperative).count();
        items.push((
            format!(r#"<line x1="0" y1="0" x2="22" y2="0" stroke="{c}" stroke-width="2.5"/>"#),
            format!(
                "{}, home {}: {} legs ({coop} cooperative)",
                u.name,
                u.home,
                t.legs.len()
            ),
        ));
    }
    items.push((
        r##"<line x1="0" y1="0" x2="22" y2="0" stroke="#555" stroke-width="2" stroke-dasharray="7 4"/>"##.into(),
        "cooperative leg: two UAVs carry one part".into(),
    ));
    items.push((
        r##"<rect x="6" y="-4.5" width="9" height="9" fill="#fff" stroke="#8a5a00" stroke-width="1.2"/>"##.into(),
        "stock location (a part waits there)".into(),
    ));
    items.push((
        r##"<circle cx="11" cy="0" r="4" fill="#fff" stroke="#1d4f80" stroke-width="1.2"/>"##
            .into(),
        "assembly location (a part is placed there)".into(),
    ));
    items.push((
        r##"<rect x="4" y="-7" width="14" height="14" rx="3" fill="#fff" stroke="#2f6b2f" stroke-width="1.4"/>"##.into(),
        "home (take-off, landing, battery swap)".into(),
    ));
    for (i, (swatch, text)) in items.iter().enumerate() {
        let x = MARGIN + (i % cols) as f64 * col_w;
        let ly = y + 10.0 + (i / cols) as f64 * 18.0;
        let _ = writeln!(
            w,
            r#"<g transform="translate({},{})">{swatch}<text x="28" y="4" font-size="10">{}</text></g>"#,
            num(x),
            num(ly),
            escape(text)
        );
    }
    let _ = writeln!(w, "</g>");
    y + 10.0 + items.len().div_ceil(cols) as f64 * 18.0
}
