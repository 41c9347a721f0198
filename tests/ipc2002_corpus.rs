//! The 289 problems of `../shared/benchmarks/ipc2002` (blocks, logistics, depots, and the
//! IPC-2002 temporal Depots, ZenoTravel and Satellite with hand-written MTP), planned through
//! the library with the default (live) `forall`, each compared byte for byte with the first
//! plan JSHOP2 printed. Debug builds plan every fifth problem (the README's `cargo test
//! --release` plans all). Skipped, with a message, when `../shared` is absent.

mod ipc2002_support;

use aerie::htn::ForallMode;
use ipc2002_support::{corpus, jshop2_text, plan};
use rayon::prelude::*;

#[test]
fn every_problem_gives_jshop2s_first_plan() {
    let Some(dir) = corpus() else { return };
    let mut cases = Vec::new();
    for folder in std::fs::read_dir(&dir).unwrap() {
        let folder = folder.unwrap().path();
        if !folder.join("domain.jshop").is_file() {
            continue;
        }
        for f in std::fs::read_dir(&folder).unwrap() {
            let stem = f
                .unwrap()
                .path()
                .file_stem()
                .unwrap()
                .to_string_lossy()
                .into_owned();
            if stem != "domain" && folder.join(format!("expected/{stem}.raw")).is_file() {
                cases.push((folder.clone(), stem));
            }
        }
    }
    cases.sort();
    assert_eq!(cases.len(), 289, "problems with an expected plan");
    if cfg!(debug_assertions) {
        eprintln!("debug build: planning every fifth problem");
        cases = cases.into_iter().step_by(5).collect();
    }
    let failed: Vec<String> = cases
        .par_iter()
        .filter_map(|(folder, stem)| {
            let (_, problem, sol) = plan(folder, stem, ForallMode::Live);
            let want = std::fs::read_to_string(folder.join(format!("expected/{stem}.raw")));
            let name = format!("{}/{stem}", folder.file_name().unwrap().to_string_lossy());
            (jshop2_text(&problem, &sol) != want.unwrap()).then_some(name)
        })
        .collect();
    assert!(
        failed.is_empty(),
        "plans differing from JSHOP2's: {failed:?}"
    );
}
