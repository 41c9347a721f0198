//! Planning with time through the real CLI: the worked two-truck example under MTP gives the
//! expected overlapping schedule, `--mtp` and the emitted `aerie mtp` files give the same plans
//! and times, and the hand-written SHOP2-style domain prints its timed plan.

use assert_cmd::Command;

fn aerie(args: &[&str]) -> String {
    let out = Command::cargo_bin("aerie")
        .unwrap()
        .args(args)
        .assert()
        .success();
    String::from_utf8(out.get_output().stdout.clone()).unwrap()
}

const DELIVERY_TIMED: &str = "\
0.000: (load p1 t1 a) [2.000]
0.000: (load p2 t2 c) [2.000]
2.000: (drive t1 a b) [10.000]
2.000: (drive t2 c d) [5.000]
7.000: (unload p2 t2 d) [2.000]
7.000: (load p4 t2 d) [2.000]
9.000: (drive t2 d a) [6.000]
12.000: (unload p1 t1 b) [2.000]
12.000: (load p3 t1 b) [2.000]
14.000: (drive t1 b c) [7.000]
15.000: (unload p4 t2 a) [2.000]
21.000: (unload p3 t1 c) [2.000]
";

#[test]
fn delivery_under_mtp_overlaps() {
    let d = ["domains/delivery.jshop", "problems/delivery.jshop"];
    // the trucks work in parallel; loading p3 overlaps unloading p1 (both only read t1's place)
    assert_eq!(
        aerie(&["plan", "--mtp", d[0], d[1], "--format", "timed"]),
        DELIVERY_TIMED
    );
    // the cost stays the sum of the durations; the steps carry their times
    let timed = aerie(&["plan", "--mtp", d[0], d[1], "--format", "jshop2"]);
    assert!(
        timed.starts_with("Plan cost: 44.0\n\n(!load p1 t1 a 0.0 2.0)\n"),
        "{timed}"
    );
    let clean = aerie(&["plan", d[0], d[1], "--format", "jshop2"]);
    assert!(
        clean.starts_with("Plan cost: 44.0\n\n(!load p1 t1 a)\n"),
        "{clean}"
    );
    // without --mtp the plan has no timed step: `--format timed` of it is an error
    // (tests/cli/requests.rs)
}

#[test]
fn mtp_in_memory_equals_the_emitted_files() {
    let dir = tempfile::tempdir().unwrap();
    let (od, op) = (dir.path().join("d.jshop"), dir.path().join("p.jshop"));
    let (od, op) = (od.to_str().unwrap(), op.to_str().unwrap());
    let d = ["domains/delivery.jshop", "problems/delivery.jshop"];
    aerie(&[
        "mtp",
        d[0],
        "-o",
        od,
        "--problem",
        d[1],
        "--problem-output",
        op,
    ]);
    for format in ["jshop2", "timed"] {
        let memory = aerie(&[
            "plan", "--mtp", d[0], d[1], "--plans", "all", "--format", format,
        ]);
        let files = aerie(&["plan", od, op, "--plans", "all", "--format", format]);
        assert_eq!(memory, files, "{format}");
    }
    // the emitted domain keeps to JSHOP2's grammar and built-ins: no max, no eval
    let text = std::fs::read_to_string(od).unwrap();
    assert!(!text.contains("(max") && !text.contains("(eval"));
    assert!(text.contains("(or ((call >= ?mtp-w0 ?mtp-wr0) (assign ?mtp-t1 ?mtp-w0))"));
    assert!(text.contains("(or (mtp-time-at ?t ?mtp-ww0 ?mtp-wr0) ((not (mtp-time-at ?t ?mtp-ww0 ?mtp-wr0)) (assign ?mtp-ww0 0) (assign ?mtp-wr0 0)))"));
}

#[test]
fn schedule_json_and_gantt() {
    let d = ["domains/delivery.jshop", "problems/delivery.jshop"];
    let json = aerie(&[
        "plan", "--mtp", d[0], d[1], "--format", "json", "--rows", "truck", "--label", "package",
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let plan = &v["plans"][0];
    assert_eq!(plan["makespan"], 23.0);
    assert_eq!(plan["rows"], serde_json::json!(["t1", "t2"]));
    let s = &plan["steps"][6];
    assert_eq!(s["operator"], "!load");
    assert_eq!(
        (s["start"].as_f64(), s["end"].as_f64()),
        (Some(12.0), Some(14.0))
    );
    assert_eq!(s["rows"], serde_json::json!(["t1"]));
    assert_eq!(s["label"], "p3");
    let dir = tempfile::tempdir().unwrap();
    let (pj, svg) = (dir.path().join("plan.json"), dir.path().join("chart.svg"));
    std::fs::write(&pj, json).unwrap();
    aerie(&["gantt", pj.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    let chart = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(chart.matches("<title>").count(), 12);
    assert!(chart.contains(">makespan 23<") && chart.contains(">p3<"));
}

#[test]
fn hand_written_shop2_style_domain_prints_its_schedule() {
    let timed = aerie(&[
        "plan",
        "domains/airlift.jshop",
        "problems/airlift.jshop",
        "--format",
        "timed",
    ]);
    assert_eq!(
        timed,
        "\
0.000: (board ana plane1 seville) [10.000]
0.000: (board eva plane2 madrid) [10.000]
10.000: (fly plane1 seville lisbon) [60.000]
10.000: (fly plane2 madrid seville) [100.000]
70.000: (debark ana plane1 lisbon) [10.000]
80.000: (fly plane1 lisbon seville) [60.000]
110.000: (debark eva plane2 seville) [10.000]
140.000: (board ben plane1 seville) [10.000]
150.000: (fly plane1 seville lisbon) [60.000]
210.000: (debark ben plane1 lisbon) [10.000]
"
    );
    let jshop2 = aerie(&[
        "plan",
        "domains/airlift.jshop",
        "problems/airlift.jshop",
        "--format",
        "jshop2",
    ]);
    assert!(
        jshop2.starts_with("Plan cost: 220.0\n"),
        "the cost is the makespan: {jshop2}"
    );
}

#[test]
fn mtp_command_reports_errors_and_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.jshop");
    std::fs::write(&bad, "(defdomain d (\n  (:operator (!a ?d) () ?d nil)))\n").unwrap();
    let out = dir.path().join("out.jshop");
    Command::cargo_bin("aerie")
        .unwrap()
        .args(["mtp", bad.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .assert()
        .code(1)
        .stderr(predicates::str::contains("variable delete list `?d`"))
        .stderr(predicates::str::contains("bad.jshop:2:"));
    assert!(!out.exists());
    let warn = dir.path().join("warn.jshop");
    std::fs::write(
        &warn,
        "(defdomain d ((:operator (!a ?x) ((not (at ?x b))) () ((at ?x b))))))\n",
    )
    .unwrap();
    Command::cargo_bin("aerie")
        .unwrap()
        .args(["mtp", warn.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .assert()
        .success()
        .stderr(predicates::str::contains(
            "the read of `at` under or/not/imply/forall is not stamped",
        ));
    assert!(out.exists());
}

/// The operator and arguments of every step, with `strip`: without the two time arguments of
/// timed steps.
fn untimed_steps(json: &str, strip: bool) -> Vec<(String, Vec<serde_json::Value>)> {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    let steps = v["plans"][0]["steps"].as_array().unwrap();
    steps
        .iter()
        .map(|s| {
            let mut args = s["args"].as_array().unwrap().clone();
            if strip && s.get("start").is_some() {
                args.truncate(args.len() - 2);
            }
            (s["operator"].as_str().unwrap().to_string(), args)
        })
        .collect()
}

#[test]
fn mtp_keeps_the_plans_of_the_conformance_domains() {
    let Some(root) = crate::support::shared::require("../shared/conformance/jshop2") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    for case in [
        "basic",
        "blocks",
        "forall",
        "logistics",
        "madrts",
        "oldblocks",
        "propagation",
        "rover",
    ] {
        let d = root.join(format!("{case}/{case}"));
        let p = root.join(format!("{case}/problem"));
        let (d, p) = (d.to_str().unwrap(), p.to_str().unwrap());
        let clean = aerie(&["plan", d, p, "--format", "json"]);
        let timed = aerie(&["plan", "--mtp", d, p, "--format", "json"]);
        // (madrts' steps already end in two numbers: the clean plan is not stripped)
        assert_eq!(
            untimed_steps(&clean, false),
            untimed_steps(&timed, true),
            "{case}"
        );
        // and the timed plan replays on the preprocessed domain, times included
        let plan = dir.path().join(format!("{case}.txt"));
        std::fs::write(&plan, aerie(&["plan", "--mtp", d, p, "--format", "jshop2"])).unwrap();
        let out = aerie(&["validate", "--mtp", d, p, plan.to_str().unwrap()]);
        assert!(out.starts_with("plan 1: valid"), "{case}: {out}");
    }
}
