//! Every input the `gantt` fuzz target kept (a crash, a hang or an interesting case) in
//! `tests/fixtures/fuzz_gantt/`, run again through the target's own body.

use std::path::Path;

#[test]
fn kept_gantt_fuzz_inputs_stay_fixed() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fuzz_gantt");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        crate::support::fuzz_gantt::run(&std::fs::read(&path).unwrap());
        n += 1;
    }
    assert!(n > 0, "no inputs in {}", dir.display());
}
