//! `aerie::mission::run`: the mission checks on the paper's allocation, on ours, on every scene
//! with 2, 4, 6 and 8 UAVs; determinism; missions the fleet cannot fly.

use super::{checked, paper_allocation, run};
use aerie::allocation::AllocationError;
use aerie::mission::{self, MissionError, MissionOptions, Stage};
use aerie::scene;

#[test]
fn arcas11_with_the_papers_allocation_passes_the_mission_checks() {
    let m = run(&scene::arcas11_mission(), Some(paper_allocation()), None);
    let summary = checked(&m);
    assert_eq!(summary.assembly.len(), 11);
    assert_eq!(m.allocation.objective.name, "given");
    // the cooperative parts are carried by Listing 4's pairs, in their own colours
    for (part, pair) in [
        ("Box001", ["uav1", "uav4"]),
        ("Box002", ["uav2", "uav3"]),
        ("Box003", ["uav1", "uav3"]),
    ] {
        let steps: Vec<_> = m
            .schedule
            .schedule
            .steps
            .iter()
            .filter(|s| s.group.as_deref() == Some(part))
            .collect();
        assert!(steps.iter().any(|s| s.operator == "!assemble2"), "{part}");
        for s in steps.iter().filter(|s| s.rows.len() == 2) {
            assert_eq!(s.rows, pair, "{part}: {}", s.action());
        }
    }
    let times: Vec<Stage> = m.times.iter().map(|(s, _)| *s).collect();
    assert_eq!(times, Stage::ALL);
}

#[test]
fn our_allocation_on_every_scene_with_2_4_6_and_8_uavs() {
    let dir = std::path::Path::new("problems");
    let mut scenes: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path().join("scene.toml"))
        .filter(|p| p.exists())
        .collect();
    scenes.sort();
    assert_eq!(scenes.len(), 4);
    for path in &scenes {
        let scene = scene::load_mission(path).unwrap();
        for n in [2, 4, 6, 8] {
            let m = run(&scene, None, Some(n));
            assert_eq!(m.scene.uavs.len(), n);
            let summary = checked(&m);
            assert_eq!(
                summary.assembly.len(),
                scene.parts.len(),
                "{}",
                path.display()
            );
            // the per-UAV totals add up
            let busy: f64 = m.schedule.uavs.iter().map(|u| u.busy).sum();
            let checked_busy: f64 = summary.busy.values().sum();
            assert!((busy - checked_busy).abs() < 1e-6, "{busy} {checked_busy}");
            let makespan = m.schedule.schedule.makespan + 1e-9;
            for u in &m.schedule.uavs {
                assert!(
                    u.flight <= makespan && u.busy <= makespan && u.idle >= -1e-9,
                    "{u:?}"
                );
                assert!(u.battery_used <= u.busy + 1e-9, "{u:?}");
            }
        }
    }
}

#[test]
fn a_seed_gives_the_same_files() {
    let scene = scene::arcas11_mission();
    let a = run(&scene, None, Some(3));
    let b = run(&scene, None, Some(3));
    assert_eq!(a.files(), b.files());
}

#[test]
fn missions_the_fleet_cannot_fly_fail_with_the_reason() {
    let mut weak = scene::arcas11_mission();
    weak.uavs.iter_mut().for_each(|u| u.payload = 0.3);
    let e = mission::run(&weak, &MissionOptions::default(), &mut |_| {}).unwrap_err();
    assert!(
        matches!(
            e,
            MissionError::Allocation(AllocationError::TooHeavy { .. })
        ),
        "{e}"
    );
    let mut flat = scene::arcas11_mission();
    flat.uavs.iter_mut().for_each(|u| u.battery = 40.0);
    let e = mission::run(&flat, &MissionOptions::default(), &mut |_| {}).unwrap_err();
    let MissionError::BatteryTooSmall { needed, .. } = &e else {
        panic!("{e}")
    };
    assert!(
        *needed > 40.0 && e.to_string().contains("is too small for the trip of"),
        "{e}"
    );
    assert_eq!(code(&e), "aerie::mission::battery_too_small");
    let e = mission::run(
        &scene::arcas11_mission(),
        &MissionOptions {
            uavs: Some(0),
            ..MissionOptions::default()
        },
        &mut |_| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("at least one UAV"), "{e}");
    assert_eq!(code(&e), "aerie::scene::empty_fleet");
}

#[test]
fn planner_limits_stop_the_mission_with_the_reason() {
    let options = MissionOptions {
        limits: mission::Limits {
            nodes: 20,
            ..mission::Limits::default()
        },
        ..MissionOptions::default()
    };
    let e = mission::run(&scene::arcas11_mission(), &options, &mut |_| {}).unwrap_err();
    assert!(
        matches!(e, MissionError::PlanLimit { limit: "node", .. }),
        "{e}"
    );
    assert_eq!(code(&e), "aerie::mission::plan_limit");
}

#[test]
fn a_domain_that_does_not_read_fails_with_its_own_diagnostics() {
    // a `)` lost at column ~70,000 of a one-line domain: drawn by the JSHOP2 renderer as a
    // window around the span, and summarised (never drawn, never a panic) through miette
    let padding = " ".repeat(70_000);
    let text = format!("(defdomain broken ({padding}(:operator (!go ?x) () () ())");
    let options = MissionOptions {
        domain: Some(aerie::syntax::Source::new("broken.jshop", text)),
        ..MissionOptions::default()
    };
    let e = mission::run(&scene::arcas11_mission(), &options, &mut |_| {}).unwrap_err();
    let MissionError::Jshop2(d) = &e else {
        panic!("not the domain's diagnostics: {e}");
    };
    assert_eq!(d.source.name, "broken.jshop");
    let drawn = d.render();
    assert!(drawn.contains("broken.jshop:1:"), "{drawn}");
    assert!(drawn.lines().all(|l| l.chars().count() < 300), "{drawn}");
    let summary = format!("{:?}", miette::Report::new(e));
    assert!(summary.contains("broken.jshop"), "{summary}");
}

/// The stable code of a mission error.
fn code(e: &MissionError) -> String {
    miette::Diagnostic::code(e)
        .map(|c| c.to_string())
        .unwrap_or_default()
}

#[test]
fn a_domain_that_finds_no_mission_says_so_with_the_dead_end() {
    // reads, transforms and accepts the generated problem, but its one method never applies
    let text = "(defdomain uav_assembly (\n  (:operator (!wait ?u) ((quadrotor ?u)) () () 1)\n  \
                (:method (mission ?goal) ((never ?goal)) ((!wait uav1)))))";
    let options = MissionOptions {
        domain: Some(aerie::syntax::Source::new("never.jshop", text)),
        ..MissionOptions::default()
    };
    let e = mission::run(&scene::arcas11_mission(), &options, &mut |_| {}).unwrap_err();
    assert_eq!(code(&e), "aerie::mission::no_plan");
    assert!(
        matches!(&e, MissionError::NoPlan { dead_end: Some(d), .. } if d.contains("mission assemble")),
        "{e}"
    );
    assert!(
        e.to_string()
            .starts_with("no plan: the domain finds no mission"),
        "{e}"
    );
}

#[test]
fn the_assembly_counts_against_the_scenes_time_limit() {
    // The scene's one `[planner] time_limit` bounds reading it, planning its assembly and
    // splitting its meshes for the report (`Mission::report`); the mission did not count the
    // assembly, so the report had the whole limit again.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/tower30/scene.toml");
    let scene = scene::load_mission(&path).unwrap();
    let read = scene.time_spent;
    let m = mission::run(&scene, &MissionOptions::default(), &mut |_| {}).unwrap();
    let assembly = m
        .times
        .iter()
        .find(|(stage, _)| *stage == Stage::Assembly)
        .map(|t| t.1)
        .unwrap();
    assert!(assembly > std::time::Duration::ZERO);
    assert_eq!(m.scene.time_spent, read + assembly);
}
