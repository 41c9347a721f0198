//! The numeric options shared by several subcommands, each read with its range: a value out of
//! range is a bad command line (exit 2), as clap's own errors, never a failure of the run.
//! (`--time-limit` of `plan` and `validate` is [`super::plan::parse_secs`]; counts of one
//! subcommand are read where it is defined.)

use aerie::report::gantt::{MAX_WIDTH, MIN_WIDTH};
use aerie::scene::MAX_FLEET;

/// A time limit in seconds, from 0 to [`aerie::input::MAX_SECONDS`], read as `aerie plan
/// --time-limit` reads it (0 stops the search at its first look at the clock).
pub fn seconds(text: &str) -> Result<f64, aerie::input::SecondsError> {
    aerie::input::parse_seconds(text).map(|d| d.as_secs_f64())
}

/// A fleet size (`--uavs`): 1 to [`MAX_FLEET`] UAVs.
pub fn fleet(text: &str) -> Result<usize, NumberError> {
    in_range(text, 1..=MAX_FLEET, Quantity::Fleet)
}

/// A memory budget in MiB (`aerie plan --max-memory`), 0 to [`aerie::memory::MAX_MIB`] (0
/// stops the search at once, as a node or time limit of 0).
pub fn memory_mib(text: &str) -> Result<u64, NumberError> {
    in_range(text, 0..=aerie::memory::MAX_MIB, Quantity::MemoryMib)
}

/// The largest balance weight: 1e9 s of travel per unit of imbalance (as good as balance
/// alone; more would make the scores lose the travel's seconds).
pub const MAX_BALANCE_WEIGHT: f64 = 1e9;

/// `--balance-weight`: seconds of travel per unit of the balance penalty, 0 to
/// [`MAX_BALANCE_WEIGHT`].
pub fn balance_weight(text: &str) -> Result<f64, NumberError> {
    in_range(text, 0.0..=MAX_BALANCE_WEIGHT, Quantity::BalanceWeight)
}

/// The longest Late Acceptance history (as `allocation::Settings` checks it).
pub const MAX_HISTORY: usize = 1 << 24;

/// `--history`: Late Acceptance's history length, 1 to [`MAX_HISTORY`] steps.
pub fn history(text: &str) -> Result<usize, NumberError> {
    in_range(text, 1..=MAX_HISTORY, Quantity::History)
}

/// `aerie gantt --width`: the time axis in pixels, [`MIN_WIDTH`] to [`MAX_WIDTH`].
pub fn width(text: &str) -> Result<f64, NumberError> {
    in_range(text, MIN_WIDTH..=MAX_WIDTH, Quantity::Width)
}

/// The largest `aerie gantt --label-arg`: an index past it is a typo (a step of ten thousand
/// arguments has no legible label).
pub const MAX_LABEL_ARG: usize = 9999;

/// `aerie gantt --label-arg`: a step's argument, 0 (its first) to [`MAX_LABEL_ARG`].
pub fn label_arg(text: &str) -> Result<usize, NumberError> {
    in_range(text, 0..=MAX_LABEL_ARG, Quantity::LabelArg)
}

/// What a numeric option holds, for [`NumberError`]'s message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Fleet,
    MemoryMib,
    BalanceWeight,
    History,
    Width,
    LabelArg,
}

/// A numeric option's value that is not a number or not in the option's range: the text given
/// and what the option holds (clap shows it under the option's name, exit 2).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("`{text}` is not {}", expected(*.quantity))]
pub struct NumberError {
    pub text: String,
    pub quantity: Quantity,
}

/// What `quantity` is and its range, as [`NumberError`] words it.
fn expected(quantity: Quantity) -> String {
    match quantity {
        Quantity::Fleet => format!("a fleet size: 1 to {MAX_FLEET} UAVs are planned"),
        Quantity::MemoryMib => format!(
            "a memory limit: a whole number of MiB from 0 to {}",
            aerie::memory::MAX_MIB
        ),
        Quantity::BalanceWeight => {
            format!("a balance weight: seconds of travel from 0 to {MAX_BALANCE_WEIGHT:e}")
        }
        Quantity::History => format!("a history length: 1 to {MAX_HISTORY} steps"),
        Quantity::Width => format!("a width in pixels from {MIN_WIDTH} to {MAX_WIDTH}"),
        Quantity::LabelArg => {
            format!("an argument index: 0 to {MAX_LABEL_ARG} (0 is a step's first argument)")
        }
    }
}

/// `text` read as a number in `range` (NaN is in none), or the error for `quantity`.
fn in_range<T: std::str::FromStr + PartialOrd>(
    text: &str,
    range: std::ops::RangeInclusive<T>,
    quantity: Quantity,
) -> Result<T, NumberError> {
    match text.trim().parse::<T>() {
        Ok(n) if range.contains(&n) => Ok(n),
        _ => Err(NumberError {
            text: text.to_string(),
            quantity,
        }),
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
        assert_eq!(width("200"), Ok(200.0));
        assert!(width("199.9").is_err() && width("NaN").is_err());
        assert_eq!(label_arg(" 9999"), Ok(9999));
        assert_eq!(
            label_arg("10000").unwrap_err().to_string(),
            "`10000` is not an argument index: 0 to 9999 (0 is a step's first argument)"
        );
    }
}
