//! The file sets the reader's tests run on.

use std::path::{Path, PathBuf};

/// The JSHOP2 examples: every file in the case folders of `../shared/conformance/jshop2/`
/// (they have no extension), without `expected/`.
pub fn conformance() -> Option<Vec<PathBuf>> {
    files("../shared/conformance/jshop2", |p| {
        p.extension().is_none() && !p.components().any(|c| c.as_os_str() == "expected")
    })
}

/// The folder of the JSHOP2 examples, `../shared/conformance/jshop2` (skipped without it, as
/// [`super::shared::require`] says; the benchmarks use it too).
pub fn conformance_dir() -> Option<PathBuf> {
    super::shared::require(super::root().join("../shared/conformance/jshop2"))
}

/// The `.jshop` domains and problems of `../shared/benchmarks/ipc2002/*/`.
pub fn benchmarks() -> Option<Vec<PathBuf>> {
    files("../shared/benchmarks/ipc2002", is_jshop)
}

/// The `.jshop` files under one of our own folders (`domains`, `tests/fixtures/valid`, ...);
/// empty when the folder does not exist yet.
pub fn own(dir: &str) -> Vec<PathBuf> {
    files(dir, is_jshop).unwrap_or_default()
}

fn is_jshop(p: &Path) -> bool {
    p.extension().is_some_and(|e| e == "jshop")
}

/// The files under `dir` (relative to the crate root) that `keep` selects, sorted; `None` (with
/// a message) when the folder is absent.
fn files(dir: &str, keep: impl Fn(&Path) -> bool) -> Option<Vec<PathBuf>> {
    let root = super::root().join(dir);
    if dir.starts_with("../shared") {
        super::shared::require(&root)?;
    } else if !root.is_dir() {
        return None;
    }
    let found = walk(&root)
        .into_iter()
        .filter(|p| keep(p.strip_prefix(&root).unwrap()))
        .collect();
    Some(found)
}

/// Every file under `dir` (an absolute path), recursively, sorted.
pub fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                found.push(path);
            }
        }
    }
    found.sort();
    found
}
