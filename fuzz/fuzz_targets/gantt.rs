//! Feeds arbitrary bytes to the Gantt chart's JSON reader and draws what it accepts (the body is
//! `tests/support/fuzz_gantt.rs`, which the tests also run on every kept crash).
#![no_main]

include!("../../tests/support/fuzz_gantt.rs");

libfuzzer_sys::fuzz_target!(|data: &[u8]| run(data));
