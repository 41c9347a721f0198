//! The `aerie` binary, one module per subcommand: arguments, output and exit codes.

mod allocate;
mod assemble;
mod check;
mod exit_codes;
mod fmt;
mod plan;
