//! The assembly plan's dependency graph: one node per part in columns by level (level 0, the
//! parts that need no other, on the left), an edge from each precondition to the part that
//! needs it. Within a column the parts are ordered by the mean place of their neighbours
//! (barycentre sweeps, both ways), which keeps edges short and crossings few.
//!
//! ```
//! let scene = aerie::scene::arcas11();
//! let plan = aerie::assembly::plan(&scene).unwrap().plan;
//! let svg = aerie::report::graph::svg(&plan);
//! assert!(svg.contains(r#"data-from="Box001" data-to="Box008""#));
//! ```

use super::svg::{escape, hex, ink, level_colour, num};
use crate::assembly::AssemblyPlan;
use std::collections::HashMap;
use std::fmt::Write as _;

const NODE_H: f64 = 18.0;
const GAP: f64 = 6.0;
const MARGIN: f64 = 20.0;
const TOP: f64 = 50.0;
const CHAR_W: f64 = 6.4;

/// The graph as an SVG document.
pub fn svg(plan: &AssemblyPlan) -> String {
    let levels = plan.levels();
    let count = levels.len().max(1);
    let mut columns: Vec<Vec<&str>> = levels.clone();
    let needs: HashMap<&str, Vec<&str>> = plan
        .operations
        .iter()
        .map(|o| {
            (
                o.part.as_str(),
                o.preconditions.iter().map(String::as_str).collect(),
            )
        })
        .collect();
    let mut needed_by: HashMap<&str, Vec<&str>> = HashMap::new();
    for (part, pre) in &needs {
        for p in pre {
            needed_by.entry(p).or_default().push(part);
        }
    }
    for _ in 0..4 {
        for k in 1..columns.len() {
            sort_by_neighbours(&mut columns, k, k - 1, &needs);
        }
        for k in (0..columns.len().saturating_sub(1)).rev() {
            sort_by_neighbours(&mut columns, k, k + 1, &needed_by);
        }
    }
    let longest = plan
        .operations
        .iter()
        .map(|o| o.part.chars().count())
        .max()
        .unwrap_or(4);
    let node_w = longest as f64 * CHAR_W + 14.0;
    let col_w = node_w + 70.0;
    let tallest = columns.iter().map(Vec::len).max().unwrap_or(0) as f64;
    let plot_h = tallest * (NODE_H + GAP);
    let mut place: HashMap<&str, (f64, f64, usize)> = HashMap::new();
    for (k, col) in columns.iter().enumerate() {
        let h = col.len() as f64 * (NODE_H + GAP);
        let y0 = TOP + 20.0 + (plot_h - h) / 2.0;
        for (i, part) in col.iter().enumerate() {
            place.insert(
                part,
                (MARGIN + k as f64 * col_w, y0 + i as f64 * (NODE_H + GAP), k),
            );
        }
    }
    let title = format!(
        "Assembly plan: {} operations in {} levels",
        plan.operations.len(),
        levels.len()
    );
    let note = "an arrow from each part to the parts that need it";
    let text_w = (title.len() as f64 * 8.2).max(note.len() as f64 * 6.0);
    let width = (MARGIN * 2.0 + (columns.len().max(1) - 1) as f64 * col_w + node_w)
        .max(MARGIN * 2.0 + text_w);
    let height = TOP + 20.0 + plot_h + 16.0;
    let mut w = String::new();
    let _ = writeln!(
        w,
        r#"<svg xmlns="http://www.w3.org/2000/svg" class="dependencies" width="{}" height="{}" viewBox="0 0 {} {}" font-family="Helvetica, Arial, sans-serif" font-size="10">"#,
        num(width),
        num(height),
        num(width),
        num(height)
    );
    let _ = writeln!(w, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        w,
        r##"<defs><marker id="graph-arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" orient="auto"><path d="M0,1 L9,5 L0,9 z" fill="#8895a3"/></marker></defs>"##
    );
    let _ = writeln!(
        w,
        r##"<text class="title" x="{MARGIN}" y="22" font-size="14" font-weight="bold">{title}</text><text class="note" x="{MARGIN}" y="37" font-size="11" fill="#555">{note}</text>"##
    );
    for k in 0..columns.len() {
        let _ = writeln!(
            w,
            r##"<text class="level" x="{}" y="{}" fill="#555">level {k}</text>"##,
            num(MARGIN + k as f64 * col_w),
            num(TOP + 8.0)
        );
    }
    let _ = writeln!(
        w,
        r##"<g class="edges" fill="none" stroke="#8895a3" stroke-width="1" stroke-opacity="0.7" marker-end="url(#graph-arrow)">"##
    );
    for op in &plan.operations {
        let Some(&(tx, ty, _)) = place.get(op.part.as_str()) else {
            continue;
        };
        for pre in &op.preconditions {
            let Some(&(fx, fy, _)) = place.get(pre.as_str()) else {
                continue;
            };
            let (x1, y1) = (fx + node_w, fy + NODE_H / 2.0);
            let (x2, y2) = (tx, ty + NODE_H / 2.0);
            let c = (x2 - x1) / 2.0;
            let _ = writeln!(
                w,
                r#"<path class="edge" data-from="{}" data-to="{}" d="M{} {} C{} {} {} {} {} {}"/>"#,
                escape(pre),
                escape(&op.part),
                num(x1),
                num(y1),
                num(x1 + c),
                num(y1),
                num(x2 - c),
                num(y2),
                num(x2),
                num(y2)
            );
        }
    }
    let _ = writeln!(w, "</g>");
    let _ = writeln!(w, r#"<g class="nodes">"#);
    for op in &plan.operations {
        let Some(&(x, y, k)) = place.get(op.part.as_str()) else {
            continue;
        };
        let c = level_colour(k, count);
        let name = escape(&op.part);
        let needs = if op.preconditions.is_empty() {
            "needs no other part".to_string()
        } else {
            format!("needs {}", op.preconditions.join(", "))
        };
        let _ = writeln!(
            w,
            r##"<g class="node" data-part="{name}"><title>{name} (level {k}, {}): {}</title><rect x="{}" y="{}" width="{}" height="{NODE_H}" rx="4" fill="{}" stroke="#333" stroke-width="0.6"/><text x="{}" y="{}" text-anchor="middle" fill="{}">{name}</text></g>"##,
            op.action.as_str(),
            escape(&needs),
            num(x),
            num(y),
            num(node_w),
            hex(c),
            num(x + node_w / 2.0),
            num(y + NODE_H / 2.0 + 3.5),
            ink(c)
        );
    }
    let _ = writeln!(w, "</g>");
    w.push_str("</svg>\n");
    w
}

/// Orders column `k` by the mean position of each part's neighbours in column `other`
/// (parts without neighbours there keep their place).
fn sort_by_neighbours(
    columns: &mut [Vec<&str>],
    k: usize,
    other: usize,
    neighbours: &HashMap<&str, Vec<&str>>,
) {
    let pos: HashMap<&str, usize> = columns[other]
        .iter()
        .enumerate()
        .map(|(i, p)| (*p, i))
        .collect();
    let keys: Vec<f64> = columns[k]
        .iter()
        .enumerate()
        .map(|(i, part)| {
            let near: Vec<f64> = neighbours
                .get(part)
                .into_iter()
                .flatten()
                .filter_map(|n| pos.get(n).map(|p| *p as f64))
                .collect();
            if near.is_empty() {
                i as f64
            } else {
                near.iter().sum::<f64>() / near.len() as f64
            }
        })
        .collect();
    let mut order: Vec<usize> = (0..columns[k].len()).collect();
    order.sort_by(|a, b| keys[*a].total_cmp(&keys[*b]).then(a.cmp(b)));
    columns[k] = order.into_iter().map(|i| columns[k][i]).collect();
}
