//! `domains/uav_assembly.jshop` (Listings 1 and 2 of the ARCAS paper) on the hand-written arcas11
//! problem with the paper's allocation (Listing 4), planned in clean form with MTP: the mission
//! checks of `tests/support/uav_assembly.rs` on the schedule, `aerie check` and `aerie validate`, the
//! one-UAV-only and two-UAV-only variants, battery swaps and a battery too small, a priority
//! order, and tiny problems whose times were worked out by hand.

use crate::support::uav_assembly::{Facts, Summary, check, layered_problem};
use aerie::htn::task_text;
use aerie::htn::{Planner, Solution};
use aerie::syntax::{Source, parse_problem};
use aerie::temporal::Schedule;
use aerie::temporal::{Layout, read};
use assert_cmd::Command;

const DOMAIN: &str = "domains/uav_assembly.jshop";
const ARCAS11: &str = "tests/fixtures/uav_assembly/arcas11_paper.jshop";

fn fixture(name: &str) -> String {
    std::fs::read_to_string(format!("tests/fixtures/uav_assembly/{name}")).unwrap()
}

/// A problem planned in clean form with MTP: its facts, the solution and the schedule of its
/// first plan (None without a plan).
struct Planned {
    facts: Facts,
    solution: Solution,
    schedule: Option<Schedule>,
    jshop2: String,
    /// Without a plan: the tasks at the search's deepest dead end.
    dead_end: Vec<String>,
}

fn plan_mtp(problem: &str) -> Planned {
    let layout = Layout {
        rows: Some("quadrotor".into()),
        label: Some("object".into()),
    };
    let dsrc = Source::read(DOMAIN).unwrap();
    let psrc = Source::new("problem.jshop", problem);
    let (domain, mtp) = read::domain(&dsrc, true).unwrap_or_else(|e| panic!("{}", e.render()));
    let p =
        read::problem(&psrc, &domain, mtp.as_ref()).unwrap_or_else(|e| panic!("{}", e.render()));
    let mut planner = Planner::new(&domain);
    planner.why(true).max_nodes(1_000_000);
    let solution = planner.solve(&p).unwrap();
    let schedule = solution
        .plans
        .first()
        .map(|pl| read::schedule(pl, &p, 0, &layout));
    let jshop2 = solution
        .plans
        .iter()
        .map(|pl| pl.jshop2(p.names()))
        .collect();
    let dead_end = solution.dead_end.iter().flat_map(|d| &d.tasks);
    let dead_end = dead_end.map(|t| task_text(&t.task, p.names())).collect();
    Planned {
        facts: Facts::of(&parse_problem(&psrc).unwrap()),
        solution,
        schedule,
        jshop2,
        dead_end,
    }
}

/// Plans a problem and runs the mission checks on its schedule.
fn plan_and_check(problem: &str) -> (Planned, Summary) {
    let planned = plan_mtp(problem);
    let schedule = planned.schedule.as_ref().expect("a plan");
    let summary = check(&planned.facts, schedule).unwrap_or_else(|e| panic!("{}", e.join("\n")));
    (planned, summary)
}

/// `text` with its `assigned` facts replaced by `assigned` (part, UAVs).
fn with_assigned(text: &str, assigned: &[(&str, &[&str])]) -> String {
    let mut out = String::new();
    let mut done = false;
    for line in text.lines() {
        if line.trim_start().starts_with("(assigned ") {
            if !done {
                for (p, us) in assigned {
                    for u in *us {
                        out.push_str(&format!("   (assigned {p} {u})\n"));
                    }
                }
                done = true;
            }
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    assert!(done, "no assigned facts to replace");
    out
}

fn replaced(text: &str, pairs: &[(&str, &str)]) -> String {
    pairs.iter().fold(text.to_string(), |t, (a, b)| {
        assert!(t.contains(a), "{a} not in the problem");
        t.replace(a, b)
    })
}

fn aerie(args: &[&str]) -> assert_cmd::assert::Assert {
    Command::cargo_bin("aerie").unwrap().args(args).assert()
}

fn step<'a>(s: &'a Schedule, action: &str) -> &'a aerie::temporal::TimedStep {
    s.steps
        .iter()
        .find(|x| x.action() == action)
        .unwrap_or_else(|| panic!("no step {action}"))
}

#[test]
fn arcas11_with_the_papers_allocation_passes_the_mission_checks() {
    let (planned, summary) = plan_and_check(&fixture("arcas11_paper.jshop"));
    let s = planned.schedule.as_ref().unwrap();
    assert_eq!(planned.facts.parts.len(), 11);
    assert_eq!(summary.assembly.len(), 11);
    // the heavy parts: each two-UAV step of Box001..Box003 names exactly its pair
    for (part, pair) in [
        ("box001", ["uav1", "uav4"]),
        ("box002", ["uav2", "uav3"]),
        ("box003", ["uav1", "uav3"]),
    ] {
        for op in ["!synchro_wait_v", "!pick2", "!move2", "!assemble2"] {
            let steps: Vec<_> = s
                .steps
                .iter()
                .filter(|x| x.operator == op && x.args.contains(&part.to_string()))
                .collect();
            assert_eq!(steps.len(), 1, "{op} {part}");
            assert_eq!(steps[0].rows, pair, "{op} {part}");
            assert_eq!(steps[0].label.as_deref(), Some(part));
        }
    }
    // the bridge waits for the four pillars it rests on, the slabs for their two
    let bridge = summary.assembly["box003"].0;
    for pillar in ["box008", "box009", "box010", "box011"] {
        assert!(bridge >= summary.assembly[pillar].1);
    }
    // rows and labels are there (the domain mentions quadrotor and object)
    assert_eq!(s.rows, ["uav1", "uav2", "uav3", "uav4"]);
    assert!(s.steps.iter().all(|x| !x.rows.is_empty()));
    // the figures of this plan, pinned (the tiny problems below check the arithmetic by hand)
    assert_eq!(planned.solution.stats.backtracks, 0);
    assert_eq!(s.steps.len(), 82);
    assert!(
        (summary.makespan - 191.5168_f64).abs() < 1e-3,
        "{}",
        summary.makespan
    );
}

#[test]
fn the_checks_catch_broken_schedules() {
    let planned = plan_mtp(&fixture("arcas11_paper.jshop"));
    let good = planned.schedule.unwrap();
    let facts = planned.facts;
    let broken = |edit: &dyn Fn(&mut Schedule), expect: &str| {
        let mut s = good.clone();
        edit(&mut s);
        let errors = check(&facts, &s).expect_err(expect);
        assert!(errors.iter().any(|e| e.contains(expect)), "{errors:?}");
    };
    let find =
        |s: &Schedule, action: &str| s.steps.iter().position(|x| x.action() == action).unwrap();
    let shift = |s: &mut Schedule, i: usize, to: f64| {
        let st = &mut s.steps[i];
        st.end = to + st.duration;
        st.start = to;
    };
    // the bridge placed before a pillar is
    broken(
        &|s| {
            let i = find(s, "(assemble2 uav1 uav3 box003 6.0)");
            shift(s, i, 60.0)
        },
        "before its dependency",
    );
    // one UAV in two steps at once
    broken(
        &|s| {
            let i = find(s, "(pick uav1 box004 7.0)");
            shift(s, i, 140.0)
        },
        "uav1 is in two steps at once",
    );
    // a part placed twice, or by a UAV it is not assigned
    broken(
        &|s| {
            let i = find(s, "(assemble uav1 box004 8.0)");
            let mut twice = s.steps[i].clone();
            twice.start += 1000.0;
            twice.end += 1000.0;
            s.steps.push(twice);
        },
        "box004 is assembled more than once",
    );
    broken(
        &|s| {
            let i = find(s, "(pick2 uav1 uav4 box001 1.0)");
            s.steps[i].args[1] = "uav2".into();
        },
        "box001 is handled by uav2",
    );
    // the two carriers of a part at different instants
    broken(
        &|s| {
            let i = find(s, "(move2 uav2 uav3 box002 3.0 4.0)");
            let mut second = s.steps[i].clone();
            s.steps[i].args.retain(|a| a != "uav3");
            second.args.retain(|a| a != "uav2");
            second.start += 0.5;
            second.end += 0.5;
            s.steps.push(second);
        },
        "the Carry of box002",
    );
    // a battery that runs out
    let mut weak = facts.clone();
    weak.battery.insert("uav2".into(), 100.0);
    let errors = check(&weak, &good).unwrap_err();
    assert!(
        errors.iter().any(|e| e.starts_with("uav2's battery is -")),
        "{errors:?}"
    );
}

#[test]
fn aerie_check_and_mtp_report_nothing() {
    let out = aerie(&["check", DOMAIN, ARCAS11]).success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap()
        + &String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(text.contains("0 errors, 0 warnings"), "{text}");
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("mtp.jshop");
    let out = aerie(&["mtp", DOMAIN, "-o", o.to_str().unwrap()]).success();
    assert!(out.get_output().stderr.is_empty(), "MTP warnings");
    // every read MTP must see is stamped, and exactly the declared timelines are written
    let ast = aerie::syntax::parse_domain(&Source::read(DOMAIN).unwrap()).unwrap();
    let out = aerie::temporal::mtp::domain(&ast).unwrap();
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
    let mut timelines: Vec<_> = aerie::temporal::mtp::timelines(&ast)
        .unwrap()
        .into_iter()
        .collect();
    timelines.sort();
    assert_eq!(
        timelines,
        [("assembled".to_string(), 1), ("battery".to_string(), 1)]
    );
    // and the emitted problem keeps its name, a Java identifier JSHOP2 can compile
    let (d, p) = (dir.path().join("d.jshop"), dir.path().join("p.jshop"));
    let (d, p) = (d.to_str().unwrap(), p.to_str().unwrap());
    aerie(&[
        "mtp",
        DOMAIN,
        "-o",
        d,
        "--problem",
        ARCAS11,
        "--problem-output",
        p,
    ])
    .success();
    let emitted = std::fs::read_to_string(p).unwrap();
    assert!(
        emitted.contains("(defproblem arcas11 uav_assembly"),
        "{emitted}"
    );
}

#[test]
fn validate_accepts_the_plan_and_rejects_an_assembly_moved_before_a_dependency() {
    let planned = plan_mtp(&fixture("arcas11_paper.jshop"));
    let s = planned.schedule.as_ref().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("plan.txt");
    std::fs::write(&good, &planned.jshop2).unwrap();
    let validate = |plan: &std::path::Path| {
        aerie(&["validate", "--mtp", DOMAIN, ARCAS11, plan.to_str().unwrap()])
    };
    validate(&good).success();
    // Box004 rests on Box010 and Box011: place it right when Box010's placing starts
    let slab = step(s, "(assemble uav1 box004 8.0)");
    let pillar = step(s, "(assemble uav4 box010 20.0)");
    let old = format!("(!assemble uav1 box004 8.0 {:?} 10.0)", slab.start);
    let new = format!("(!assemble uav1 box004 8.0 {:?} 10.0)", pillar.start);
    assert!(planned.jshop2.contains(&old), "{old}");
    let bad = dir.path().join("moved.txt");
    std::fs::write(&bad, planned.jshop2.replace(&old, &new)).unwrap();
    let out = validate(&bad).code(3);
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap()
        + &String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(text.contains("box004"), "{text}");
    // the message names the timeline in conflict (uav1's battery, whose previous use ends
    // later) and the dependency behind it: Box010's assembly, which uav1 waits for first
    assert!(
        text.contains("it writes the timeline (battery uav1 …) from"),
        "{text}"
    );
    let (_, wait) = text
        .split_once("(!synchro_wait uav1 box004 box010 ")
        .unwrap_or_else(|| panic!("{text}"));
    let wait = wait.lines().next().unwrap();
    assert!(
        wait.contains("which it must follow, waits for step")
            && wait.contains("((!assemble uav4 box010 20.0 ")
            && wait.contains("on the timeline (assembled box010 …) until"),
        "{wait}"
    );
}

#[test]
fn one_uav_per_part() {
    let text = with_assigned(
        &fixture("arcas11_paper.jshop"),
        &[
            ("Box001", &["uav1"]),
            ("Box002", &["uav2"]),
            ("Box003", &["uav3"]),
            ("Box004", &["uav4"]),
            ("Box005", &["uav1"]),
            ("Box006", &["uav2"]),
            ("Box007", &["uav3"]),
            ("Box008", &["uav4"]),
            ("Box009", &["uav1"]),
            ("Box010", &["uav2"]),
            ("Box011", &["uav3"]),
        ],
    );
    let (planned, _) = plan_and_check(&text);
    let s = planned.schedule.unwrap();
    assert!(
        s.steps
            .iter()
            .all(|x| !x.operator.ends_with('2') && x.operator != "!synchro_wait_v")
    );
}

#[test]
fn two_uavs_per_part() {
    let pairs: [&[&str]; 4] = [
        &["uav1", "uav2"],
        &["uav3", "uav4"],
        &["uav1", "uav3"],
        &["uav2", "uav4"],
    ];
    let parts: Vec<String> = (1..=11).map(|k| format!("Box{k:03}")).collect();
    let assigned: Vec<(&str, &[&str])> = parts
        .iter()
        .enumerate()
        .map(|(i, p)| (p.as_str(), pairs[i % 4]))
        .collect();
    let (planned, _) = plan_and_check(&with_assigned(&fixture("arcas11_paper.jshop"), &assigned));
    let s = planned.schedule.unwrap();
    assert!(
        s.steps
            .iter()
            .all(|x| !matches!(x.operator.as_str(), "!pick" | "!assemble"))
    );
    assert_eq!(
        s.steps
            .iter()
            .filter(|x| x.operator == "!assemble2")
            .count(),
        11
    );
}

#[test]
fn small_batteries_are_swapped_at_home() {
    // 100 s of flight: enough for any one trip, not for two
    let mut text = fixture("arcas11_paper.jshop");
    for u in 1..=4 {
        text = replaced(
            &text,
            &[
                (
                    &format!("(battery uav{u} 1200)"),
                    &format!("(battery uav{u} 100)"),
                ),
                (
                    &format!("(battery_capacity uav{u} 1200)"),
                    &format!("(battery_capacity uav{u} 100)"),
                ),
            ],
        );
    }
    let (planned, summary) = plan_and_check(&text);
    let s = planned.schedule.as_ref().unwrap();
    let swaps = s
        .steps
        .iter()
        .filter(|x| x.operator == "!swap_battery")
        .count();
    assert!(swaps >= 4, "{swaps} swaps");
    for u in ["uav1", "uav2", "uav3", "uav4"] {
        assert!(summary.battery_left[u] >= 0.0);
    }
    // a swap happens at home, landed: land, swap, take off
    for (i, x) in s
        .steps
        .iter()
        .enumerate()
        .filter(|(_, x)| x.operator == "!swap_battery")
    {
        let u = &x.args[0];
        let before = s.steps[..i]
            .iter()
            .rev()
            .find(|y| y.args.contains(u))
            .unwrap();
        let after = s.steps[i + 1..]
            .iter()
            .find(|y| y.args.contains(u))
            .unwrap();
        assert_eq!(
            (before.operator.as_str(), after.operator.as_str()),
            ("!land", "!take_off")
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let (p, pl) = (dir.path().join("p.jshop"), dir.path().join("plan.txt"));
    std::fs::write(&p, &text).unwrap();
    std::fs::write(&pl, &planned.jshop2).unwrap();
    aerie(&[
        "validate",
        "--mtp",
        DOMAIN,
        p.to_str().unwrap(),
        pl.to_str().unwrap(),
    ])
    .success();
}

#[test]
fn a_mission_that_cannot_be_done_stops_at_a_step_naming_why() {
    let fails = |edits: &[(&str, &str)], why: &str| {
        let text = replaced(&fixture("arcas11_paper.jshop"), edits);
        let planned = plan_mtp(&text);
        assert!(planned.solution.plans.is_empty());
        // a dead end is not a reason to try other orders of the parts: at most about twice
        // the nodes of the whole plan (188)
        let nodes = planned.solution.stats.nodes;
        assert!(nodes < 400, "{nodes} nodes");
        let [task] = planned.dead_end.as_slice() else {
            panic!("{:?}", planned.dead_end)
        };
        assert!(task.starts_with(why), "{task}");
        text
    };
    // uav3's first trip (Box002 with uav2, from home and back) needs more than 60 s of flight
    let text = fails(
        &[
            ("(battery uav3 1200)", "(battery uav3 60)"),
            ("(battery_capacity uav3 1200)", "(battery_capacity uav3 60)"),
        ],
        "(!!battery_too_small uav3 box002 -8.43",
    );
    // the same through the CLI: no plan, exit code 3
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.jshop");
    std::fs::write(&p, &text).unwrap();
    aerie(&["plan", "--mtp", DOMAIN, p.to_str().unwrap()]).code(3);
    // a part no UAV is assigned; a dependency cycle (Box001 and Box008 wait for each other:
    // six parts are left); a wrong count
    fails(
        &[("(assigned Box007 uav2)", "")],
        "(!!no_uav_assigned box007)",
    );
    fails(
        &[("(depends Box001 nil)", "(depends Box001 (Box008))")],
        "(!!no_part_can_be_assembled 6.0)",
    );
    fails(
        &[("(remaining_tasks 11)", "(remaining_tasks 12)")],
        "(!!no_part_can_be_assembled 1.0)",
    );
    // only the charge after a swap is small: the first battery does the whole mission
    let text = replaced(
        &fixture("arcas11_paper.jshop"),
        &[("(battery_capacity uav3 1200)", "(battery_capacity uav3 60)")],
    );
    plan_and_check(&text);
}

/// The tiny problem: a by u1, b (on a) by u2; `pair`: b by u1 and u2 together.
fn tiny(pair: bool, battery_u1: u32) -> String {
    let mut t = fixture("tiny.jshop");
    if pair {
        t = replaced(
            &t,
            &[("(assigned b u2)", "(assigned b u1)\n   (assigned b u2)")],
        );
    }
    let b = battery_u1.to_string();
    replaced(
        &t,
        &[
            ("(battery u1 100)", &format!("(battery u1 {b})")),
            (
                "(battery_capacity u1 100)",
                &format!("(battery_capacity u1 {b})"),
            ),
        ],
    )
}

// Worked out by hand from tiny.jshop. u1: take-off 0-2, h1->sa 5 m at 1 m/s 2-7, pick 7-11,
// sa->ta 6 m 11-17, placing a 17-22. u2: take-off 0-2, h2->sb 10 m at 2 m/s 2-7, then waits
// for a until 22: pick 22-26, sb->tb 6 m at 2 m/s 26-29, placing b 29-34. Home: u1 ta->h1 11 m
// 22-33, lands 33-36; u2 tb->h2 8 m at 2 m/s 34-38, lands 38-41.
const TINY: &str = "\
0.000: (take_off u1 h1) [2.000]
0.000: (take_off u2 h2) [2.000]
2.000: (move u1 h1 sa) [5.000]
2.000: (move u2 h2 sb) [5.000]
7.000: (pick u1 a sa) [4.000]
11.000: (move u1 sa ta) [6.000]
17.000: (assemble u1 a ta) [5.000]
22.000: (synchro_wait u2 b a) [0.000]
22.000: (pick u2 b sb) [4.000]
22.000: (move u1 ta h1) [11.000]
26.000: (move u2 sb tb) [3.000]
29.000: (assemble u2 b tb) [5.000]
33.000: (land u1 h1) [3.000]
34.000: (move u2 tb h2) [4.000]
38.000: (land u2 h2) [3.000]
";

// b carried by both: u1 flies ta->sb (4 m, 22-26) while u2 has been waiting there since 7;
// they meet at 26, pick 26-32 (cooperative 6 s), carry 6 m at the slower 1 m/s 32-38, place
// 38-45 (cooperative 7 s). Home: u1 tb->h1 21 m 45-66, lands 66-69; u2 8 m at 2 m/s 45-49,
// lands 49-52.
const TINY_PAIR: &str = "\
0.000: (take_off u1 h1) [2.000]
0.000: (take_off u2 h2) [2.000]
2.000: (move u1 h1 sa) [5.000]
2.000: (move u2 h2 sb) [5.000]
7.000: (pick u1 a sa) [4.000]
11.000: (move u1 sa ta) [6.000]
17.000: (assemble u1 a ta) [5.000]
22.000: (move u1 ta sb) [4.000]
26.000: (synchro_wait_v u1 u2 b) [0.000]
26.000: (synchro_wait u1 b a) [0.000]
26.000: (synchro_wait u2 b a) [0.000]
26.000: (pick2 u1 u2 b sb) [6.000]
32.000: (move2 u1 u2 b sb tb) [6.000]
38.000: (assemble2 u1 u2 b tb) [7.000]
45.000: (move u1 tb h1) [21.000]
45.000: (move u2 tb h2) [4.000]
49.000: (land u2 h2) [3.000]
66.000: (land u1 h1) [3.000]
";

// The pair with a 60 s battery on u1: after a it has 60 - 22 = 38, but b needs 4 + 6 + 6 + 7
// and 21 + 3 home = 47, so it flies home (11, 22-33), lands 33-36, swaps 36-46, takes off 46-48
// and flies h1->sb (15 m, 48-63); from home with a full battery b needs 2 + 15 + 6 + 6 + 7 + 21
// + 3 = 60: exactly enough, 0 left at the end.
const TINY_SWAP: &str = "\
0.000: (take_off u1 h1) [2.000]
0.000: (take_off u2 h2) [2.000]
2.000: (move u1 h1 sa) [5.000]
2.000: (move u2 h2 sb) [5.000]
7.000: (pick u1 a sa) [4.000]
11.000: (move u1 sa ta) [6.000]
17.000: (assemble u1 a ta) [5.000]
22.000: (move u1 ta h1) [11.000]
33.000: (land u1 h1) [3.000]
36.000: (swap_battery u1 h1) [10.000]
46.000: (take_off u1 h1) [2.000]
48.000: (move u1 h1 sb) [15.000]
63.000: (synchro_wait_v u1 u2 b) [0.000]
63.000: (synchro_wait u1 b a) [0.000]
63.000: (synchro_wait u2 b a) [0.000]
63.000: (pick2 u1 u2 b sb) [6.000]
69.000: (move2 u1 u2 b sb tb) [6.000]
75.000: (assemble2 u1 u2 b tb) [7.000]
82.000: (move u1 tb h1) [21.000]
82.000: (move u2 tb h2) [4.000]
86.000: (land u2 h2) [3.000]
103.000: (land u1 h1) [3.000]
";

#[test]
fn tiny_problems_give_the_times_worked_out_by_hand() {
    for (text, expected, makespan, left) in [
        (tiny(false, 100), TINY, 41.0, [64.0, 74.0]),
        (tiny(true, 100), TINY_PAIR, 69.0, [31.0, 67.0]),
        (tiny(true, 60), TINY_SWAP, 106.0, [0.0, 67.0]),
    ] {
        let (planned, summary) = plan_and_check(&text);
        assert_eq!(planned.schedule.as_ref().unwrap().timed_plan(), expected);
        assert_eq!(summary.makespan, makespan);
        assert_eq!(
            [summary.battery_left["u1"], summary.battery_left["u2"]],
            left
        );
    }
    // with 40 s, b cannot be done even from home with a full battery: 2 + 15 + 6 + 6 + 7 + 21
    // + 3 = 60, 20 missing
    let planned = plan_mtp(&tiny(true, 40));
    assert_eq!(planned.dead_end, ["(!!battery_too_small u1 b -20.0)"]);
}

#[test]
fn a_priority_order_is_followed() {
    // the paper's rule places the pillars in object order (Box008 first); priorities put the
    // pillars of Box002 first, and Box004 (on Box010 and Box011) before the bridge
    let order = [
        "Box002", "Box001", "Box011", "Box010", "Box004", "Box009", "Box008", "Box003", "Box005",
        "Box007", "Box006",
    ];
    let mut text = fixture("arcas11_paper.jshop");
    let facts: String = order
        .iter()
        .enumerate()
        .map(|(i, p)| format!("   (priority {p} {})\n", i + 1))
        .collect();
    text = replaced(
        &text,
        &[(
            "   (remaining_tasks 11)\n",
            &format!("   (remaining_tasks 11)\n{facts}"),
        )],
    );
    let (planned, _) = plan_and_check(&text);
    let s = planned.schedule.unwrap();
    let placed: Vec<String> = s
        .steps
        .iter()
        .filter(|x| x.operator.starts_with("!assemble"))
        .map(|x| x.label.clone().unwrap())
        .collect();
    let expected: Vec<String> = order.iter().map(|p| p.to_lowercase()).collect();
    assert_eq!(placed, expected);
    // without priorities: parts without dependencies first, then the pillars (another part
    // depends on them), then the rest, each group in object order
    let planned = plan_mtp(&fixture("arcas11_paper.jshop"));
    let placed: Vec<String> = planned
        .schedule
        .unwrap()
        .steps
        .iter()
        .filter(|x| x.operator.starts_with("!assemble"))
        .map(|x| x.label.clone().unwrap())
        .collect();
    let paper: Vec<String> = [1, 2, 8, 9, 10, 11, 3, 4, 5, 6, 7]
        .iter()
        .map(|k| format!("box{k:03}"))
        .collect();
    assert_eq!(placed, paper);
}

/// The fixture's travel data follow the scene by the rule of its header: location 2k-1 is the
/// stock location of the scene's k-th part, 2k its assembly location, 23-26 the homes.
#[test]
fn the_fixture_travel_and_duration_data_are_the_scenes() {
    let scene: toml::Table = std::fs::read_to_string("problems/arcas11/scene.toml")
        .unwrap()
        .parse()
        .unwrap();
    let array = |k: &str| {
        scene[k]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_table().unwrap())
    };
    let position = |id: i64| -> Vec<f64> {
        let l = array("location")
            .find(|l| l["id"].as_integer() == Some(id))
            .unwrap();
        l["position"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_float().unwrap())
            .collect()
    };
    let mut expected = Vec::new();
    for (k, part) in array("part").enumerate() {
        for (paper, key) in [(2 * k + 1, "stock"), (2 * k + 2, "assembly_location")] {
            expected.push((paper, position(part[key].as_integer().unwrap())));
        }
    }
    for u in array("uav") {
        let home = u["home"].as_integer().unwrap();
        expected.push((home as usize, position(home)));
    }
    let text = fixture("arcas11_paper.jshop");
    let problem = parse_problem(&Source::new("arcas11", text.as_str())).unwrap();
    let (mut found, mut durations, mut uav_facts) = (Vec::new(), 0, 0);
    for atom in &problem.pairs[0].state {
        let aerie::syntax::ast::Atom::Pred(a) = atom else {
            continue;
        };
        let nums: Vec<f64> = a
            .args
            .iter()
            .filter_map(|t| match t {
                aerie::syntax::ast::TermAst::Num { value, .. } => Some(*value),
                _ => None,
            })
            .collect();
        if a.pred.name == "position" {
            found.push((nums[0] as usize, nums[1..].to_vec()));
        }
        let aerie::syntax::ast::TermAst::Const(first) = &a.args[0] else {
            continue;
        };
        let key = match a.pred.name.as_str() {
            "duration" => {
                let d = scene["durations"][&first.name].as_float();
                assert_eq!(d, Some(nums[0]), "{}", first.name);
                durations += 1;
                continue;
            }
            "speed" => "speed",
            "battery" | "battery_capacity" => "battery",
            "home" => "home",
            _ => continue,
        };
        let uav = array("uav")
            .find(|u| u["name"].as_str() == Some(&first.name))
            .unwrap();
        let v = &uav[key];
        assert_eq!(
            v.as_float().or(v.as_integer().map(|i| i as f64)),
            Some(nums[0]),
            "{a:?}"
        );
        uav_facts += 1;
    }
    assert_eq!((durations, uav_facts), (7, 16));
    found.sort_by_key(|f| f.0);
    expected.sort_by_key(|e| e.0);
    assert_eq!(found, expected);
}

/// The generated layered problems (the bench's 300-part one among them) are missions the checks
/// accept, with a battery swap when the battery is small.
#[test]
fn layered_problems_pass_the_mission_checks() {
    for (parts, uavs) in [(1, 1), (12, 2), (60, 6)] {
        let (planned, summary) = plan_and_check(&layered_problem(parts, uavs));
        assert_eq!(summary.assembly.len(), parts);
        assert_eq!(planned.solution.stats.backtracks, 0, "{parts} parts");
    }
    let small = layered_problem(12, 2).replace("1200)", "150)");
    let (planned, _) = plan_and_check(&small);
    let s = planned.schedule.unwrap();
    assert!(s.steps.iter().any(|x| x.operator == "!swap_battery"));
}
