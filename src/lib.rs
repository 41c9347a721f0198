//! Aerie: an HTN planning engine (an interpreter for the SHOP2/JSHOP2 language) and a mission
//! planner for teams of aerial robots that build structures.
//!
//! Stages (see `../shared/DESIGN.md`): [`syntax`] reads JSHOP2 domains and problems,
//! [`htn`] plans with them, [`assembly`] turns a 3D structure into a partially ordered assembly
//! plan, [`allocation`] assigns its parts to the UAVs.

pub mod allocation;
pub mod assembly;
pub mod error;
pub mod htn;
pub mod input;
pub mod mission;
pub mod output;
pub mod repl;
pub mod report;
pub mod scene;
pub mod syntax;
pub mod temporal;
