//! One test per file: every fixture, regression domain, JSHOP2 conformance case and IPC-2002
//! problem is its own test case (named `KIND::NAME`, filtered like any test:
//! `cargo test --release --test files -- ipc2002::depots`), so the first failure hides none of
//! the others. Cases of the corpora in `../shared` are ignored, with their reason, when it is
//! absent.
//!
//! A new fixture is a new file (`tests/fixtures/valid`, `tests/fixtures/invalid`) or folder
//! (`tests/domains/FEATURE/`); nothing here lists them.

#[path = "../support/mod.rs"]
mod support;

mod api;
mod codes;
mod conformance;
mod features;
mod ipc2002;
mod syntax;
mod verify;

use libtest_mimic::{Arguments, Trial};

fn main() {
    let args = Arguments::from_args();
    let mut trials: Vec<Trial> = Vec::new();
    trials.extend(syntax::trials());
    trials.extend(codes::trials());
    trials.extend(api::trials());
    trials.extend(features::trials());
    trials.extend(conformance::trials());
    trials.extend(ipc2002::trials());
    trials.extend(verify::trials());
    libtest_mimic::run(&args, trials).exit();
}

/// A test case standing for a corpus that is absent: ignored (counted in the summary), the
/// reason in its name; failed when `AERIE_REQUIRE_SHARED` is set (CI).
pub fn absent(kind: &str, what: &std::path::Path) -> Trial {
    let name = format!("{kind}::absent: {}", what.display());
    if support::shared::required() {
        let why = format!(
            "{} is absent, and {} is set",
            what.display(),
            support::shared::REQUIRE
        );
        return Trial::test(name, move || Err(why.into()));
    }
    Trial::test(name, || Ok(())).with_ignored_flag(true)
}
