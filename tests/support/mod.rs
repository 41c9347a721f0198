//! Helpers shared by the test binaries (each includes this module with `#[path]` and uses a
//! part of it).
#![allow(dead_code)]

pub mod candidates;
pub mod corpus;
pub mod fuzz_gantt;
pub mod fuzz_plan;
pub mod fuzz_read;
pub mod fuzz_repl;
pub mod ipc2002;
pub mod shared;
pub mod svg;
pub mod uav_assembly;
