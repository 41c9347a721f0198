//! The JSHOP2 reader: lexer and parser (nom), syntax tree, diagnostics, pretty-printer.

pub mod ast;
