//! Feeds a domain and a problem (separated by a NUL byte) to the planner under small limits;
//! what is checked is in `tests/support/fuzz_plan.rs`, which the tests also run on every input
//! the fuzzer broke (`tests/fixtures/fuzz_plan/`).
#![no_main]

#[path = "../../tests/support/fuzz_plan.rs"]
mod fuzz_plan;

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_plan::check(data));
