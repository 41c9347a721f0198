//! The Gantt chart: its structure pinned by a snapshot, its size and well-formedness at 50 rows
//! and 2,000 steps, and the `aerie gantt` command.

use crate::support::timed_step;
use aerie::report::gantt::{GanttOptions, svg};
use aerie::temporal::Schedule;
use assert_cmd::Command;
use quick_xml::Reader;
use quick_xml::events::Event;

fn mission() -> Schedule {
    let mut steps = vec![
        timed_step(0, "!take_off", &["uav1"], 0.0, 5.0, &["uav1"]),
        timed_step(1, "!take_off", &["uav4"], 0.0, 5.0, &["uav4"]),
        timed_step(
            2,
            "!pick",
            &["uav4", "uav1", "box001"],
            10.0,
            4.0,
            &["uav4", "uav1"],
        ),
        timed_step(3, "!move", &["uav2", "l3", "l4"], 0.0, 12.5, &["uav2"]),
        timed_step(
            4,
            "!assemble",
            &["uav2", "uav3", "box002"],
            14.0,
            6.0,
            &["uav2", "uav3"],
        ),
        timed_step(5, "!assemble", &["uav3", "box009"], 2.0, 6.0, &["uav3"]),
        timed_step(
            6,
            "!assemble",
            &["uav1", "uav4", "box001"],
            14.0,
            3.0,
            &["uav1", "uav4"],
        ),
        timed_step(8, "!finish", &[], 20.0, 0.5, &[]),
    ];
    for s in &mut steps {
        s.label = s.args.iter().find(|a| a.starts_with("box")).cloned();
    }
    Schedule::new(
        ["uav1", "uav2", "uav3", "uav4"].map(String::from).to_vec(),
        steps,
    )
}

/// Counts the elements by name, checking that the document is well-formed XML.
fn elements(svg: &str) -> std::collections::BTreeMap<String, usize> {
    let mut reader = Reader::from_str(svg);
    let mut counts = std::collections::BTreeMap::new();
    loop {
        match reader.read_event().expect("well-formed SVG") {
            Event::Start(e) | Event::Empty(e) => {
                let name = e.name().into_inner().to_string();
                *counts.entry(name).or_insert(0) += 1;
            }
            Event::Eof => break,
            _ => {}
        }
    }
    counts
}

#[test]
fn mission_chart_structure() {
    let chart = svg(
        &mission(),
        &GanttOptions {
            title: Some("Mission".into()),
            ..GanttOptions::default()
        },
    );
    insta::assert_snapshot!("mission_chart", chart);
    let counts = elements(&chart);
    // 1 background + 5 row bands + 11 step rectangles (8 steps, 3 of them on 2 rows) + 3 swatches
    assert_eq!(counts["rect"], 20);
    assert_eq!(counts["title"], 11);
    // one colour per set of shared rows, whatever the argument order: uav1 + uav4 once
    assert_eq!(chart.matches(">uav1 + uav4<").count(), 1);
    assert_eq!(chart.matches(">uav2 + uav3<").count(), 1);
    assert!(chart.contains(">makespan 20.5<"));
    assert!(
        chart.contains(">(other)<"),
        "the finishing step has a row of its own"
    );
    // the part is written over both rows of the cooperative pick
    assert_eq!(chart.matches(">box001<").count(), 4);
}

#[test]
fn fifty_rows_two_thousand_steps() {
    let rows: Vec<String> = (1..=50).map(|i| format!("uav{i}")).collect();
    let mut ends = vec![0.0f64; 50];
    let mut steps = Vec::new();
    for i in 0..2000usize {
        let a = (i * 7) % 50;
        if i % 9 == 0 {
            let b = (a + 1 + i % 13) % 50;
            let start = ends[a].max(ends[b]);
            ends[a] = start + 3.0;
            ends[b] = start + 3.0;
            let (ra, rb) = (rows[a].as_str(), rows[b].as_str());
            steps.push(timed_step(i, "!carry", &[ra, rb], start, 3.0, &[ra, rb]));
        } else {
            let start = ends[a];
            ends[a] += 1.0 + (i % 5) as f64;
            let ra = rows[a].as_str();
            steps.push(timed_step(
                i,
                "!move",
                &[ra],
                start,
                1.0 + (i % 5) as f64,
                &[ra],
            ));
        }
    }
    let shared = steps.iter().filter(|s| s.rows.len() == 2).count();
    let schedule = Schedule::new(rows, steps);
    let chart = svg(&schedule, &GanttOptions::default());
    let counts = elements(&chart);
    assert_eq!(counts["title"], 2000 + shared);
    let height: f64 = chart
        .split("height=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(height < 1600.0, "50 rows fit on a page: {height}");
    assert!(chart.contains("more (hover a step)"));
}

#[test]
fn gantt_command_writes_the_chart() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("plan.json");
    let out = dir.path().join("chart.svg");
    let plans = format!("{{\"plans\": [{}]}}", mission().to_json());
    std::fs::write(&json, plans).unwrap();
    Command::cargo_bin("aerie")
        .unwrap()
        .args(["gantt", json.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .args(["--label-arg", "0"])
        .assert()
        .success();
    let chart = std::fs::read_to_string(&out).unwrap();
    assert!(chart.contains(">uav2<") && chart.contains("makespan 20.5"));
}

#[test]
fn gantt_command_rejects_bad_schedules() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("bad.json");
    let out = dir.path().join("chart.svg");
    for (text, want) in [
        (
            "{\"steps\": [",
            "bad.json:1:11: not JSON: EOF while parsing a list",
        ),
        (
            "{\"steps\": 3}",
            "bad.json: not a schedule: no `steps` array",
        ),
        (
            "{\"steps\": [{\"operator\": \"!a\", \"start\": 0}]}",
            "bad.json: step 0: `!a` needs both `start` and `duration`",
        ),
    ] {
        std::fs::write(&json, text).unwrap();
        Command::cargo_bin("aerie")
            .unwrap()
            .args(["gantt", json.to_str().unwrap(), "-o", out.to_str().unwrap()])
            .assert()
            .code(1)
            .stderr(predicates::str::contains(want));
    }
    Command::cargo_bin("aerie")
        .unwrap()
        .args(["gantt", "/nonexistent.json", "-o", out.to_str().unwrap()])
        .assert()
        .code(1)
        .stderr(predicates::str::contains("/nonexistent.json: no such file"));
    assert!(!out.exists());
}

#[test]
fn overlapping_steps_on_a_row_get_lanes() {
    let s = Schedule::new(
        vec!["t1".into()],
        vec![
            timed_step(0, "!unload", &["p1", "t1"], 12.0, 2.0, &["t1"]),
            timed_step(1, "!load", &["p3", "t1"], 12.0, 2.0, &["t1"]),
            timed_step(2, "!drive", &["t1"], 14.0, 7.0, &["t1"]),
        ],
    );
    let chart = svg(&s, &GanttOptions::default());
    // one row band two lanes high; the second step in the second lane, the third back in the first
    assert!(
        chart.contains(r#"y="58.0" width="1200.0" height="44.0""#),
        "{chart}"
    );
    assert_eq!(chart.matches(r#"y="61.0" width"#).count(), 2);
    assert_eq!(chart.matches(r#"y="83.0" width"#).count(), 1);
}

#[test]
fn cooperative_parts_have_colours_of_their_own_and_waits_stay_visible() {
    // one pair carries two parts: two groups, two colours; a zero-length wait is a 3 px bar
    let mut steps = vec![
        timed_step(
            0,
            "!pick",
            &["uav1", "uav2", "box001"],
            0.0,
            4.0,
            &["uav1", "uav2"],
        ),
        timed_step(1, "!synchro_wait", &["uav1", "box002"], 4.0, 0.0, &["uav1"]),
        timed_step(
            2,
            "!pick",
            &["uav1", "uav2", "box002"],
            4.0,
            4.0,
            &["uav1", "uav2"],
        ),
        timed_step(3, "!move", &["uav1", "l1", "l2"], 8.0, 2.0, &["uav1"]),
    ];
    steps[0].group = Some("box001".into());
    steps[1].group = Some("box002".into());
    steps[2].group = Some("box002".into());
    let chart = svg(
        &Schedule::new(vec!["uav1".into(), "uav2".into()], steps),
        &GanttOptions::default(),
    );
    assert!(chart.contains(">box001 (uav1 + uav2)<") && chart.contains(">box002 (uav1 + uav2)<"));
    let fill = |tip: &str| -> Vec<String> {
        chart
            .lines()
            .flat_map(|l| l.split("<rect "))
            .filter(|r| r.contains(tip))
            .map(|r| {
                r.split("fill=\"")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
                    .to_string()
            })
            .collect()
    };
    let (a, b) = (
        fill("(pick uav1 uav2 box001)"),
        fill("(pick uav1 uav2 box002)"),
    );
    assert_eq!(
        (a.len(), b.len()),
        (2, 2),
        "each cooperative step on both rows"
    );
    assert!(a[0] == a[1] && b[0] == b[1] && a[0] != b[0], "{a:?} {b:?}");
    assert_eq!(
        fill("(synchro_wait uav1 box002)"),
        b[..1],
        "the wait is in its part's colour"
    );
    assert_eq!(
        fill("(move uav1 l1 l2)"),
        ["#8fb3d9"],
        "independent steps in one colour"
    );
    let wait = chart
        .lines()
        .find(|l| l.contains("(synchro_wait uav1 box002)"))
        .unwrap();
    assert!(
        wait.contains(r#"width="3.0""#) && wait.contains(r##"stroke="#111""##),
        "{wait}"
    );
}

/// A schedule of `steps` (operator, start, duration) on one row `r`, as `aerie gantt` reads it.
fn chart_of(
    dir: &std::path::Path,
    steps: &[(&str, f64, f64)],
    extra: &[&str],
) -> (i32, String, String) {
    let json = dir.join("s.json");
    let out = dir.join("s.svg");
    let _ = std::fs::remove_file(&out);
    let steps: Vec<String> = steps
        .iter()
        .map(|(op, s, d)| {
            format!(
                r#"{{"operator": "{op}", "args": ["r"], "start": {s:e}, "duration": {d:e}, "rows": ["r"]}}"#
            )
        })
        .collect();
    let text = format!(r#"{{"rows": ["r"], "steps": [{}]}}"#, steps.join(","));
    std::fs::write(&json, text).unwrap();
    let o = Command::cargo_bin("aerie")
        .unwrap()
        .args(["gantt", json.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .args(extra)
        .timeout(std::time::Duration::from_secs(20))
        .output()
        .unwrap();
    let chart = std::fs::read_to_string(&out).unwrap_or_default();
    (
        o.status.code().unwrap_or(-1),
        chart,
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Every number a chart writes is finite and its document well-formed (the fuzz target's check).
fn well_formed(chart: &str) {
    crate::support::fuzz_gantt::check(chart);
}

#[test]
fn huge_times_are_refused_or_printed_as_numbers_never_saturated() {
    let dir = tempfile::tempdir().unwrap();
    // 1e13 s is drawn, and the makespan printed as it is (not `9223372036854775807`).
    let (code, chart, _) = chart_of(dir.path(), &[("!a", 0.0, 1e13)], &[]);
    assert_eq!(code, 0);
    assert!(chart.contains("makespan 10000000000000<"), "{chart}");
    well_formed(&chart);
    // 9.3e18 and 1.75e308 (which looped on ticks) are refused with the step named.
    for start in [9.3e18, 1.75e308] {
        let (code, chart, err) = chart_of(dir.path(), &[("!a", start, 0.0)], &[]);
        assert_eq!(code, 1, "{err}");
        assert!(
            err.contains("step 0: `!a` has a time beyond ±1e15 s"),
            "{err}"
        );
        assert!(chart.is_empty());
    }
    // The library draws any schedule: far times at the axis' end, a finite document.
    let far = Schedule::new(
        vec!["r".into()],
        vec![
            timed_step(0, "!a", &["r"], 1.75e308, 0.0, &["r"]),
            timed_step(1, "!b", &["r"], -1e300, 1.0, &["r"]),
        ],
    );
    let chart = svg(&far, &GanttOptions::default());
    well_formed(&chart);
    assert!(chart.contains("makespan 1.75e308"), "{chart}");
}

#[test]
fn negative_starts_are_on_the_axis() {
    let dir = tempfile::tempdir().unwrap();
    let (code, chart, err) = chart_of(
        dir.path(),
        &[("!early", -5.0, 2.0), ("!late", 0.0, 10.0)],
        &[],
    );
    assert_eq!(code, 0, "{err}");
    well_formed(&chart);
    // The axis starts at a tick at or before -5, and every bar is inside the plot.
    let axis = chart.split(r#"<g class="axis""#).nth(1).unwrap();
    let first: f64 = axis
        .split("fill=\"#333\">")
        .nth(1)
        .unwrap()
        .split('<')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(first <= -5.0, "{chart}");
    let left = 60.0;
    for rect in chart.split("<rect ").filter(|r| r.contains("<title>")) {
        let x: f64 = rect
            .split("x=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!((left - 2.0..=left + 1200.0).contains(&x), "bar at x = {x}");
    }
}

#[test]
fn width_must_be_a_finite_number_of_pixels() {
    let dir = tempfile::tempdir().unwrap();
    for w in ["inf", "NaN", "-3", "0", "1e300"] {
        let arg = format!("--width={w}");
        let (code, chart, err) = chart_of(dir.path(), &[("!a", 0.0, 1.0)], &[&arg]);
        assert_eq!(code, 2, "--width {w}: {err}");
        assert!(
            err.contains("is not a width in pixels from 200 to 100000"),
            "{err}"
        );
        assert!(chart.is_empty());
    }
    let (code, chart, _) = chart_of(dir.path(), &[("!a", 0.0, 1.0)], &["--width", "300"]);
    assert_eq!(code, 0);
    assert!(chart.contains(r#"width="300.0""#));
    // The library keeps any width within its bounds.
    let s = Schedule::new(
        vec!["r".into()],
        vec![timed_step(0, "!a", &["r"], 0.0, 1.0, &["r"])],
    );
    for width in [f64::INFINITY, f64::NAN, -1.0, 1e300] {
        let chart = svg(
            &s,
            &GanttOptions {
                width,
                ..GanttOptions::default()
            },
        );
        well_formed(&chart);
    }
}

#[test]
fn names_xml_cannot_carry_give_a_valid_document() {
    let s = Schedule::new(
        vec!["u\u{0}1".into(), "u<2>&\"".into()],
        vec![
            timed_step(
                0,
                "!fly\u{1}",
                &["u\u{0}1", "p\u{7}"],
                0.0,
                2.0,
                &["u\u{0}1"],
            ),
            timed_step(1, "!land", &["u<2>&\""], 1.0, 2.0, &["u<2>&\""]),
        ],
    );
    let chart = svg(
        &s,
        &GanttOptions {
            title: Some("t\u{0}\u{ffff}".into()),
            ..GanttOptions::default()
        },
    );
    assert!(!chart.contains('\u{0}') && !chart.contains('\u{1}') && !chart.contains('\u{ffff}'));
    assert!(chart.contains("u\u{fffd}1") && chart.contains("u&lt;2&gt;&amp;&quot;"));
    well_formed(&chart);
}

#[test]
fn gantt_errors_carry_their_codes() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = chart_of(dir.path(), &[("!a", 1e16, 1.0)], &[]);
    assert_eq!(code, 1);
    assert!(err.contains("aerie::temporal::bad_step"), "{err}");
    let (code, _, err) = chart_of(dir.path(), &[("!a", 0.0, 1.0)], &["--plan", "2"]);
    assert_eq!(code, 1);
    assert!(err.contains("aerie::temporal::no_such_plan"), "{err}");
    assert!(
        err.contains("the file holds 1 plan; plan number 2"),
        "{err}"
    );
    let json = dir.path().join("s.json");
    std::fs::write(&json, "[1, 2]").unwrap();
    let o = Command::cargo_bin("aerie")
        .unwrap()
        .args([
            "gantt",
            json.to_str().unwrap(),
            "-o",
            "/nonexistent-dir/c.svg",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("aerie::temporal::bad_schedule"), "{err}");
    let (code, _, _) = chart_of(dir.path(), &[("!a", 0.0, 1.0)], &[]);
    assert_eq!(code, 0);
    let o = Command::cargo_bin("aerie")
        .unwrap()
        .args(["gantt", dir.path().join("s.json").to_str().unwrap()])
        .args(["-o", "/nonexistent-dir/c.svg"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1));
    assert!(err.contains("aerie::output::io"), "{err}");
    assert!(
        err.contains("cannot write /nonexistent-dir/c.svg: the folder /nonexistent-dir does not"),
        "{err}"
    );
}
