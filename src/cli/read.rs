//! `aerie check` and `aerie fmt`: read JSHOP2 files, report diagnostics, print canonical form.

use super::{Exit, print_error};
use aerie::output::{count, write_atomic};
use aerie::syntax;
use std::io::IsTerminal;
use std::path::PathBuf;

pub fn check(files: &[PathBuf]) -> Exit {
    let color = std::io::stderr().is_terminal();
    let checked = syntax::files::check_files(files);
    let (mut errors, mut warnings, mut notes) = (0, 0, 0);
    for c in &checked {
        eprint!("{}", c.render(color));
        errors += c.errors();
        warnings += c.warnings();
        notes += c.notes();
    }
    let notes = match notes {
        0 => String::new(),
        n => format!(", {}", count(n, "note")),
    };
    eprintln!(
        "checked {}: {}, {}{notes}",
        count(checked.len(), "file"),
        count(errors, "error"),
        count(warnings, "warning")
    );
    if errors > 0 { Exit::Error } else { Exit::Ok }
}

/// What `aerie fmt` does with the formatted text.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum FmtMode {
    /// Print every file, formatted, to standard output.
    Print,
    /// Change nothing; name the files that are not formatted (exit 1 if any).
    Check,
    /// Rewrite the files that are not formatted, each atomically.
    Write,
}

/// `aerie fmt FILES...`: canonical layout with the comments and blank lines kept. A file with
/// syntax errors is reported and left alone (exit 1).
pub fn fmt(files: &[PathBuf], mode: FmtMode) -> Exit {
    let mut failed = false;
    let mut unformatted = 0;
    for path in files {
        let source = match syntax::Source::read(path) {
            Ok(s) => s,
            Err(d) => {
                let empty = syntax::Source::new(path.display().to_string(), "");
                print_error(&syntax::Diagnostics::new(empty, vec![d]).into());
                failed = true;
                continue;
            }
        };
        let parsed = syntax::parse(&source);
        let Some(tree) = parsed.file.as_ref().filter(|_| !parsed.has_errors()) else {
            let errors: Vec<_> = parsed
                .diagnostics
                .into_iter()
                .filter(|d| d.is_error())
                .collect();
            print_error(&syntax::Diagnostics::new(source, errors).into());
            failed = true;
            continue;
        };
        let text = syntax::print::formatted(tree, &source.text);
        // The layout may move text, never change what it means: checked before anything is
        // written.
        let again = syntax::parse(&syntax::Source::new(source.name.clone(), text.as_str()));
        let same = again
            .file
            .as_ref()
            .is_some_and(|t| syntax::print::file(t) == syntax::print::file(tree));
        if !same {
            eprintln!(
                "{}: the formatted text reads differently (a bug in `aerie fmt`); left as it is",
                source.name
            );
            failed = true;
            continue;
        }
        match mode {
            FmtMode::Print => print!("{text}"),
            FmtMode::Check if *text != *source.text => {
                eprintln!("{}: not formatted", source.name);
                unformatted += 1;
            }
            FmtMode::Write if *text != *source.text => {
                match write_atomic(path, text.as_bytes(), &[]) {
                    Ok(()) => eprintln!("{}: formatted", source.name),
                    Err(e) => {
                        print_error(&e.into());
                        failed = true;
                    }
                }
            }
            FmtMode::Check | FmtMode::Write => {}
        }
    }
    if mode == FmtMode::Check && unformatted > 0 {
        eprintln!(
            "{unformatted} of {} not formatted: `aerie fmt --write` formats them",
            count(files.len(), "file")
        );
    }
    if failed || unformatted > 0 {
        Exit::Error
    } else {
        Exit::Ok
    }
}
