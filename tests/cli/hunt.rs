//! The bad-input hunt of issue 16 (about 120 inputs across the subcommands, README "Bad
//! input"): each input that did not get a clean answer, kept as a test. Every run is under the
//! 4 GB address-space limit of [`crate::run`].

use crate::run::{aerie, fails, no_temporary_files, root, write};
use std::io::Read;
use std::os::unix::fs::FileTypeExt;

#[test]
fn an_output_that_is_a_fifo_is_written_through_it_not_replaced() {
    // Renaming a finished temporary file over the path replaced a device or a FIFO with a
    // file (as root, `-o /dev/full` replaced the machine's /dev/full).
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("chart.svg");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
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
    // `--uavs 1000000` ran for minutes building and allocating a million UAVs.
    for cmd in ["allocate", "mission"] {
        let o = aerie(&[&cmd, &"--uavs", &"1000000", &"--no-progress"]);
        fails(
            &o,
            1,
            &[
                "aerie::scene::fleet",
                "a fleet of 1000000 UAVs: at most 10000 are planned",
            ],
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
