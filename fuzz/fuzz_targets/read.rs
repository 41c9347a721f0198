//! Feeds arbitrary bytes to the reader; what is checked is in `tests/support/fuzz_read.rs`,
//! which the tests also run on every crash found (`tests/fixtures/fuzz/`).
#![no_main]

#[path = "../../tests/support/fuzz_read.rs"]
mod fuzz_read;

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_read::check(data));
