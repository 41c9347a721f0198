//! Running the `aerie` binary as the hardening tests do: from the crate root, under a 4 GB
//! address-space limit (`ulimit -v`) and a time-out, so that a case that ran away with the
//! memory or hung fails as such.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::Duration;

pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The address-space limit of every run, in KiB (4 GB).
pub const MEMORY_KIB: u64 = 4 * 1024 * 1024;

/// One argument of [`aerie`]: a `&str`, a path, ...
pub type Arg<'a> = &'a dyn AsRef<OsStr>;

/// `aerie ARGS...` from the crate root, under the memory limit, stopped after 120 s.
pub fn aerie(args: &[Arg]) -> Output {
    aerie_with(args, &[])
}

/// [`aerie`] with environment variables set.
pub fn aerie_with(args: &[Arg], env: &[(&str, &str)]) -> Output {
    let mut cmd = assert_cmd::Command::from_std(under(MEMORY_KIB, args));
    cmd.envs(env.iter().copied())
        .timeout(Duration::from_secs(120));
    cmd.output().unwrap()
}

/// The command `aerie ARGS...` from the crate root under an address-space limit of `kib` KiB
/// (to spawn and read as it runs, or to run under another limit).
pub fn under(kib: u64, args: &[Arg]) -> std::process::Command {
    let mut cmd = std::process::Command::new("sh");
    cmd.current_dir(ROOT)
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(assert_cmd::cargo::cargo_bin("aerie"))
        .args(args.iter().map(|a| a.as_ref()));
    cmd
}

/// Asserts the exit code and that stderr contains every one of `needles`; returns stderr.
#[track_caller]
pub fn fails(out: &Output, code: i32, needles: &[&str]) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(
        out.status.code(),
        Some(code),
        "stdout: {}\nstderr: {stderr}",
        String::from_utf8_lossy(&out.stdout)
    );
    for n in needles {
        assert!(stderr.contains(n), "`{n}` not in stderr:\n{stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// Asserts that every one of `needles` is in the message `said` read as one line: miette's
/// wrapped lines joined, the bars of its source boxes removed.
#[track_caller]
pub fn says(said: &str, needles: &[&str]) {
    let flat: Vec<&str> = said
        .lines()
        .map(|l| l.trim().trim_start_matches('│').trim())
        .collect();
    let flat = flat.join(" ");
    for m in needles {
        assert!(flat.contains(m), "`{m}` not in:\n{said}");
    }
}

/// A named pipe at `path` (made with mkfifo(1)).
pub fn mkfifo(path: &Path) {
    let made = std::process::Command::new("mkfifo").arg(path).status();
    assert!(made.unwrap().success(), "mkfifo {}", path.display());
}

pub fn write(dir: &Path, name: &str, text: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

pub fn root(rel: &str) -> PathBuf {
    Path::new(ROOT).join(rel)
}

/// No temporary file of an atomic write is left in `dir`.
#[track_caller]
pub fn no_temporary_files(dir: &Path) {
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

/// Every `--help` stands on its own: no reference to documents a user of the binary does not
/// have (the SPEC, the rustdoc, the repository's markdown files).
#[test]
fn help_texts_are_self_contained() {
    let commands = [
        "", "plan", "check", "fmt", "mtp", "validate", "gantt", "repl", "assemble", "allocate",
        "mission",
    ];
    for c in commands {
        let args: Vec<&str> = [c, "--help"]
            .into_iter()
            .filter(|a| !a.is_empty())
            .collect();
        let out = assert_cmd::Command::cargo_bin("aerie")
            .unwrap()
            .args(&args)
            .output()
            .unwrap();
        assert!(out.status.success(), "aerie {c} --help");
        let help = String::from_utf8(out.stdout).unwrap();
        for cited in ["SPEC", "§", "rustdoc", ".md", "module documentation"] {
            assert!(
                !help.contains(cited),
                "`aerie {c} --help` cites {cited}:\n{help}"
            );
        }
    }
}
