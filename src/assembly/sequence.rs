//! The assembly plan (Listing 3 of the paper): operations in a valid total order, each with the
//! parts that must be in place before it.

use crate::scene::Direction;

/// `base` for a part resting on the ground only, `connection` otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    Base,
    Connection,
}

impl Action {
    pub fn as_str(self) -> &'static str {
        match self {
            Action::Base => "base",
            Action::Connection => "connection",
        }
    }
}

/// Assembling one part.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Operation {
    pub part: String,
    pub action: Action,
    /// Parts assembled earlier that this one needs (it rests on them, it would block their
    /// insertion, or its partial structure only stands with them), in plan order.
    pub preconditions: Vec<String>,
    /// The side the part comes in from: above, or sideways along an axis (then down).
    pub approach: Direction,
}

/// Operations in an order that is always safe; an operation may also run as soon as its
/// preconditions are met.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct AssemblyPlan {
    pub operations: Vec<Operation>,
}

impl AssemblyPlan {
    /// Parts grouped by level: level 0 needs nothing, level k needs only parts of lower levels
    /// (and at least one of level k-1). Assumes the plan is in a valid order.
    pub fn levels(&self) -> Vec<Vec<&str>> {
        let mut level_of: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
        let mut levels: Vec<Vec<&str>> = Vec::new();
        for op in &self.operations {
            let level = op
                .preconditions
                .iter()
                .filter_map(|p| level_of.get(p.as_str()))
                .map(|l| l + 1)
                .max()
                .unwrap_or(0);
            level_of.insert(&op.part, level);
            if levels.len() <= level {
                levels.resize_with(level + 1, Vec::new);
            }
            levels[level].push(&op.part);
        }
        levels
    }

    /// The operation that assembles `part`.
    pub fn operation(&self, part: &str) -> Option<&Operation> {
        self.operations.iter().find(|o| o.part == part)
    }
}
