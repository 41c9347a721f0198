//! `aerie check` and `aerie fmt`: read JSHOP2 files, report diagnostics, print canonical form.

use aerie::syntax;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

pub fn check(files: &[PathBuf]) -> ExitCode {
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
        n => format!(", {n} note(s)"),
    };
    eprintln!(
        "checked {} file(s): {errors} error(s), {warnings} warning(s){notes}",
        checked.len()
    );
    if errors > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

pub fn fmt(file: &PathBuf) -> ExitCode {
    let color = std::io::stderr().is_terminal();
    let checked = syntax::files::check_files(std::slice::from_ref(file));
    let c = &checked[0];
    match &c.file {
        Some(tree) => {
            print!("{}", syntax::print::file(tree));
            ExitCode::SUCCESS
        }
        None => {
            eprint!("{}", c.render(color));
            ExitCode::FAILURE
        }
    }
}
