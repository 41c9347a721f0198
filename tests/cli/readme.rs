//! Every shell block of the README runs as written: each ```` ```sh ```` line (in order, all in
//! one scratch folder that sees the project's files and `../shared`, so that nothing is written
//! into the source tree) exits 0, and each ```` ```console ```` transcript (`$ COMMAND`, then what
//! it prints; for `aerie repl`, the `aerie> ` entries are its input) prints what the README shows,
//! times in milliseconds aside. ```` ```text ```` blocks are synopses, not commands; a block
//! without a label fails the test. Commands that are not Aerie's own (the test suite itself,
//! cargo-fuzz) are listed in `NOT_RUN` and counted in the output.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Commands the test does not run (by their start): the suite itself and the fuzzers.
const NOT_RUN: &[&str] = &[
    "cargo test --release",
    "cargo install cargo-fuzz",
    "cd fuzz && cargo +nightly fuzz run",
];

struct Block {
    label: String,
    first_line: usize,
    lines: Vec<String>,
}

fn blocks(readme: &str) -> Vec<Block> {
    let mut out: Vec<Block> = Vec::new();
    let mut open: Option<Block> = None;
    for (i, line) in readme.lines().enumerate() {
        match (line.strip_prefix("```"), open.take()) {
            (Some(label), None) => {
                open = Some(Block {
                    label: label.trim().to_string(),
                    first_line: i + 1,
                    lines: Vec::new(),
                })
            }
            (Some(_), Some(b)) => out.push(b),
            (None, Some(mut b)) => {
                b.lines.push(line.to_string());
                open = Some(b);
            }
            (None, None) => {}
        }
    }
    assert!(open.is_none(), "a code block of the README is never closed");
    out
}

/// A scratch folder `aerie/` holding links to every entry of the project root (but `target`
/// and `out`), next to a link `shared` to `../shared`.
fn scratch() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("aerie");
    std::fs::create_dir(&root).unwrap();
    for entry in std::fs::read_dir(ROOT).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name();
        if name == "target" || name == "out" || name == ".git" {
            continue;
        }
        std::os::unix::fs::symlink(entry.path(), root.join(&name)).unwrap();
    }
    let shared = crate::support::shared::require(Path::new(ROOT).join("../shared"));
    if let Some(shared) = shared {
        std::os::unix::fs::symlink(shared.canonicalize().unwrap(), dir.path().join("shared"))
            .unwrap();
    }
    (dir, root)
}

/// `cargo run --release -- ARGS` is `aerie ARGS`; the trailing `# comment` goes, its
/// `exit code N` (and what follows) gives the expected exit code.
fn command(line: &str) -> (String, i32) {
    let (cmd, comment) = match line.find(" #") {
        Some(i) => (line[..i].trim(), &line[i + 2..]),
        None => (line.trim(), ""),
    };
    let code = comment.trim().strip_prefix("exit code ").map_or(0, |n| {
        let digits: String = n.chars().take_while(char::is_ascii_digit).collect();
        digits.parse().unwrap()
    });
    let cmd = match cmd.strip_prefix("cargo run --release -- ") {
        Some(rest) => format!("aerie {rest}"),
        None => cmd.to_string(),
    };
    (cmd, code)
}

fn run(root: &Path, cmd: &str, stdin: &str) -> (i32, String) {
    let bin = Path::new(env!("CARGO_BIN_EXE_aerie")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(cmd)
        .current_dir(root)
        .env("PATH", path)
        .env("COLUMNS", "80")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    (out.status.code().unwrap_or(-1), text)
}

/// `12.3 ms`, `12.3ms` and JSON's `"time_ms":0.0123` become `T ms` and `"time_ms":T`: what
/// varies from run to run.
fn mask(text: &str) -> String {
    let mut out = Vec::new();
    for line in text.lines() {
        let mut line = line.to_string();
        if let Some(i) = line.find("\"time_ms\":") {
            let at = i + "\"time_ms\":".len();
            let end = line[at..]
                .find(|c: char| !(c.is_ascii_digit() || ".eE-+".contains(c)))
                .map_or(line.len(), |n| at + n);
            line.replace_range(at..end, "T");
        }
        let words: Vec<&str> = line.split(' ').collect();
        let mut masked = Vec::with_capacity(words.len());
        for (i, w) in words.iter().enumerate() {
            let number =
                |w: &str| !w.is_empty() && w.chars().all(|c| c.is_ascii_digit() || c == '.');
            if number(w) && words.get(i + 1).is_some_and(|n| n.starts_with("ms")) {
                masked.push("T".to_string());
            } else {
                masked.push(w.to_string());
            }
        }
        out.push(masked.join(" ").trim_end().to_string());
    }
    out.join("\n").trim_end().to_string()
}

/// One `$ COMMAND` of a console block and the lines it prints.
fn transcripts(b: &Block) -> Vec<(String, Vec<String>)> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for line in &b.lines {
        match line.strip_prefix("$ ") {
            Some(cmd) => out.push((cmd.to_string(), Vec::new())),
            None => match out.last_mut() {
                Some((_, shown)) => shown.push(line.clone()),
                None => panic!(
                    "README line {}: a console block starts with `$ `",
                    b.first_line
                ),
            },
        }
    }
    out
}

#[test]
fn every_shell_block_of_the_readme_runs_as_written() {
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap();
    let (_dir, root) = scratch();
    let (mut ran, mut not_run) = (0, Vec::new());
    for b in blocks(&readme) {
        match b.label.as_str() {
            "text" => {}
            "sh" => {
                for line in &b.lines {
                    let t = line.trim();
                    if t.is_empty() || t.starts_with('#') {
                        continue;
                    }
                    let (cmd, want) = command(t);
                    if NOT_RUN.iter().any(|n| cmd.starts_with(n)) {
                        not_run.push(cmd);
                        continue;
                    }
                    let (code, text) = run(&root, &cmd, "");
                    assert_eq!(code, want, "README line {}: `{cmd}`\n{text}", b.first_line);
                    ran += 1;
                }
            }
            "console" => {
                for (cmd, shown) in transcripts(&b) {
                    let (cmd, want) = command(&cmd);
                    let input: String = shown
                        .iter()
                        .filter_map(|l| l.strip_prefix("aerie> ").or(l.strip_prefix("...... ")))
                        .map(|l| format!("{l}\n"))
                        .collect();
                    let (code, text) = run(&root, &cmd, &input);
                    assert_eq!(code, want, "README line {}: `{cmd}`\n{text}", b.first_line);
                    assert_eq!(
                        mask(&text),
                        mask(&shown.join("\n")),
                        "README line {}: `{cmd}` prints something else",
                        b.first_line
                    );
                    ran += 1;
                }
            }
            other => panic!(
                "README line {}: code block labelled `{other}`: label it sh (commands), console \
                 (a transcript) or text",
                b.first_line
            ),
        }
    }
    println!(
        "README: {ran} commands ran, {} not run: {not_run:?}",
        not_run.len()
    );
    assert!(ran >= 15, "only {ran} README commands ran");
}
/// A table cell's code: `` `x` `` or ``` `` x `` ```.
fn code_cell(cell: &str) -> String {
    let c = cell.trim();
    match c.strip_prefix("``").and_then(|c| c.strip_suffix("``")) {
        Some(inner) => inner.trim().to_string(),
        None => c.trim_matches('`').to_string(),
    }
}

#[test]
fn every_bad_input_of_the_readme_table_gets_its_answer() {
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap();
    let section = readme
        .split("\n## Bad input\n")
        .nth(1)
        .expect("a section `## Bad input`");
    let section = section.split("\n## ").next().unwrap();
    let (_dir, root) = scratch();
    let mut rows = 0;
    for line in section.lines().filter(|l| l.starts_with("| ")).skip(1) {
        let cells: Vec<&str> = line.trim().trim_matches('|').split(" | ").collect();
        assert_eq!(
            cells.len(),
            4,
            "README bad-input row with {} cells: {line}",
            cells.len()
        );
        let (cmd, code, says) = (code_cell(cells[1]), cells[2].trim(), code_cell(cells[3]));
        let code: i32 = code.parse().unwrap();
        let (got, text) = run(&root, &cmd, "");
        assert_eq!(got, code, "`{cmd}`\n{text}");
        assert!(
            text.contains(&says),
            "`{cmd}` does not say `{says}`:\n{text}"
        );
        assert!(!text.contains("panicked"), "`{cmd}`\n{text}");
        rows += 1;
    }
    assert!(
        rows >= 15,
        "only {rows} rows in the README's bad-input table"
    );
}
