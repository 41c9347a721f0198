//! Issue 14's two benchmarks on arcas11 (4 UAVs).
//!
//! `candidates/threads/N`: the planner in the loop, candidates planned per second through the
//! library as the optimiser evaluates them (`PlannerCost::plan_makespan`: one parsed and
//! MTP-timed domain, one lowered problem, its initial state without candidate facts built once
//! per thread; per candidate a copy of that state with the candidate's `assigned` and
//! `priority` facts added, the HTN search up to the first plan, the plan's makespan), on 1
//! thread and on every core (a rayon pool of 2 threads on the 2-core reference machine). The
//! candidates are 256 seeded random allocations that keep the payloads, every other one with a
//! random part order (`tests/support/candidates.rs`); each is planned, none cached. Criterion
//! reports the throughput in candidates per second. Before timing, the bench prints what the
//! process used per candidate on each pool (getrusage: CPU time, user and system, page faults,
//! context switches) beside the wall time of the same runs, and the load average: wall time
//! above the CPU time is time the threads waited for a core.
//!
//! `optimise/arcas11_4uavs/N`: the whole default optimisation (`optimise::optimise` with
//! `optimise::settings()`, seed 0, as `aerie mission` runs it: the paper's objective, then 4
//! Late Acceptance runs on the timing model on rayon's threads, the best planned by the HTN
//! planner) to its final result, which must be the proven optimum (181.353 s,
//! `tests/mission/exact.rs`); on 1 thread and on every core. After each, the bench prints the
//! result and what the last sample's optimisations used (wall and CPU time, as above).
//!
//! Run with `cargo bench --bench candidates` (`-- candidates` or `-- optimise` for one group).
//! For the instructions per candidate: `valgrind --tool=callgrind
//! --toggle-collect='*PlannerCost*plan_makespan*' target/release/deps/candidates-*
//! --bench --profile-time 1 candidates/threads/1`, then the inclusive count of
//! `plan_makespan` over its number of calls (`callgrind_annotate`).

use aerie::allocation::{Candidate, Model};
use aerie::mission::optimise::{self, PlannerCost};
use aerie::mission::{Limits, MissionDomain};
use aerie::scene;
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rayon::prelude::*;
use std::time::{Duration, Instant};

#[path = "../tests/support/candidates.rs"]
mod candidates;

/// The `aerie` binary's allocator (mimalloc, its arena reservation set as the binary sets it):
/// the optimiser runs in that binary. (Its test runs with the binary's: not here.)
#[path = "../src/cli/allocator.rs"]
#[allow(dead_code)]
mod allocator;

const COUNT: usize = 256;

/// arcas11's least makespan with 4 UAVs, proven by the exact mode (`tests/mission/exact.rs`).
const OPTIMUM: f64 = 181.353;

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
    // What the process uses per candidate on each pool, beside the wall time of the same
    // runs (criterion's figures below are wall time only). Not under a profiler
    // (`--profile-time`), where only the timed candidates should count.
    let profiling = std::env::args().any(|a| a == "--profile-time");
    let pools: Vec<(usize, rayon::ThreadPool)> =
        thread_counts().into_iter().map(|n| (n, pool(n))).collect();
    if !profiling {
        for (threads, pool) in &pools {
            let rounds = 8;
            let used = Usage::of(|| {
                for _ in 0..rounds {
                    pool.install(run);
                }
            });
            let count = (rounds * COUNT) as f64;
            used.report(&format!("{threads} thread(s)"), count, "candidate");
        }
    }
    let mut group = c.benchmark_group("candidates");
    group.sample_size(10);
    group.throughput(Throughput::Elements(COUNT as u64));
    for (threads, pool) in &pools {
        group.bench_with_input(BenchmarkId::new("threads", threads), threads, |b, _| {
            b.iter(|| pool.install(run))
        });
    }
    group.finish();

    // The whole default optimisation, to its final result.
    let settings = optimise::settings();
    let optimised =
        || optimise::optimise(&cost, &model, &settings, &mut |_| {}).expect("arcas11 optimises");
    let mut group = c.benchmark_group("optimise");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(60));
    for (threads, pool) in &pools {
        // Timed by hand to also take the CPU time of the last sample's runs.
        let mut last = None;
        group.bench_with_input(
            BenchmarkId::new("arcas11_4uavs", threads),
            threads,
            |b, _| {
                b.iter_custom(|runs| {
                    let mut result = None;
                    let used = Usage::of(|| {
                        for _ in 0..runs {
                            result = Some(pool.install(optimised));
                        }
                    });
                    let wall = Duration::from_secs_f64(used.wall);
                    last = result.map(|o| (o, used, runs));
                    wall
                })
            },
        );
        // Checked and printed after timing: nothing runs when a filter leaves the group out.
        let Some((o, used, runs)) = last else {
            continue;
        };
        let makespan = o.makespan.expect("a plan");
        assert!(
            (makespan - OPTIMUM).abs() < 1e-3,
            "the default optimisation reaches the proven optimum: {makespan}"
        );
        let search = o.solved.allocation.search.as_ref().expect("a search");
        eprintln!(
            "arcas11, 4 UAVs, {threads} thread(s): makespan {makespan:.3} s, the proven \
             optimum ({}); {} runs, the best's {} steps, best at step {}, stopped by {}",
            o.scored_by.describe(),
            search.runs,
            search.steps,
            search.best_step,
            search.stopped_by.describe(),
        );
        used.report(&format!("{threads} thread(s)"), runs as f64, "optimisation");
    }
    group.finish();
}

/// 1 thread, and every core if there are more.
fn thread_counts() -> Vec<usize> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if cores > 1 { vec![1, cores] } else { vec![1] }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
}

/// What the process used while a closure ran: wall time, CPU time (user, system), page faults
/// and context switches (getrusage), and the load average after it.
struct Usage {
    wall: f64,
    user: f64,
    system: f64,
    minor_faults: i64,
    major_faults: i64,
    voluntary: i64,
    involuntary: i64,
    load: String,
}

impl Usage {
    fn of(f: impl FnOnce()) -> Usage {
        let (before, start) = (rusage(), Instant::now());
        f();
        let (after, wall) = (rusage(), start.elapsed().as_secs_f64());
        let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        Usage {
            wall,
            user: seconds(after.ru_utime) - seconds(before.ru_utime),
            system: seconds(after.ru_stime) - seconds(before.ru_stime),
            minor_faults: after.ru_minflt - before.ru_minflt,
            major_faults: after.ru_majflt - before.ru_majflt,
            voluntary: after.ru_nvcsw - before.ru_nvcsw,
            involuntary: after.ru_nivcsw - before.ru_nivcsw,
            load: load
                .split_whitespace()
                .take(3)
                .collect::<Vec<_>>()
                .join(" "),
        }
    }

    /// Prints it per `what`, of which it did `count` (in us per candidate, else in s).
    fn report(&self, pool: &str, count: f64, what: &str) {
        let cpu = self.user + self.system;
        let candidates = what == "candidate";
        let (scale, unit) = if candidates { (1e6, "us") } else { (1.0, "s") };
        let per = |x: f64| x * scale / count;
        let each = |n: i64| n as f64 / count;
        let rates = if candidates {
            format!(
                "; {:.0} per CPU second, {:.0} per wall second",
                count / cpu,
                count / self.wall
            )
        } else {
            String::new()
        };
        eprintln!(
            "{pool}, per {what}: {:.2} {unit} wall, {:.2} {unit} CPU ({:.2} user + {:.2} system\
             {rates}); page faults {:.3} minor, {:.3} major; context switches {:.3} voluntary, \
             {:.3} involuntary; load average {}",
            per(self.wall),
            per(cpu),
            per(self.user),
            per(self.system),
            each(self.minor_faults),
            each(self.major_faults),
            each(self.voluntary),
            each(self.involuntary),
            self.load,
        );
    }
}

/// The process's resource usage so far.
fn rusage() -> libc::rusage {
    // SAFETY: all zeros is a valid rusage (plain integers), which getrusage overwrites.
    let mut r: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: getrusage writes the struct it is given.
    let ok = unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut r) } == 0;
    assert!(ok, "the process's resource usage");
    r
}

criterion_group!(benches, bench);
criterion_main!(benches);
