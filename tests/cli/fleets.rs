//! Fleets of thousands of UAVs (`--uavs` up to 10,000): the setup before any allocation (the
//! fleet, the reach and battery checks, the problem, the allocation's tables) is near-linear in
//! the fleet, so a refusal or a time limit comes promptly. Not speed tests: each bound is many
//! times what the command takes on a quiet machine (a margin for a loaded one), and each case
//! took far longer before.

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
    // the first mission gives up at the limit and the bound says there is none.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("allocation.json");
    let clock = Instant::now();
    let o = aerie_with(
        &[
            &"allocate",
            &"--uavs",
            &"10000",
            &"--time-limit",
            &"0.5",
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
