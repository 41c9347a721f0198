//! Aerie: an HTN planning engine (an interpreter for the SHOP2/JSHOP2 language that gives
//! JSHOP2's plans byte for byte) and a mission planner for teams of aerial robots that build
//! structures.
//!
//! The stages, in the order data flows through them (each one module, one entry point, plain
//! data in and out; a stage uses only the stages before it):
//!
//! | stage | what it does | entry point |
//! |---|---|---|
//! | [`syntax`] | reads, checks and formats JSHOP2 domains and problems | [`syntax::parse_domain`] |
//! | [`htn`] | plans with them, exactly as JSHOP2 does | [`htn::Planner::solve`] |
//! | [`temporal`] | Multi-Timeline Preprocessing, schedules, plan validation | [`temporal::mtp::domain`] |
//! | [`scene`] | the structure, its locations and the fleet (TOML) | [`scene::load`] |
//! | [`assembly`] | a stability-checked, partially ordered assembly plan | [`assembly::plan`] |
//! | [`allocation`] | which UAV carries which part | [`allocation::solve`] |
//! | [`mission`] | the whole pipeline: scene to timed plan, schedule and Gantt chart | [`mission::run`] |
//! | [`report`] | figures drawn from plans | [`report::gantt::svg`] |
//! | [`repl`] | the interactive session | [`repl::run`] |
//!
//! ```text
//! JSHOP2 text -> syntax -> htn -> temporal -> mission -> report
//! scene TOML  -> scene  -> assembly -> allocation -^
//! ```
//!
//! Beside the stages: files are read through [`input`] (regular files under a size limit) and
//! written through [`output`] (never over an input, each atomically); [`memory`] is the memory
//! budget a long search keeps to ([`memory::MemoryLimit`]: the planners stop with a limit
//! error rather than the allocator aborting the process). Every stage's error converts into
//! [`Error`] ([`error`]: stable code, spans, help; [`Error::render`]).
//! The library prints nothing: the `aerie` binary (`src/cli/`) owns arguments, output and exit
//! codes. CONTRIBUTING.md in the repository is the developer guide (module map, where tests go).

pub mod allocation;
pub mod assembly;
pub mod error;
pub use error::{Error, ErrorKind};
pub mod htn;
pub mod input;
pub mod memory;
pub mod mission;
pub mod output;
pub mod repl;
pub mod report;
pub mod scene;
pub mod syntax;
pub mod temporal;
