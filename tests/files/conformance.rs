//! JSHOP2 conformance: the 21 cases of `../shared/conformance/run`, through the real binaries
//! (`aerie plan` and `examples/jshop2_functions` for the cases with user functions), compared
//! byte for byte with what JSHOP2 printed. Ignored when `../shared` is absent, or for the user
//! function cases when the example is not built (`cargo test` builds it) or older than the
//! library (a stale copy); with `AERIE_REQUIRE_SHARED` set (CI), each of these fails instead. A
//! last case, `conformance::all_21_cases`, checks that the 21 cases are JSHOP2's 21 outputs.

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
    // `cargo test` builds the examples; `cargo test --test files` alone may not have, or may
    // have left a copy built before the library last changed.
    let example = example_problem(&with_fns);
    let mut trials: Vec<Trial> = CASES
        .iter()
        .map(|&(name, dom, prob, n, fns)| {
            let bin = if fns { with_fns.clone() } else { aerie.clone() };
            let dir = dir.clone();
            let unusable = if fns { example.clone() } else { None };
            let required = crate::support::shared::required();
            let ignored = unusable.is_some() && !required;
            Trial::test(format!("conformance::{name}"), move || {
                if let Some(why) = unusable {
                    return Err(why.into());
                }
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
            .with_ignored_flag(ignored)
        })
        .collect();
    trials.push(Trial::test("conformance::all_21_cases", move || {
        let mut outputs: Vec<String> = std::fs::read_dir(dir.join("expected"))
            .map_err(|e| e.to_string())?
            .filter_map(|e| {
                let name = e.ok()?.file_name().into_string().ok()?;
                Some(name.strip_suffix(".raw")?.to_string())
            })
            .collect();
        outputs.sort();
        let mut cases: Vec<String> = CASES.iter().map(|c| c.0.to_string()).collect();
        cases.sort();
        if cases.len() != 21 || cases != outputs {
            return Err(format!("cases {cases:?}, JSHOP2's outputs {outputs:?}").into());
        }
        Ok(())
    }));
    trials
}

/// Why the example `bin` cannot be used (missing, or older than the library it links), if so.
fn example_problem(bin: &Path) -> Option<String> {
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let Some(built) = modified(bin) else {
        return Some(format!(
            "{} is not built: `cargo build --release --examples`",
            bin.display()
        ));
    };
    let lib = bin.parent()?.parent()?.join("libaerie.rlib");
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/jshop2_functions.rs");
    for newer in [lib, source] {
        if modified(&newer).is_some_and(|t| t > built) {
            return Some(format!(
                "{} is older than {}: a stale copy (`cargo build --release --examples`)",
                bin.display(),
                newer.display()
            ));
        }
    }
    None
}
