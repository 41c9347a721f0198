//! The numeric options shared by several subcommands, each read with its range: a value out of
//! range is a bad command line (exit 2), as clap's own errors, never a failure of the run.
//! (`--time-limit` of `plan` and `validate` is [`super::plan::parse_secs`]; counts of one
//! subcommand are read where it is defined.)

use aerie::scene::MAX_FLEET;

/// A time limit in seconds, from 0 to [`aerie::input::MAX_SECONDS`], read as `aerie plan
/// --time-limit` reads it (0 stops the search at its first look at the clock).
pub fn seconds(text: &str) -> Result<f64, aerie::input::SecondsError> {
    aerie::input::parse_seconds(text).map(|d| d.as_secs_f64())
}

/// A fleet size (`--uavs`): 1 to [`MAX_FLEET`] UAVs.
pub fn fleet(text: &str) -> Result<usize, String> {
    in_range(text, 1..=MAX_FLEET, || {
        format!("`{text}` is not a fleet size: 1 to {MAX_FLEET} UAVs are planned")
    })
}

/// A memory budget in MiB (`aerie plan --max-memory`), 0 to [`aerie::memory::MAX_MIB`] (0
/// stops the search at once, as a node or time limit of 0).
pub fn memory_mib(text: &str) -> Result<u64, String> {
    let max = aerie::memory::MAX_MIB;
    in_range(text, 0..=max, || {
        format!("`{text}` is not a memory limit: a whole number of MiB from 0 to {max}")
    })
}

/// The largest balance weight: 1e9 s of travel per unit of imbalance (as good as balance
/// alone; more would make the scores lose the travel's seconds).
pub const MAX_BALANCE_WEIGHT: f64 = 1e9;

/// `--balance-weight`: seconds of travel per unit of the balance penalty, 0 to
/// [`MAX_BALANCE_WEIGHT`].
pub fn balance_weight(text: &str) -> Result<f64, String> {
    in_range(text, 0.0..=MAX_BALANCE_WEIGHT, || {
        format!(
            "`{text}` is not a balance weight: seconds of travel from 0 to {MAX_BALANCE_WEIGHT:e}"
        )
    })
}

/// The longest Late Acceptance history (as `allocation::Settings` checks it).
pub const MAX_HISTORY: usize = 1 << 24;

/// `--history`: Late Acceptance's history length, 1 to [`MAX_HISTORY`] steps.
pub fn history(text: &str) -> Result<usize, String> {
    in_range(text, 1..=MAX_HISTORY, || {
        format!("`{text}` is not a history length: 1 to {MAX_HISTORY} steps")
    })
}

/// `text` read as a number in `range` (NaN is in none), or the error `not` words.
fn in_range<T: std::str::FromStr + PartialOrd>(
    text: &str,
    range: std::ops::RangeInclusive<T>,
    not: impl FnOnce() -> String,
) -> Result<T, String> {
    match text.trim().parse::<T>() {
        Ok(n) if range.contains(&n) => Ok(n),
        _ => Err(not()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_number_has_its_range() {
        assert_eq!(seconds("0"), Ok(0.0));
        assert!(seconds("1e308").is_err() && seconds("-1").is_err() && seconds("NaN").is_err());
        assert_eq!(fleet("10000"), Ok(10000));
        assert!(fleet("0").is_err() && fleet("10001").is_err() && fleet("-1").is_err());
        assert_eq!(balance_weight("0"), Ok(0.0));
        for bad in ["-1", "NaN", "inf", "1e10", "x"] {
            assert!(balance_weight(bad).is_err(), "{bad}");
        }
        assert_eq!(memory_mib("0"), Ok(0));
        assert_eq!(memory_mib("1000000000"), Ok(1_000_000_000));
        for bad in ["1000000001", "-1", "1.5", "2G", "99999999999999999999", ""] {
            assert!(memory_mib(bad).is_err(), "{bad}");
        }
        assert_eq!(history("16777216"), Ok(1 << 24));
        assert!(history("0").is_err() && history("16777217").is_err());
    }
}
