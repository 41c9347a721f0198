//! The JSHOP2 reader (`aerie::syntax`): parsing, the grammar's examples, limits, the corpora, and
//! printing that round-trips. A new reader test goes into one of these modules; a new fixture
//! file into `tests/fixtures/` (each is its own test in the `files` binary).

mod corpus;
mod diagnostics;
mod format;
mod grammar;
mod lexer;
mod limits;
mod parse;
mod roundtrip;
mod source;
mod suggestions;
