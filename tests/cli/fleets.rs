//! Fleets of thousands of UAVs (`--uavs` up to 10,000), or of hundreds of speeds over
//! thousands of parts: the setup before any allocation (the fleet, the reach and battery
//! checks, the problem, the allocation's tables) is near-linear in the fleet and the parts, so
//! a refusal or a time limit comes promptly, in little memory. Not speed tests: each bound is
//! many times what the command takes on a quiet machine (a margin for a loaded one), and each
//! case took far longer before.

use super::run::{aerie_with, fails};
use std::time::Instant;

const ONE_THREAD: [(&str, &str); 1] = [("RAYON_NUM_THREADS", "1")];

#[test]
fn the_exact_mode_refuses_ten_thousand_uavs_at_once() {
    // Each location was looked up in a list (15 s in the reach check alone) and the pair-speed
    // table held every pair of UAVs: the refusal came after about 25 s.
    let clock = Instant::now();
    let o = aerie_with(
        &[
            &"allocate",
            &"--uavs",
            &"10000",
            &"--exact",
            &"--no-progress",
        ],
        &ONE_THREAD,
    );
    let seconds = clock.elapsed().as_secs_f64();
    fails(&o, 1, &["aerie::allocation::too_many_ways_for_exact"]);
    assert!(seconds < 10.0, "refused after {seconds:.1} s");
}

#[test]
fn ten_thousand_uavs_allocate_within_a_short_time_limit() {
    // The makespan objective's first mission cloned the timeline for each of a two-UAV part's
    // 50 million pairs, and the bound kept them all (5 GB): over 60 s for a 0.5 s limit. Now
    // the first mission gives up at the limit and the bound says there is none. (The limit,
    // 2 s, counts the command's setup too: a fleet of 10,000 UAVs and its planner's problem.)
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("allocation.json");
    let clock = Instant::now();
    let o = aerie_with(
        &[
            &"allocate",
            &"--uavs",
            &"10000",
            &"--time-limit",
            &"2",
            &"--no-progress",
            &"-o",
            &out,
        ],
        &ONE_THREAD,
    );
    let seconds = clock.elapsed().as_secs_f64();
    let said = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{said}");
    assert!(said.contains("10000 UAVs"), "{said}");
    assert!(
        said.contains("no bound (more than 2097152 ways to carry the parts)"),
        "{said}"
    );
    assert!(seconds < 20.0, "allocated in {seconds:.1} s");
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(json["score"]["hard"], 0, "{json}");
    assert_eq!(json["routes"].as_array().unwrap().len(), 10000);
}

/// A scene of `parts` boxes side by side, each carried 40 m from its stock, and `uavs` UAVs
/// of as many distinct speeds, each at its own home: its positions, as the test computes the
/// routes' times from them.
struct SpreadScene {
    toml: String,
    stock: Vec<[f64; 3]>,
    assembly: Vec<[f64; 3]>,
    home: Vec<[f64; 3]>,
    speed: Vec<f64>,
}

fn spread_scene(parts: usize, uavs: usize) -> SpreadScene {
    let mut toml = String::from(
        "name = \"spread\"\n[durations]\ntake_off = 5.0\npick = 8.0\nassembly = 10.0\n\
         landing = 5.0\ncooperative_pick = 12.0\ncooperative_assembly = 15.0\n\
         battery_swap = 30.0\n",
    );
    let mut s = SpreadScene {
        toml: String::new(),
        stock: Vec::new(),
        assembly: Vec::new(),
        home: Vec::new(),
        speed: Vec::new(),
    };
    let columns = 40;
    let mut location = |id: usize, kind: &str, at: [f64; 3]| {
        toml += &format!(
            "[[location]]\nid = {id}\nkind = \"{kind}\"\nposition = [{}, {}, {}]\n",
            at[0], at[1], at[2]
        );
        at
    };
    for k in 0..parts {
        let (x, y) = ((k % columns) as f64 * 0.5, (k / columns) as f64 * 0.5);
        s.stock
            .push(location(2 * k + 1, "stock", [x + 40.0, y, 0.0]));
        s.assembly
            .push(location(2 * k + 2, "assembly", [x, y, 0.5]));
    }
    for u in 0..uavs {
        let at = [
            -2.0 - (u % columns) as f64,
            -2.0 - (u / columns) as f64,
            0.0,
        ];
        s.home.push(location(2 * parts + 1 + u, "home", at));
    }
    for k in 0..parts {
        let (x, y) = ((k % columns) as f64 * 0.5, (k / columns) as f64 * 0.5);
        toml += &format!(
            "[[part]]\nname = \"p{k}\"\nshape = {{ box = [0.2, 0.2, 0.2] }}\n\
             position = [{x}, {y}, 0.1]\nmass = 0.5\nstock = {}\nassembly_location = {}\n",
            2 * k + 1,
            2 * k + 2
        );
    }
    for u in 0..uavs {
        let speed = 1.0 + u as f64 / 1024.0;
        s.speed.push(speed);
        toml += &format!(
            "[[uav]]\nname = \"u{u}\"\nhome = {}\npayload = 0.6\nspeed = {speed}\n\
             battery = 1000000.0\n",
            2 * parts + 1 + u
        );
    }
    s.toml = toml;
    s
}

#[test]
fn many_distinct_speeds_and_parts_allocate_in_little_memory() {
    // The flight times between parts were a table per distinct speed of the fleet: speeds x
    // parts^2, here 300 x 1,500^2 times (5.4 GB): the allocator aborted under the 4 GB limit.
    // Now a table that large is not built and its legs are computed when asked: the routes'
    // times must be the scene's rule (distance over speed), leg by leg.
    let (parts, uavs) = (1500, 300);
    let scene = spread_scene(parts, uavs);
    let dir = tempfile::tempdir().unwrap();
    let (path, out) = (dir.path().join("spread.toml"), dir.path().join("a.json"));
    std::fs::write(&path, &scene.toml).unwrap();
    let o = aerie_with(
        &[
            &"allocate",
            &path,
            &"--objective",
            &"travel-balance",
            &"--time-limit",
            &"0",
            &"--no-progress",
            &"-o",
            &out,
        ],
        &ONE_THREAD,
    );
    let said = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{said}");
    assert!(said.contains("1500 parts, 1500 tasks, 300 UAVs"), "{said}");
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(json["score"]["hard"], 0, "{json}");
    let number = |name: &str| name[1..].parse::<usize>().unwrap();
    let leg = |a: [f64; 3], b: [f64; 3], v: f64| {
        let d: f64 = (0..3).map(|i| (b[i] - a[i]) * (b[i] - a[i])).sum();
        d.sqrt() / v
    };
    let (mut visits, mut travel) = (0, 0.0);
    for route in json["routes"].as_array().unwrap() {
        let u = number(route["uav"].as_str().unwrap());
        let parts: Vec<usize> = route["visits"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| number(p.as_str().unwrap()))
            .collect();
        let v = scene.speed[u];
        let mut expected = 0.0;
        let mut at = scene.home[u];
        for &p in &parts {
            expected += leg(at, scene.stock[p], v) + leg(scene.stock[p], scene.assembly[p], v);
            at = scene.assembly[p];
        }
        if !parts.is_empty() {
            expected += leg(at, scene.home[u], v);
        }
        let time = route["travel"].as_f64().unwrap();
        assert!(
            (time - expected).abs() <= 1e-9 * expected,
            "{route}: {expected}"
        );
        visits += parts.len();
        travel += time;
    }
    assert_eq!(visits, parts);
    let total = json["score"]["travel"].as_f64().unwrap();
    assert!(
        (total - travel).abs() <= 1e-9 * total,
        "{total} vs {travel}"
    );
}
