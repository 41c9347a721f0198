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

/// How a session ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Every entry (and the files loaded first) succeeded.
    Done,
    /// Something failed: a file to load, an entry of a script, the terminal.
    Failed,
}

/// Runs a script: every entry echoed after `aerie> `, then its output; [`Outcome::Failed`]
/// when an entry failed, so that a script runner can say so. A last entry whose lists are never
/// closed is not run: an error names its line and the lines it took in.
pub fn batch(session: &mut Session, script: &str) -> Outcome {
    let split = input::split(script);
    let mut quit = false;
    for (_, entry) in &split.entries {
        echo(entry);
        if let Flow::Quit = session.eval(entry) {
            quit = true;
            break;
        }
    }
    if let (Some(u), false) = (&split.unclosed, quit) {
        say!("aerie> {}", input::excerpt(&u.text));
        say!(
            "error: line {}: {} never closed: lines {}-{} (the rest of the script) were read as \
             part of this entry, which was not run",
            u.line,
            if u.open == 1 {
                "a list opened in this entry is".to_string()
            } else {
                format!("{} lists opened in this entry are", u.open)
            },
            u.line,
            u.last
        );
        session.failed = true;
    }
    if session.failed {
        Outcome::Failed
    } else {
        Outcome::Done
    }
}

/// Echoes an entry of a script: its first line after `aerie> `, the next ones after `...... `,
/// at most [`input::ECHO_LINES`] lines of at most [`input::ECHO_BYTES`] bytes each
/// ([`input::excerpt`]), then how many lines were left out.
fn echo(entry: &str) {
    let mut lines = entry.lines();
    say!("aerie> {}", input::excerpt(lines.next().unwrap_or("")));
    for l in lines.by_ref().take(input::ECHO_LINES - 1) {
        say!("...... {}", input::excerpt(l));
    }
    let more = lines.count();
    if more > 0 {
        say!("...... ({more} more lines)");
    }
}

fn start(domain: Option<PathBuf>, problem: Option<PathBuf>, script: Option<PathBuf>) -> Outcome {
    let mut s = Session::new();
    // A domain goes first whatever the order given (`aerie repl PROBLEM DOMAIN` works too).
    let mut files: Vec<PathBuf> = domain.into_iter().chain(problem).collect();
    files.sort_by_key(|p| Session::is_problem_file(p));
    for p in &files {
        if let Err(failed) = s.load(p) {
            s.fail(failed);
        }
    }
    let read = |p: Option<&Path>| -> Result<String, String> {
        let mut text = String::new();
        match p {
            Some(p) => text = crate::input::read_to_string(p).map_err(|e| e.reason())?,
            None => {
                let max = crate::input::max_size();
                std::io::stdin()
                    .take(max.saturating_add(1))
                    .read_to_string(&mut text)
                    .map_err(|e| e.to_string())?;
                if text.len() as u64 > max {
                    return Err(format!("over the input size limit of {max} bytes"));
                }
            }
        }
        Ok(text)
    };
    if script.is_some() || !std::io::stdin().is_terminal() {
        return match read(script.as_deref()) {
            Ok(text) => batch(&mut s, &text),
            Err(e) => {
                let name = script.map_or("standard input".into(), |p| p.display().to_string());
                let message = format!("cannot read `{name}`: {e}");
                eprintln!("error: {}", crate::syntax::visible(&message));
                Outcome::Failed
            }
        };
    }
    match editor::interactive(&mut s) {
        Ok(()) => Outcome::Done,
        Err(e) => {
            eprintln!("error: the terminal failed: {e}");
            Outcome::Failed
        }
    }
}

/// `aerie repl [DOMAIN] [PROBLEM] [--batch FILE]`, in a thread with a large stack (deeply
/// recursive axioms, as `aerie plan`).
pub fn run(domain: Option<PathBuf>, problem: Option<PathBuf>, script: Option<PathBuf>) -> Outcome {
    crate::htn::on_deep_stack("REPL", move || start(domain, problem, script)).unwrap_or_else(|e| {
        let shown = crate::Error::from(e).render(std::io::stderr().is_terminal());
        eprint!("{shown}");
        Outcome::Failed
    })
}
