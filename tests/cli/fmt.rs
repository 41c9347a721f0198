//! `aerie fmt`: several files, `--check`, `--write` (atomic, permissions kept), broken files
//! left alone.

use super::run::no_temporary_files;
use assert_cmd::Command;
use predicates::str::contains;
use std::path::{Path, PathBuf};

fn aerie() -> Command {
    Command::cargo_bin("aerie").unwrap()
}

const MESSY: &str = "; the domain\n(defdomain d (   ; its elements\n(:operator (!a ?x) ((p ?x)) () ((q ?x)))\n\n\n; the method\n(:method (m ?x) () ((!a ?x) (!a ?x)))))\n";
const PROBLEM: &str = "(defproblem p d ((p x)) ((m x)))\n";

/// A folder with a messy domain, a problem already formatted and a broken file.
fn folder() -> (tempfile::TempDir, PathBuf, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let messy = dir.path().join("messy.jshop");
    let clean = dir.path().join("clean.jshop");
    let broken = dir.path().join("broken.jshop");
    std::fs::write(&messy, MESSY).unwrap();
    std::fs::write(&clean, PROBLEM).unwrap();
    let clean_text = aerie().arg("fmt").arg(&clean).output().unwrap().stdout;
    std::fs::write(&clean, clean_text).unwrap();
    std::fs::write(&broken, "(defdomain d ((:operator (!a) ((p 1.)) () ())))\n").unwrap();
    (dir, messy, clean, broken)
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

#[test]
fn fmt_prints_every_file_with_its_comments() {
    let (_dir, messy, clean, _) = folder();
    let out = aerie().arg("fmt").arg(&messy).arg(&clean).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    insta::assert_snapshot!("fmt_two_files", text);
    assert!(
        text.contains("; the domain\n(defdomain d\n  ( ; its elements\n"),
        "{text}"
    );
    assert!(
        text.contains("\n    ; the method\n    (:method (m ?x)"),
        "{text}"
    );
    assert!(
        text.ends_with("(defproblem p d\n  ((p x))\n  ((m x)))\n"),
        "{text}"
    );
}

#[test]
fn fmt_check_names_the_files_to_format_and_changes_none() {
    let (_dir, messy, clean, _) = folder();
    aerie()
        .args(["fmt", "--check"])
        .arg(&clean)
        .assert()
        .success()
        .stderr("");
    aerie()
        .args(["fmt", "--check"])
        .arg(&messy)
        .arg(&clean)
        .assert()
        .code(1)
        .stderr(contains("messy.jshop: not formatted"))
        .stderr(contains("1 of 2 files not formatted"));
    assert_eq!(read(&messy), MESSY);
}

#[test]
fn fmt_write_rewrites_in_place_atomically() {
    let (dir, messy, clean, broken) = folder();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&messy, std::fs::Permissions::from_mode(0o640)).unwrap();
    }
    let expected = aerie().arg("fmt").arg(&messy).output().unwrap().stdout;
    let before_clean = std::fs::metadata(&clean).unwrap().modified().unwrap();
    aerie()
        .args(["fmt", "--write"])
        .arg(&messy)
        .arg(&clean)
        .arg(&broken)
        .assert()
        .code(1)
        .stderr(contains("messy.jshop: formatted"))
        .stderr(contains("aerie::syntax::bad_number"));
    assert_eq!(read(&messy).as_bytes(), expected);
    assert_eq!(
        std::fs::metadata(&clean).unwrap().modified().unwrap(),
        before_clean,
        "a formatted file is not rewritten"
    );
    assert!(
        read(&broken).contains("1."),
        "a broken file is left as it was"
    );
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&messy).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o640);
    }
    no_temporary_files(dir.path());
    aerie()
        .args(["fmt", "--check"])
        .arg(&messy)
        .arg(&clean)
        .assert()
        .success();
}

#[test]
fn fmt_write_keeps_a_hard_link() {
    // The rename of the formatted copy gave the path a new file: the other name of a file
    // linked into two folders kept the old text. It is now written into the same file.
    use std::os::unix::fs::MetadataExt;
    let (dir, messy, _, _) = folder();
    let other = dir.path().join("other-name.jshop");
    std::fs::hard_link(&messy, &other).unwrap();
    let expected = aerie().arg("fmt").arg(&messy).output().unwrap().stdout;
    let inode = std::fs::metadata(&messy).unwrap().ino();
    aerie()
        .args(["fmt", "--write"])
        .arg(&messy)
        .assert()
        .success()
        .stderr(contains("messy.jshop: formatted"));
    assert_eq!(read(&messy).as_bytes(), expected);
    assert_eq!(
        read(&other).as_bytes(),
        expected,
        "the other name sees it too"
    );
    let m = std::fs::metadata(&messy).unwrap();
    assert_eq!(
        (m.ino(), m.nlink()),
        (inode, 2),
        "still one file with two names"
    );
    no_temporary_files(dir.path());
}

#[test]
fn fmt_check_and_write_exclude_each_other() {
    aerie()
        .args(["fmt", "--check", "--write", "x.jshop"])
        .assert()
        .code(2);
}
