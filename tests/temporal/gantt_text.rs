//! What the Gantt chart writes (`aerie::report::gantt::svg`): its time axis on nice ticks
//! (1, 2 or 5 times a power of ten, about ten of them) and short times, step names shortened to
//! their bar or left out, and every name escaped.

use aerie::report::gantt::{GanttOptions, svg};
use aerie::temporal::{Schedule, TimedStep};

fn step(op: &str, start: f64, d: f64) -> TimedStep {
    TimedStep {
        index: 0,
        operator: op.into(),
        args: Vec::new(),
        start,
        duration: d,
        end: start + d,
        rows: vec!["uav1".into()],
        label: None,
        group: None,
    }
}

/// The chart of steps one after the other on one row, `width` pixels wide.
fn chart(steps: &[(&str, f64)], width: f64, title: Option<&str>) -> String {
    let mut start = 0.0;
    let steps = steps
        .iter()
        .map(|&(op, d)| {
            start += d;
            step(op, start - d, d)
        })
        .collect();
    let options = GanttOptions {
        width,
        title: title.map(str::to_string),
        ..GanttOptions::default()
    };
    svg(&Schedule::new(vec!["uav1".into()], steps), &options)
}

/// The texts of the elements of `group` (`<g class="GROUP">`), in order.
fn texts(svg: &str, group: &str) -> Vec<String> {
    let start = svg
        .find(&format!("<g class=\"{group}\""))
        .unwrap_or_else(|| panic!("no {group} in {svg}"));
    let body = &svg[start..start + svg[start..].find("</g>").unwrap()];
    body.split("<text")
        .skip(1)
        .map(|t| {
            let t = &t[t.find('>').unwrap() + 1..];
            t[..t.find("</text>").unwrap()].to_string()
        })
        .collect()
}

/// The tick labels of the time axis (each written over and under the plot).
fn ticks(makespan: f64) -> Vec<String> {
    let all = texts(&chart(&[("!a", makespan)], 1200.0, None), "axis");
    assert_eq!(all.len() % 2, 0);
    assert!(all.chunks(2).all(|pair| pair[0] == pair[1]), "{all:?}");
    all.into_iter().step_by(2).collect()
}

fn numbers(from: u32, to: u32, by: u32) -> Vec<String> {
    (from..=to)
        .step_by(by as usize)
        .map(|n| n.to_string())
        .collect()
}

#[test]
fn ticks_are_nice() {
    assert_eq!(ticks(12.0), numbers(0, 12, 2));
    assert_eq!(ticks(100.0), numbers(0, 100, 10));
    assert_eq!(
        ticks(0.35),
        ["0", "0.05", "0.1", "0.15", "0.2", "0.25", "0.3", "0.35"]
    );
    assert_eq!(ticks(7.0), numbers(0, 7, 1));
    let makespan = |m: f64| texts(&chart(&[("!a", m)], 1200.0, None), "makespan");
    assert_eq!(makespan(2.5), ["makespan 2.5"]);
    assert_eq!(makespan(12.0), ["makespan 12"]);
}

#[test]
fn labels_are_shortened_or_dropped() {
    // 1000 pixels for 100 s: bars of 100, 30 and 10 pixels, then one to the end of the axis.
    let svg = chart(
        &[
            ("!box001", 10.0),
            ("!box002", 3.0),
            ("!box003", 1.0),
            ("!rest", 86.0),
        ],
        1000.0,
        Some("a<b&\"c\""),
    );
    assert_eq!(texts(&svg, "steps"), ["box001", "box…", "rest"]);
    assert!(
        svg.contains(">a&lt;b&amp;&quot;c&quot;</text>"),
        "the title escaped: {svg}"
    );
}
