//! The limits a search obeys (time, a cancel flag, memory), checked between search nodes and
//! inside the prover's enumeration of a precondition or an axiom, so that one node whose
//! precondition has millions of satisfiers stops as promptly as a long search.
//!
//! The check is a countdown: every search node, every atom query and every stored atom a query
//! visits takes one tick, and only every [`TICKS`]-th looks at the clock and the flag (every
//! [`MEMORY_EVERY`]-th of those also at the process's memory, [`memory`]). A stop travels up
//! as a [`PlanError`] that [`PlanError::limit`] recognises; the search turns it into
//! [`Limit`] and keeps the plans found before it.

use super::error::PlanError;
use super::search::{Limit, SearchOptions};
use std::cell::Cell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

pub(crate) use crate::memory;
pub use memory::{Budget, MemoryLimit};

/// Ticks between two looks at the clock and the cancel flag (a few hundred microseconds of
/// prover work).
pub const TICKS: u32 = 4096;
/// Looks at the clock between two looks at the memory (one read of `/proc/self/statm`).
pub const MEMORY_EVERY: u32 = 16;

/// What the prover and the search check their limits with (see the module documentation).
pub struct Guard {
    deadline: Option<Instant>,
    cancel: Option<Arc<AtomicBool>>,
    memory: Option<memory::Meter>,
    ticks: Cell<u32>,
    rounds: Cell<u32>,
    /// The progress hook's interval, and when it is next due.
    progress: Option<(Duration, Cell<Instant>)>,
    due: Cell<bool>,
}

impl Default for Guard {
    /// No limits: the countdown still runs, and finds nothing to check.
    fn default() -> Self {
        Guard {
            deadline: None,
            cancel: None,
            memory: None,
            ticks: Cell::new(TICKS),
            rounds: Cell::new(0),
            progress: None,
            due: Cell::new(false),
        }
    }
}

impl Guard {
    /// The limits of `opts`, the time limit counted from `start`; the memory budget's base is
    /// the process's memory at its first check (nothing is read before). A time limit of 0 and
    /// a memory budget of 0 bytes are looked at on the first tick (the search stops at once, as
    /// with `max_nodes` 0), not after the first [`TICKS`] (or [`MEMORY_EVERY`] times as many).
    pub fn new(opts: &SearchOptions, start: Instant) -> Guard {
        let no_memory = opts.memory == memory::MemoryLimit::Bytes(0);
        let at_once = opts.time_limit == Some(Duration::ZERO) || no_memory;
        Guard {
            ticks: Cell::new(if at_once { 0 } else { TICKS }),
            rounds: Cell::new(if no_memory { MEMORY_EVERY - 1 } else { 0 }),
            deadline: opts.time_limit.and_then(|t| start.checked_add(t)),
            cancel: opts.cancel.clone(),
            memory: memory::Meter::start(opts.memory),
            progress: opts
                .progress
                .as_ref()
                .map(|p| (p.every, Cell::new(start + p.every))),
            ..Guard::default()
        }
    }

    /// Takes one tick; every [`TICKS`] ticks, checks the limits.
    #[inline(always)]
    pub fn tick(&self) -> Result<(), PlanError> {
        let t = self.ticks.get();
        if t != 0 {
            self.ticks.set(t - 1);
            return Ok(());
        }
        self.check()
    }

    #[cold]
    #[inline(never)]
    fn check(&self) -> Result<(), PlanError> {
        self.ticks.set(TICKS);
        match self.exceeded() {
            Some(l) => Err(PlanError::stopped(l)),
            None => Ok(()),
        }
    }

    /// The first limit exceeded now, if any (also marks the progress hook due).
    pub fn exceeded(&self) -> Option<Limit> {
        if self
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
        {
            return Some(Limit::Interrupted);
        }
        if self.deadline.is_some() || self.progress.is_some() {
            let now = Instant::now();
            if self.deadline.is_some_and(|d| now >= d) {
                return Some(Limit::Time);
            }
            if let Some((every, next)) = &self.progress
                && now >= next.get()
            {
                next.set(now + *every);
                self.due.set(true);
            }
        }
        let r = self.rounds.get() + 1;
        self.rounds.set(r % MEMORY_EVERY);
        if r == MEMORY_EVERY
            && let Some(m) = &self.memory
            && m.exceeded()
        {
            return Some(Limit::Memory(m.budget()));
        }
        None
    }

    /// Whether the progress hook is due (and no longer, once asked).
    pub fn progress_due(&self) -> bool {
        self.due.replace(false)
    }

    /// The most memory the process gained over its base at any check, in bytes.
    pub fn peak_memory(&self) -> u64 {
        self.memory.as_ref().map_or(0, memory::Meter::peak)
    }
}
