//! What a search ends with: the limit that stopped it and its statistics.

use super::DeadEnd;
use crate::htn::guard::Budget;
use std::time::Duration;

/// Which limit stopped a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    Time,
    Nodes,
    Depth,
    /// [`crate::htn::SearchOptions::cancel`] was set.
    Interrupted,
    /// The process reached the memory budget ([`crate::htn::SearchOptions::memory`]).
    Memory(Budget),
}

impl std::fmt::Display for Limit {
    /// `the time limit`, `the node limit`, `the depth limit`, `an interruption`, `the memory
    /// limit (N MiB of memory)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Limit::Time => f.write_str("the time limit"),
            Limit::Nodes => f.write_str("the node limit"),
            Limit::Depth => f.write_str("the depth limit"),
            Limit::Interrupted => f.write_str("an interruption"),
            Limit::Memory(b) => write!(f, "the memory limit ({b})"),
        }
    }
}

/// Search statistics.
#[derive(Clone, Debug, Default)]
pub struct SearchStats {
    /// Search nodes (calls of JSHOP2's `findPlanHelper`).
    pub nodes: u64,
    /// Nodes left without a plan.
    pub backtracks: u64,
    /// The deepest search stack.
    pub max_depth: usize,
    /// The most atoms in the state at any node.
    pub peak_state: usize,
    /// The most resident memory the process gained over its first memory check, at the later
    /// ones (bytes; 0 without a memory budget, or for a search too short for a second check).
    pub peak_memory: u64,
    pub time: Duration,
}

/// The result of searching one problem.
pub struct Outcome {
    pub stats: SearchStats,
    pub limit: Option<Limit>,
    /// With [`SearchOptions::why`], the deepest node at which no task could be reduced.
    pub dead_end: Option<DeadEnd>,
}
