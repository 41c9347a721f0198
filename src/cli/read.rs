//! `aerie check` and `aerie fmt`: read JSHOP2 files, report diagnostics, print canonical form.

use super::Exit;
use aerie::syntax;
use std::io::IsTerminal;
use std::path::PathBuf;

pub fn check(files: &[PathBuf]) -> Exit {
    let color = std::io::stderr().is_terminal();
    let checked = syntax::files::check_files(files);
    let (mut errors, mut warnings) = (0, 0);
    for c in &checked {
        eprint!("{}", c.render(color));
        errors += c.errors();
        warnings += c.warnings();
    }
    eprintln!(
        "checked {} file(s): {errors} error(s), {warnings} warning(s)",
        checked.len()
    );
    if errors > 0 { Exit::Error } else { Exit::Ok }
}

pub fn fmt(file: &PathBuf) -> Exit {
    let color = std::io::stderr().is_terminal();
    let checked = syntax::files::check_files(std::slice::from_ref(file));
    let c = &checked[0];
    match &c.file {
        Some(tree) => {
            print!("{}", syntax::print::file(tree));
            Exit::Ok
        }
        None => {
            eprint!("{}", c.render(color));
            Exit::Error
        }
    }
}
