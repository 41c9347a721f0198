//! Every integration test but the fixture files' (`tests/files/`), in one binary: one test
//! binary links the library and the physics engine once, where a binary per stage linked and
//! monomorphised them once each. Each stage keeps its folder, `tests/STAGE/mod.rs` declaring its
//! modules; run one stage with `cargo test --release --test stages STAGE::` (e.g. `htn::`).

#[path = "../support/mod.rs"]
mod support;

#[path = "../error/mod.rs"]
mod error;

#[path = "../input/mod.rs"]
mod input;

#[path = "../syntax/mod.rs"]
mod syntax;

#[path = "../htn/mod.rs"]
mod htn;

#[path = "../temporal/mod.rs"]
mod temporal;

#[path = "../scene/mod.rs"]
mod scene;

#[path = "../assembly/mod.rs"]
mod assembly;

#[path = "../allocation/mod.rs"]
mod allocation;

#[path = "../mission/mod.rs"]
mod mission;

#[path = "../report/mod.rs"]
mod report;

#[path = "../repl/mod.rs"]
mod repl;

#[path = "../cli/mod.rs"]
mod cli;
