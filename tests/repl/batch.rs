//! Golden tests of `aerie repl --batch`: every script `tests/repl/NAME.repl` is run from the
//! crate root and its transcript compared with `tests/repl/golden/NAME.snap`
//! (insta; times in milliseconds are masked). Also: standard input that is not a terminal is a
//! script too, and nothing typed panics the session (property test).

use assert_cmd::Command;
use proptest::prelude::*;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// `12.3 ms` becomes `T ms`.
fn mask_times(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for line in s.lines() {
        let words: Vec<&str> = line.split(' ').collect();
        let mut masked = Vec::with_capacity(words.len());
        for (i, w) in words.iter().enumerate() {
            let is_ms = words.get(i + 1).is_some_and(|n| n.starts_with("ms"));
            let num = w.chars().all(|c| c.is_ascii_digit() || c == '.') && !w.is_empty();
            masked.push(if is_ms && num { "T" } else { w });
        }
        out.push_str(&masked.join(" "));
        out.push('\n');
    }
    out
}

/// The transcript of a script run from the crate root, times masked.
fn transcript(script: &Path, code: i32) -> String {
    let out = Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(ROOT)
        .arg("repl")
        .arg("--batch")
        .arg(script)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(code), "exit code of {script:?}");
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    mask_times(&String::from_utf8(out.stdout).unwrap())
}

/// Runs `tests/repl/NAME.repl` with `@TMP@` in it standing for a fresh temporary folder (so
/// that no script writes into the source tree), and compares its transcript with the golden.
fn run_script(name: &str, code: i32) {
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().display().to_string();
    let script =
        std::fs::read_to_string(Path::new(ROOT).join(format!("tests/repl/{name}.repl"))).unwrap();
    let path = dir.path().join(format!("{name}.repl"));
    std::fs::write(&path, script.replace("@TMP@", &tmp)).unwrap();
    let text = transcript(&path, code).replace(&tmp, "@TMP@");
    snapshot(name, &text);
}

fn snapshot(name: &str, text: &str) {
    insta::with_settings!({snapshot_path => "golden", prepend_module_to_snapshot => false}, {
        insta::assert_snapshot!(name, text);
    });
}

#[test]
fn basic_script() {
    let basic = Path::new(ROOT).join("../shared/conformance/jshop2/basic");
    if crate::support::shared::require(basic).is_none() {
        return;
    }
    run_script("basic", 0);
}

#[test]
fn endless_script() {
    // Two `:step K` with no K-th reduction fail.
    run_script("endless", 1);
}

#[test]
fn errors_script() {
    // Every entry fails or answers; the script's exit code says some failed.
    run_script("errors", 1);
}

#[test]
fn time_script() {
    // `tests/repl/time.repl` writes its chart into `@TMP@`, here a fresh directory.
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().display().to_string();
    let script = std::fs::read_to_string(Path::new(ROOT).join("tests/repl/time.repl")).unwrap();
    let path = dir.path().join("time.repl");
    std::fs::write(&path, script.replace("@TMP@", &tmp)).unwrap();
    let text = transcript(&path, 0).replace(&tmp, "@TMP@");
    snapshot("time", &text);

    // `:mtp show` prints the domain `aerie mtp` writes (after its header line).
    let generated = dir.path().join("mtp.jshop");
    Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(ROOT)
        .args(["mtp", "domains/delivery.jshop", "-o"])
        .arg(&generated)
        .assert()
        .success();
    let generated = std::fs::read_to_string(&generated).unwrap();
    let (_, generated) = generated.split_once('\n').unwrap();
    let shown = text.split("aerie> :mtp show\n").nth(1).unwrap();
    assert!(shown.starts_with(generated.trim_end()), "{shown}");

    // `:timed` after `:mtp`: the two trucks work at once, so some steps overlap.
    let steps: Vec<(f64, f64)> = text
        .lines()
        .filter_map(|l| {
            let (start, rest) = l.split_once(": (")?;
            let duration = rest.rsplit_once(" [")?.1.strip_suffix(']')?;
            Some((start.parse().ok()?, duration.parse().ok()?))
        })
        .collect();
    assert_eq!(steps.len(), 12, "{text}");
    let overlap = steps.iter().enumerate().any(|(i, a)| {
        steps[i + 1..]
            .iter()
            .any(|b| b.0 < a.0 + a.1 && a.0 < b.0 + b.1)
    });
    assert!(overlap, "no two timed steps overlap:\n{text}");

    // `:gantt` draws the chart `aerie plan --mtp --format json --rows truck` + `aerie gantt` do.
    let svg = std::fs::read_to_string(dir.path().join("delivery.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains(">t1<"), "{svg}");
    let json = Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(ROOT)
        .args([
            "plan",
            "--mtp",
            "domains/delivery.jshop",
            "problems/delivery.jshop",
        ])
        .args(["--format", "json", "--rows", "truck"])
        .output()
        .unwrap();
    assert!(json.status.success());
    let plans = dir.path().join("plans.json");
    std::fs::write(&plans, json.stdout).unwrap();
    let cli_svg = dir.path().join("cli.svg");
    Command::cargo_bin("aerie")
        .unwrap()
        .arg("gantt")
        .arg(&plans)
        .arg("-o")
        .arg(&cli_svg)
        .assert()
        .success();
    assert_eq!(svg, std::fs::read_to_string(&cli_svg).unwrap());
}

/// The output of each entry of a transcript, by the entry's first line.
pub(crate) fn outputs(transcript: &str) -> Vec<(&str, &str)> {
    transcript
        .split("aerie> ")
        .skip(1)
        .map(|e| e.split_once('\n').unwrap_or((e, "")))
        .collect()
}

#[test]
fn time_commands_fail_with_the_schedules_codes() {
    // `:timed` and `:gantt` fail as `aerie plan --format timed` and `aerie gantt` do: an
    // untimed plan, a `--rows` type without constants, a chart that cannot be written, each
    // drawn with its code and help; nothing is written.
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().display();
    let script = dir.path().join("time_errors.repl");
    let entries = [
        ":load domains/delivery.jshop",
        ":load problems/delivery.jshop",
        ":timed",
        &format!(":gantt {tmp}/chart.svg"),
        ":mtp",
        &format!(":gantt {tmp}/chart.svg --rows airplane"),
        &format!(":gantt {tmp}/no-such-dir/chart.svg"),
    ];
    std::fs::write(&script, entries.join("\n")).unwrap();
    let text = transcript(&script, 1);
    let out = outputs(&text);
    // (an entry that plans first prints the plan, then its error)
    let failed: Vec<(&str, &str)> = out
        .iter()
        .filter_map(|(e, o)| Some((*e, o.lines().find(|l| l.starts_with("aerie::"))?)))
        .collect();
    assert_eq!(
        failed,
        [
            (entries[2], "aerie::temporal::untimed"),
            (entries[3], "aerie::temporal::untimed"),
            (entries[5], "aerie::temporal::no_constants"),
            (entries[6], "aerie::output::io"),
        ],
        "{text}"
    );
    assert!(out[2].1.contains("plan 1 has no timed step"), "{text}");
    assert!(out[2].1.contains("`:mtp` in the REPL"), "{text}");
    assert!(
        out[5].1.contains("no constant of type `airplane`"),
        "{text}"
    );
    assert!(!dir.path().join("chart.svg").exists());
}

#[test]
fn standard_input_that_is_not_a_terminal_is_a_script() {
    let script = std::fs::read_to_string(Path::new(ROOT).join("tests/repl/endless.repl")).unwrap();
    let piped = Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(ROOT)
        .arg("repl")
        .write_stdin(script)
        .output()
        .unwrap();
    let batch = Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(ROOT)
        .args(["repl", "--batch", "tests/repl/endless.repl"])
        .output()
        .unwrap();
    assert_eq!(piped.status.code(), batch.status.code());
    let (a, b) = (piped.stdout, batch.stdout);
    assert_eq!(
        mask_times(&String::from_utf8(a).unwrap()),
        mask_times(&String::from_utf8(b).unwrap())
    );
}

const TINY: &str = "(defdomain tiny (
  (:operator (!get ?x) ((free ?x)) ((free ?x)) ((have ?x)))
  (:operator (!put ?x) ((have ?x)) ((have ?x)) ((free ?x)) 2)
  (:- (owned ?x) ((have ?x)))
  (:method (swap ?x ?y) ((owned ?x)) ((!put ?x) (!get ?y)))))";

const WORDS: &[&str] = &[
    "(",
    ")",
    "(",
    ")",
    ":plan --max-nodes 999",
    ":plan all --max-nodes 999",
    ":step",
    ":step 1",
    ":step 2",
    ":step stop",
    "?-",
    ":apply",
    ":undo",
    ":why",
    ":tree",
    ":state",
    ":domain",
    ":problem",
    ":trace on",
    ":trace off",
    ":mtp",
    ":timed",
    ":gantt /nonexistent-dir/x.svg --rows a",
    "(!get",
    "(!put",
    "(swap",
    "(owned",
    "(free",
    "(have",
    "?x",
    "?y",
    "a",
    "b",
    "1",
    "-2.5",
    "(:method",
    "(:operator",
    "(:-",
    "(defproblem p tiny",
    "(defdomain",
    "nil",
    "(call +",
    "(not",
    "(and",
    "(or",
    "(forall",
    ";",
    "\n",
    ":first",
    ":sort-by",
    "#",
    "\"",
    ":unordered",
    ":immediate",
    "é",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Random entries never panic the session (each gets an answer or an error).
    #[test]
    fn nothing_typed_panics(words in proptest::collection::vec(proptest::sample::select(WORDS), 0..40)) {
        let mut s = aerie::repl::Session::new();
        s.eval(TINY);
        s.eval("(defproblem p tiny ((free a) (have b)) ((swap b a)))");
        let script = words.join(" ");
        for (_, entry) in aerie::repl::input::split(&script).entries {
            s.eval(&entry);
        }
    }
}

/// `aerie repl ARGS` with `script` on standard input: (exit code, stdout).
fn repl_with(args: &[&str], script: &str) -> (i32, String) {
    let out = Command::cargo_bin("aerie")
        .unwrap()
        .current_dir(ROOT)
        .arg("repl")
        .args(args)
        .write_stdin(script)
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    (out.status.code().unwrap_or(-1), text)
}

#[test]
fn an_unclosed_list_in_a_script_is_an_error_naming_its_line() {
    let script = ":domain\n(:method (m)\n  () ((!a))\n:plan\n:quit\n";
    let (code, text) = repl_with(&["domains/delivery.jshop"], script);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("aerie> :domain\ndomain delivery"), "{text}");
    let last = text.rsplit("aerie> ").next().unwrap();
    assert!(
        last.starts_with("(:method (m)\naerie::repl::unclosed_list\n"),
        "{text}"
    );
    // (the message is wrapped at 80 columns)
    assert!(
        last.contains("× line 2: a list opened in this entry is never closed: lines 2-5"),
        "{text}"
    );
}

#[test]
fn the_domain_is_loaded_first_whatever_the_order_of_the_files() {
    let (code, text) = repl_with(
        &["problems/delivery.jshop", "domains/delivery.jshop"],
        ":plan\n",
    );
    assert_eq!(code, 0, "{text}");
    let domain = text.find("domain delivery").unwrap();
    let problem = text.find("problem two_trucks").unwrap();
    assert!(domain < problem && text.contains("plan 1 of 1"), "{text}");
    // A problem alone says what is missing.
    let (code, text) = repl_with(&["problems/delivery.jshop"], "");
    assert_eq!(code, 1);
    assert!(text.starts_with("aerie::repl::problem_first\n"), "{text}");
    assert!(
        text.contains("problems/delivery.jshop is a problem, and no domain is loaded"),
        "{text}"
    );
    assert!(
        text.contains(
            "help: load its domain first (`:load DOMAIN`, or `aerie repl DOMAIN PROBLEM`)"
        ),
        "{text}"
    );
}
