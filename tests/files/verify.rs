//! The verifier (`aerie validate`, full decomposition mode, through the library) on the
//! IPC-2002 corpus: JSHOP2's first plan of each of the 289 problems is a decomposition of its
//! problem (the timed SimpleTime plans with their times, as their domains compute them), and
//! for the clean domains (blocks, logistics, Depots STRIPS) so is the `aerie plan --mtp` plan,
//! its starts checked against MTP's timelines. One test per problem and form,
//! `verify::DOMAIN/PROBLEM` and `verify::mtp::DOMAIN/PROBLEM`. Timings: BENCHMARKS.md.

use crate::support::ipc2002::jshop2_text;
use aerie::htn::Planner;
use aerie::syntax::Source;
use aerie::temporal::read;
use aerie::temporal::validate::{Files, Mode, PlanVerdict, Verdict, run};
use libtest_mimic::Trial;
use std::path::Path;

/// The folders whose domain is clean (not already timed): their plans have an `--mtp` form.
const CLEAN: [&str; 3] = ["blocks", "logistic", "depots"];

pub fn trials() -> Vec<Trial> {
    let Some(cases) = crate::ipc2002::cases() else {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/ipc2002");
        return vec![crate::absent("verify", &dir)];
    };
    let mut out = Vec::new();
    for (i, (folder, stem)) in cases.into_iter().enumerate() {
        let name = folder.file_name().unwrap().to_string_lossy().into_owned();
        // Debug builds verify every fifth problem (`cargo test --release` verifies all).
        let skip = cfg!(debug_assertions) && i % 5 != 0;
        let (f, s) = (folder.clone(), stem.clone());
        out.push(
            Trial::test(format!("verify::{name}/{stem}"), move || {
                let plan = std::fs::read_to_string(f.join(format!("expected/{s}.raw")))?;
                verified(&f, &s, &plan, false)
            })
            .with_ignored_flag(skip),
        );
        if CLEAN.contains(&name.as_str()) {
            out.push(
                Trial::test(format!("verify::mtp::{name}/{stem}"), move || {
                    verified(&folder, &stem, &mtp_plan(&folder, &stem), true)
                })
                .with_ignored_flag(skip),
            );
        }
    }
    out
}

/// What `aerie plan --mtp DOMAIN PROBLEM --format jshop2` prints.
fn mtp_plan(folder: &Path, stem: &str) -> String {
    let d = Source::read(folder.join("domain.jshop")).unwrap();
    let p = Source::read(folder.join(format!("{stem}.jshop"))).unwrap();
    let (domain, mtp) = read::domain(&d, true).unwrap_or_else(|e| panic!("{}", e.render()));
    let problem = read::problem(&p, &domain, mtp.as_ref()).unwrap();
    let sol = Planner::new(&domain).solve(&problem).unwrap();
    assert_eq!(sol.plans.len(), 1, "{stem}: one plan under MTP");
    jshop2_text(&problem, &sol)
}

/// Verifies the plan file text `plan` of `folder/stem.jshop` (with `mtp`, as a plan of
/// `aerie plan --mtp`).
fn verified(folder: &Path, stem: &str, plan: &str, mtp: bool) -> Result<(), libtest_mimic::Failed> {
    let d = Source::read(folder.join("domain.jshop"))?;
    let p = Source::read(folder.join(format!("{stem}.jshop")))?;
    let plan = Source::new(format!("{stem}.plan"), plan);
    let files = Files {
        domain: &d,
        problem: &p,
        plan: &plan,
        mtp,
        part: None,
        mode: Mode::Verify,
    };
    let v = run(&files, |_| {}).map_err(|e| e.render())?;
    match v.verdicts.as_slice() {
        [
            PlanVerdict {
                verdict: Verdict::Valid(ok),
                ..
            },
        ] if ok.steps == plan.text.lines().filter(|l| l.starts_with('(')).count() => Ok(()),
        other => Err(format!("{stem}: {other:?}").into()),
    }
}
