//! How numbers read in Aerie's messages and summaries (files keep every digit).

use std::fmt::Display;

/// `n thing` or `n things` (`1 part`, `2 parts`, `3 branches`), for any count (`usize`,
/// `u64`, ...).
pub fn count<N: Copy + Display + PartialEq + From<u8>>(n: N, thing: &str) -> String {
    format!("{n} {}", noun(n == N::from(1), thing))
}

/// Counts given as alternatives, the noun agreeing with the last: `1 argument`, `2 arguments`,
/// `1 or 2 arguments` (`ns` empty: `0 arguments`).
pub fn either(ns: &[usize], thing: &str) -> String {
    let listed: Vec<String> = ns.iter().map(usize::to_string).collect();
    match ns.last() {
        None => count(0usize, thing),
        Some(&last) => format!("{} {}", listed.join(" or "), noun(last == 1, thing)),
    }
}

fn noun(one: bool, thing: &str) -> String {
    match (one, thing.ends_with('h')) {
        (true, _) => thing.to_string(),
        (false, true) => format!("{thing}es"),
        (false, false) => format!("{thing}s"),
    }
}

/// A computed quantity (a mass, a payload) for a message: rounded to 12 significant digits,
/// so that floating-point noise does not show (`4.000000000000001` is `4`,
/// `0.30000000000000004` is `0.3`), and with an exponent beyond 1e15 or below 1e-6 (`1e-300`,
/// not 300 zeros). For display only: outputs that are data (JSON, XML) keep every digit.
pub fn rounded(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let r: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    if r == 0.0 {
        "0".to_string()
    } else if (1e-6..1e15).contains(&r.abs()) {
        r.to_string()
    } else {
        format!("{r:e}")
    }
}
