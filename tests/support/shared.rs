//! What tests need from outside the repository: `../shared` (JSHOP2's examples with their
//! outputs, the IPC-2002 corpus) and built examples. A test asks with [`require`]; when the thing
//! is absent it is skipped with a line `SKIPPED: ...` written straight to the terminal (not
//! captured by the test harness, so every skip shows in the output of `cargo test`), unless
//! `AERIE_REQUIRE_SHARED` is set (`.ci/run` sets it): then a missing folder or file fails the
//! test.

use std::io::Write;
use std::path::{Path, PathBuf};

/// The variable that makes every test needing `../shared` or a built example fail without it.
pub const REQUIRE: &str = "AERIE_REQUIRE_SHARED";

/// Whether missing test inputs fail the tests (CI) rather than skip them.
pub fn required() -> bool {
    std::env::var_os(REQUIRE).is_some_and(|v| !v.is_empty() && v != "0")
}

/// `path` if it exists; else `None` after a `SKIPPED` line, or a panic when [`required`].
#[track_caller]
pub fn require(path: impl AsRef<Path>) -> Option<PathBuf> {
    let path = path.as_ref();
    if path.exists() {
        return Some(path.to_path_buf());
    }
    assert!(
        !required(),
        "{} is absent, and {REQUIRE} is set: the tests that need it cannot run",
        path.display()
    );
    skipped(&format!("{} is absent", path.display()));
    None
}

/// Writes `SKIPPED: why (at FILE:LINE)` to the process's standard error, past the harness's
/// capture.
#[track_caller]
pub fn skipped(why: &str) {
    let at = std::panic::Location::caller();
    let line = format!("SKIPPED: {why} (test at {}:{})\n", at.file(), at.line());
    let _ = std::io::stderr().lock().write_all(line.as_bytes());
}
