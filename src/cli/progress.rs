//! What `aerie plan` shows while it searches: a progress line on a terminal, and Ctrl-C.

use aerie::htn::Progress;
use aerie::output::count;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// How often the search reports its progress.
pub const EVERY: Duration = Duration::from_millis(100);

/// A search shorter than this shows no progress line.
const AFTER: Duration = Duration::from_secs(1);

/// The progress line on standard error (nodes, depth, plans found, time), shown once a search has
/// run for a second and only when standard error is a terminal: never in a pipe or a file.
#[derive(Clone)]
pub struct Line {
    bar: ProgressBar,
    shown: Arc<AtomicBool>,
    on: bool,
}

impl Line {
    /// A line that shows when `wanted` and standard error is a terminal.
    pub fn new(wanted: bool) -> Line {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template("{spinner} {msg}") {
            bar.set_style(style);
        }
        Line {
            bar,
            shown: Arc::new(AtomicBool::new(false)),
            on: wanted && std::io::stderr().is_terminal(),
        }
    }

    /// The search's hook ([`aerie::htn::Planner::progress`]).
    pub fn update(&self, p: &Progress) {
        if !self.on || p.elapsed < AFTER {
            return;
        }
        if !self.shown.swap(true, Ordering::Relaxed) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        self.bar.set_message(format!(
            "searching: {}, depth {}, {} found, {:.1} s (Ctrl-C stops)",
            count(p.nodes, "node"),
            p.depth,
            count(p.plans, "plan"),
            p.elapsed.as_secs_f64()
        ));
        self.bar.tick();
    }

    /// Runs `f` (which prints) with the line out of the way.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        self.bar.suspend(f)
    }

    /// Removes the line.
    pub fn clear(&self) {
        self.bar.finish_and_clear();
    }
}

/// The flag Ctrl-C sets: the first Ctrl-C stops the search (the plans found so far are printed,
/// with the statistics, exit code 4); a second one ends the process at once (exit code 130, as a
/// shell reports an interrupted command). Only for a person at a terminal (standard input or
/// error is one): a program that runs Aerie keeps SIGINT's usual meaning, and no thread waits
/// for it (whose address space counts against a `ulimit -v`).
pub fn ctrl_c() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    if !(std::io::stdin().is_terminal() || std::io::stderr().is_terminal()) {
        return flag;
    }
    let seen = flag.clone();
    // Fails only if a handler is already set (the process plans once), which keeps that one.
    let _ = ctrlc::set_handler(move || {
        if seen.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    flag
}
