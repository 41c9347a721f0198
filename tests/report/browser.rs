//! report.html in a real browser (Debian's Chromium, driven by `chromium.rs`): the
//! page loads with no console error and no network request; at t = 0, half the makespan and
//! the end, the DOM shows the parts assembled by then and each UAV where the schedule puts it,
//! and the Gantt chart's cursor at that time; hovering a step shows it. Screenshots of the
//! three instants are written to `target/tmp/report-browser/` to look at.
//!
//! Skipped, with a message, where no Chromium is installed; under CI (`CI` set) a missing
//! browser fails the test instead (`.ci/run` installs it).

use super::chromium::Chromium;
use super::{arcas11, write_mission};
use aerie::temporal::Schedule;
use serde_json::Value;
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn chromium() -> Option<PathBuf> {
    let from_env = std::env::var_os("AERIE_CHROMIUM").map(PathBuf::from);
    from_env
        .into_iter()
        .chain(
            [
                "/usr/bin/chromium",
                "/usr/bin/chromium-browser",
                "/usr/bin/google-chrome",
            ]
            .map(PathBuf::from),
        )
        .find(|p| p.is_file())
}

/// Evaluates `js` in the page, an expression that returns `JSON.stringify(...)`, and parses it.
fn json(tab: &mut Chromium, js: &str) -> Value {
    serde_json::from_str(tab.evaluate(js).as_str().unwrap()).unwrap()
}

/// Where each UAV is at `t`, from schedule.json alone: on the `!move`/`!move2` step it flies
/// then (between its two location arguments), else where its last one ended, else at home.
fn expected_place(schedule: &Schedule, scene: &aerie::scene::Scene, uav: &str, t: f64) -> [f64; 2] {
    let xy = |arg: &str| {
        let id = arg.parse::<f64>().unwrap() as u32;
        let p = scene.location(id).unwrap().position;
        [p.x, p.y]
    };
    let home = scene.uavs.iter().find(|u| u.name == uav).unwrap().home;
    let mut at = xy(&home.to_string());
    let mut moves: Vec<_> = schedule
        .steps
        .iter()
        .filter(|s| {
            s.rows.iter().any(|r| r == uav) && (s.operator == "!move" || s.operator == "!move2")
        })
        .collect();
    moves.sort_by(|a, b| a.start.total_cmp(&b.start));
    for s in moves {
        let n = s.args.len();
        let (from, to) = (xy(&s.args[n - 2]), xy(&s.args[n - 1]));
        if t < s.start {
            break;
        }
        if t < s.end {
            let f = (t - s.start) / s.duration;
            return [
                from[0] + (to[0] - from[0]) * f,
                from[1] + (to[1] - from[1]) * f,
            ];
        }
        at = to;
    }
    at
}

/// Each part's state at `t` from schedule.json: assembled once its `!assemble`/`!assemble2`
/// step has ended, placing during it.
fn expected_state(schedule: &Schedule, part: &str, t: f64) -> &'static str {
    let s = schedule
        .steps
        .iter()
        .find(|s| s.operator.starts_with("!assemble") && s.label.as_deref() == Some(part))
        .unwrap_or_else(|| panic!("{part} is assembled by some step"));
    if t >= s.end {
        "assembled"
    } else if t >= s.start {
        "placing"
    } else {
        "waiting"
    }
}

/// What overlaps on the site map now, by the boxes of its layout (`data-box`: the labels,
/// the location markers, the UAVs' names as the replay placed them; the UAVs' dots): each
/// label that covers another label or a marker, each UAV name that covers a UAV, and each
/// label the browser draws outside its box (`getBBox`, the font's own metrics, against the
/// box the layout estimated).
const OVERLAPS: &str = r#"(() => {
  const svg = document.querySelector('#fig-site svg.site');
  const box = (e) => e.dataset.box.split(' ').map(Number);
  const labels = [...svg.querySelectorAll('.label[data-box]')];
  const marks = [...svg.querySelectorAll('g.location[data-box]')];
  const dots = [...svg.querySelectorAll('g.uav-marker circle')].map((c) => {
    const x = Number(c.getAttribute('cx')), y = Number(c.getAttribute('cy'));
    return [x - 8, y - 8, x + 8, y + 8];
  });
  const over = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
  const bad = [];
  const named = svg.querySelectorAll('g.uav-marker .label[data-box]').length;
  const uavs = svg.querySelectorAll('g.uav-marker').length;
  if (named !== uavs) bad.push(`${named} of the ${uavs} UAV names placed (with a box)`);
  if (marks.length === 0) bad.push('no location marker with a box');
  labels.forEach((a, i) => {
    const b = box(a), g = a.getBBox();
    if (g.x < b[0] - 1 || g.y < b[1] - 1 || g.x + g.width > b[2] + 1 || g.y + g.height > b[3] + 1)
      bad.push(`"${a.textContent}" drawn at ${[g.x, g.y, g.x + g.width, g.y + g.height]} outside its box ${b}`);
    labels.slice(i + 1).forEach((c) => {
      if (over(b, box(c))) bad.push(`"${a.textContent}" ${b} covers "${c.textContent}" ${box(c)}`);
    });
    marks.forEach((m) => {
      if (over(b, box(m))) bad.push(`"${a.textContent}" ${b} covers location ${m.dataset.id}`);
    });
    if (a.closest('g.uav-marker'))
      dots.forEach((d) => { if (over(b, d)) bad.push(`"${a.textContent}" ${b} covers a UAV at ${d}`); });
  });
  return JSON.stringify(bad);
})()"#;

const STATE: &str = r#"JSON.stringify({
  time: Number(document.body.dataset.time),
  world: document.querySelector('#fig-site svg.site').dataset.world.split(' ').map(Number),
  uavs: [...document.querySelectorAll('g.uav-marker')].map(g => ({
    uav: g.dataset.uav,
    cx: Number(g.querySelector('circle').getAttribute('cx')),
    cy: Number(g.querySelector('circle').getAttribute('cy')) })),
  parts: [...document.querySelectorAll('#fig-structure svg.structure g.view g.part')].map(g => ({
    part: g.dataset.part, state: g.dataset.state, opacity: Number(getComputedStyle(g).opacity) })),
  cursor: Number(document.getElementById('gantt-cursor').getAttribute('x1')),
  zero: Number(document.querySelector('#fig-gantt g.axis line').getAttribute('x1')),
  end: Number(document.querySelector('#fig-gantt g.makespan line').getAttribute('x1')),
  clock: document.getElementById('clock').textContent,
  resources: performance.getEntriesByType('resource').length,
  settled: document.getAnimations().length === 0
})"#;

#[test]
fn the_replay_shows_the_mission_at_the_start_the_middle_and_the_end() {
    let Some(path) = chromium() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must run the browser test: install chromium (.ci/run does)"
        );
        eprintln!(
            "skipped: no Chromium installed (apt-get install chromium, or set AERIE_CHROMIUM)"
        );
        return;
    };
    let m = arcas11();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report-browser");
    let _ = std::fs::remove_dir_all(&out);
    let dir = write_mission(m, &out);
    let page = dir.join("report.html").canonicalize().unwrap();
    let url = format!("file://{}", page.display());
    let schedule = Schedule::from_json(
        "schedule.json",
        &std::fs::read_to_string(dir.join("schedule.json")).unwrap(),
        1,
    )
    .unwrap();
    let scene = &m.scene;

    let mut tab = Chromium::launch(&path, (1500, 1400), &out.join("chromium.log"));
    tab.navigate(&url);
    tab.wait_until("document.querySelector('g.uav-marker') !== null");

    let makespan = schedule.makespan;
    for (name, t) in [
        ("start", 0.0),
        ("middle", makespan / 2.0),
        ("end", makespan),
    ] {
        tab.evaluate(&format!("location.hash = 't={t}'"));
        let deadline = Instant::now() + Duration::from_secs(30);
        let state: Value = loop {
            let v = json(&mut tab, STATE);
            // The time shown, and the parts' fades (CSS transitions) over.
            if (v["time"].as_f64().unwrap() - t).abs() < 1e-9 && v["settled"] == true {
                break v;
            }
            assert!(
                Instant::now() < deadline,
                "{name}: the page never showed t = {t}: {v}"
            );
            std::thread::sleep(Duration::from_millis(20));
        };
        // Parts: those assembled by t, and only those, are shown assembled.
        let parts = state["parts"].as_array().unwrap();
        assert_eq!(parts.len(), m.scene.parts.len());
        for p in parts {
            let part = p["part"].as_str().unwrap();
            let want = expected_state(&schedule, part, t);
            assert_eq!(p["state"], want, "{name} (t = {t}): {part}");
            let opacity = p["opacity"].as_f64().unwrap();
            match want {
                "assembled" => assert_eq!(opacity, 1.0, "{part} drawn solid"),
                _ => assert!(
                    opacity < 0.6,
                    "{part} faint before it is assembled ({opacity})"
                ),
            }
        }
        // UAVs: where the schedule puts them, in the map's coordinates.
        let w: Vec<f64> = state["world"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        for u in state["uavs"].as_array().unwrap() {
            let uav = u["uav"].as_str().unwrap();
            let [x, y] = expected_place(&schedule, scene, uav, t);
            let (cx, cy) = (w[0] + w[2] * x, w[1] - w[2] * y);
            let (gx, gy) = (u["cx"].as_f64().unwrap(), u["cy"].as_f64().unwrap());
            assert!(
                (gx - cx).abs() < 0.5 && (gy - cy).abs() < 0.5,
                "{name}: {uav} at ({gx}, {gy}), expected ({cx}, {cy})"
            );
        }
        assert_eq!(state["uavs"].as_array().unwrap().len(), scene.uavs.len());
        // The Gantt cursor stands at t on the chart's axis.
        let (zero, end) = (
            state["zero"].as_f64().unwrap(),
            state["end"].as_f64().unwrap(),
        );
        let want = zero + (end - zero) * t / makespan;
        assert!(
            (state["cursor"].as_f64().unwrap() - want).abs() < 0.01,
            "{name}: the cursor"
        );
        assert!(state["clock"].as_str().unwrap().starts_with("t = "));
        assert_eq!(state["resources"], 0, "the page loads no resource");
        // No label on the site map covers another, a marker or a UAV (the UAVs' names are
        // placed around them as they fly): "uav1" used to sit on "stock area A" and "uav3"
        // on station 5 at half the makespan.
        let overlaps: Vec<String> = serde_json::from_value(json(&mut tab, OVERLAPS)).unwrap();
        assert!(overlaps.is_empty(), "{name} (t = {t}): {overlaps:#?}");
        // The window shows the figures just below the sticky header (the slider and clock).
        tab.evaluate(
            "window.scrollTo(0, document.getElementById('figures').offsetTop - document.querySelector('header').offsetHeight - 8)",
        );
        // There, the site map and its magnified inset fit the window (it needed scrolling).
        let inset = tab.evaluate(
            "document.querySelector('#fig-site g.inset').getBoundingClientRect().bottom - window.innerHeight",
        );
        assert!(
            inset.as_f64().unwrap() <= 0.0,
            "the inset ends {inset} px below the window"
        );
        std::fs::write(out.join(format!("replay-{name}.png")), tab.screenshot()).unwrap();
    }
    // The site map fills its figure's width (it was drawn at its own 1,000 px in a figure
    // about 1,420 px wide, labels of 9 px): in this 1,500 px window at 1.35 times that or more,
    // the smallest label (9 px) 12 px or more.
    let fit = json(
        &mut tab,
        r#"(() => { const svg = document.querySelector('#fig-site svg.site');
                 const fig = document.getElementById('fig-site');
                 const inner = fig.clientWidth - parseFloat(getComputedStyle(fig).paddingLeft)
                     - parseFloat(getComputedStyle(fig).paddingRight);
                 const shown = svg.getBoundingClientRect();
                 return JSON.stringify({inner, width: shown.width,
                     scale: shown.width / svg.viewBox.baseVal.width,
                     aspect: (shown.width / shown.height) / (svg.viewBox.baseVal.width / svg.viewBox.baseVal.height)}); })()"#,
    );
    let (inner, width) = (
        fit["inner"].as_f64().unwrap(),
        fit["width"].as_f64().unwrap(),
    );
    assert!(
        (width - inner).abs() < 2.0,
        "the site map fills its figure: {fit}"
    );
    assert!(
        fit["scale"].as_f64().unwrap() >= 1.35,
        "labels legible: {fit}"
    );
    assert!(
        (fit["aspect"].as_f64().unwrap() - 1.0).abs() < 0.01,
        "not distorted: {fit}"
    );

    // At the start every UAV is home; at the end every one is home again and all is built.
    // (Checked above through the schedule; here the two ends said plainly.)
    for u in &scene.uavs {
        let home = scene.location(u.home).unwrap().position;
        assert_eq!(
            expected_place(&schedule, scene, &u.name, 0.0),
            [home.x, home.y]
        );
        assert_eq!(
            expected_place(&schedule, scene, &u.name, makespan),
            [home.x, home.y]
        );
    }

    // Hovering a step of the Gantt chart shows its operator, arguments, start and duration.
    let tip = json(
        &mut tab,
        r#"(() => { const r = document.querySelector('#fig-gantt g.steps rect[data-step]');
                 r.dispatchEvent(new MouseEvent('mouseover', {bubbles: true, clientX: 10, clientY: 10}));
                 const t = document.getElementById('tip');
                 return JSON.stringify({step: Number(r.dataset.step), hidden: t.hidden, text: t.textContent}); })()"#,
    );
    let step = &schedule.steps[tip["step"].as_u64().unwrap() as usize];
    let text = tip["text"].as_str().unwrap();
    assert_eq!(tip["hidden"], false);
    assert!(
        text.contains(&step.operator) && text.contains(&step.args.join(" ")),
        "{text}"
    );
    assert!(
        text.contains(&format!("start {} s", (step.start * 10.0).round() / 10.0)),
        "{text}"
    );
    assert!(text.contains("duration"), "{text}");

    // Play runs the mission forward.
    tab.evaluate("location.hash = 't=0'; document.getElementById('play').click()");
    std::thread::sleep(Duration::from_millis(600));
    let t = tab.evaluate("Number(document.body.dataset.time)");
    assert!(t.as_f64().unwrap() > 0.0, "playing moves the time on");

    // What the page asked the network for, and what it complained of, from the events
    // Chromium sent all along.
    let (mut requests, mut errors) = (Vec::new(), Vec::new());
    for event in tab.events() {
        let params = &event["params"];
        match event["method"].as_str().unwrap() {
            "Network.requestWillBeSent" => {
                requests.push(params["request"]["url"].as_str().unwrap().to_string())
            }
            "Runtime.consoleAPICalled"
                if params["type"] == "error" || params["type"] == "warning" =>
            {
                errors.push(format!("console: {}", params["args"]))
            }
            "Runtime.exceptionThrown" => {
                errors.push(format!("exception: {}", params["exceptionDetails"]))
            }
            "Log.entryAdded" if params["entry"]["level"] == "error" => {
                errors.push(format!("log: {}", params["entry"]["text"]))
            }
            _ => {}
        }
    }
    let others: Vec<&String> = requests
        .iter()
        .filter(|u| u.split('#').next() != Some(url.as_str()))
        .collect();
    assert!(
        others.is_empty(),
        "no request but the page itself: {others:?}"
    );
    assert!(errors.is_empty(), "console errors: {errors:?}");
}
