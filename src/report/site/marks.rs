//! What the site map draws at its locations: the markers, their numbers and the names of the
//! UAVs based at each home, placed by [`Layout`] so that no label covers another or a marker
//! (every marker and label carries its box, `data-box`); the scale bar and the legend.

use super::kind_name;
use crate::report::labels::{Boxed, Layout, Placed, text_height, text_width};
use crate::report::svg::{escape, nice, num, short, uav_colour};
use crate::report::track::Track;
use crate::scene::{LocationKind, Scene};
use std::collections::HashMap;
use std::fmt::Write as _;

const NUMBER_SIZE: f64 = 9.0;
const UAV_SIZE: f64 = 10.0;

/// A marker to draw: several ids at one place share it.
pub struct Place {
    pub kind: LocationKind,
    pub at: [f64; 2],
    pub ids: Vec<u32>,
    pub numbered: bool,
}

impl Place {
    /// The box its marker covers (with its stroke).
    fn marker(&self) -> Boxed {
        let half = match self.kind {
            LocationKind::Stock => 5.2,
            LocationKind::Assembly if !self.numbered => 2.4,
            LocationKind::Assembly => 4.8,
            LocationKind::Home => 7.8,
        };
        Boxed::around(self.at, half, half)
    }

    fn label(&self) -> String {
        self.ids
            .iter()
            .map(u32::to_string)
            .collect::<Vec<_>>()
            .join("/")
    }

    /// The UAVs based here: (index, name), in the fleet's order.
    fn uavs<'a>(&self, homes: &Homes<'a>) -> Vec<(usize, &'a str)> {
        if self.kind != LocationKind::Home {
            return Vec::new();
        }
        let mut here: Vec<(usize, &str)> = (self.ids.iter())
            .filter_map(|id| homes.0.get(id))
            .flatten()
            .copied()
            .collect();
        here.sort_unstable_by_key(|&(i, _)| i);
        here
    }
}

/// The fleet by home: per location id, the UAVs based there (index, name), built once for a
/// picture (not a scan of the fleet per home).
pub struct Homes<'a>(HashMap<u32, Vec<(usize, &'a str)>>);

impl<'a> Homes<'a> {
    pub fn of(scene: &'a Scene) -> Homes<'a> {
        let mut by: HashMap<u32, Vec<(usize, &str)>> = HashMap::new();
        for (i, u) in scene.uavs.iter().enumerate() {
            by.entry(u.home).or_default().push((i, u.name.as_str()));
        }
        Homes(by)
    }
}

/// A place's labels where they went: its number, and the names of the UAVs based there.
#[derive(Default)]
pub struct Labels {
    number: Option<Placed>,
    uavs: Option<Placed>,
}

/// Blocks the markers of `places` in `layout`: no label may cover them.
pub fn block(places: &[Place], layout: &mut Layout) {
    places.iter().for_each(|p| layout.block(p.marker()));
}

/// Places the labels of `places` in `layout` (their markers blocked): the UAV names below
/// right of their home, the numbers above right of their marker, each moved (with a leader
/// line from the marker's centre when it goes farther) where it covers nothing placed before,
/// or left out when no place is free (counted by the layout).
pub fn place(homes: &Homes<'_>, places: &[Place], layout: &mut Layout) -> Vec<Labels> {
    let mut labels: Vec<Labels> = places.iter().map(|_| Labels::default()).collect();
    for (p, l) in places.iter().zip(&mut labels) {
        let uavs = p.uavs(homes);
        if uavs.is_empty() {
            continue;
        }
        let w = (uavs.iter())
            .map(|(_, n)| text_width(n, UAV_SIZE, true))
            .fold(0.0, f64::max);
        let h = text_height(uavs.len(), UAV_SIZE, UAV_SIZE);
        let (x, y) = (p.at[0] + 9.0, p.at[1] + 13.0 - 0.9 * UAV_SIZE);
        let spot = Boxed {
            x0: x,
            y0: y,
            x1: x + w,
            y1: y + h,
        };
        l.uavs = layout.preferring(&[spot], p.at);
    }
    for (p, l) in places.iter().zip(&mut labels) {
        if !p.numbered {
            continue;
        }
        let dx = if p.kind == LocationKind::Home {
            9.0
        } else {
            5.0
        };
        let w = text_width(&p.label(), NUMBER_SIZE, false);
        let (x, y) = (p.at[0] + dx, p.at[1] - 4.0 - 0.9 * NUMBER_SIZE);
        let spot = Boxed {
            x0: x,
            y0: y,
            x1: x + w,
            y1: y + text_height(1, NUMBER_SIZE, 0.0),
        };
        l.number = layout.preferring(&[spot], p.at);
    }
    labels
}

/// One location marker with its labels.
pub fn location(w: &mut String, homes: &Homes<'_>, place: &Place, labels: &Labels) {
    let [x, y] = place.at;
    let label = place.label();
    let _ = write!(
        w,
        r#"<g class="location" data-id="{label}" data-kind="{}"{}>"#,
        kind_name(place.kind),
        place.marker().attribute()
    );
    match place.kind {
        LocationKind::Stock => {
            let _ = write!(
                w,
                r##"<rect x="{}" y="{}" width="9" height="9" fill="#fff" stroke="#8a5a00" stroke-width="1.2"/>"##,
                num(x - 4.5),
                num(y - 4.5)
            );
        }
        LocationKind::Assembly if !place.numbered => {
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
        }
    }
    if let Some(at) = &labels.uavs {
        let _ = write!(
            w,
            r#"{}<g class="label uav-names"{}>"#,
            at.leader_svg(),
            at.bounds.attribute()
        );
        for (j, (i, name)) in place.uavs(homes).iter().enumerate() {
            let [tx, ty] = at.baseline(UAV_SIZE, UAV_SIZE, j);
            let _ = write!(
                w,
                r#"<text class="uav-name" x="{}" y="{}" font-size="10" font-weight="bold" fill="{}">{}</text>"#,
                num(tx),
                num(ty),
                uav_colour(*i),
                escape(name)
            );
        }
        let _ = write!(w, "</g>");
    }
    if let Some(at) = &labels.number {
        let [tx, ty] = at.baseline(NUMBER_SIZE, 0.0, 0);
        let _ = write!(
            w,
            r##"{}<text class="label" x="{}" y="{}"{} font-size="9" fill="#222" stroke="#fff" stroke-width="2.2" paint-order="stroke">{}</text>"##,
            at.leader_svg(),
            num(tx),
            num(ty),
            at.bounds.attribute(),
            escape(&label)
        );
    }
    let _ = writeln!(w, "</g>");
}

/// A scale bar of a round length; returns the y under it.
pub fn scale_bar(w: &mut String, s: f64, at: [f64; 2], unit: &str) -> f64 {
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

/// The most UAVs the key lists one by one; past them, one line says how many more there are.
const LEGEND_UAVS: usize = 48;

/// How many of a fleet of `n` UAVs the key lists one by one.
fn legend_uavs(n: usize) -> usize {
    if n <= LEGEND_UAVS { n } else { LEGEND_UAVS - 1 }
}

/// The key's lines for a fleet of `n`: its UAVs (at most [`LEGEND_UAVS`] lines) and four for
/// the kinds of leg and location.
pub fn legend_lines(n: usize) -> usize {
    n.min(LEGEND_UAVS) + 4
}

/// The key: one line per UAV (the first of a large fleet, and how many more), the kinds of
/// leg and of location, in columns from `x` across `across` pixels; returns the y under it.
pub fn legend(w: &mut String, scene: &Scene, tracks: &[Track], x: f64, across: f64, y: f64) -> f64 {
    let _ = writeln!(w, r#"<g class="legend">"#);
    let col_w = super::LEGEND_COL;
    let cols = (across / col_w).floor().max(1.0) as usize;
    let mut items: Vec<(String, String)> = Vec::new(); // (swatch markup at 0,0, text)
    let shown = legend_uavs(scene.uavs.len());
    for (k, (t, u)) in tracks.iter().zip(&scene.uavs).enumerate().take(shown) {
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
    let more = scene.uavs.len() - shown;
    if more > 0 {
        items.push((
            String::new(),
            format!("and {more} more UAVs, each in a colour of its own"),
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
        let x = x + (i % cols) as f64 * col_w;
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
