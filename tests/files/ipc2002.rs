//! The 289 problems of `../shared/benchmarks/ipc2002` (blocks, logistics, depots, and the
//! IPC-2002 temporal Depots, ZenoTravel and Satellite with hand-written MTP), planned through
//! the library with the default (live) `forall`, each compared byte for byte with the first
//! plan JSHOP2 printed. Skipped, with a message, when `../shared` is absent.

use crate::support::ipc2002::{corpus, jshop2_text, plan};
use aerie::htn::ForallMode;
use libtest_mimic::Trial;
use std::path::PathBuf;

/// One test per problem, `ipc2002::DOMAIN/PROBLEM`.
pub fn trials() -> Vec<Trial> {
    let Some(cases) = cases() else {
        return vec![crate::absent(
            "ipc2002",
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/ipc2002"),
        )];
    };
    cases
        .into_iter()
        .enumerate()
        .map(|(i, (folder, stem))| {
            let name = format!(
                "ipc2002::{}/{stem}",
                folder.file_name().unwrap().to_string_lossy()
            );
            Trial::test(name, move || {
                let (_, problem, sol) = plan(&folder, &stem, ForallMode::Live);
                let want = std::fs::read_to_string(folder.join(format!("expected/{stem}.raw")));
                assert_eq!(
                    jshop2_text(&problem, &sol),
                    want.unwrap(),
                    "JSHOP2's first plan"
                );
                Ok(())
            })
            // Debug builds plan every fifth problem (`cargo test --release` plans all).
            .with_ignored_flag(cfg!(debug_assertions) && i % 5 != 0)
        })
        .collect()
}

/// The corpus's problems with an expected plan, `(folder, stem)`, sorted (all 289), or `None`
/// when it is absent.
pub fn cases() -> Option<Vec<(PathBuf, String)>> {
    let dir = corpus()?;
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
    Some(cases)
}
