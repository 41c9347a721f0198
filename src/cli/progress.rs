//! Ctrl-C during `aerie plan`.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// The flag Ctrl-C sets: the first Ctrl-C stops the search (the plans found so far are printed,
/// with the statistics, exit code 4); a second one ends the process at once (exit code 130, as a
/// shell reports an interrupted command).
pub fn ctrl_c() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let seen = flag.clone();
    // Fails only if a handler is already set (the process plans once), which keeps that one.
    let _ = ctrlc::set_handler(move || {
        if seen.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    flag
}
