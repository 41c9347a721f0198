//! The bad-input hunt of issue 16 (about 120 inputs across the subcommands, README "Bad
//! input"): each input that did not get a clean answer, kept as a test. Every run is under the
//! 4 GB address-space limit of [`super::run`].

use super::run::{aerie, fails, mkfifo, no_temporary_files, root, write};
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
/// A rendered message's words joined by single spaces: its wrapping (which depends on the
/// length of a temporary path) and the frame's `│` undone.
fn unwrapped(said: &str) -> String {
    let words: Vec<&str> = said
        .split(|c: char| c.is_whitespace() || c == '│')
        .filter(|w| !w.is_empty())
        .collect();
    words.join(" ")
}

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
        &"--steps",
        &"2000",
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

#[test]
fn an_output_through_a_dangling_link_writes_its_target_and_keeps_the_link() {
    // A symbolic link whose target did not exist yet was replaced by a file (the rename went
    // over the link), a loop of links too; and a dangling link to another output of the same
    // command was not seen as that output, so one file was written twice.
    let dir = tempfile::tempdir().unwrap();
    let schedule = write(
        dir.path(),
        "s.json",
        r#"{"steps":[{"operator":"!a","args":[],"start":0,"duration":5,"rows":["r"]}]}"#,
    );
    let link = dir.path().join("chart.svg");
    std::os::unix::fs::symlink("charts/new.svg", &link).unwrap();
    std::fs::create_dir(dir.path().join("charts")).unwrap();
    let o = aerie(&[&"gantt", &schedule, &"-o", &link]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::symlink_metadata(&link).unwrap().is_symlink());
    let svg = std::fs::read_to_string(dir.path().join("charts/new.svg")).unwrap();
    assert!(svg.starts_with("<svg"), "{svg}");
    no_temporary_files(dir.path());

    let (a, b) = (dir.path().join("loop-a.svg"), dir.path().join("loop-b.svg"));
    std::os::unix::fs::symlink(&b, &a).unwrap();
    std::os::unix::fs::symlink(&a, &b).unwrap();
    let o = aerie(&[&"gantt", &schedule, &"-o", &a]);
    let said = unwrapped(&fails(&o, 1, &["aerie::output::io"]));
    assert!(said.contains("a loop of symbolic links"), "{said}");
    assert!(std::fs::symlink_metadata(&a).unwrap().is_symlink());

    let to_d = dir.path().join("to-d.jshop");
    std::os::unix::fs::symlink("d.jshop", &to_d).unwrap();
    let o = aerie(&[
        &"mtp",
        &"domains/delivery.jshop",
        &"-o",
        &dir.path().join("d.jshop"),
        &"--problem",
        &"problems/delivery.jshop",
        &"--problem-output",
        &to_d,
    ]);
    fails(&o, 1, &["aerie::output::same_output"]);
    assert!(!dir.path().join("d.jshop").exists(), "nothing is written");
}

#[test]
fn a_negative_or_infinite_mtp_duration_is_an_error_at_its_step() {
    // Under `--mtp` a timed operator's duration is its cost: a cost of -5 planned a schedule
    // whose steps end before they start, and 1/0 one of infinite steps (printed, exit 0);
    // `--format timed` took the `Infinity` step for an untimed one; `validate` accepted a
    // start of 1e400 (infinite) and blamed the next step.
    let dir = tempfile::tempdir().unwrap();
    let problem = write(dir.path(), "p.jshop", "(defproblem p d () ((!a x)))");
    for (cost, shown, why) in [
        ("-5", "(!a x 0.0 -5.0)", "negative duration"),
        ("(call / 1 0)", "(!a x 0.0 Infinity)", "not a finite number"),
    ] {
        let domain = write(
            dir.path(),
            "d.jshop",
            format!("(defdomain d ((:operator (!a ?x) () () () {cost})))"),
        );
        for format in ["text", "timed", "json", "jshop2"] {
            let o = aerie(&[&"plan", &domain, &problem, &"--mtp", &"--format", &format]);
            fails(&o, 1, &["aerie::temporal::bad_time", shown, why]);
            assert!(
                !String::from_utf8_lossy(&o.stdout).contains(shown),
                "{format}"
            );
        }
        let plan = write(dir.path(), "plan.txt", format!("{shown}\n"));
        let o = aerie(&[&"validate", &domain, &problem, &plan, &"--mtp"]);
        let said = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(3), "{said}");
        // (`Infinity` is no number in JSHOP2's text: a step without its times)
        assert!(said.contains("INVALID at step 1"), "{said}");
    }
    // The REPL's schedules are checked too.
    let script = write(
        dir.path(),
        "s.repl",
        ":load d.jshop\n:load p.jshop\n:mtp\n:timed\n",
    );
    let o = std::process::Command::new(assert_cmd::cargo::cargo_bin("aerie"))
        .current_dir(dir.path())
        .args(["repl", "--batch"])
        .arg(&script)
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains("aerie::temporal::bad_time"), "{said}");
}

#[test]
fn a_start_beyond_every_number_is_blamed_on_its_own_step() {
    // `1e400` reads as infinity: the step was taken (a later start is allowed) and the next
    // one refused for starting before it ends.
    let dir = tempfile::tempdir().unwrap();
    let plan = write(
        dir.path(),
        "plan.txt",
        "(!load p1 t1 a 0.0 2.0)\n(!drive t1 a b 1e400 10.0)\n(!unload p1 t1 b 12.0 2.0)\n",
    );
    let o = aerie(&[
        &"validate",
        &"domains/delivery.jshop",
        &"problems/delivery.jshop",
        &plan,
        &"--mtp",
    ]);
    let said = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(3), "{said}");
    assert!(
        said.contains("INVALID at step 2") && said.contains("not a finite number"),
        "{said}"
    );
}

#[test]
fn names_with_invisible_characters_are_refused() {
    // A bidirectional override or a zero-width space in a part's name went into the plan's
    // XML and the summaries as it was: `B\u{202e}esa` shows as another name than the file's.
    let dir = tempfile::tempdir().unwrap();
    let base = include_str!("../fixtures/scenes/two_boxes.toml");
    for (what, from, to) in [
        ("part", "name = \"Base\"", "name = \"B\\u202Eesa\""),
        ("part", "name = \"Top\"", "name = \"T\\u200Bop\""),
        ("UAV", "name = \"uav1\"", "name = \"uav\\u2066\""),
        ("scene", "name = \"two\"", "name = \"tw\\uFEFFo\""),
    ] {
        let s = write(dir.path(), "s.toml", base.replacen(from, to, 1));
        let o = aerie(&[&"assemble", &s, &"-o", &dir.path().join("plan.xml")]);
        fails(&o, 1, &["aerie::scene::input", &format!("{what} name \"")]);
        assert!(!dir.path().join("plan.xml").exists());
    }
    let xml = write(
        dir.path(),
        "plan.xml",
        "<plans><assemblyPlan><assemblyOperation action=\"base\">\
         <effect><at part=\"B\u{202e}esa\"/></effect></assemblyOperation>\
         </assemblyPlan></plans>",
    );
    let o = aerie(&[&"allocate", &"--assembly", &xml, &"--no-progress"]);
    let said = unwrapped(&fails(&o, 1, &["aerie::assembly::plan_input"]));
    assert!(said.contains("must be printable text"), "{said}");
}

#[test]
fn utf16_text_is_named_as_such() {
    // A file saved as UTF-16 ("Unicode" in some editors) was "not a text file: it holds a NUL
    // or a byte that is not UTF-8" or "not UTF-8 text (byte 0)".
    let dir = tempfile::tempdir().unwrap();
    let utf16 = |text: &str, bom: bool| {
        let mut b: Vec<u8> = if bom { vec![0xFF, 0xFE] } else { vec![] };
        b.extend(text.encode_utf16().flat_map(u16::to_le_bytes));
        b
    };
    let domain = std::fs::read_to_string(root("domains/delivery.jshop")).unwrap();
    let scene = include_str!("../fixtures/scenes/two_boxes.toml");
    for (name, bytes, args) in [
        ("d.jshop", utf16(&domain, true), vec!["check"]),
        ("e.jshop", utf16(&domain, false), vec!["check"]),
        ("s.toml", utf16(scene, true), vec!["assemble"]),
        ("r.repl", utf16(":help\n", true), vec!["repl", "--batch"]),
    ] {
        let f = write(dir.path(), name, bytes);
        let mut a: Vec<&dyn AsRef<std::ffi::OsStr>> = args.iter().map(|a| a as _).collect();
        a.push(&f);
        // (without any blank: the message may wrap at the hyphen of `little-endian`)
        let said: String = unwrapped(&fails(&aerie(&a), 1, &[])).split(' ').collect();
        assert!(
            said.contains("itisUTF-16(little-endian)text") && said.contains("saveitasUTF-8"),
            "{name}: {said}"
        );
    }
}

#[test]
fn a_mesh_vertex_beyond_every_coordinate_is_named_as_such() {
    // A vertex at 1e30 m (its hull enormous, or infinite in the engine's f32) was "its shape has
    // no volume (flat or empty)".
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "tet.obj",
        "v 0 0 0\nv 0.2 0 0\nv 0 0.2 0\nv 0 0 1e30\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n",
    );
    let s = write(
        dir.path(),
        "s.toml",
        "[[part]]\nname = \"t\"\nshape = { mesh = { file = \"tet.obj\" } }\nposition = [0.0, 0.0, 0.0]\n",
    );
    let o = aerie(&[&"assemble", &s]);
    let said = unwrapped(&fails(&o, 1, &["aerie::scene::input"]));
    assert!(
        said.contains("a point 1e30 m from its origin, beyond the 1e7 m"),
        "{said}"
    );
}

#[test]
fn a_battery_too_small_for_any_trip_is_said_before_any_planning() {
    // A mission of many parts planned the assembly and the allocation (a 10,000-part scene:
    // 15 minutes) before it found that no UAV flies a trip; `aerie allocate` wrote its
    // allocation (exit 0). An unstable structure shows that nothing was planned first.
    let dir = tempfile::tempdir().unwrap();
    let base = include_str!("../fixtures/scenes/two_boxes.toml");
    let scene = base
        .replace("battery = 1200.0", "battery = 20.0")
        .replace("position = [0.0, 0.0, 0.15]", "position = [0.3, 0.0, 0.15]");
    let s = write(dir.path(), "s.toml", scene);
    let out = dir.path().join("m");
    let mission = aerie(&[&"mission", &s, &"--no-progress", &"--out", &out]);
    let allocate = aerie(&[&"allocate", &s, &"--no-progress"]);
    for o in [mission, allocate] {
        let said = fails(&o, 3, &["aerie::mission::battery_too_small"]);
        assert!(!said.contains("not stable"), "{said}");
    }
    assert!(!out.exists(), "no mission folder");
}

#[test]
fn a_plan_step_with_the_wrong_number_of_arguments_is_named_as_such() {
    // `(!load p1 t1 a extra)` was "it is not the plan's next step", and a timed plan with one
    // start `nan` was read as untimed and refused at its first step.
    let dir = tempfile::tempdir().unwrap();
    let plan = write(dir.path(), "p.txt", "(!load p1 t1 a extra)\n");
    let o = aerie(&[
        &"validate",
        &"domains/delivery.jshop",
        &"problems/delivery.jshop",
        &plan,
    ]);
    let said = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(3), "{said}");
    assert!(
        said.contains("INVALID at step 1")
            && said.contains("the domain's `!load` takes 3 arguments; this step has 4"),
        "{said}"
    );
    let timed = write(
        dir.path(),
        "t.txt",
        "(!load p1 t1 a 0.0 2.0)\n(!drive t1 a b nan 10.0)\n(!unload p1 t1 b 12.0 2.0)\n",
    );
    let o = aerie(&[
        &"validate",
        &"domains/delivery.jshop",
        &"problems/delivery.jshop",
        &timed,
    ]);
    let said = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(3), "{said}");
    assert!(said.contains("INVALID at step 2"), "{said}");
    // The REPL's :apply says it too.
    let script = write(
        dir.path(),
        "s.repl",
        ":load domains/delivery.jshop\n:load problems/delivery.jshop\n:apply (!load p1)\n",
    );
    let o = aerie(&[&"repl", &"--batch", &script]);
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains("(!load p1) does not apply: `!load` takes 3 arguments, not 1"),
        "{said}"
    );
}

#[test]
fn counts_are_singular_for_one_and_masses_are_shown_rounded() {
    // A one-part scene was "1 parts, 1 levels, ... 1 stability checks"; the box of 0.2 x 0.2 x
    // 0.1 m at 1000 kg/m³ "weighs 4.000000000000001 kg" (its volume's floating-point noise).
    let dir = tempfile::tempdir().unwrap();
    let two = include_str!("../fixtures/scenes/two_boxes.toml");
    let one = &two[..two.rfind("[[part]]").unwrap()];
    let s = write(dir.path(), "one.toml", one);
    let o = aerie(&[&"assemble", &s, &"--check"]);
    let said = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{said}");
    assert!(
        said.contains("two: 1 part, 1 level, widest level 1, 1 stability check (median"),
        "{said}"
    );
    assert!(said.contains("stands (1 simulation)"), "{said}");
    let o = aerie(&[&"allocate", &s, &"--no-progress"]);
    let said = unwrapped(&fails(&o, 3, &["aerie::allocation::needs_pair"]));
    assert!(
        said.contains("part `Base` weighs 4 kg, more than uav1's payload of 0.6 kg"),
        "{said}"
    );
}

#[test]
fn counts_read_in_the_singular_for_one_and_in_the_plural_otherwise() {
    // Messages said "checked 1 file(s): 1 error(s)", "holds 1 plan(s)", "takes 3 argument(s)";
    // every count now agrees with its number, `u64` counts too (the progress line's nodes).
    use aerie::output::{count, either};
    assert_eq!(count(1u64, "plan"), "1 plan");
    assert_eq!(count(0u64, "plan"), "0 plans");
    assert_eq!(count(2usize, "branch"), "2 branches");
    assert_eq!(either(&[1], "argument"), "1 argument");
    assert_eq!(either(&[3], "argument"), "3 arguments");
    assert_eq!(either(&[1, 2], "argument"), "1 or 2 arguments");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.jshop");
    std::fs::write(&bad, "(defdomain d ((:operator (!a) () () ()))").unwrap();
    let said = aerie(&[&"check", &bad]);
    let said = String::from_utf8_lossy(&said.stderr);
    assert!(
        said.contains("checked 1 file: 1 error, 0 warnings"),
        "{said}"
    );
    // A predicate nothing makes true, read in three places, checked with two problems.
    let domain = dir.path().join("d.jshop");
    std::fs::write(
        &domain,
        "(defdomain d ((:operator (!a) ((ghost)) () ()) (:operator (!b) ((ghost)) () ())\n\
         (:operator (!c) ((ghost)) () ())))\n",
    )
    .unwrap();
    let problem = |name: &str| {
        let path = dir.path().join(format!("{name}.jshop"));
        std::fs::write(&path, format!("(defproblem {name} d () ((!a)))\n")).unwrap();
        path
    };
    let (p1, p2) = (problem("p1"), problem("p2"));
    let said = aerie(&[&"check", &domain, &p1, &p2]);
    super::run::says(
        &String::from_utf8_lossy(&said.stderr),
        &[
            "no initial state (of the 2 problems checked)",
            "read here and in 2 more places",
            "checked 3 files: 0 errors, 0 warnings, 1 note",
        ],
    );
    // Read in two places, checked with one problem.
    std::fs::write(
        &domain,
        "(defdomain d ((:operator (!a) ((ghost)) () ()) (:operator (!b) ((ghost)) () ())))\n",
    )
    .unwrap();
    let said = aerie(&[&"check", &domain, &p1]);
    super::run::says(
        &String::from_utf8_lossy(&said.stderr),
        &[
            "no initial state (of the 1 problem checked)",
            "read here and in 1 more place",
            "checked 2 files: 0 errors, 0 warnings, 1 note",
        ],
    );
}
