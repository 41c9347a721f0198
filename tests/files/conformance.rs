//! JSHOP2 conformance: the 21 cases of `../shared/conformance/run`, through the real binaries
//! (`aerie plan` and `examples/jshop2_functions` for the cases with user functions), compared
//! byte for byte with what JSHOP2 printed. Skipped, with a message, when `../shared` is absent.

use libtest_mimic::Trial;
use std::path::{Path, PathBuf};
use std::process::Command;

const CASES: &[(&str, &str, &str, &str, bool)] = &[
    ("basic", "basic/basic", "basic/problem", "1", false),
    ("basic_ra", "basic/basic", "basic/problem", "all", false),
    ("blocks", "blocks/blocks", "blocks/problem", "1", false),
    ("blocks_r3", "blocks/blocks", "blocks/problem", "3", false),
    (
        "smallproblem",
        "blocks/blocks",
        "blocks/smallproblem",
        "all",
        false,
    ),
    ("forall", "forall/forall", "forall/problem", "all", false),
    (
        "foralltest",
        "foralltest/forall",
        "foralltest/problem",
        "1",
        false,
    ),
    (
        "freecell",
        "freecell/freecell",
        "freecell/problem",
        "1",
        true,
    ),
    (
        "freecell_r3",
        "freecell/freecell",
        "freecell/problem",
        "3",
        true,
    ),
    (
        "logistics",
        "logistics/logistics",
        "logistics/problem",
        "1",
        false,
    ),
    (
        "logistics_r3",
        "logistics/logistics",
        "logistics/problem",
        "3",
        false,
    ),
    (
        "logistics_r100",
        "logistics/logistics",
        "logistics/problem",
        "100",
        false,
    ),
    ("madrts", "madrts/madrts", "madrts/problem", "all", false),
    (
        "oldblocks",
        "oldblocks/oldblocks",
        "oldblocks/problem",
        "1",
        false,
    ),
    (
        "oldblocks_ra",
        "oldblocks/oldblocks",
        "oldblocks/problem",
        "all",
        false,
    ),
    (
        "propagation",
        "propagation/propagation",
        "propagation/problem",
        "1",
        false,
    ),
    (
        "propagation_ra",
        "propagation/propagation",
        "propagation/problem",
        "all",
        false,
    ),
    ("rover", "rover/rover", "rover/problem", "1", false),
    ("rover_r3", "rover/rover", "rover/problem", "3", false),
    ("test", "test/test", "test/problem", "12", true),
    ("test_ra", "test/test", "test/problem", "all", true),
];

/// One test per case, `conformance::NAME`.
pub fn trials() -> Vec<Trial> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/conformance/jshop2");
    if !dir.is_dir() {
        return vec![crate::absent("conformance", &dir)];
    }
    let aerie = PathBuf::from(env!("CARGO_BIN_EXE_aerie"));
    let with_fns = aerie.parent().unwrap().join("examples/jshop2_functions");
    CASES
        .iter()
        .map(|&(name, dom, prob, n, fns)| {
            let bin = if fns { with_fns.clone() } else { aerie.clone() };
            let dir = dir.clone();
            // `cargo test` builds the examples; `cargo test --test files` alone may not have.
            let missing = !bin.exists();
            Trial::test(format!("conformance::{name}"), move || {
                let out = Command::new(&bin)
                    .arg("plan")
                    .arg(dir.join(dom))
                    .arg(dir.join(prob))
                    .args(["--plans", n, "--format", "jshop2"])
                    .output()
                    .unwrap();
                let want = std::fs::read(dir.join("expected").join(format!("{name}.raw"))).unwrap();
                assert!(
                    out.status.success(),
                    "{}",
                    String::from_utf8_lossy(&out.stderr)
                );
                assert_eq!(
                    String::from_utf8_lossy(&out.stdout),
                    String::from_utf8_lossy(&want),
                    "{name} differs from JSHOP2"
                );
                Ok(())
            })
            .with_ignored_flag(missing)
        })
        .collect()
}
