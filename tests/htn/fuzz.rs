//! The planner's fuzz target's checks (`tests/support/fuzz_plan.rs`) on its seeds and on every
//! input the fuzzer broke (`tests/fixtures/fuzz_plan/`).

use std::path::Path;

fn inputs(dir: &str) -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_none_or(|x| x != "md"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_seed_and_every_input_the_fuzzer_broke_plans_cleanly() {
    let seeds = inputs("fuzz/seeds/plan");
    assert!(seeds.len() >= 20, "{} seeds", seeds.len());
    for path in seeds.iter().chain(&inputs("tests/fixtures/fuzz_plan")) {
        let bytes = std::fs::read(path).unwrap();
        let r = std::panic::catch_unwind(|| crate::support::fuzz_plan::check(&bytes));
        assert!(
            r.is_ok(),
            "{} fails the planner fuzz target",
            path.display()
        );
    }
}
