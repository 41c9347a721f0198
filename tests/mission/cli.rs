//! `aerie mission` through the real binary: the six files, `aerie validate` on them, the Gantt
//! chart of Fig. 3 (its structure pinned), the same files for a seed, infeasible scenes.

use crate::support::svg::attr;
use assert_cmd::Command;
use std::path::Path;

const FILES: [&str; 6] = [
    "assembly_plan.xml",
    "allocation.json",
    "problem.jshop",
    "plan.txt",
    "schedule.json",
    "gantt.svg",
];

fn aerie(args: &[&str]) -> assert_cmd::assert::Assert {
    Command::cargo_bin("aerie").unwrap().args(args).assert()
}

fn mission(out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["mission", "--out", out.to_str().unwrap()];
    args.extend(extra);
    let done = aerie(&args).success();
    String::from_utf8_lossy(&done.get_output().stdout).to_string()
}

#[test]
fn mission_writes_six_files_that_validate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let summary = mission(&out, &[]);
    for f in FILES {
        assert!(out.join(f).is_file(), "{f}");
    }
    for key in [
        "makespan",
        "total flight time",
        "uav1",
        "battery used",
        "stages: assembly",
    ] {
        assert!(summary.contains(key), "{key} in\n{summary}");
    }
    let path = |f: &str| out.join(f).to_str().unwrap().to_string();
    // as the issue writes it: no --mtp, the timed plan of the clean domain is recognised
    let validate = |plan: &str| {
        let (d, p) = ("domains/uav_assembly.jshop", path("problem.jshop"));
        Command::cargo_bin("aerie")
            .unwrap()
            .args(["validate", d, &p, plan])
            .assert()
    };
    let ok = validate(&path("plan.txt")).success();
    let note = String::from_utf8_lossy(&ok.get_output().stderr).to_string();
    assert!(note.contains("checked as with --mtp"), "{note}");
    // Box008 (on Box001) placed before Box001's placing ends: rejected
    let plan = std::fs::read_to_string(out.join("plan.txt")).unwrap();
    let time = |line: &str| -> (f64, f64) {
        let f: Vec<f64> = line
            .trim_end_matches(')')
            .rsplit(' ')
            .take(2)
            .map(|x| x.parse().unwrap())
            .collect();
        (f[1], f[0])
    };
    let base = plan.lines().find(|l| l.contains(" box001 2.0 ")).unwrap();
    let (start, duration) = time(base);
    let moved = plan
        .lines()
        .find(|l| l.starts_with("(!assemble uav") && l.contains(" box008 "));
    let moved = moved.unwrap();
    let (s8, d8) = (time(moved).0, time(moved).1);
    let early = format!(
        "{} {} {})",
        &moved[..moved.len() - 1].rsplitn(3, ' ').nth(2).unwrap(),
        start + duration - 1.0,
        d8
    );
    assert!(s8 >= start + duration, "{moved} after {base}");
    let bad = dir.path().join("bad.txt");
    std::fs::write(&bad, plan.replace(moved, &early)).unwrap();
    let out = validate(bad.to_str().unwrap()).code(3);
    let o = out.get_output();
    let said = String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
    assert!(said.contains("INVALID") && said.contains(&early), "{said}");
}

#[test]
fn a_seed_gives_byte_identical_files() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    mission(&a, &["--seed", "7", "--quiet"]);
    mission(&b, &["--seed", "7", "--quiet"]);
    for f in FILES {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
}

/// The Gantt chart's structure: per row, each step's operator, colour class and label.
fn structure(svg: &str) -> String {
    let legend: Vec<(String, String)> = svg
        .split("<g class=\"legend\">")
        .nth(1)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let fill = attr(l, "fill")?.to_string();
            let name = l
                .split("font-size=\"11\">")
                .nth(1)?
                .split('<')
                .next()?
                .to_string();
            Some((fill, name))
        })
        .collect();
    let rows: Vec<(f64, String)> = svg
        .split("<g class=\"rows\">")
        .nth(1)
        .unwrap()
        .split("</g>")
        .next()
        .unwrap()
        .lines()
        .filter_map(|l| {
            let y = attr(l, "y")?.parse().ok()?;
            let name = l
                .split("font-size=\"11\">")
                .nth(1)?
                .split('<')
                .next()?
                .to_string();
            Some((y, name))
        })
        .collect();
    let steps = svg.split("<g class=\"steps\"").nth(1).unwrap();
    let mut out = String::new();
    for line in steps.split("</g>").next().unwrap().lines().skip(1) {
        for rect in line.split("<rect ").skip(1) {
            let y: f64 = attr(rect, "y").unwrap().parse().unwrap();
            let row = &rows.iter().rev().find(|(ry, _)| *ry <= y).unwrap().1;
            let fill = attr(rect, "fill").unwrap();
            let class = legend
                .iter()
                .find(|(f, _)| f == fill)
                .map_or("?", |(_, n)| n.as_str());
            let title = rect.split("<title>(").nth(1).unwrap();
            let op = title.split([' ', ')']).next().unwrap();
            let label = rect
                .split("fill=\"#111\">")
                .nth(1)
                .map(|t| t.split('<').next().unwrap());
            let instant = if rect.contains("stroke=\"#111\"") {
                " (instant)"
            } else {
                ""
            };
            out.push_str(&format!(
                "{row} {op} [{class}]{instant} {}\n",
                label.unwrap_or("")
            ));
        }
    }
    out
}

#[test]
fn the_gantt_chart_is_fig_3() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    mission(&out, &["--quiet"]);
    let svg = std::fs::read_to_string(out.join("gantt.svg")).unwrap();
    let s = structure(&svg);
    insta::assert_snapshot!("arcas11_gantt", s);
    // one row per UAV; part names over assembly steps only; three cooperative colours
    for r in ["uav1", "uav2", "uav3", "uav4"] {
        assert!(svg.contains(&format!(">{r}</text>")), "{r}");
    }
    for l in s.lines() {
        let labelled = !l.ends_with("] ") && !l.ends_with("(instant) ");
        assert_eq!(labelled, l.contains(" assemble"), "{l}");
    }
    let mut groups: Vec<&str> = s
        .lines()
        .filter_map(|l| l.split('[').nth(1)?.split(' ').next())
        .filter(|c| c.starts_with("Box"))
        .collect();
    groups.sort();
    groups.dedup();
    assert_eq!(groups, ["Box001", "Box002", "Box003"]);
    assert!(s.contains("synchro_wait_v [Box001") && s.contains("(instant)"));
}

#[test]
fn a_scene_the_fleet_cannot_build_fails_with_exit_3() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("weak.toml");
    let text = aerie::scene::ARCAS11.replace("payload = 0.6", "payload = 0.3");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("out");
    let run = |s: &Path| {
        Command::cargo_bin("aerie")
            .unwrap()
            .args([
                "mission",
                s.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .assert()
    };
    let done = run(&scene).code(3);
    let stderr = String::from_utf8_lossy(&done.get_output().stderr).to_string();
    assert!(
        stderr.contains("more than the two strongest UAVs can carry"),
        "{stderr}"
    );
    std::fs::write(
        &scene,
        aerie::scene::ARCAS11.replace("battery = 1200.0", "battery = 40.0"),
    )
    .unwrap();
    let done = run(&scene).code(3);
    let stderr = String::from_utf8_lossy(&done.get_output().stderr).to_string();
    assert!(stderr.contains("too small for the trip"), "{stderr}");
    assert!(!out.exists(), "nothing written for a failed mission");
    // a scene that is not a mission: an error at its key
    std::fs::write(
        &scene,
        aerie::scene::ARCAS11.replace("assembly_location = 4\n", "assembly_location = 2\n"),
    )
    .unwrap();
    let done = run(&scene).code(1);
    let stderr = String::from_utf8_lossy(&done.get_output().stderr).to_string();
    assert!(
        stderr.contains("aerie::scene::shared_assembly_location"),
        "{stderr}"
    );
    let at = aerie::scene::ARCAS11
        .find("assembly_location = 4\n")
        .unwrap();
    let line = aerie::scene::ARCAS11[..at].matches('\n').count() + 1;
    assert!(stderr.contains(&format!("weak.toml:{line}:21")), "{stderr}");
}

#[test]
fn the_default_makespan_objective_reports_the_paper_objectives_makespan_the_bound_and_the_gap() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let summary = mission(&out, &["--allocation-steps", "300"]);
    for key in [
        "lower bound 175.5 s",
        "gap",
        "objective makespan: makespan",
        "searched on the timing model, confirmed by the planner",
        "travel + balance's allocation 277.9 s",
        "Listing 4's allocation 191.5 s",
    ] {
        assert!(summary.contains(key), "{key} in\n{summary}");
    }
    let json = std::fs::read_to_string(out.join("allocation.json")).unwrap();
    assert!(json.contains("\"name\": \"makespan\""), "{json}");
    // the paper's objective by flag: its makespan, the bound and Listing 4's
    let summary = mission(&out, &["--objective", "travel-balance"]);
    for key in [
        "makespan 277.9 s",
        "gap 58.4%",
        "objective travel+balance: makespan 277.9 s; Listing 4's allocation 191.5 s",
    ] {
        assert!(summary.contains(key), "{key} in\n{summary}");
    }
    let args = [
        "mission",
        "--objective",
        "travel-balance",
        "--domain-order",
        "--out",
    ];
    let done = aerie(&[&args[..], &[out.to_str().unwrap()]].concat()).code(2);
    let err = String::from_utf8_lossy(&done.get_output().stderr).to_string();
    assert!(err.contains("aerie::usage::domain_order"), "{err}");
}

/// The default optimiser (the makespan objective, no `--exact`) flies arcas11's proven optimum
/// with its 4 UAVs for several seeds, within its default step budget, and `aerie validate`
/// accepts the plan.
#[test]
fn the_makespan_objective_reaches_the_proven_optimum_and_its_plan_validates() {
    let dir = tempfile::tempdir().unwrap();
    for seed in ["0", "1", "2"] {
        let out = dir.path().join(seed);
        let summary = mission(&out, &["--seed", seed]);
        assert!(
            summary.contains("makespan 181.4 s"),
            "seed {seed}:\n{summary}"
        );
        let json = std::fs::read_to_string(out.join("allocation.json")).unwrap();
        let json: serde_json::Value = serde_json::from_str(&json).unwrap();
        let makespan = json["score"]["cost"].as_f64().unwrap();
        assert!((makespan - 181.353).abs() < 1e-3, "seed {seed}: {makespan}");
        let search = &json["search"];
        assert_eq!(search["runs"], 4, "seed {seed}");
        assert!(search["steps"].as_u64().unwrap() <= 400_000, "seed {seed}");
        assert_ne!(search["stopped_by"], "time_limit", "seed {seed}");
        let files = ["problem.jshop", "plan.txt"].map(|f| out.join(f).display().to_string());
        let domain = format!("{}/domains/uav_assembly.jshop", env!("CARGO_MANIFEST_DIR"));
        aerie(&["validate", &domain, &files[0], &files[1]]).success();
    }
}

#[test]
fn the_exact_mode_flies_the_proven_optimum_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let summary = mission(&out, &["--exact", "--uavs", "2"]);
    for key in [
        "makespan 301.3 s",
        "lower bound 301.3 s (proven optimal; before the search 292.6 s",
        "gap 0.0%",
        "exact search: complete",
        "objective makespan (exact): makespan 301.3 s; travel + balance's allocation",
    ] {
        assert!(summary.contains(key), "{key} in\n{summary}");
    }
    let json = std::fs::read_to_string(out.join("allocation.json")).unwrap();
    assert!(json.contains("\"proven\": true"), "{json}");
    let files = ["problem.jshop", "plan.txt"].map(|f| out.join(f).display().to_string());
    let domain = format!("{}/domains/uav_assembly.jshop", env!("CARGO_MANIFEST_DIR"));
    aerie(&["validate", &domain, &files[0], &files[1]]).success();
    // No time for the proof: the summary says which phase the limit stopped.
    let summary = mission(
        &dir.path().join("none"),
        &["--exact", "--allocation-time-limit", "0"],
    );
    assert!(
        summary.contains("exact search: stopped by the time limit, in the travel + balance start"),
        "{summary}"
    );
}

#[test]
fn a_mission_whose_assembly_uses_the_time_limit_stops_with_the_limit_code() {
    // One `[planner] time_limit` for the scene: reading it, planning its assembly (30 parts,
    // about 0.4 s) and drawing its meshes; 10 ms here.
    let dir = tempfile::tempdir().unwrap();
    let scene = format!(
        "{}/tests/fixtures/scenes/tower30_10ms.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = dir.path().join("out");
    let done = aerie(&["mission", &scene, "--out", out.to_str().unwrap()]).code(4);
    let err = String::from_utf8_lossy(&done.get_output().stderr).to_string();
    assert!(err.contains("aerie::assembly::limit"), "{err}");
    assert!(err.contains("time_limit = 0.01 s"), "{err}");
    assert!(!out.exists(), "no files written");
}
