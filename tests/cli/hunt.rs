//! The bad-input hunt of issue 16 (about 120 inputs across the subcommands, README "Bad
//! input"): each input that did not get a clean answer, kept as a test. Every run is under the
//! 4 GB address-space limit of [`crate::run`].

use crate::run::{aerie, fails, mkfifo, no_temporary_files, root, write};
use std::io::Read;
use std::os::unix::fs::FileTypeExt;

#[test]
fn an_output_that_is_a_fifo_is_written_through_it_not_replaced() {
    // Renaming a finished temporary file over the path replaced a device or a FIFO with a
    // file (as root, `-o /dev/full` replaced the machine's /dev/full).
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("chart.svg");
    mkfifo(&fifo);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            std::fs::File::open(fifo)
                .unwrap()
                .read_to_string(&mut text)
                .unwrap();
            text
        })
    };
    let schedule = write(
        dir.path(),
        "s.json",
        r#"{"steps":[{"operator":"!a","args":[],"start":0,"duration":5,"rows":["r"]}]}"#,
    );
    let o = aerie(&[&"gantt", &schedule, &"-o", &fifo]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        reader.join().unwrap().starts_with("<svg"),
        "the chart came through"
    );
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "still a FIFO");
    no_temporary_files(dir.path());
}

#[test]
fn a_fleet_beyond_the_limit_is_refused_at_once() {
    // `--uavs 1000000` ran for minutes building and allocating a million UAVs; now a bad
    // command line (the library's own check, `aerie::scene::fleet_too_large`, is
    // tests/assembly/codes.rs's).
    for cmd in ["allocate", "mission"] {
        let o = aerie(&[&cmd, &"--uavs", &"1000000", &"--no-progress"]);
        fails(
            &o,
            2,
            &["`1000000` is not a fleet size: 1 to 10000 UAVs are planned"],
        );
    }
}

#[test]
fn a_file_given_as_the_reports_folder_is_named_as_such() {
    // Was "README.md/schedule.json: Not a directory (os error 20)".
    let o = aerie(&[&"report", &root("README.md")]);
    fails(
        &o,
        1,
        &[
            "aerie::report::io",
            "README.md: not a folder: give the folder",
        ],
    );
}

#[test]
fn a_tiny_number_in_a_scene_is_shown_short() {
    // Was `speed` = 0.000…0001 with 300 digits.
    let dir = tempfile::tempdir().unwrap();
    let scene =
        include_str!("../fixtures/scenes/two_boxes.toml").replace("speed = 2.0", "speed = 1e-300");
    let s = write(dir.path(), "s.toml", scene);
    let o = aerie(&[&"assemble", &s]);
    fails(&o, 1, &["`speed` = 1e-300 is out of range"]);
}

/// The bytes of `out` that a terminal would take as control codes (all but line breaks).
fn control_bytes(out: &[u8]) -> Vec<u8> {
    out.iter()
        .copied()
        .filter(|&b| (b < 0x20 && b != b'\n') || b == 0x7f)
        .collect()
}

#[test]
fn control_characters_in_a_scene_are_shown_escaped() {
    // A NUL in a message was drawn as nothing (looking like a space) and an escape sequence in
    // a part's name or a line of the file reached the terminal.
    let dir = tempfile::tempdir().unwrap();
    let base = include_str!("../fixtures/scenes/two_boxes.toml");
    let raw = write(
        dir.path(),
        "raw.toml",
        base.replace("name = \"two\"", "name = \"t\u{1b}[2Jw\0o\""),
    );
    let o = aerie(&[&"assemble", &raw]);
    assert!(control_bytes(&o.stderr).is_empty(), "{:?}", o.stderr);
    // The header counts the file's characters; the caret is under the escape.
    let err = fails(&o, 1, &["raw.toml:1:10", r#"1 │ name = "t\u{1b}[2Jw\0o""#]);
    assert!(err.contains("·          ───┬──"), "{err}");

    let quoted = write(
        dir.path(),
        "quoted.toml",
        base.replacen("kind = \"stock\"", "kind = \"st\\u0000ock\\u0007\"", 1),
    );
    let o = aerie(&[&"assemble", &quoted]);
    assert!(control_bytes(&o.stderr).is_empty(), "{:?}", o.stderr);
    fails(&o, 1, &[r"unknown location kind `st\0ock\u{7}`"]);
}

#[test]
fn control_characters_in_a_domain_are_shown_escaped_at_their_columns() {
    // Past the first KiB a NUL is not taken for a binary file: it was drawn as U+FFFD, as any
    // control character, ambiguous with a byte that is not UTF-8.
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{}(defdomain d ((:operator (!a) ((p \0 \u{1b}[2J \u{202e} 1.)) () ())))\n",
        "; padding\n".repeat(120)
    );
    let d = write(dir.path(), "d.jshop", text);
    let o = aerie(&[&"check", &d]);
    assert!(control_bytes(&o.stderr).is_empty(), "{:?}", o.stderr);
    let err = fails(
        &o,
        1,
        &[
            // `1.` is the 44th character of line 121 (NUL 35, ESC 37, U+202E 42).
            "d.jshop:121:44]",
            "the character '\\0' (U+0000)",
        ],
    );
    // The caret under `1.` stands where the escapes put it.
    let block: Vec<&str> = err.lines().skip_while(|l| !l.contains("121:44]")).collect();
    let line = r"121 │ (defdomain d ((:operator (!a) ((p \0 \u{1b}[2J \u{202e} 1.)) () ())))";
    assert_eq!(block[2].trim_start(), line, "{err}");
    let number = block[2].find("1.)").unwrap();
    let caret = block[3].chars().position(|c| c == '─');
    assert_eq!(caret, Some(block[2][..number].chars().count()), "{err}");
}

#[test]
fn a_large_fleets_summaries_list_ten_uavs() {
    // `allocate --uavs 10000` listed every UAV's task count on one line, `mission` printed a
    // table row per UAV; the files hold them all.
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("a.json");
    let o = aerie(&[
        &"allocate",
        &"--uavs",
        &"1000",
        &"--no-progress",
        &"-o",
        &json,
    ]);
    let said = String::from_utf8(o.stderr).unwrap();
    assert!(o.status.success(), "{said}");
    assert!(said.contains("uav10 "), "{said}");
    assert!(!said.contains("uav11 "), "{said}");
    let tail = format!(
        ", … and 990 more UAVs, 0 of them with tasks: every route in {})",
        json.display()
    );
    assert!(said.contains(&tail), "{said}");
    let routes = std::fs::read_to_string(&json).unwrap();
    assert!(
        routes.contains("\"uav1000\""),
        "allocation.json has every UAV"
    );

    let out = dir.path().join("m");
    let o = aerie(&[
        &"mission",
        &"--uavs",
        &"60",
        &"--objective",
        &"travel-balance",
        &"--no-progress",
        &"--out",
        &out,
    ]);
    let said = String::from_utf8(o.stdout).unwrap();
    assert!(o.status.success(), "{said}");
    let rows = said.lines().filter(|l| l.starts_with("uav")).count();
    assert_eq!(rows, 11, "the header and ten UAVs:\n{said}");
    assert!(
        said.contains(
            "… and 50 more UAVs (0 of them with tasks): every UAV's figures in schedule.json"
        ),
        "{said}"
    );
    assert!(
        !said.contains("-0.0"),
        "a UAV without steps is busy 0.0 s, not -0.0:\n{said}"
    );
    let schedule = std::fs::read_to_string(out.join("schedule.json")).unwrap();
    assert!(
        schedule.contains("\"uav60\""),
        "schedule.json has every UAV"
    );
}

#[test]
fn names_with_control_characters_are_refused_where_they_are_written() {
    // The scene's, a UAV's and an area's name went into every summary line raw (a `\u001b`
    // in TOML is a real ESC): only part names were checked.
    let dir = tempfile::tempdir().unwrap();
    let base = include_str!("../fixtures/scenes/two_boxes.toml");
    for (what, from, to) in [
        ("scene", "name = \"two\"", "name = \"t\\u001b[2Jwo\""),
        ("UAV", "name = \"uav1\"", "name = \"uav\\u0007\""),
        (
            "area",
            "kind = \"stock\"",
            "kind = \"stock\"\narea = \"A\\u0000\"",
        ),
    ] {
        let s = write(dir.path(), "s.toml", base.replacen(from, to, 1));
        let o = aerie(&[&"allocate", &s, &"--no-progress"]);
        assert!(control_bytes(&o.stderr).is_empty(), "{:?}", o.stderr);
        fails(&o, 1, &["aerie::scene::input", &format!("{what} name \"")]);
    }
}
