//! The `aerie` binary, one module per subcommand: arguments, output and exit codes.

mod allocate;
mod allocate_limits;
mod assemble;
mod check;
mod codes_plan;
mod codes_report;
mod codes_scene;
mod codes_temporal;
mod exit_codes;
mod fleets;
mod fmt;
mod hunt;
mod inputs;
mod interrupt;
mod numbers;
mod plan;
mod plan_limits;
mod readback;
mod readme;
mod requests;
mod run;
mod safety;
mod validate;
mod validate_files;
