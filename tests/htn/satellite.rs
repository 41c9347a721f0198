//! Satellite (IPC-2002 SimpleTime, hand-written MTP): `!!retract-node-task` deletes, with a
//! `forall`, the `node-task` atoms it iterates. JSHOP2's live iteration removes only every other
//! one, so the default (live) plans take some images twice, exactly as JSHOP2's do; with
//! `--forall snapshot` every wanted image is taken exactly once. Skipped, with a message, when
//! `../shared` is absent.

use crate::support::ipc2002::{corpus, jshop2_text, plan};
use aerie::htn::ForallMode;
use assert_cmd::Command;
use std::collections::BTreeMap;

/// The `(have_image DIRECTION MODE)` goals of a problem's task list.
fn goals(text: &str) -> Vec<(String, String)> {
    text.match_indices("(have_image ")
        .map(|(i, m)| {
            let rest = &text[i + m.len()..];
            let args: Vec<&str> = rest[..rest.find(')').unwrap()].split_whitespace().collect();
            (args[0].to_string(), args[1].to_string())
        })
        .collect()
}

/// How many times each (direction, mode) is imaged by a printed plan's `!take_image` steps
/// (`(!take_image SATELLITE DIRECTION INSTRUMENT MODE START DURATION)`).
fn images(plan: &str) -> BTreeMap<(String, String), usize> {
    let mut n = BTreeMap::new();
    for line in plan.lines().filter(|l| l.starts_with("(!take_image ")) {
        let a: Vec<&str> = line
            .trim_matches(|c| c == '(' || c == ')')
            .split(' ')
            .collect();
        *n.entry((a[2].to_string(), a[4].to_string())).or_insert(0) += 1;
    }
    n
}

const PROBLEMS: [&str; 2] = ["easy-p03", "hard-p05"];

#[test]
fn with_snapshot_forall_every_image_is_taken_once() {
    let Some(dir) = corpus() else { return };
    let dir = dir.join("satellite-simpletime");
    for stem in PROBLEMS {
        let wanted = goals(&std::fs::read_to_string(dir.join(format!("{stem}.jshop"))).unwrap());
        assert!(wanted.len() >= 4, "{stem}: goals {wanted:?}");
        let (_, problem, sol) = plan(&dir, stem, ForallMode::Snapshot);
        let taken = images(&jshop2_text(&problem, &sol));
        let want: BTreeMap<_, _> = wanted.into_iter().map(|g| (g, 1)).collect();
        assert_eq!(taken, want, "{stem}: images taken, by (direction, mode)");
    }
}

#[test]
fn live_forall_repeats_images_as_jshop2_does() {
    let Some(dir) = corpus() else { return };
    let dir = dir.join("satellite-simpletime");
    for stem in PROBLEMS {
        let (_, problem, sol) = plan(&dir, stem, ForallMode::Live);
        let text = jshop2_text(&problem, &sol);
        let expected = std::fs::read_to_string(dir.join(format!("expected/{stem}.raw"))).unwrap();
        assert_eq!(text, expected, "{stem}: live plan differs from JSHOP2's");
        let taken = images(&text);
        assert!(taken.values().any(|&n| n > 1), "{stem}: {taken:?}");
    }
}

#[test]
fn the_cli_flag_selects_snapshot_semantics() {
    let Some(dir) = corpus() else { return };
    let dir = dir.join("satellite-simpletime");
    let (_, problem, sol) = plan(&dir, PROBLEMS[0], ForallMode::Snapshot);
    let out = Command::cargo_bin("aerie")
        .unwrap()
        .arg("plan")
        .arg(dir.join("domain.jshop"))
        .arg(dir.join(format!("{}.jshop", PROBLEMS[0])))
        .args(["--format", "jshop2", "--forall", "snapshot"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(
        String::from_utf8(out.stdout).unwrap(),
        jshop2_text(&problem, &sol)
    );
    Command::cargo_bin("aerie")
        .unwrap()
        .args(["plan", "d", "p", "--forall", "sometimes"])
        .assert()
        .code(2);
}

#[test]
fn aerie_check_warns_about_the_forall_that_deletes_what_it_iterates() {
    let Some(dir) = corpus() else { return };
    let out = Command::cargo_bin("aerie")
        .unwrap()
        .arg("check")
        .arg(dir.join("satellite-simpletime/domain.jshop"))
        .output()
        .unwrap();
    assert!(out.status.success(), "warnings only");
    let text =
        String::from_utf8_lossy(&out.stderr).to_string() + &String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("aerie::check::forall_deletes_iterated"),
        "{text}"
    );
    assert!(
        text.contains("deletes `node-task` atoms while iterating over them"),
        "{text}"
    );
    assert!(
        text.contains("domain.jshop:51:"),
        "the span of !!retract-node-task's forall: {text}"
    );
}
