//! The interactive loop on rustyline: history in the user's data directory, multi-line entries
//! and colours decided by the real lexer, completion of commands, file names and the names of
//! the domain and problem; Ctrl-C cancels the input at the prompt or a running search, Ctrl-D
//! leaves.
//!
//! Control characters never reach the terminal from the input line: pasted ones are shown as
//! control pictures (`␇`, `␛`; `input::highlight`), quoted insert (Ctrl-V, Ctrl-Q), the one
//! way to type a raw ESC, is off, and history entries and file names are recalled or completed
//! with their control characters as pictures or not at all. Nor do the invisible ones (bidi
//! controls, zero-width characters) that could reorder or hide the line: they are left out,
//! the character after each is marked, and a note after the entry names them
//! (`(invisible: \u{202e} at col 4)`).

use super::input;
use super::session::{Flow, Session, say};
use super::{ReplError, ReplWarning};
use rustyline::completion::{Completer, FilenameCompleter, Pair};
use rustyline::error::ReadlineError;
use rustyline::highlight::{CmdKind, Highlighter};
use rustyline::hint::{Hint, Hinter};
use rustyline::history::FileHistory;
use rustyline::validate::{ValidationContext, ValidationResult, Validator};
use rustyline::{Cmd, Config, Context, Editor, GraphemeClusterMode, Helper, KeyEvent};
use std::borrow::Cow;
use std::cell::RefCell;
use std::path::PathBuf;
use std::rc::Rc;
use std::sync::atomic::Ordering;

/// Where the history is kept: `$XDG_DATA_HOME/aerie/history` (or the platform's data folder).
pub fn history_path() -> Option<PathBuf> {
    dirs::data_dir().map(|d| d.join("aerie").join("history"))
}

#[derive(Helper)]
struct ReplHelper {
    files: FilenameCompleter,
    /// Commands and the names of the session, refreshed after every entry.
    words: Rc<RefCell<Vec<String>>>,
}

impl Completer for ReplHelper {
    type Candidate = Pair;

    fn complete(
        &self,
        line: &str,
        pos: usize,
        ctx: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<Pair>)> {
        let before = &line[..pos];
        let t = before.trim_start();
        if [":load ", ":save "].iter().any(|c| t.starts_with(c)) {
            let (start, mut found) = self.files.complete(line, pos, ctx)?;
            found.retain(|p| !p.replacement.chars().any(crate::syntax::hidden));
            return Ok((start, found));
        }
        let start = before
            .rfind(|c: char| c.is_whitespace() || c == '(' || c == ')')
            .map_or(0, |i| i + 1);
        let word = &before[start..];
        if word.is_empty() {
            return Ok((pos, Vec::new()));
        }
        let found = self
            .words
            .borrow()
            .iter()
            .filter(|w| w.starts_with(word))
            .map(|w| Pair {
                display: w.clone(),
                replacement: w.clone(),
            })
            .collect();
        Ok((start, found))
    }
}

/// The note after an entry that holds invisible characters (`input::invisible_note`): shown,
/// never inserted (a hint's completion would put it into the line on Right or End).
struct Note(String);

impl Hint for Note {
    fn display(&self) -> &str {
        &self.0
    }

    fn completion(&self) -> Option<&str> {
        None
    }
}

impl Hinter for ReplHelper {
    type Hint = Note;

    fn hint(&self, line: &str, _pos: usize, _ctx: &Context<'_>) -> Option<Note> {
        input::invisible_note(line).map(Note)
    }
}

impl Highlighter for ReplHelper {
    fn highlight<'l>(&self, line: &'l str, _pos: usize) -> Cow<'l, str> {
        Cow::Owned(input::highlight(line))
    }

    fn highlight_hint<'h>(&self, hint: &'h str) -> Cow<'h, str> {
        Cow::Owned(format!("\x1b[1;31m{hint}\x1b[0m"))
    }

    /// Every edit redraws the line (its colours), a move of the cursor alone does not: the
    /// picture does not depend on where the cursor is, and rustyline redraws a moved cursor's
    /// line without its hint, which would drop the note on the invisible characters the line
    /// still holds. It also redraws so once after any `true`; so while the note shows, `false`
    /// for edits too: rustyline redraws a line with a hint on every edit anyway.
    fn highlight_char(&self, line: &str, _pos: usize, kind: CmdKind) -> bool {
        !matches!(kind, CmdKind::MoveCursor) && input::invisible_note(line).is_none()
    }
}

impl Validator for ReplHelper {
    fn validate(&self, ctx: &mut ValidationContext<'_>) -> rustyline::Result<ValidationResult> {
        Ok(if input::open_lists(ctx.input()) > 0 {
            ValidationResult::Incomplete
        } else {
            ValidationResult::Valid(None)
        })
    }
}

/// Runs the interactive loop until `:quit` or Ctrl-D; what it goes on without (the history,
/// Ctrl-C during a search) is handed to `warn` as it happens. A terminal that fails ends it.
pub fn interactive(
    session: &mut Session,
    warn: &mut dyn FnMut(ReplWarning),
) -> Result<(), ReplError> {
    looped(session, warn).map_err(|error| ReplError::Terminal { error })
}

fn looped(session: &mut Session, warn: &mut dyn FnMut(ReplWarning)) -> Result<(), ReadlineError> {
    // Widths by Unicode's rules, where a control character in the line takes one column, as
    // its picture does (rustyline's default for most terminals counts it as none).
    let config = Config::builder()
        .grapheme_cluster_mode(GraphemeClusterMode::Unicode)
        .auto_add_history(false)
        .history_ignore_dups(true)?
        .max_history_size(10_000)?
        .build();
    let mut rl: Editor<ReplHelper, FileHistory> = Editor::with_config(config)?;
    let words = Rc::new(RefCell::new(session.words()));
    rl.set_helper(Some(ReplHelper {
        files: FilenameCompleter::new(),
        words: words.clone(),
    }));
    // Quoted insert would put a raw ESC in the line, which rustyline lays out as the start
    // of an escape sequence (zero columns): a JSHOP2 entry has no use for one.
    for key in ['V', 'Q'] {
        rl.bind_sequence(KeyEvent::ctrl(key), Cmd::Noop);
    }
    let mut history = history_path();
    let unwritable = |h: &std::path::Path, error: ReadlineError| ReplWarning::HistoryUnwritable {
        path: h.display().to_string(),
        error,
    };
    if let Some(h) = &history {
        if let Some(dir) = h.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        if h.exists()
            && let Err(error) = rl.load_history(h)
        {
            warn(ReplWarning::HistoryUnreadable {
                path: h.display().to_string(),
                error,
            });
        }
        // Entries an older session kept with control characters: pictured, file rewritten.
        let entries: Vec<String> = rl.history().iter().cloned().collect();
        if entries.iter().any(|e| input::pictured(e) != e.as_str()) {
            rl.clear_history()?;
            for e in &entries {
                let _ = rl.add_history_entry(input::pictured(e).as_ref());
            }
            if let Err(e) = rl.save_history(h) {
                warn(unwritable(h, e));
                history = None;
            }
        }
    }
    let flag = session.cancel.clone();
    // Outside `readline` the terminal sends SIGINT: it stops a running search.
    if let Err(error) = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed)) {
        warn(ReplWarning::NoInterrupt { error });
    }
    say!("aerie REPL: `:help` lists the commands, Ctrl-D leaves");
    loop {
        match rl.readline("aerie> ") {
            Ok(line) => {
                if line.trim().is_empty() {
                    continue;
                }
                let _ = rl.add_history_entry(line.as_str());
                if let Some(h) = &history
                    && let Err(e) = rl.append_history(h)
                {
                    warn(unwritable(h, e));
                    history = None;
                }
                if let Flow::Quit = session.eval(&line) {
                    break;
                }
                *words.borrow_mut() = session.words();
            }
            Err(ReadlineError::Interrupted) => say!("(cancelled: Ctrl-D or :quit leaves)"),
            Err(ReadlineError::Eof) => break,
            Err(e) => return Err(e),
        }
    }
    Ok(())
}
