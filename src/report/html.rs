//! `report.html`: one self-contained page (no network: every picture, style and script is
//! inline, and its Content-Security-Policy forbids loading anything) with the mission's summary,
//! the allocation per UAV, the three figures, the assembly plan's dependency graph, and a replay:
//! a time slider and a play button that move the UAVs on the site map, show the parts in the
//! structure as they are assembled and move a cursor over the Gantt chart. Hovering a step (in
//! the Gantt chart or a route's leg) shows its operator, arguments, start and duration.
//!
//! The page's address may set the time: `report.html#t=120.5`. The state it shows is in the DOM
//! for tests and tools: `body[data-time]`; per UAV a `g.uav-marker[data-uav]` whose circle
//! stands at the UAV's place in the site map's coordinates (see [`super::site`]); per part
//! `data-state` = `waiting`, `placing` or `assembled` on its shapes in the structure's view.

use super::svg::{escape, short, uav_colour};
use super::track::tracks;
use super::{MissionView, ReportOptions, Solids, UavFigures, site, structure};
use crate::temporal::TimedStep;
use serde_json::{Value, json};
use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;

const STYLE: &str = include_str!("report.css");
const SCRIPT: &str = include_str!("replay.js");

/// The page of a mission, its parts drawn as `solids`.
pub fn page(m: &MissionView<'_>, solids: &Solids, options: &ReportOptions) -> String {
    let site_svg = site::svg(m.scene, solids, m.schedule, &site::SiteOptions::default());
    let structure_svg = structure::svg(
        m.scene,
        solids,
        m.assembly,
        Some(m.allocation),
        &structure::StructureOptions {
            colour: options.colour,
            ..structure::StructureOptions::default()
        },
    );
    with_figures(m, &site_svg, &structure_svg)
}

/// The page of a mission around its site map and structure drawn already (as [`page`] draws
/// them: [`super::figures`] draws each once for its file and the page).
pub(super) fn with_figures(m: &MissionView<'_>, site_svg: &str, structure_svg: &str) -> String {
    let scene = m.scene;
    let schedule = m.schedule;
    let graph_svg = super::graph::svg(m.assembly);
    let title = format!("{}: mission report", scene.name);
    let mut w = String::new();
    let _ = writeln!(
        w,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">"
    );
    let _ = writeln!(
        w,
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src data:\">"
    );
    let _ = writeln!(
        w,
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
    );
    let _ = writeln!(
        w,
        "<title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body data-time=\"0\">",
        escape(&title)
    );
    let _ = writeln!(w, "<header><h1>{}</h1>", escape(&title));
    let _ = writeln!(
        w,
        r#"<div id="controls"><button id="play" type="button">Play</button><input id="time" type="range" min="0" max="{}" step="any" value="0" aria-label="mission time"><output id="clock">t = 0 s</output><label>speed <select id="speed"><option value="5">5x</option><option value="10" selected>10x</option><option value="25">25x</option><option value="50">50x</option></select></label></div></header>"#,
        schedule.makespan
    );
    let _ = writeln!(w, "<main>");
    summary(&mut w, m);
    allocation(&mut w, m);
    let _ = writeln!(
        w,
        r#"<section id="now"><h2>At this instant</h2><table><thead><tr><th>UAV</th><th>step</th><th>from</th><th>until</th></tr></thead><tbody>"#
    );
    for (k, u) in scene.uavs.iter().enumerate() {
        let _ = writeln!(
            w,
            r#"<tr data-uav="{}"><td><span class="swatch" style="background:{}"></span>{}</td><td class="op">-</td><td class="from"></td><td class="until"></td></tr>"#,
            escape(&u.name),
            uav_colour(k),
            escape(&u.name)
        );
    }
    let _ = writeln!(w, "</tbody></table></section>");
    let _ = writeln!(
        w,
        r#"<section id="figures"><div class="figure wide" id="fig-site"><h2>Fig. 1: the site and the routes</h2>{site_svg}</div>"#
    );
    let _ = writeln!(
        w,
        r#"<div class="figure" id="fig-structure"><h2>Fig. 2: the structure</h2>{structure_svg}</div>"#
    );
    let _ = writeln!(
        w,
        r#"<div class="figure wide" id="fig-gantt"><h2>Fig. 3: the schedule</h2>{}</div></section>"#,
        m.gantt
    );
    let _ = writeln!(
        w,
        r#"<section id="dependencies"><h2>The assembly plan's dependencies</h2>{graph_svg}</section>"#
    );
    let _ = writeln!(w, "</main>\n<div id=\"tip\" role=\"tooltip\" hidden></div>");
    let data = serde_json::to_string(&data(m)).expect("plain data always serialises");
    let _ = writeln!(
        w,
        "<script type=\"application/json\" id=\"mission-data\">{}</script>",
        data.replace('<', "\\u003c")
            .replace('>', "\\u003e")
            .replace('&', "\\u0026")
    );
    let _ = writeln!(w, "<script>\n{SCRIPT}</script>\n</body>\n</html>");
    w
}

fn summary(w: &mut String, m: &MissionView<'_>) {
    let s = m.schedule;
    let flight: f64 = m.uavs.iter().map(|u| u.flight).sum();
    let pairs = m
        .allocation
        .parts
        .iter()
        .filter(|p| p.uavs.len() > 1)
        .count();
    let score = &m.allocation.score;
    let rows = [
        ("scene", m.scene.name.clone()),
        ("parts", m.scene.parts.len().to_string()),
        ("assembly levels", m.assembly.levels().len().to_string()),
        ("UAVs", m.scene.uavs.len().to_string()),
        ("parts two UAVs carry", pairs.to_string()),
        ("makespan", format!("{:.1} s", s.makespan)),
        ("total flight time", format!("{flight:.1} s")),
        ("timed steps", s.steps.len().to_string()),
        (
            "allocation",
            format!(
                "{}: travel {:.1} s, balance {}",
                m.allocation.objective.name, score.travel, score.balance
            ),
        ),
    ];
    let _ = writeln!(
        w,
        r#"<section id="summary"><h2>Summary</h2><table class="keys">"#
    );
    for (k, v) in rows {
        let _ = writeln!(w, "<tr><th>{k}</th><td>{}</td></tr>", escape(&v));
    }
    let _ = writeln!(w, "</table></section>");
}

fn allocation(w: &mut String, m: &MissionView<'_>) {
    let _ = writeln!(
        w,
        r#"<section id="allocation"><h2>Allocation per UAV</h2><table><thead><tr><th>UAV</th><th>home</th><th>parts, in the order visited</th><th>tasks</th><th>busy s</th><th>flight s</th><th>idle s</th><th>battery used</th></tr></thead><tbody>"#
    );
    // Looked up by name, each built once: the first route of a UAV, the first figures, the
    // parts carried by two.
    let mut routes: HashMap<&str, &[String]> = HashMap::new();
    for r in &m.allocation.routes {
        routes.entry(r.uav.as_str()).or_insert(r.visits.as_slice());
    }
    let mut figures: HashMap<&str, &UavFigures> = HashMap::new();
    for f in m.uavs {
        figures.entry(f.uav.as_str()).or_insert(f);
    }
    let coop: HashSet<&str> = m
        .allocation
        .parts
        .iter()
        .filter(|p| p.uavs.len() > 1)
        .map(|p| p.part.as_str())
        .collect();
    for (k, u) in m.scene.uavs.iter().enumerate() {
        let visits = routes.get(u.name.as_str()).copied().unwrap_or_default();
        let parts: Vec<String> = visits
            .iter()
            .map(|p| {
                if coop.contains(p.as_str()) {
                    format!("<b title=\"carried with another UAV\">{}</b>", escape(p))
                } else {
                    escape(p)
                }
            })
            .collect();
        let f = figures.get(u.name.as_str());
        let cell = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1}"));
        let _ = writeln!(
            w,
            r#"<tr data-uav="{}"><td><span class="swatch" style="background:{}"></span>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{} / {}</td></tr>"#,
            escape(&u.name),
            uav_colour(k),
            escape(&u.name),
            u.home,
            parts.join(", "),
            visits.len(),
            cell(f.map(|f| f.busy)),
            cell(f.map(|f| f.flight)),
            cell(f.map(|f| f.idle)),
            cell(f.map(|f| f.battery_used)),
            short(u.battery)
        );
    }
    let _ = writeln!(
        w,
        "</tbody></table><p class=\"note\">Bold: a part carried by two UAVs.</p></section>"
    );
}

/// What the replay script needs: the steps, each UAV's legs (in site coordinates) and each
/// part's placing.
fn data(m: &MissionView<'_>) -> Value {
    let scene = m.scene;
    let places = scene.location_index();
    let at = |id: u32| {
        places
            .get(&id)
            .map_or([0.0, 0.0], |l| [l.position.x, l.position.y])
    };
    let steps: Vec<Value> = m
        .schedule
        .steps
        .iter()
        .map(|s| {
            json!({"op": s.operator, "args": s.args, "start": s.start, "duration": s.duration,
                   "end": s.end, "rows": s.rows})
        })
        .collect();
    let uavs: Vec<Value> = tracks(scene, m.schedule)
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let legs: Vec<Value> = t
                .legs
                .iter()
                .map(|l| {
                    let (a, b) = (at(l.from), at(l.to));
                    json!([l.start, l.end, a[0], a[1], b[0], b[1], l.step])
                })
                .collect();
            json!({"name": t.uav, "colour": uav_colour(k), "home": at(t.home), "legs": legs})
        })
        .collect();
    // Per label, the step that ends last (the last of them when several end together), in
    // one pass over the steps.
    let mut last: HashMap<&str, &TimedStep> = HashMap::new();
    for s in &m.schedule.steps {
        if let Some(label) = s.label.as_deref() {
            last.entry(label)
                .and_modify(|l| {
                    if s.end.total_cmp(&l.end).is_ge() {
                        *l = s;
                    }
                })
                .or_insert(s);
        }
    }
    let parts: Vec<Value> = scene
        .parts
        .iter()
        .map(|p| match last.get(p.name.as_str()) {
            Some(s) => json!({"name": p.name, "start": s.start, "end": s.end}),
            None => json!({"name": p.name, "start": null, "end": null}),
        })
        .collect();
    json!({"makespan": m.schedule.makespan, "steps": steps, "uavs": uavs, "parts": parts})
}
