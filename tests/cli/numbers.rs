//! Every numeric option of every subcommand is read with its range (README, "Exit codes"): a
//! value out of range, negative, NaN, infinite or absurd is a bad command line (exit 2) naming
//! the option and the range, before any work; a limit of 0 is a limit, not "none".

use super::run;

const DOMAIN: &str = "domains/delivery.jshop";
const PROBLEM: &str = "problems/delivery.jshop";

/// [`run::aerie`] with `&str` arguments: (exit code, standard output, standard error).
fn aerie(args: &[&str]) -> (Option<i32>, String, String) {
    let args: Vec<run::Arg> = args.iter().map(|a| a as run::Arg).collect();
    let out = run::aerie(&args);
    let text = |b: Vec<u8>| String::from_utf8_lossy(&b).into_owned();
    (out.status.code(), text(out.stdout), text(out.stderr))
}

#[test]
fn out_of_range_numbers_are_bad_command_lines() {
    // (the command line up to the option, the option, a value, what the error says)
    let secs = "longer than the longest time limit, 1e9 s";
    let not_secs = "is not a number of seconds";
    let plan = ["plan", DOMAIN, PROBLEM];
    let validate = ["validate", DOMAIN, PROBLEM, "plan.txt"];
    let cases: &[(&[&str], &str, &str, &str)] = &[
        (&plan, "--time-limit", "1e308", secs),
        (&plan, "--time-limit", "-1", not_secs),
        (&plan, "--plans", "0", "not a positive number or `all`"),
        (&plan, "--max-nodes", "-1", "invalid digit"),
        (&plan, "--max-depth", "1.5", "invalid digit"),
        (
            &plan,
            "--max-memory",
            "99999999999999999999",
            "is not a memory limit: a whole number of MiB from 0 to 1000000000",
        ),
        (&plan, "--max-memory", "1000000001", "is not a memory limit"),
        (&plan, "--max-memory", "2G", "is not a memory limit"),
        (&validate, "--time-limit", "inf", secs),
        (
            &["gantt", "plans.json", "-o", "x.svg"],
            "--plan",
            "0",
            "0 is not in 1..",
        ),
        (&validate, "--part", "0", "0 is not in 1.."),
        (
            &["gantt", "plans.json", "-o", "x.svg"],
            "--width",
            "inf",
            "is not a width in pixels",
        ),
        (
            &["gantt", "plans.json", "-o", "x.svg"],
            "--label-arg",
            "10000",
            "is not an argument index: 0 to 9999",
        ),
        (
            &["gantt", "plans.json", "-o", "x.svg"],
            "--label-arg",
            "-1",
            "is not an argument index: 0 to 9999",
        ),
        (&["allocate"], "--time-limit", "1e308", secs),
        (&["allocate"], "--time-limit", "NaN", not_secs),
        (&["allocate"], "--time-limit", "-0.5", not_secs),
        (&["allocate"], "--allocation-time-limit", "inf", secs),
        (
            &["allocate"],
            "--uavs",
            "0",
            "is not a fleet size: 1 to 10000 UAVs",
        ),
        (
            &["allocate"],
            "--uavs",
            "10001",
            "is not a fleet size: 1 to 10000 UAVs",
        ),
        (
            &["allocate"],
            "--balance-weight",
            "-1",
            "is not a balance weight",
        ),
        (
            &["allocate"],
            "--balance-weight",
            "NaN",
            "is not a balance weight",
        ),
        (
            &["allocate"],
            "--balance-weight",
            "1e308",
            "is not a balance weight",
        ),
        (
            &["allocate"],
            "--history",
            "0",
            "is not a history length: 1 to 16777216",
        ),
        (
            &["allocate"],
            "--history",
            "16777217",
            "is not a history length",
        ),
        (&["allocate"], "--seed", "-1", "invalid digit"),
        (&["allocate"], "--steps", "1e3", "invalid digit"),
        (&["allocate"], "--unimproved", "-5", "invalid digit"),
        (&["mission"], "--allocation-time-limit", "1e308", secs),
        (&["mission"], "--allocation-time-limit", "nan", not_secs),
        (&["mission"], "--plan-time-limit", "inf", secs),
        (&["mission"], "--uavs", "0", "is not a fleet size"),
        (&["mission"], "--uavs", "1000000", "is not a fleet size"),
        (&["mission"], "--max-nodes", "-1", "invalid digit"),
        (&["mission"], "--seed", "x", "invalid digit"),
        (&["mission"], "--allocation-steps", "-1", "invalid digit"),
        (
            &["check", DOMAIN],
            "--max-input-size",
            "99999999T",
            "too large a size limit: the largest is 1T",
        ),
        (
            &["check", DOMAIN],
            "--max-input-size",
            "2T",
            "the largest is 1T",
        ),
        (
            &["check", DOMAIN],
            "--max-input-size",
            "0",
            "the smallest is 1 byte",
        ),
        (
            &["check", DOMAIN],
            "--max-input-size",
            "0K",
            "the smallest is 1 byte",
        ),
        (
            &["check", DOMAIN],
            "--max-input-size",
            "1KBB",
            "is not a size",
        ),
    ];
    for (line, option, value, says) in cases {
        let given = format!("{option}={value}");
        let mut args = line.to_vec();
        args.push(&given);
        let (code, out, err) = aerie(&args);
        let shown = args.join(" ");
        assert_eq!(code, Some(2), "aerie {shown}\n{err}");
        assert!(out.is_empty(), "aerie {shown}: {out}");
        // (clap names an alias by the option's name: `--time-limit`)
        let named = format!("invalid value '{value}' for '--");
        assert!(
            err.contains(&named) && err.contains(says),
            "aerie {shown}:\n{err}"
        );
    }
}

#[test]
fn an_allocation_time_limit_of_zero_keeps_the_first_allocation_built() {
    // `--time-limit 0` stops the local search before its first step (as `plan --time-limit
    // 0` stops the planner at once): the construction's allocation, exit 0.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("allocation.json");
    let out = out.to_str().unwrap();
    for objective in ["travel-balance", "makespan"] {
        let (code, _, err) = aerie(&[
            "allocate",
            "--time-limit",
            "0",
            "--objective",
            objective,
            "--no-progress",
            "-o",
            out,
        ]);
        assert_eq!(code, Some(0), "{err}");
        assert!(err.contains("0 steps, stopped by time limit"), "{err}");
        let json = std::fs::read_to_string(out).unwrap();
        assert!(json.contains(r#""stopped_by": "time_limit""#), "{json}");
    }
}

#[test]
fn a_label_argument_no_step_has_draws_the_chart_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let plans = dir.path().join("plans.json");
    let chart = dir.path().join("chart.svg");
    let args = [
        "plan", DOMAIN, PROBLEM, "--mtp", "--rows", "truck", "--format", "json",
    ];
    let (code, json, err) = aerie(&args);
    assert_eq!(code, Some(0), "{err}");
    std::fs::write(&plans, json).unwrap();
    let (plans, chart) = (plans.to_str().unwrap(), chart.to_str().unwrap());
    let (code, _, err) = aerie(&["gantt", plans, "-o", chart, "--label-arg", "0"]);
    assert_eq!((code, err.as_str()), (Some(0), ""));
    let (code, _, err) = aerie(&["gantt", plans, "-o", chart, "--label-arg", "9999"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.starts_with("warning: no step of ")
            && err.contains("has an argument 9999 (0-based; they take at most ")
            && err.contains("--label-arg 9999 writes no label"),
        "{err}"
    );
}
