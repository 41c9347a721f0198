//! Issue 14's planner in the loop: candidates planned per second on arcas11 (4 UAVs) through
//! the library, as the optimiser evaluates them (`PlannerCost::plan_makespan`: one parsed and
//! MTP-timed domain, one lowered problem, its initial state without candidate facts built once
//! per thread; per candidate a copy of that state with the candidate's `assigned` and
//! `priority` facts added, the HTN search up to the first plan, the plan's makespan), on 1
//! thread and on every core (a rayon pool of 2 threads on the 2-core reference machine).
//!
//! The candidates are 256 seeded random allocations that keep the payloads, every other one
//! with a random part order (`tests/support/candidates.rs`); each is planned, none cached.
//! Criterion reports the throughput in candidates per second.
//!
//! Run with `cargo bench --bench candidates`. For the instructions per candidate:
//! `valgrind --tool=callgrind --toggle-collect='*PlannerCost*plan_makespan*'
//! target/release/deps/candidates-* --bench --profile-time 1 candidates/threads/1`, then the
//! inclusive count of `plan_makespan` over its number of calls (`callgrind_annotate`).

use aerie::allocation::{Candidate, Model};
use aerie::mission::{Limits, MissionDomain, optimise::PlannerCost};
use aerie::scene;
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rayon::prelude::*;

#[path = "../tests/support/candidates.rs"]
mod candidates;

/// The `aerie` binary's allocator (mimalloc, its arena reservation set as the binary sets it):
/// the optimiser runs in that binary. (Its test runs with the binary's: not here.)
#[path = "../src/cli/allocator.rs"]
#[allow(dead_code)]
mod allocator;

const COUNT: usize = 256;

fn bench(c: &mut Criterion) {
    let scene = scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).expect("arcas11 plans").plan;
    let model = Model::new(&scene, &plan).expect("arcas11's model");
    let domain = MissionDomain::embedded().expect("the embedded domain");
    let cost = PlannerCost::new(&domain, &scene, &plan, &model, Limits::default())
        .expect("arcas11's problem");
    let mut rng = candidates::Rng(0x5eed_cafe_f00d_0001);
    let list: Vec<Candidate> = (0..COUNT)
        .map(|i| candidates::candidate(&model, &mut rng, i % 2 == 1))
        .collect();
    let run = || -> Vec<Option<f64>> {
        list.par_iter()
            .map(|c| cost.plan_makespan(&model, c))
            .collect()
    };
    let makespans = run();
    let flown: Vec<f64> = makespans.iter().flatten().copied().collect();
    assert_eq!(
        flown.len(),
        COUNT,
        "every random candidate of arcas11 flies"
    );
    eprintln!(
        "arcas11, {} UAVs: {COUNT} candidates, makespan {:.1} to {:.1} s",
        model.uavs.len(),
        flown.iter().copied().fold(f64::INFINITY, f64::min),
        flown.iter().copied().fold(0.0, f64::max),
    );
    // The CPU time of the process per candidate, on one thread: what a core can do whatever
    // the machine's load (criterion's figures below are wall time). Not under a profiler
    // (`--profile-time`), where only the timed candidates should count.
    if !std::env::args().any(|a| a == "--profile-time") {
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("a thread pool");
        let rounds = 8;
        let before = cpu_time();
        for _ in 0..rounds {
            one.install(run);
        }
        let per = (cpu_time() - before) / (rounds * COUNT) as f64;
        eprintln!(
            "one thread: {:.0} us of CPU per candidate ({:.0} candidates per CPU second)",
            per * 1e6,
            1.0 / per
        );
    }
    let mut group = c.benchmark_group("candidates");
    group.sample_size(10);
    group.throughput(Throughput::Elements(COUNT as u64));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut counts = vec![1];
    if cores > 1 {
        counts.push(cores);
    }
    for threads in counts {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        group.bench_with_input(BenchmarkId::new("threads", threads), &threads, |b, _| {
            b.iter(|| pool.install(run))
        });
    }
    group.finish();
}

/// The CPU time the process has used, in seconds.
fn cpu_time() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes the struct it is given.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) } == 0;
    assert!(ok, "the process's CPU clock");
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

criterion_group!(benches, bench);
criterion_main!(benches);
