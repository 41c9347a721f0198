//! The whole mission (`aerie::mission::run`: assembly, allocation, problem, HTN + MTP plan,
//! schedule, Gantt chart), from the scene's text. Goals on the 2-core machine: arcas11 (4 UAVs)
//! under 0.3 s, pyramid91 with 8 UAVs under 10 s; a generated 300-part structure with 16 UAVs
//! runs, its stage times printed. Before timing, each case prints one run's stage times.

use aerie::assembly::generate;
use aerie::mission::{self, MissionOptions};
use aerie::scene;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

/// The mission fields a generated stack gets: the site and fleet rules (UAVs of 3.5 kg payload:
/// random boxes weigh up to 6.75 kg), the durations of arcas11.
const MISSION: &str = "
[site]
[fleet]
count = 4
payload = 3.5
speed = 1.0
battery = 1200.0
[durations]
take_off = 5.0
pick = 8.0
assembly = 10.0
landing = 5.0
cooperative_pick = 12.0
cooperative_assembly = 15.0
battery_swap = 30.0
";

fn scene_text(name: &str) -> String {
    let path = format!(
        "{}/../problems/{name}/scene.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).expect("scene file")
}

/// The generated structure: a random stack, its mission fields placed before its parts.
fn random(parts: usize) -> String {
    let text = generate::random_stack(11, parts);
    let at = text.find("[[part]]").expect("a part");
    format!("{}{MISSION}\n{}", &text[..at], &text[at..])
}

fn run(text: &str, uavs: Option<usize>) -> mission::Mission {
    let scene = scene::parse_mission(text, "bench", ".".as_ref()).expect("scene");
    let options = MissionOptions {
        uavs,
        ..MissionOptions::default()
    };
    mission::run(&scene, &options, &mut |_| {})
        .unwrap_or_else(|e| panic!("{:?}", miette::Report::new(e)))
}

fn report(name: &str, m: &mission::Mission) {
    let stages: Vec<String> = m
        .times
        .iter()
        .map(|(s, t)| format!("{} {:.1} ms", s.name(), t.as_secs_f64() * 1e3))
        .collect();
    let total: f64 = m.times.iter().map(|(_, t)| t.as_secs_f64()).sum();
    eprintln!(
        "{name}: {} parts, {} UAVs, makespan {:.1} s, {} steps, {} nodes; {}; total {:.3} s",
        m.scene.parts.len(),
        m.scene.uavs.len(),
        m.schedule.schedule.makespan,
        m.schedule.schedule.steps.len(),
        m.plan_nodes,
        stages.join(", "),
        total
    );
}

fn bench(c: &mut Criterion) {
    let cases = [
        ("arcas11", scene::ARCAS11.to_string(), None),
        ("pyramid91_8uavs", scene_text("pyramid91"), Some(8)),
        ("random300_16uavs", random(300), Some(16)),
    ];
    let mut group = c.benchmark_group("mission");
    group.sample_size(10);
    for (name, text, uavs) in &cases {
        report(name, &run(text, *uavs));
        group.bench_function(*name, |b| b.iter(|| black_box(run(text, *uavs))));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
