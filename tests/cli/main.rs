//! The `aerie` binary, one module per subcommand: arguments, output and exit codes.

mod assemble;
mod check;
mod fmt;
mod plan;
