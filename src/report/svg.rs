//! What the report's pictures share: text escaping, numbers as short text, the palettes (one
//! colour per UAV, the same in every picture; one per assembly level), "nice" scale steps.

use std::fmt::Write as _;

/// `s` with the five XML special characters escaped, for text and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A coordinate with one decimal, without a trailing `.0` (`12`, `3.5`, `-0.2`).
pub fn num(x: f64) -> String {
    let r = (x * 10.0).round() / 10.0;
    let r = if r == 0.0 { 0.0 } else { r };
    if r.fract() == 0.0 {
        format!("{}", r as i64)
    } else {
        format!("{r:.1}")
    }
}

/// A time or length as short text: `12`, `2.5`, `0.125`.
pub fn short(t: f64) -> String {
    if (t - t.round()).abs() < 1e-9 {
        format!("{}", t.round() as i64)
    } else {
        let s = format!("{t:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// The points of a polygon as an SVG `points` value.
pub fn points(pts: &[[f64; 2]]) -> String {
    let mut out = String::new();
    for (i, p) in pts.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        let _ = write!(out, "{},{}", num(p[0]), num(p[1]));
    }
    out
}

/// The UAV colours (Tableau 10, colour-blind safer than a rainbow); past ten, hues a golden
/// angle apart.
const UAVS: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf",
    "#bcbd22", "#7f7f7f",
];

/// The colour of the `i`-th UAV of the fleet, the same in every picture of a report.
pub fn uav_colour(i: usize) -> String {
    match UAVS.get(i) {
        Some(c) => c.to_string(),
        None => hsl((i as f64 * 137.508 + 20.0) % 360.0, 0.6, 0.45),
    }
}

/// Assembly levels from the ground up: a sequential ramp (dark blue to yellow, after viridis)
/// so that higher levels read as lighter; past nine levels the ramp is sampled more finely.
const LEVELS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];

/// The colour of assembly level `level` of `levels` (0 = the parts that need nothing).
pub fn level_colour(level: usize, levels: usize) -> [u8; 3] {
    let n = levels.max(1);
    if n == 1 {
        return LEVELS[3];
    }
    // Spread the levels over the ramp, skipping its darkest end (text must stay readable).
    let t = 0.15 + 0.85 * level.min(n - 1) as f64 / (n - 1) as f64;
    let x = t * (LEVELS.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x.fract());
    let j = (i + 1).min(LEVELS.len() - 1);
    let mix = |k: usize| (LEVELS[i][k] as f64 * (1.0 - f) + LEVELS[j][k] as f64 * f).round() as u8;
    [mix(0), mix(1), mix(2)]
}

/// `#rrggbb` of an RGB triple.
pub fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// An RGB triple of `#rrggbb`; grey for anything else.
pub fn rgb(colour: &str) -> [u8; 3] {
    let h = colour.trim_start_matches('#');
    let byte = |i: usize| h.get(i..i + 2).and_then(|b| u8::from_str_radix(b, 16).ok());
    match (h.len(), byte(0), byte(2), byte(4)) {
        (6, Some(r), Some(g), Some(b)) => [r, g, b],
        _ => [128, 128, 128],
    }
}

/// `colour` lit by `light` (0 = black, 1 = as it is, above 1 towards white).
pub fn shade(c: [u8; 3], light: f64) -> [u8; 3] {
    c.map(|v| {
        let v = v as f64;
        let out = if light <= 1.0 {
            v * light
        } else {
            v + (255.0 - v) * (light - 1.0).min(1.0)
        };
        out.round().clamp(0.0, 255.0) as u8
    })
}

/// Black or white, whichever reads better on `c`.
pub fn ink(c: [u8; 3]) -> &'static str {
    let l = 0.299 * c[0] as f64 + 0.587 * c[1] as f64 + 0.114 * c[2] as f64;
    if l > 140.0 { "#111" } else { "#fff" }
}

fn hsl(h: f64, s: f64, l: f64) -> String {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let x = c * (1.0 - ((h / 60.0) % 2.0 - 1.0).abs());
    let m = l - c / 2.0;
    let (r, g, b) = match (h / 60.0) as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    hex([r, g, b].map(|v| ((v + m) * 255.0).round() as u8))
}

/// A "nice" step (1, 2 or 5 times a power of ten) of about `raw`.
pub fn nice(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * 0.999)
        .unwrap_or(10.0 * mag)
}
