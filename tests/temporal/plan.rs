//! Planning with time through the real CLI: the worked two-truck example under MTP gives the
//! expected overlapping schedule, `--mtp` and the emitted `aerie mtp` files give the same plans
//! and times, the hand-written SHOP2-style domain prints its timed plan, and small domains give
//! the schedules computed by hand (a synchronised carry, overlapping readers, a shared timeline,
//! `--optimal cost` against `--optimal makespan`).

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

/// Plans `domain` and `problem` (JSHOP2 text) with `--mtp` and returns the timed plan.
fn timed(domain: &str, problem: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let (d, p) = (dir.path().join("d.jshop"), dir.path().join("p.jshop"));
    std::fs::write(&d, domain).unwrap();
    std::fs::write(&p, problem).unwrap();
    let (d, p) = (d.to_str().unwrap(), p.to_str().unwrap());
    aerie(&["plan", "--mtp", d, p, "--format", "timed"])
}

/// Two UAVs carry one beam together: the carry writes both UAVs' places, so it starts when the
/// later one has arrived (u1 at 3, u2 at 5), and both fly home at its end (5 + 4 = 9).
#[test]
fn a_synchronised_carry_waits_for_the_later_uav() {
    let domain = "(defdomain carry (
      (:operator (!fly ?u ?from ?to) ((at ?u ?from) (dist ?from ?to ?d))
        ((at ?u ?from)) ((at ?u ?to)) ?d)
      (:operator (!carry ?u1 ?u2 ?box ?from ?to) ((at ?u1 ?from) (at ?u2 ?from) (at ?box ?from))
        ((at ?u1 ?from) (at ?u2 ?from) (at ?box ?from)) ((at ?u1 ?to) (at ?u2 ?to) (at ?box ?to)) 4)
      (:method (deliver ?box ?u1 ?u2 ?from ?to ?h1 ?h2) ()
        ((!fly ?u1 ?h1 ?from) (!fly ?u2 ?h2 ?from) (!carry ?u1 ?u2 ?box ?from ?to)
         (!fly ?u1 ?to ?h1) (!fly ?u2 ?to ?h2)))))";
    let problem = "(defproblem lift carry
      ((at u1 h1) (at u2 h2) (at beam s) (dist h1 s 3) (dist h2 s 5) (dist t h1 2) (dist t h2 6))
      ((deliver beam u1 u2 s t h1 h2)))";
    assert_eq!(
        timed(domain, problem),
        "0.000: (fly u1 h1 s) [3.000]\n\
         0.000: (fly u2 h2 s) [5.000]\n\
         5.000: (carry u1 u2 beam s t) [4.000]\n\
         9.000: (fly u1 t h1) [2.000]\n\
         9.000: (fly u2 t h2) [6.000]\n"
    );
}

/// Two inspections only read `(open g)`: both start when the gate is open (2) and overlap; the
/// close writes `(open g)`, so it waits for the later reader's end (2 + 5 = 7).
#[test]
fn readers_overlap_and_a_writer_waits_for_the_last_reader() {
    let domain = "(defdomain gate (
      (:operator (!open ?g) ((closed ?g)) ((closed ?g)) ((open ?g)) 2)
      (:operator (!inspect ?u ?g ?d) ((open ?g) (slow ?u ?d)) () ((inspected ?u ?g)) ?d)
      (:operator (!close ?g) ((open ?g)) ((open ?g)) ((closed ?g)) 1)
      (:method (survey ?g) () ((!open ?g) (!inspect u1 ?g 3) (!inspect u2 ?g 5) (!close ?g)))))";
    let problem = "(defproblem p gate ((closed g) (slow u1 3) (slow u2 5)) ((survey g)))";
    assert_eq!(
        timed(domain, problem),
        "0.000: (open g) [2.000]\n\
         2.000: (inspect u1 g 3.0) [3.000]\n\
         2.000: (inspect u2 g 5.0) [5.000]\n\
         7.000: (close g) [1.000]\n"
    );
}

/// One landing pad as a shared timeline (`pad-used` keyed by no argument): u1 lands on arrival
/// (3 to 7); u2, there at 1, waits for the pad (7 to 11). Each takes off again when its own
/// landing, which read its place, has ended: u1 at 7, u2 at 11.
#[test]
fn a_shared_timeline_serialises_its_writers() {
    let domain = "(defdomain pad (
      (:- (mtp-timeline at) nil)
      (:- (mtp-timeline pad-used 0) nil)
      (:operator (!fly ?u ?a ?b) ((at ?u ?a) (dist ?a ?b ?d)) ((at ?u ?a)) ((at ?u ?b)) ?d)
      (:operator (!land ?u) ((at ?u base)) () ((landed ?u) (pad-used ?u)) 4)
      (:method (sortie ?u1 ?u2) ()
        ((!fly ?u1 a base) (!fly ?u2 b base) (!land ?u1) (!land ?u2)
         (!fly ?u2 base c) (!fly ?u1 base a)))))";
    let problem = "(defproblem p pad
      ((at u1 a) (at u2 b) (dist a base 3) (dist b base 1) (dist base c 2) (dist base a 3))
      ((sortie u1 u2)))";
    assert_eq!(
        timed(domain, problem),
        "0.000: (fly u1 a base) [3.000]\n\
         0.000: (fly u2 b base) [1.000]\n\
         3.000: (land u1) [4.000]\n\
         7.000: (land u2) [4.000]\n\
         7.000: (fly u1 base a) [3.000]\n\
         11.000: (fly u2 base c) [2.000]\n"
    );
}

/// `--optimal cost` and `--optimal makespan` choose different plans. Two jobs, each done by
/// worker a (2 time units) or b (3), workers exclusive; the plans in search order:
///
/// | workers | cost | schedule                           | makespan |
/// |---------|------|------------------------------------|----------|
/// | a, a    | 4    | a: j1 0-2, then j2 2-4             | 4        |
/// | a, b    | 5    | a: j1 0-2; b: j2 0-3               | 3        |
/// | b, a    | 5    | b: j1 0-3; a: j2 0-2               | 3        |
/// | b, b    | 6    | b: j1 0-3, then j2 3-6             | 6        |
///
/// The cheapest is (a, a); the shortest (a, b), the first of the two with makespan 3.
#[test]
fn optimal_cost_and_optimal_makespan_choose_different_plans() {
    let dir = tempfile::tempdir().unwrap();
    let (d, p) = (dir.path().join("d.jshop"), dir.path().join("p.jshop"));
    std::fs::write(
        &d,
        "(defdomain jobs (
          (:- (mtp-exclusive worker) nil)
          (:operator (!work ?w ?j ?d) ((worker ?w) (takes ?w ?d)) () ((done ?j)) ?d)
          (:method (both ?j1 ?j2) () ((do ?j1) (do ?j2)))
          (:method (do ?j) ((takes ?w ?d)) ((!work ?w ?j ?d)))))",
    )
    .unwrap();
    std::fs::write(
        &p,
        "(defproblem p jobs ((worker a) (worker b) (takes a 2) (takes b 3)) ((both j1 j2)))",
    )
    .unwrap();
    let (d, p) = (d.to_str().unwrap(), p.to_str().unwrap());
    let cheapest = "0.000: (work a j1 2.0) [2.000]\n2.000: (work a j2 2.0) [2.000]\n";
    let shortest = "0.000: (work a j1 2.0) [2.000]\n0.000: (work b j2 3.0) [3.000]\n";
    let timed = |optimal: &[&str]| {
        let mut args = vec!["plan", "--mtp", d, p, "--format", "timed"];
        args.extend(optimal);
        aerie(&args)
    };
    assert_eq!(timed(&["--optimal", "cost"]), cheapest);
    assert_eq!(timed(&["--optimal"]), cheapest, "--optimal alone is cost");
    assert_eq!(timed(&["--optimal", "makespan"]), shortest);
    // a bare --optimal before the files takes none of them as its value
    let before = aerie(&["plan", "--optimal", "--mtp", d, p, "--format", "timed"]);
    assert_eq!(before, cheapest);
    let json = aerie(&[
        "plan",
        d,
        p,
        "--mtp",
        "--optimal",
        "makespan",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(
        (
            v["plans"][0]["cost"].as_f64(),
            v["plans"][0]["makespan"].as_f64()
        ),
        (Some(5.0), Some(3.0))
    );
    // without --mtp the plan has no timed step: there is no makespan to minimise
    Command::cargo_bin("aerie")
        .unwrap()
        .args(["plan", d, p, "--optimal", "makespan"])
        .assert()
        .code(1)
        .stderr(predicates::str::contains("aerie::temporal::untimed"));
}
