//! Data safety and inputs (issue 16): no output goes over an input (also through links), two
//! outputs of one command never share a file, nothing is written unless the whole command
//! succeeded; inputs are regular files under the size limit, each refusal naming the path.
//! Every run is under the 4 GB address-space limit of [`super::run`].

use super::run::{aerie, aerie_with, fails, mkfifo, no_temporary_files, root, write};
use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};

const DOMAIN: &str = "domains/delivery.jshop";
const PROBLEM: &str = "problems/delivery.jshop";

fn copy(dir: &Path, from: &str, name: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::copy(root(from), &p).unwrap();
    p
}

#[track_caller]
fn unchanged(path: &Path, from: &str) {
    assert_eq!(
        std::fs::read(path).unwrap(),
        std::fs::read(root(from)).unwrap(),
        "{} changed",
        path.display()
    );
}

#[test]
fn mtp_refuses_to_write_over_its_domain_also_through_links() {
    let dir = tempfile::tempdir().unwrap();
    let d = copy(dir.path(), DOMAIN, "d.jshop");
    let soft = dir.path().join("soft.jshop");
    symlink(&d, &soft).unwrap();
    let hard = dir.path().join("hard.jshop");
    std::fs::hard_link(&d, &hard).unwrap();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    let dotted = dir.path().join("sub/../d.jshop");
    for out in [&d, &soft, &hard, &dotted] {
        let o = aerie(&[&"mtp", &d, &"-o", out]);
        fails(
            &o,
            1,
            &[
                "aerie::output::overwrites_input",
                &out.display().to_string(),
            ],
        );
        unchanged(&d, DOMAIN);
    }
}

#[test]
fn mtp_refuses_two_outputs_on_one_file() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("x.jshop");
    let o = aerie(&[
        &"mtp",
        &DOMAIN,
        &"-o",
        &x,
        &"--problem",
        &PROBLEM,
        &"--problem-output",
        &x,
    ]);
    fails(&o, 1, &["aerie::output::same_output"]);
    assert!(!x.exists(), "nothing is written");
    // The same through a link to an existing file.
    write(dir.path(), "y.jshop", "old");
    symlink(dir.path().join("y.jshop"), dir.path().join("link.jshop")).unwrap();
    let o = aerie(&[
        &"mtp",
        &DOMAIN,
        &"-o",
        &dir.path().join("y.jshop"),
        &"--problem",
        &PROBLEM,
        &"--problem-output",
        &dir.path().join("link.jshop"),
    ]);
    fails(&o, 1, &["aerie::output::same_output"]);
    assert_eq!(std::fs::read(dir.path().join("y.jshop")).unwrap(), b"old");
}

#[test]
fn mtp_with_a_bad_problem_leaves_the_domain_output_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let out = write(dir.path(), "out.jshop", "old");
    let bad = write(dir.path(), "bad.jshop", "(defproblem p delivery ((at truck");
    let o = aerie(&[
        &"mtp",
        &DOMAIN,
        &"-o",
        &out,
        &"--problem",
        &bad,
        &"--problem-output",
        &dir.path().join("p.jshop"),
    ]);
    fails(&o, 1, &["bad.jshop"]);
    assert_eq!(std::fs::read(&out).unwrap(), b"old");
    assert!(!dir.path().join("p.jshop").exists());
    // And both are written when both succeed, through a symbolic link too.
    let target = write(dir.path(), "target.jshop", "old");
    symlink(&target, dir.path().join("via.jshop")).unwrap();
    let o = aerie(&[
        &"mtp",
        &DOMAIN,
        &"-o",
        &dir.path().join("via.jshop"),
        &"--problem",
        &PROBLEM,
        &"--problem-output",
        &dir.path().join("p.jshop"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        std::fs::symlink_metadata(dir.path().join("via.jshop"))
            .unwrap()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .contains("defdomain")
    );
    assert!(
        std::fs::read_to_string(dir.path().join("p.jshop"))
            .unwrap()
            .contains("defproblem")
    );
    no_temporary_files(dir.path());
}

#[test]
fn gantt_assemble_allocate_and_mission_refuse_to_write_over_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let json = write(d, "plan.json", "{}");
    let o = aerie(&[&"gantt", &json, &"-o", &json]);
    fails(&o, 1, &["aerie::output::overwrites_input"]);
    assert_eq!(std::fs::read(&json).unwrap(), b"{}");

    let scene = copy(d, "problems/arcas11/scene.toml", "s.toml");
    let o = aerie(&[&"assemble", &scene, &"-o", &scene]);
    fails(&o, 1, &["aerie::output::overwrites_input"]);
    unchanged(&scene, "problems/arcas11/scene.toml");

    let o = aerie(&[&"allocate", &scene, &"-o", &scene, &"--no-progress"]);
    fails(&o, 1, &["aerie::output::overwrites_input"]);
    unchanged(&scene, "problems/arcas11/scene.toml");

    // The scene is named like one of the six files the mission writes into its folder.
    let named = copy(d, "problems/arcas11/scene.toml", "plan.txt");
    let o = aerie(&[&"mission", &named, &"--out", &d, &"--quiet"]);
    fails(&o, 1, &["aerie::output::overwrites_input", "plan.txt"]);
    unchanged(&named, "problems/arcas11/scene.toml");
    assert!(
        !d.join("gantt.svg").exists(),
        "no file of the mission is written"
    );
}

#[test]
fn the_repl_never_saves_over_a_loaded_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = copy(dir.path(), DOMAIN, "d.jshop");
    let p = copy(dir.path(), PROBLEM, "p.jshop");
    let (ds, ps) = (d.display(), p.display());
    let saved = dir.path().join("saved.jshop");
    let script = write(
        dir.path(),
        "s.repl",
        format!(
            ":load {ds}\n:load {ps}\n:mtp\n:save {ds}\n:save {ps}\n:plan\n\
             :gantt {ps} --rows truck\n:save {}\n",
            saved.display()
        ),
    );
    let o = aerie(&[&"repl", &"--batch", &script]);
    assert_eq!(o.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        stdout
            .matches("the output would overwrite an input")
            .count(),
        3,
        "{stdout}"
    );
    unchanged(&d, DOMAIN);
    unchanged(&p, PROBLEM);
    assert!(saved.exists(), "{stdout}");
}

#[test]
fn inputs_must_be_regular_files() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    mkfifo(&fifo);
    let missing = dir.path().join("missing.jshop");
    let cases: [(&dyn AsRef<std::ffi::OsStr>, &str); 4] = [
        (&"/dev/zero", "a character device, not a regular file"),
        (&fifo, "a FIFO, not a regular file"),
        (&dir.path(), "a folder, not a regular file"),
        (&missing, "no such file"),
    ];
    for (input, says) in cases {
        let name = Path::new(input.as_ref()).display().to_string();
        fails(&aerie(&[&"plan", &DOMAIN, input]), 1, &[&name, says]);
        fails(&aerie(&[&"plan", input, &PROBLEM]), 1, &[&name, says]);
        fails(&aerie(&[&"check", input]), 1, &[&name, says]);
        fails(
            &aerie(&[&"gantt", input, &"-o", &dir.path().join("g.svg")]),
            1,
            &[&name, says],
        );
        fails(&aerie(&[&"assemble", input]), 1, &[&name, says]);
        fails(
            &aerie(&[&"allocate", input, &"--no-progress"]),
            1,
            &[&name, says],
        );
        fails(
            &aerie(&[&"mission", input, &"--out", &dir.path().join("m")]),
            1,
            &[&name, says],
        );
        let o = aerie(&[&"repl", &"--batch", input]);
        fails(&o, 1, &[&name, says]);
    }
}

#[test]
fn inputs_over_the_size_limit_are_refused() {
    let o = aerie(&[&"plan", &DOMAIN, &PROBLEM, &"--max-input-size", &"1K"]);
    fails(&o, 1, &["over the input size limit of 1024 bytes", DOMAIN]);
    let o = aerie_with(&[&"check", &DOMAIN], &[("AERIE_MAX_INPUT_SIZE", "100")]);
    fails(&o, 1, &["over the input size limit of 100 bytes"]);
    let o = aerie(&[&"plan", &DOMAIN, &PROBLEM, &"--max-input-size", &"1M"]);
    assert!(o.status.success());
    let o = aerie(&[&"plan", &DOMAIN, &PROBLEM, &"--max-input-size", &"lots"]);
    fails(&o, 2, &["not a size"]);
    // A limit of 0 would refuse every input: a bad command line, from the variable too.
    let o = aerie_with(&[&"check", &DOMAIN], &[("AERIE_MAX_INPUT_SIZE", "0")]);
    fails(&o, 2, &["the smallest is 1 byte"]);
}

#[test]
fn input_errors_carry_their_codes() {
    // `aerie gantt` reports the reader's own error (the JSHOP2 readers fold it into theirs).
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g.svg");
    let latin1 = write(dir.path(), "latin1.json", b"{\"steps\": [\"caf\xe9\"]}");
    let big = write(dir.path(), "big.json", vec![b' '; 2048]);
    let missing = dir.path().join("missing.json");
    let cases: [(&dyn AsRef<std::ffi::OsStr>, &str); 4] = [
        (&missing, "aerie::input::missing"),
        (&"/dev/zero", "aerie::input::not_a_file"),
        (&big, "aerie::input::too_large"),
        (&latin1, "aerie::input::not_text"),
    ];
    for (input, code) in cases {
        let o = aerie(&[&"gantt", input, &"-o", &out, &"--max-input-size", &"1K"]);
        fails(&o, 1, &[code]);
    }
    assert!(!out.exists());
}

/// A box of 0.2 x 0.2 x 0.1 m as an OBJ mesh.
const BOX_OBJ: &str = "o base\nv -0.1 -0.1 -0.05\nv 0.1 -0.1 -0.05\nv 0.1 0.1 -0.05\nv -0.1 0.1 -0.05\n\
v -0.1 -0.1 0.05\nv 0.1 -0.1 0.05\nv 0.1 0.1 0.05\nv -0.1 0.1 0.05\n\
f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

#[test]
fn mission_checks_its_outputs_before_the_run_and_names_only_the_files_it_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let obj = write(d, "base.obj", BOX_OBJ);
    // The two-box mission with its base read from the mesh.
    let scene = include_str!("../fixtures/scenes/two_boxes.toml")
        .replacen(
            "shape = { box = [0.2, 0.2, 0.1] }",
            "shape = { mesh = { file = \"base.obj\" } }\nmass = 0.3",
            1,
        )
        .replacen(
            "shape = { box = [0.1, 0.1, 0.1] }",
            "shape = { box = [0.1, 0.1, 0.1] }\nmass = 0.2",
            1,
        );
    assert!(scene.contains("base.obj") && scene.contains("mass = 0.2"));
    let scene = write(d, "s.toml", scene);

    // structure.svg is a link to the mesh: refused before the run (which, with one search
    // node, would end at the planner's limit, exit 4), the mesh as it was.
    let out = d.join("linked");
    std::fs::create_dir(&out).unwrap();
    symlink(&obj, out.join("structure.svg")).unwrap();
    let o = aerie(&[&"mission", &scene, &"--out", &out, &"--max-nodes", &"1"]);
    fails(&o, 1, &["aerie::output::overwrites_input", "structure.svg"]);
    assert_eq!(std::fs::read_to_string(&obj).unwrap(), BOX_OBJ);
    assert_eq!(
        std::fs::read_dir(&out).unwrap().count(),
        1,
        "nothing written"
    );
    // The same limit without the link: the run stops (exit 4) and writes nothing.
    let stopped = d.join("stopped");
    let o = aerie(&[&"mission", &scene, &"--out", &stopped, &"--max-nodes", &"1"]);
    fails(&o, 4, &[]);
    assert!(!stopped.exists(), "no folder for a mission that failed");
    assert!(o.stdout.is_empty(), "nothing claimed");

    // A mission that runs says, after the run, exactly the files it wrote.
    let fresh = d.join("fresh");
    let o = aerie(&[&"mission", &scene, &"--out", &fresh]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    let last = stdout.lines().last().unwrap();
    let said = format!("wrote 9 files in {}: ", fresh.display());
    assert!(last.starts_with(&said), "{stdout}");
    let mut named: Vec<&str> = last[said.len()..].split(", ").collect();
    let mut there: Vec<String> = std::fs::read_dir(&fresh)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    named.sort_unstable();
    there.sort_unstable();
    assert_eq!(named, there);
    no_temporary_files(&fresh);
}
