//! Reading input files (`aerie::input`), through every kind of reader of the binary (JSHOP2
//! text, JSON schedule, TOML scene, XML assembly plan): what is not a regular file, too large,
//! missing, not UTF-8 or unreadable is an error naming the path (`aerie::input::*`, or the
//! JSHOP2 reader's `aerie::syntax::*`); a UTF-8 BOM is skipped and CR-only or CRLF line ends
//! count as line ends, the error drawn on its own line.

use super::run::{Arg, aerie, aerie_with, fails, write};
use std::os::unix::fs::symlink;
use std::path::Path;

/// The subcommands and how each names its one input: `aerie ARGS... INPUT`.
fn readers(dir: &Path) -> Vec<(&'static str, Vec<String>)> {
    let scene = write(
        dir,
        "s.toml",
        std::fs::read(super::run::root("problems/arcas11/scene.toml")).unwrap(),
    );
    let out = |name: &str| dir.join(name).display().to_string();
    vec![
        ("check", vec!["check".into()]),
        ("gantt", vec!["gantt".into(), "-o".into(), out("g.svg")]),
        (
            "assemble",
            vec!["assemble".into(), "-o".into(), out("a.xml")],
        ),
        (
            "allocate",
            vec![
                "allocate".into(),
                scene.display().to_string(),
                "-o".into(),
                out("alloc.json"),
                "--assembly".into(),
            ],
        ),
    ]
}

/// Runs every reader on `input`: each fails with exit 1, names the path, says `why` and
/// writes nothing.
#[track_caller]
fn every_reader_refuses(input: &Path, why: &str, env: &[(&str, &str)]) {
    let dir = tempfile::tempdir().unwrap();
    let shown = input.display().to_string();
    for (name, args) in readers(dir.path()) {
        let mut all: Vec<Arg> = args.iter().map(|a| a as Arg).collect();
        all.push(&input);
        let out = aerie_with(&all, env);
        let stderr = fails(&out, 1, &[&shown, why]);
        assert!(stderr.len() < 4000, "{name}: {stderr}");
        for f in ["g.svg", "a.xml", "alloc.json"] {
            assert!(!dir.path().join(f).exists(), "{name} wrote {f}");
        }
    }
}

#[test]
fn an_endless_device_is_refused_without_reading_it() {
    every_reader_refuses(
        Path::new("/dev/zero"),
        "a character device, not a regular file",
        &[],
    );
}

#[test]
fn a_folder_given_as_a_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    every_reader_refuses(dir.path(), "a folder, not a regular file", &[]);
}

#[test]
fn a_missing_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    every_reader_refuses(&dir.path().join("nothing.here"), "no such file", &[]);
}

#[test]
fn a_file_over_the_size_limit_is_refused_with_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let big = write(dir.path(), "big", vec![b' '; 8192]);
    every_reader_refuses(
        &big,
        "8192 bytes, over the input size limit of 6144 bytes",
        &[("AERIE_MAX_INPUT_SIZE", "6K")],
    );
}

#[test]
fn a_path_the_system_cannot_open_is_an_io_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "plain.json", "{}");
    // through a regular file as if it were a folder, and a loop of links: refused even as root
    let through = file.join("inside.json");
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    symlink(&b, &a).unwrap();
    symlink(&a, &b).unwrap();
    for (input, why) in [
        (&through, "Not a directory"),
        (&a, "Too many levels of symbolic links"),
    ] {
        every_reader_refuses(input, why, &[]);
        let out = aerie(&[&"gantt", input, &"-o", &dir.path().join("g.svg")]);
        fails(&out, 1, &["aerie::input::io", why]);
    }
}

#[test]
fn latin1_text_is_refused_at_its_byte() {
    let dir = tempfile::tempdir().unwrap();
    let domain = write(
        dir.path(),
        "d.jshop",
        b"(defdomain d ((:operator (!a) () () ((caf\xe9)))))",
    );
    let out = aerie(&[&"check", &domain]);
    fails(&out, 1, &["aerie::syntax::binary_file", "d.jshop:1:42"]);
    let json = write(dir.path(), "s.json", b"{\"steps\": [\"caf\xe9\"]}");
    let out = aerie(&[&"gantt", &json, &"-o", &dir.path().join("g.svg")]);
    fails(&out, 1, &["aerie::input::not_text", "s.json", "byte 15"]);
    let scene = write(dir.path(), "s.toml", b"name = \"caf\xe9\"\n");
    let out = aerie(&[&"assemble", &scene]);
    fails(&out, 1, &["s.toml", "not UTF-8 text (byte 11)"]);
}

/// A domain whose third line has a warning (`?y` never bound), with `sep` between lines.
fn domain_with_a_warning_on_line_3(sep: &str) -> String {
    [
        "(defdomain d (",
        "(:operator (!a) () () ())",
        "(:operator (!b ?x) () () (?y))))",
    ]
    .join(sep)
}

#[test]
fn cr_only_and_crlf_line_ends_draw_the_right_line() {
    for sep in ["\r", "\r\n", "\n"] {
        let dir = tempfile::tempdir().unwrap();
        let d = write(dir.path(), "d.jshop", domain_with_a_warning_on_line_3(sep));
        let out = aerie(&[&"check", &d]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{sep:?}: {stderr}");
        assert!(stderr.contains("d.jshop:3:27"), "{sep:?}: {stderr}");
        assert!(
            stderr.contains(" 3 │ (:operator (!b ?x) () () (?y))))"),
            "{sep:?}: {stderr}"
        );
        assert!(!stderr.contains('\r'), "{sep:?}: {stderr:?}");
    }
}

#[test]
fn a_utf8_bom_is_skipped_and_columns_count_from_after_it() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("\u{feff}{}", domain_with_a_warning_on_line_3("\n"));
    let d = write(dir.path(), "d.jshop", &text);
    let out = aerie(&[&"check", &d]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("d.jshop:3:27"), "{stderr}");
    // a BOM on the first line does not shift it either
    let one = write(
        dir.path(),
        "one.jshop",
        "\u{feff}(defdomain d ((:operator (!b ?x) () () (?y))))",
    );
    let out = aerie(&[&"check", &one]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("one.jshop:1:41"), "{stderr}");
    assert!(!stderr.contains('\u{feff}'), "{stderr}");
    // and a problem with a BOM plans
    let p = write(dir.path(), "p.jshop", "\u{feff}(defproblem p d () ((!a)))");
    let out = aerie(&[&"plan", &d, &p]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
