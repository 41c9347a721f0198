//! The values of the size and time options (`--max-size`, `--time-limit`, ...), read by
//! `aerie::input::{parse_size, parse_seconds}`: units, ranges, and what a bad one says.

use aerie::input::{LARGEST_MAX_SIZE, SecondsError, SizeError, parse_seconds, parse_size};
use std::time::Duration;

#[test]
fn seconds_are_numbers_from_zero_to_the_longest_limit() {
    assert_eq!(parse_seconds("2.5"), Ok(Duration::from_millis(2500)));
    assert_eq!(parse_seconds("0"), Ok(Duration::ZERO));
    let e = parse_seconds("1e30").unwrap_err();
    assert_eq!(
        e,
        SecondsError::TooLong {
            text: "1e30".into()
        }
    );
    assert!(
        e.to_string()
            .contains("longer than the longest time limit, 1e9 s"),
        "{e}"
    );
    assert!(matches!(
        parse_seconds("inf"),
        Err(SecondsError::TooLong { .. })
    ));
    for bad in ["-1", "NaN", "two", ""] {
        let e = parse_seconds(bad).unwrap_err();
        assert_eq!(e, SecondsError::NotSeconds { text: bad.into() });
        assert!(e.to_string().contains("not a number of seconds"), "{e}");
    }
}

#[test]
fn sizes_read_with_units() {
    assert_eq!(parse_size("10"), Ok(10));
    assert_eq!(parse_size("512K"), Ok(512 << 10));
    assert_eq!(parse_size("2G"), Ok(2 << 30));
    assert_eq!(parse_size("3MiB"), Ok(3 << 20));
    assert_eq!(parse_size("1kb"), Ok(1 << 10));
    assert_eq!(parse_size("7B"), Ok(7));
    assert_eq!(parse_size("1T"), Ok(LARGEST_MAX_SIZE));
    for bad in ["2X", "", "1IB", "1KIIB", "1BB", "K", "-1", "1.5M"] {
        let e = parse_size(bad).unwrap_err();
        assert_eq!(e, SizeError::NotASize { text: bad.into() });
        assert!(e.to_string().contains("is not a size"), "{bad}: {e}");
    }
    for zero in ["0", "0K", "000"] {
        let e = parse_size(zero).unwrap_err();
        assert_eq!(e, SizeError::TooSmall { text: zero.into() });
        assert!(e.to_string().contains("the smallest is 1 byte"), "{e}");
    }
    for huge in ["1025G", "2T", "99999999999T", "18446744073709551616"] {
        let e = parse_size(huge).unwrap_err();
        assert_eq!(e, SizeError::TooLarge { text: huge.into() });
        assert!(
            e.to_string()
                .contains("too large a size limit: the largest is 1T"),
            "{huge}: {e}"
        );
    }
}
