//! Feeds arbitrary text to the REPL's line handling: entries split with the lexer, coloured and
//! evaluated by a session (the body is `tests/support/fuzz_repl.rs`, which the tests also run on
//! every kept crash).
#![no_main]

include!("../../tests/support/fuzz_repl.rs");

libfuzzer_sys::fuzz_target!(|data: &[u8]| run(data));
