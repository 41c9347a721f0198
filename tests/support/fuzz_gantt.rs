// The body of the `gantt` fuzz target (`fuzz/fuzz_targets/gantt.rs` includes this file), also
// run by `tests/temporal/fuzz.rs` on every input kept in `tests/fixtures/fuzz_gantt/`: any bytes
// given to the schedule JSON reader give a schedule or an error (rendered), never a panic or a
// hang; a schedule read is drawn as a well-formed SVG document with only finite numbers.

use aerie::report::gantt::{GanttOptions, svg};
use aerie::temporal::Schedule;

/// Reads `data` as `aerie gantt` reads a file (plan 1, or the plan number of a first byte below
/// 4, which is then not part of the text), draws it with a width, label and title chosen by the
/// length of `data`, and checks the chart.
pub fn run(data: &[u8]) {
    let (plan, data) = match data.split_first() {
        Some((b, rest)) if *b < 4 => (usize::from(*b), rest),
        _ => (1, data),
    };
    let text = String::from_utf8_lossy(data);
    let n = data.len();
    let widths = [
        1200.0,
        200.0,
        1e5,
        f64::INFINITY,
        f64::NAN,
        -3.0,
        0.0,
        1e300,
    ];
    let options = GanttOptions {
        width: widths[n % widths.len()],
        label_arg: (n % 3 == 1).then_some(n % 5),
        title: (n % 2 == 0).then(|| text.chars().take(40).collect()),
    };
    match Schedule::from_json("fuzz.json", &text, plan) {
        Err(e) => drop(format!("{:?}", miette::Report::new(e))),
        Ok(s) => check(&svg(&s, &options)),
    }
}

/// The chart is well-formed XML with only characters XML 1.0 allows, and no attribute holds a
/// number that is not finite.
pub fn check(chart: &str) {
    use quick_xml::events::Event;
    let allowed = |c: char| c >= ' ' && c != '\u{fffe}' && c != '\u{ffff}' || "\t\n\r".contains(c);
    if let Some(c) = chart.chars().find(|c| !allowed(*c)) {
        panic!("the chart holds {c:?}, which XML cannot carry");
    }
    let mut reader = quick_xml::Reader::from_str(chart);
    loop {
        match reader.read_event() {
            Ok(Event::Eof) => break,
            Ok(Event::Start(e) | Event::Empty(e)) => {
                for a in e.attributes() {
                    let a = a.expect("well-formed attributes");
                    let v = &a.value;
                    let bad = ["NaN", "inf"].iter().any(|w| v.contains(*w));
                    assert!(!bad, "attribute {:?} = {v:?}", a.key);
                }
            }
            Ok(_) => {}
            Err(e) => panic!("not well-formed at {}: {e}", reader.buffer_position()),
        }
    }
}
