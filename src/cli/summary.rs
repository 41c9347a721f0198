//! Lists in the summaries `aerie allocate` and `aerie mission` print: at most [`SHOWN`] items,
//! then how many more there are (a fleet of 10,000 UAVs printed 10,000 lines); the output
//! files hold every item.

/// The most items of one list a summary shows.
pub const SHOWN: usize = 10;

/// The first [`SHOWN`] of `items` joined with `, `, then `, … and N more WHAT, REST` when there
/// are more (`rest`: what the hidden ones hold, where to find them all).
pub fn listed(items: &[String], what: &str, rest: impl FnOnce() -> String) -> String {
    let shown = items[..items.len().min(SHOWN)].join(", ");
    match items.len().checked_sub(SHOWN).filter(|&n| n > 0) {
        None => shown,
        Some(n) => format!("{shown}, … and {n} more {what}, {}", rest()),
    }
}
