//! `aerie repl`: an interactive session to plan, query and build domains (`:help` lists the
//! commands), or, with `--batch FILE` or a standard input that is not a terminal, a script of
//! the same entries whose results are printed.
//!
//! Entries are read with the real lexer ([`input`]): an entry goes on over several lines while
//! lists are open, and brackets inside `;` comments do not count.

pub mod commands;
mod editor;
mod error;
pub mod input;
pub mod session;
mod steer;
mod time;

pub use editor::history_path;
pub use error::{ReplError, ReplWarning, Unexplained};
pub use session::{Flow, Session};

use session::say;
use std::io::{IsTerminal, Read};
use std::path::{Path, PathBuf};

/// How a session ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Every entry (and the files loaded first) succeeded.
    Done,
    /// Something failed: a file to load, an entry of a script (a terminal that fails is an
    /// error: [`ReplError::Terminal`]).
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
        let unclosed = ReplError::UnclosedList {
            line: u.line,
            last: u.last,
            open: u.open,
        };
        session.fail(unclosed.into());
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

/// Reads a script: the file `script`, or standard input (as a file, up to the input size
/// limit, UTF-8).
fn read_script(script: Option<&Path>) -> Result<String, crate::Error> {
    if let Some(p) = script {
        return Ok(crate::input::read_to_string(p)?);
    }
    let stdin = "standard input".to_string();
    let max = crate::input::max_size();
    let mut bytes = Vec::new();
    std::io::stdin()
        .take(max.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| crate::input::ReadError::Io {
            path: stdin.clone(),
            error: e.into(),
        })?;
    if bytes.len() as u64 > max {
        return Err(ReplError::StdinTooLarge { max }.into());
    }
    Ok(crate::input::text(&stdin, bytes)?)
}

fn start(
    domain: Option<PathBuf>,
    problem: Option<PathBuf>,
    script: Option<PathBuf>,
    warn: &mut dyn FnMut(ReplWarning),
) -> Result<Outcome, crate::Error> {
    let mut s = Session::new();
    // A domain goes first whatever the order given (`aerie repl PROBLEM DOMAIN` works too).
    let mut files: Vec<PathBuf> = domain.into_iter().chain(problem).collect();
    files.sort_by_key(|p| Session::is_problem_file(p));
    for p in &files {
        if let Err(failed) = s.load(p) {
            s.fail(failed);
        }
    }
    if script.is_some() || !std::io::stdin().is_terminal() {
        let text = read_script(script.as_deref())?;
        return Ok(batch(&mut s, &text));
    }
    editor::interactive(&mut s, warn)?;
    Ok(Outcome::Done)
}

/// `aerie repl [DOMAIN] [PROBLEM] [--batch FILE]`, in a thread with a large stack (deeply
/// recursive axioms, as `aerie plan`). A script that cannot be read is an error (nothing of
/// it has run; the files to load were loaded), as are a terminal that fails under the
/// interactive session ([`ReplError::Terminal`]) and a thread that cannot start; whether an
/// entry of a script failed is the [`Outcome`]. What the interactive session goes on without
/// (its history, Ctrl-C during a search) is handed to `warn` as it happens ([`ReplWarning`]).
pub fn run(
    domain: Option<PathBuf>,
    problem: Option<PathBuf>,
    script: Option<PathBuf>,
    mut warn: impl FnMut(ReplWarning) + Send + 'static,
) -> Result<Outcome, crate::Error> {
    crate::htn::on_deep_stack(crate::htn::DeepThread::Repl, move || {
        start(domain, problem, script, &mut warn)
    })?
}
