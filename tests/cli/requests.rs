//! Requests that cannot mean anything are errors with a clear message and a non-zero exit code,
//! never a silent empty success: timed output or a Gantt chart of an untimed plan, MTP on a
//! domain that is already timed, `--optimal` with several plans, rows of a type with no
//! constants, a 1-based number 0.

use assert_cmd::Command;
use predicates::str::contains;

const DELIVERY: [&str; 2] = ["domains/delivery.jshop", "problems/delivery.jshop"];
const AIRLIFT: [&str; 2] = ["domains/airlift.jshop", "problems/airlift.jshop"];

fn aerie(args: &[&str]) -> assert_cmd::assert::Assert {
    Command::cargo_bin("aerie").unwrap().args(args).assert()
}

fn plan(files: [&str; 2], extra: &[&str]) -> assert_cmd::assert::Assert {
    let mut args = vec!["plan", files[0], files[1]];
    args.extend(extra);
    aerie(&args)
}

#[test]
fn timed_output_of_an_untimed_plan_is_an_error() {
    plan(DELIVERY, &["--format", "timed"])
        .code(1)
        .stdout("")
        .stderr(contains("aerie::temporal::untimed"))
        .stderr(contains("delivery.jshop: plan 1 has no timed step"))
        .stderr(contains("--mtp"));
    // the same plan made with MTP, and a timed domain, print their timed plans
    plan(DELIVERY, &["--mtp", "--format", "timed"])
        .success()
        .stdout(contains("0.000: (load p1 t1 a) [2.000]"));
    plan(AIRLIFT, &["--format", "timed"])
        .success()
        .stdout(contains("(fly plane1 seville lisbon) [60.000]"));
}

#[test]
fn a_gantt_chart_of_an_untimed_plan_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("plan.json");
    let out = plan(DELIVERY, &["--format", "json"]).success();
    std::fs::write(&json, &out.get_output().stdout).unwrap();
    let svg = dir.path().join("chart.svg");
    let (j, s) = (json.to_str().unwrap(), svg.to_str().unwrap());
    aerie(&["gantt", j, "-o", s])
        .code(1)
        .stderr(contains("aerie::temporal::untimed"))
        // the message is drawn 80 columns wide: its end may wrap
        .stderr(contains("plan 1 has no timed step"));
    assert!(!svg.exists());
    let out = plan(DELIVERY, &["--mtp", "--format", "json", "--rows", "truck"]).success();
    std::fs::write(&json, &out.get_output().stdout).unwrap();
    aerie(&["gantt", j, "-o", s]).success();
    assert!(svg.is_file());
}

#[test]
fn mtp_on_a_domain_that_is_already_timed_is_an_error() {
    // a hand-timed domain: its steps carry their own start and duration, which it adds up
    plan(AIRLIFT, &["--mtp"])
        .code(1)
        .stderr(contains("aerie::mtp::already_timed"))
        .stderr(contains(
            "every timed operator's step carries its own start and duration",
        ))
        .stderr(contains("airlift.jshop:28:14"));
    // the output of `aerie mtp`
    let dir = tempfile::tempdir().unwrap();
    let timed = dir.path().join("timed.jshop");
    let t = timed.to_str().unwrap();
    aerie(&["mtp", DELIVERY[0], "-o", t]).success();
    plan([t, DELIVERY[1]], &[]).success();
    plan([t, DELIVERY[1]], &["--mtp"])
        .code(1)
        .stderr(contains("aerie::mtp::already_timed"))
        .stderr(contains("the domain is already timed"))
        .stderr(contains("without --mtp"));
    aerie(&[
        "mtp",
        t,
        "-o",
        dir.path().join("twice.jshop").to_str().unwrap(),
    ])
    .code(1)
    .stderr(contains("the domain is already timed"));
}

#[test]
fn optimal_with_several_plans_is_a_usage_error() {
    for n in ["2", "all"] {
        plan(DELIVERY, &["--optimal", "--plans", n])
            .code(2)
            .stdout("")
            .stderr(contains("aerie::usage::optimal_plans"))
            .stderr(contains("`--optimal` gives one plan, the cheapest"))
            .stderr(contains(format!("`--plans {n}`")));
    }
    plan(DELIVERY, &["--optimal", "--plans", "1"]).success();
}

#[test]
fn rows_of_a_type_without_constants_are_an_error() {
    plan(DELIVERY, &["--mtp", "--format", "json", "--rows", "lorry"])
        .code(1)
        .stdout("")
        .stderr(contains("aerie::temporal::no_constants"))
        .stderr(contains("`--rows lorry`: the initial state of `"))
        .stderr(contains("`(lorry c)`"));
    plan(
        DELIVERY,
        &["--mtp", "--format", "timed", "--label", "parcel"],
    )
    .code(1)
    .stderr(contains("aerie::temporal::no_constants"))
    .stderr(contains("`--label parcel`"));
    plan(
        DELIVERY,
        &[
            "--mtp", "--format", "json", "--rows", "truck", "--label", "package",
        ],
    )
    .success();
}

#[test]
fn a_one_based_number_zero_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("plan.txt");
    let out = plan(DELIVERY, &["--format", "jshop2"]).success();
    std::fs::write(&file, &out.get_output().stdout).unwrap();
    let f = file.to_str().unwrap();
    aerie(&["validate", "--part", "0", DELIVERY[0], DELIVERY[1], f])
        .code(2)
        .stderr(contains("--part"));
    aerie(&["validate", "--part", "1", DELIVERY[0], DELIVERY[1], f]).success();
    aerie(&["gantt", f, "--plan", "0", "-o", "x.svg"])
        .code(2)
        .stderr(contains("--plan"));
    // a JSON plan file's own part number is 1-based too
    let json = dir.path().join("plan.json");
    let out = plan(DELIVERY, &["--format", "json"]).success();
    let text =
        String::from_utf8_lossy(&out.get_output().stdout).replace("\"part\":1", "\"part\":0");
    std::fs::write(&json, text).unwrap();
    aerie(&["validate", DELIVERY[0], DELIVERY[1], json.to_str().unwrap()])
        .code(1)
        .stderr(contains("`part` is not a part number (1-based)"));
}
