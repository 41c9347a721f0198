//! Helpers shared by the test binaries (each includes this module with `#[path]` and uses a
//! part of it).
#![allow(dead_code)]

pub mod corpus;
pub mod ipc2002;
pub mod svg;
pub mod uav_assembly;
