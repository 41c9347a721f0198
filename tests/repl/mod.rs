//! The REPL: batch scripts and standard input (`batch`) and a real terminal (`pty`). Golden
//! scripts (`tests/repl/*.repl`) are each their own test in the `files` binary.

mod batch;
mod codes;
mod fuzz;
mod hostile;
mod input;
pub mod pty;
