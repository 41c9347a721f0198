//! Task allocation (First Fit Decreasing, then Late Acceptance to its default limits) on the
//! paper's arcas11, the ~30-part wall and tower and the 91-part pyramid with 8 UAVs, and a
//! generated 300-part stack with 16 UAVs; and the construction alone. The assembly plans are
//! made once, before timing. Each case first prints one run's tasks, steps, stop and score.

use aerie::allocation::{self, Model, Settings};
use aerie::assembly::{self, generate};
use aerie::scene::{self, FleetRule, Scene, SiteRule};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn problem(name: &str, uavs: usize) -> Scene {
    let path = format!(
        "{}/../problems/{name}/scene.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let s = scene::load_mission(path.as_ref()).expect("a mission scene");
    s.with_fleet(uavs).expect("a fleet")
}

/// `random_stack(1, parts)` with the site rule's defaults and UAVs of 4 kg payload (the
/// heaviest generated boxes need two).
fn generated(parts: usize, uavs: usize) -> Scene {
    let text = generate::random_stack(1, parts);
    let mut s = scene::parse(&text, "generated", ".".as_ref()).expect("scene");
    s.generate_site(&SiteRule::default(), uavs);
    let fleet = FleetRule {
        count: uavs,
        payload: 4.0,
        speed: 1.0,
        battery: 1e6,
    };
    s.uavs = fleet.uavs(&s.locations).expect("homes");
    s
}

fn bench(c: &mut Criterion) {
    let cases = [
        ("arcas11 (4 UAVs)", scene::arcas11_mission()),
        ("wall32 (8 UAVs)", problem("wall32", 8)),
        ("tower30 (8 UAVs)", problem("tower30", 8)),
        ("pyramid91 (8 UAVs)", problem("pyramid91", 8)),
        ("random300 (16 UAVs)", generated(300, 16)),
    ];
    let mut group = c.benchmark_group("allocate");
    group.sample_size(10);
    let construction = Settings {
        step_limit: 0,
        ..Settings::default()
    };
    for (name, s) in &cases {
        let planned = assembly::plan(s).expect("an assembly plan");
        let model = Model::new(s, &planned.plan).expect("a model");
        let solve = |settings: &Settings| {
            allocation::solve(&model, settings, None, &mut |_| {}).expect("an allocation")
        };
        let one = solve(&Settings::default());
        let search = one.allocation.search.as_ref().expect("search");
        eprintln!(
            "{name}: {} parts, {} tasks; construction travel {:.1} s balance {}, best travel \
             {:.1} s balance {}; {} steps ({:.2} M/s), stopped by {}; assembly plan {:.2} s",
            model.parts.len(),
            model.tasks.len(),
            search.construction.travel,
            search.construction.balance,
            one.allocation.score.travel,
            one.allocation.score.balance,
            search.steps,
            search.steps as f64 / one.search_seconds / 1e6,
            search.stopped_by.describe(),
            planned.stats.seconds,
        );
        group.bench_function(format!("{name} construction"), |b| {
            b.iter(|| black_box(solve(&construction)))
        });
        group.bench_function(format!("{name} search"), |b| {
            b.iter(|| black_box(solve(&Settings::default())))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
