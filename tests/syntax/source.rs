//! Places in a file (`aerie::syntax::{Source, Lines}`): offsets to one-based lines and columns,
//! counted in characters, every line ending a line ending.

use aerie::syntax::{Lines, Source};

#[test]
fn line_col_is_one_based() {
    let s = Source::new("t", "ab\ncdé\nf");
    assert_eq!(s.line_col(0), (1, 1));
    assert_eq!(s.line_col(3), (2, 1));
    assert_eq!(s.line_col(8), (3, 1));
    assert_eq!(s.line_col(100), (3, 2));
}

#[test]
fn every_line_ending_counts() {
    let lines = Lines::new("a\rb\r\nc\nd");
    assert_eq!(lines.count(), 4);
    assert_eq!(lines.line_col(2), (2, 1));
    assert_eq!(lines.line_col(5), (3, 1));
    assert_eq!(lines.line(1), "b");
    assert_eq!(lines.line(3), "d");
}
