//! Gantt charts of schedules, as standalone SVG.
//!
//! One row per resource, one rectangle per step on each row it occupies (steps that overlap on a
//! row are stacked in lanes of that row), on a time axis with ticks (top and bottom) and grid
//! lines. Colours: every step of a group (a cooperative task, such as a part carried by two UAVs:
//! [`TimedStep::group`]) in the group's own colour, on all its rows at the same instants; the other
//! steps shared by several rows in one colour per set of rows; steps on one row in one colour. A
//! step of zero duration (a wait that did not need to wait) is a narrow bar with a dark outline,
//! so that it stays visible. A legend names the colours (the first 30 groups or sets) and a red
//! line marks the makespan. Text is written over a step only where it fits; every rectangle
//! carries a `<title>` tooltip with the whole step. Steps on no row go to a last row `(other)`.
//!
//! ```
//! use aerie::temporal::{Schedule, TimedStep};
//! let step = |op: &str, a: &[&str], start: f64, d: f64, rows: &[&str]| TimedStep {
//!     index: 0, operator: op.into(), args: a.iter().map(|s| s.to_string()).collect(),
//!     start, duration: d, end: start + d, rows: rows.iter().map(|s| s.to_string()).collect(),
//!     label: None, group: None,
//! };
//! let s = Schedule::new(vec!["t1".into(), "t2".into()], vec![
//!     step("!drive", &["t1", "a", "b"], 0.0, 10.0, &["t1"]),
//!     step("!swap", &["t1", "t2"], 10.0, 2.0, &["t1", "t2"]),
//! ]);
//! let svg = aerie::report::gantt::svg(&s, &aerie::report::gantt::GanttOptions::default());
//! assert!(svg.starts_with("<svg") && svg.contains("t1 + t2") && svg.contains("makespan 12"));
//! ```

use crate::temporal::schedule::MAX_TIME;
use crate::temporal::{Schedule, TimedStep};
use std::collections::HashMap;
use std::fmt::Write as _;

/// How to draw a chart.
#[derive(Clone, Debug)]
pub struct GanttOptions {
    /// Width of the time axis in pixels (drawn within 200 to 100,000; 1,200 if not finite).
    pub width: f64,
    /// Write this argument (0-based, without the time arguments) over every step that has it,
    /// instead of the step's `label`.
    pub label_arg: Option<usize>,
    /// A title over the chart.
    pub title: Option<String>,
}

impl Default for GanttOptions {
    fn default() -> Self {
        GanttOptions {
            width: 1200.0,
            label_arg: None,
            title: None,
        }
    }
}

const ROW_H: f64 = 22.0;
const BAR_H: f64 = 16.0;
const TOP: f64 = 58.0;
const RIGHT: f64 = 40.0;
const CHAR_W: f64 = 6.1; // average advance of the 10 px sans-serif labels
const LEGEND_ITEM_W: f64 = 190.0;
/// Width in pixels of a step shorter than this (a zero-length wait): drawn centred on its instant.
const INSTANT_W: f64 = 3.0;
/// The narrowest and the widest time axis drawn (pixels).
pub const MIN_WIDTH: f64 = 200.0;
pub const MAX_WIDTH: f64 = 100_000.0;
const INDEPENDENT: &str = "#8fb3d9";
const SHARED: [&str; 12] = [
    "#e6550d", "#31a354", "#756bb1", "#d6616b", "#e7ba52", "#17becf", "#8c564b", "#e377c2",
    "#bcbd22", "#637939", "#393b79", "#7f7f7f",
];
const OTHER_ROW: &str = "(other)";
/// At most this many sets of shared rows are named in the legend (the tooltips name them all).
const LEGEND_MAX: usize = 30;

/// The colour of the `i`-th set of shared rows: a fixed palette, then hues a golden angle apart.
fn shared_colour(i: usize) -> String {
    match SHARED.get(i) {
        Some(c) => c.to_string(),
        None => format!("hsl({:.0},65%,45%)", (i as f64 * 137.508) % 360.0),
    }
}

/// A "nice" tick spacing (1, 2 or 5 times a power of ten) giving about ten ticks up to `max`.
fn tick_step(max: f64) -> f64 {
    let raw = max / 10.0;
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * 0.999)
        .unwrap_or(10.0 * mag)
}

/// A time as short text: `12`, `2.5`, `0.125`; very large or very small ones in exponent form
/// (`1.75e308`, `5e-7`), never a saturated integer.
fn time_text(t: f64) -> String {
    if !t.is_finite() || t.abs() >= 1e15 || (t != 0.0 && t.abs() < 1e-3) {
        format!("{t:e}")
    } else if (t - t.round()).abs() < 1e-9 {
        format!("{}", t.round() as i64)
    } else {
        let s = format!("{t:.3}");
        s.trim_end_matches('0').to_string()
    }
}

/// `s` as XML text or attribute value: markup characters escaped, and characters XML 1.0 cannot
/// carry at all (NUL and the other C0 controls but tab, newline and carriage return; U+FFFE,
/// U+FFFF) shown as U+FFFD, so that any name gives a valid document.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if c < ' ' || c == '\u{fffe}' || c == '\u{ffff}' => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

/// The smallest time span a chart's axis covers (seconds).
const MIN_SPAN: f64 = 1e-6;

/// A time as drawn: within ±[`MAX_TIME`] (a NaN at 0), so that every coordinate is finite.
fn drawn(t: f64) -> f64 {
    if t.is_nan() {
        0.0
    } else {
        t.clamp(-MAX_TIME, MAX_TIME)
    }
}

/// `text`, or as much of it as fits in `width` pixels followed by `…`; `None` if nothing useful fits.
fn fit(text: &str, width: f64) -> Option<String> {
    let room = ((width - 4.0) / CHAR_W).floor();
    let n = text.chars().count();
    if room >= n as f64 {
        Some(text.to_string())
    } else if room >= 3.0 {
        let keep: String = text.chars().take(room as usize - 1).collect();
        Some(keep + "…")
    } else {
        None
    }
}

/// The rows of a step that exist in the chart; steps on none go to `(other)`.
fn step_rows<'a>(step: &'a TimedStep, known: &HashMap<&str, usize>) -> Vec<&'a str> {
    let rows: Vec<&str> = step
        .rows
        .iter()
        .map(String::as_str)
        .filter(|r| known.contains_key(r))
        .collect();
    if rows.is_empty() {
        vec![OTHER_ROW]
    } else {
        rows
    }
}

/// The chart of `schedule` as an SVG document.
pub fn svg(schedule: &Schedule, options: &GanttOptions) -> String {
    let mut rows: Vec<&str> = schedule.rows.iter().map(String::as_str).collect();
    let known: HashMap<&str, usize> = rows.iter().enumerate().map(|(i, r)| (*r, i)).collect();
    let per_step: Vec<Vec<&str>> = schedule
        .steps
        .iter()
        .map(|s| step_rows(s, &known))
        .collect();
    if per_step.iter().any(|r| r == &[OTHER_ROW]) {
        rows.push(OTHER_ROW);
    }
    let row_index: HashMap<&str, usize> = rows.iter().enumerate().map(|(i, r)| (*r, i)).collect();

    // Colour classes: one for independent steps, one per group, one per other set of shared rows.
    // Each class is its group (if any) and the rows its steps occupy, in row order.
    let mut shared: Vec<(Option<&str>, Vec<&str>)> = Vec::new();
    let mut class_of: Vec<Option<usize>> = Vec::with_capacity(per_step.len());
    for (s, r) in schedule.steps.iter().zip(&per_step) {
        let mut set = r.clone();
        set.sort_by_key(|row| row_index[row]);
        set.dedup();
        let group = s.group.as_deref();
        if group.is_none() && set.len() < 2 {
            class_of.push(None);
            continue;
        }
        let found = shared.iter().position(|(g, rows)| match (g, group) {
            (Some(a), Some(b)) => *a == b,
            (None, None) => *rows == set,
            _ => false,
        });
        let i = match found {
            Some(i) => {
                let rows = &mut shared[i].1;
                rows.extend(set);
                rows.sort_by_key(|row| row_index[row]);
                rows.dedup();
                i
            }
            None => {
                shared.push((group, set));
                shared.len() - 1
            }
        };
        class_of.push(Some(i));
    }
    let use_names = options.label_arg.is_none() && schedule.steps.iter().all(|s| s.label.is_none());

    let name_w = rows.iter().map(|r| r.chars().count()).max().unwrap_or(0) as f64;
    let left = (name_w * 7.0 + 20.0).max(60.0);
    let width = if options.width.is_finite() {
        options.width.clamp(MIN_WIDTH, MAX_WIDTH)
    } else {
        GanttOptions::default().width
    };
    // The axis runs from 0 (or the earliest start, if one is negative) to the makespan, on
    // whole ticks; times beyond ±MAX_TIME are drawn at its ends.
    let makespan = drawn(schedule.makespan);
    let earliest = schedule
        .steps
        .iter()
        .map(|s| drawn(s.start))
        .fold(0.0, f64::min);
    let span = makespan - earliest;
    let step = tick_step(if span >= MIN_SPAN { span } else { 1.0 });
    let t0 = (earliest / step).floor() * step;
    let ticks = ((makespan - t0) / step).ceil().clamp(1.0, 100.0) as usize;
    let t_max = t0 + ticks as f64 * step;
    let x = |t: f64| left + (drawn(t) - t0) / (t_max - t0) * width;
    // Steps that overlap on one row go to lanes of their own (first lane free at their start).
    let mut lane_ends: Vec<Vec<f64>> = vec![Vec::new(); rows.len()];
    let mut order: Vec<usize> = (0..schedule.steps.len()).collect();
    order.sort_by(|a, b| {
        schedule.steps[*a]
            .start
            .total_cmp(&schedule.steps[*b].start)
    });
    let mut lane_of: HashMap<(usize, usize), usize> = HashMap::new();
    for i in order {
        let s = &schedule.steps[i];
        for row in &per_step[i] {
            let r = row_index[row];
            let ends = &mut lane_ends[r];
            let eps = 1e-9 * s.start.abs().max(1.0);
            let lane = match ends.iter().position(|e| *e <= s.start + eps) {
                Some(l) => l,
                None => {
                    ends.push(0.0);
                    ends.len() - 1
                }
            };
            ends[lane] = s.end.max(s.start);
            lane_of.insert((i, r), lane);
        }
    }
    let mut row_y = Vec::with_capacity(rows.len() + 1);
    let mut y = TOP;
    for ends in &lane_ends {
        row_y.push(y);
        y += ends.len().max(1) as f64 * ROW_H;
    }
    let plot_h = y - TOP;
    let bottom = TOP + plot_h;
    let legend_cols = ((left + width) / LEGEND_ITEM_W).floor().max(1.0) as usize;
    let legend_shown = shared.len().min(LEGEND_MAX);
    let legend_items = 1 + legend_shown + usize::from(shared.len() > legend_shown);
    let legend_top = bottom + 34.0;
    let total_w = left + width + RIGHT;
    let total_h = legend_top + legend_items.div_ceil(legend_cols) as f64 * 18.0 + 10.0;

    let mut out = String::new();
    let w = &mut out;
    writeln!(
        w,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{total_w:.0}" height="{total_h:.0}" viewBox="0 0 {total_w:.0} {total_h:.0}" font-family="Helvetica, Arial, sans-serif" font-size="10">"##
    )
    .unwrap();
    writeln!(w, r##"<rect width="100%" height="100%" fill="white"/>"##).unwrap();
    if let Some(title) = &options.title {
        writeln!(
            w,
            r##"<text x="{left:.1}" y="18" font-size="14" font-weight="bold">{}</text>"##,
            escape(title)
        )
        .unwrap();
    }

    // Row bands and names.
    writeln!(w, r##"<g class="rows">"##).unwrap();
    for (i, r) in rows.iter().enumerate() {
        let y = row_y[i];
        let h = lane_ends[i].len().max(1) as f64 * ROW_H;
        let fill = if i % 2 == 0 { "#f4f6f8" } else { "#ffffff" };
        writeln!(
            w,
            r##"<rect x="{left:.1}" y="{y:.1}" width="{width:.1}" height="{h:.1}" fill="{fill}"/><text x="{:.1}" y="{:.1}" text-anchor="end" font-size="11">{}</text>"##,
            left - 6.0,
            y + h / 2.0 + 4.0,
            escape(r)
        )
        .unwrap();
    }
    writeln!(w, "</g>").unwrap();

    // Time axis: grid lines and tick labels over and under the plot.
    writeln!(w, r##"<g class="axis" stroke="#c8cdd2" stroke-width="1">"##).unwrap();
    for k in 0..=ticks {
        let t = t0 + k as f64 * step;
        let xt = x(t);
        writeln!(
            w,
            r##"<line x1="{xt:.1}" y1="{:.1}" x2="{xt:.1}" y2="{:.1}"/><text x="{xt:.1}" y="{:.1}" text-anchor="middle" stroke="none" fill="#333">{t}</text><text x="{xt:.1}" y="{:.1}" text-anchor="middle" stroke="none" fill="#333">{t}</text>"##,
            TOP - 4.0,
            bottom + 4.0,
            TOP - 8.0,
            bottom + 15.0,
            t = time_text(t)
        )
        .unwrap();
    }
    writeln!(w, "</g>").unwrap();

    // Steps: each bar carries `data-step`, its index in the schedule (as site.svg's legs do).
    writeln!(
        w,
        r##"<g class="steps" stroke="#2b3a4a" stroke-width="0.5">"##
    )
    .unwrap();
    for (i, ((s, r), class)) in schedule
        .steps
        .iter()
        .zip(&per_step)
        .zip(&class_of)
        .enumerate()
    {
        let fill = class.map_or(INDEPENDENT.to_string(), shared_colour);
        let instant = x(s.end) - x(s.start) < INSTANT_W;
        let (x0, bw) = if instant {
            (x(s.start) - INSTANT_W / 2.0, INSTANT_W)
        } else {
            (x(s.start), x(s.end) - x(s.start))
        };
        let outline = if instant {
            r##" stroke="#111" stroke-width="1""##
        } else {
            ""
        };
        let text = match options.label_arg {
            Some(i) => s.args.get(i).cloned(),
            None if use_names => Some(s.operator.trim_start_matches('!').to_string()),
            None => s.label.clone(),
        };
        let shown = text.as_deref().and_then(|t| fit(t, bw));
        let tip = format!("{} {}–{}", s.action(), time_text(s.start), time_text(s.end));
        for row in r {
            let ri = row_index[row];
            let y = row_y[ri] + lane_of[&(i, ri)] as f64 * ROW_H + (ROW_H - BAR_H) / 2.0;
            write!(
                w,
                r##"<rect data-step="{i}" x="{x0:.1}" y="{y:.1}" width="{bw:.1}" height="{BAR_H}" fill="{fill}"{outline}><title>{}</title></rect>"##,
                escape(&tip)
            )
            .unwrap();
            if let Some(t) = &shown {
                write!(
                    w,
                    r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" stroke="none" fill="#111">{}</text>"##,
                    x0 + bw / 2.0,
                    y + BAR_H / 2.0 + 3.5,
                    escape(t)
                )
                .unwrap();
            }
            writeln!(w).unwrap();
        }
    }
    writeln!(w, "</g>").unwrap();

    // Makespan.
    let xm = x(schedule.makespan);
    writeln!(
        w,
        r##"<g class="makespan"><line x1="{xm:.1}" y1="{:.1}" x2="{xm:.1}" y2="{:.1}" stroke="#d62728" stroke-width="1.5" stroke-dasharray="5,3"/><text x="{xm:.1}" y="{:.1}" text-anchor="middle" fill="#d62728" font-weight="bold">makespan {}</text></g>"##,
        TOP - 20.0,
        bottom + 20.0,
        TOP - 24.0,
        time_text(schedule.makespan)
    )
    .unwrap();

    // Legend.
    writeln!(w, r##"<g class="legend">"##).unwrap();
    let more = (shared.len() > legend_shown).then(|| {
        (
            format!("… {} more (hover a step)", shared.len() - legend_shown),
            "none".to_string(),
        )
    });
    let items = std::iter::once(("one row".to_string(), INDEPENDENT.to_string()))
        .chain(
            shared
                .iter()
                .take(legend_shown)
                .enumerate()
                .map(|(i, (group, rows))| {
                    let rows = rows.join(" + ");
                    let name = match group {
                        Some(g) => format!("{g} ({rows})"),
                        None => rows,
                    };
                    (name, shared_colour(i))
                }),
        )
        .chain(more);
    for (i, (name, colour)) in items.enumerate() {
        let lx = left + (i % legend_cols) as f64 * LEGEND_ITEM_W - left.min(40.0);
        let ly = legend_top + (i / legend_cols) as f64 * 18.0;
        writeln!(
            w,
            r##"<rect x="{lx:.1}" y="{ly:.1}" width="14" height="12" fill="{colour}" stroke="#2b3a4a" stroke-width="0.5"/><text x="{:.1}" y="{:.1}" font-size="11">{}</text>"##,
            lx + 19.0,
            ly + 10.0,
            escape(&name)
        )
        .unwrap();
    }
    writeln!(w, "</g>").unwrap();
    writeln!(w, "</svg>").unwrap();
    out
}
