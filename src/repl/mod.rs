//! `aerie repl`: an interactive session to plan, query and build domains (`:help` lists the
//! commands), or, with `--batch FILE` or a standard input that is not a terminal, a script of
//! the same entries whose results are printed.
//!
//! Entries are read with the real lexer ([`input`]): an entry goes on over several lines while
//! lists are open, and brackets inside `;` comments do not count.

pub mod commands;
mod editor;
pub mod input;
pub mod session;
mod steer;
mod time;

pub use editor::history_path;
pub use session::{Flow, Session};

use session::say;
use std::io::{IsTerminal, Read};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Runs a script: every entry echoed after `aerie> `, then its output. Exit code 1 when an
/// entry failed, as a script runner should.
pub fn batch(session: &mut Session, script: &str) -> ExitCode {
    for (_, entry) in input::entries(script) {
        let mut lines = entry.lines();
        say!("aerie> {}", lines.next().unwrap_or(""));
        for l in lines {
            say!("...... {l}");
        }
        if let Flow::Quit = session.eval(&entry) {
            break;
        }
    }
    if session.failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

fn start(domain: Option<PathBuf>, problem: Option<PathBuf>, script: Option<PathBuf>) -> ExitCode {
    let mut s = Session::new();
    for p in domain.iter().chain(problem.iter()) {
        if let Err(session::Failed(m)) = s.load(p) {
            say!("error: {m}");
            s.failed = true;
        }
    }
    let read = |p: Option<&Path>| -> std::io::Result<String> {
        let mut text = String::new();
        match p {
            Some(p) => text = std::fs::read_to_string(p)?,
            None => {
                std::io::stdin().read_to_string(&mut text)?;
            }
        }
        Ok(text)
    };
    if script.is_some() || !std::io::stdin().is_terminal() {
        return match read(script.as_deref()) {
            Ok(text) => batch(&mut s, &text),
            Err(e) => {
                let name = script.map_or("standard input".into(), |p| p.display().to_string());
                eprintln!("error: cannot read `{name}`: {e}");
                ExitCode::FAILURE
            }
        };
    }
    match editor::interactive(&mut s) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: the terminal failed: {e}");
            ExitCode::FAILURE
        }
    }
}

/// `aerie repl [DOMAIN] [PROBLEM] [--batch FILE]`, in a thread with a large stack (deeply
/// recursive axioms, as `aerie plan`).
pub fn run(domain: Option<PathBuf>, problem: Option<PathBuf>, script: Option<PathBuf>) -> ExitCode {
    let worker = std::thread::Builder::new()
        .name("repl".into())
        .stack_size(1 << 30)
        .spawn(move || start(domain, problem, script));
    match worker.map(|h| h.join()) {
        Ok(Ok(code)) => code,
        _ => {
            eprintln!("error: the REPL thread failed");
            ExitCode::FAILURE
        }
    }
}
