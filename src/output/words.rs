//! How numbers read in Aerie's messages and summaries (files keep every digit).

/// `n thing` or `n things` (`1 part`, `2 parts`, `3 branches`).
pub fn count(n: usize, thing: &str) -> String {
    match (n, thing.strip_suffix('h')) {
        (1, _) => format!("1 {thing}"),
        (_, Some(_)) => format!("{n} {thing}es"),
        _ => format!("{n} {thing}s"),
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
