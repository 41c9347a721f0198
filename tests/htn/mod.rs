//! The interpreter (`aerie::htn`) through its library API: deep searches, plan inspection, errors,
//! the IPC-2002 Satellite domain, planning on several threads. A domain pinning one feature's
//! enumeration order goes into `tests/domains/FEATURE/` instead (each is its own test in the
//! `files` binary).

mod atoms;
mod builtins;
mod deep;
mod errors;
mod fuzz;
mod inspect;
mod limits;
mod props;
mod queries;
mod satellite;
mod sort_by;
mod state;
mod tables;
mod terms;
mod threads;
mod unify;
