//! Exclusive resources (`(:- (mtp-exclusive TYPE) nil)`, grammar/mtp.md "Declarations") under
//! MTP: a schedule computed by hand, `aerie validate --mtp` accepting the plans of `aerie plan
//! --mtp` on several exclusive domains, the emitted files planning the same, and a type that
//! is not a fixed set of facts refused.

use assert_cmd::Command;
use predicates::str::contains;

fn aerie(args: &[&str]) -> String {
    let out = Command::cargo_bin("aerie")
        .unwrap()
        .args(args)
        .assert()
        .success();
    String::from_utf8(out.get_output().stdout.clone()).unwrap()
}

/// One UAV places two boxes, another inspects the first. `at` is keyed by the UAV, `placed` and
/// `inspected` by the box; placing only reads u1's place, so without the declaration both
/// placings start when u1 arrives (4). Declared exclusive, u1 does one thing at a time:
///
/// | step                  | waits for                                    | start | end |
/// |-----------------------|----------------------------------------------|-------|-----|
/// | `fly u1 home site` 4  | nothing                                      | 0     | 4   |
/// | `place u1 b1` 3       | u1's place written at 4; u1 busy until 4     | 4     | 7   |
/// | `place u1 b2` 3       | u1's place (4); u1 busy until 7              | 7     | 10  |
/// | `fly u2 home site` 4  | nothing                                      | 0     | 4   |
/// | `inspect u2 b1` 2     | u2's place (4), b1 placed at 7; u2 busy to 4 | 7     | 9   |
/// | `fly u1 site home` 4  | u1's place read until 10; u1 busy until 10   | 10    | 14  |
///
/// (b1 and b2 name no resource: they read 0 on their busy timelines.) Without the declaration
/// `place u1 b2` starts at 4 and `fly u1 site home` at 7.
const PLACE: &str = "(defdomain place (
  (:- (mtp-exclusive uav) nil)
  (:operator (!fly ?u ?a ?b) ((at ?u ?a) (dist ?a ?b ?d)) ((at ?u ?a)) ((at ?u ?b)) ?d)
  (:operator (!place ?u ?b) ((uav ?u) (at ?u site) (box ?b)) () ((placed ?b)) 3)
  (:operator (!inspect ?u ?b) ((at ?u site) (placed ?b)) () ((inspected ?b ?u)) 2)
  (:method (build ?u ?v) ()
    ((!fly ?u home site) (!place ?u b1) (!place ?u b2) (!fly ?v home site) (!inspect ?v b1)
     (!fly ?u site home)))))";
const PLACE_PROBLEM: &str = "(defproblem p place
  ((uav u1) (uav u2) (box b1) (box b2) (at u1 home) (at u2 home)
   (dist home site 4) (dist site home 4))
  ((build u1 u2)))";

/// Writes the files into `dir` and returns their paths.
fn files(dir: &tempfile::TempDir, named: &[(&str, &str)]) -> Vec<String> {
    named
        .iter()
        .map(|(name, text)| {
            let path = dir.path().join(name);
            std::fs::write(&path, text).unwrap();
            path.to_str().unwrap().to_string()
        })
        .collect()
}

#[test]
fn an_exclusive_uav_does_one_thing_at_a_time() {
    let dir = tempfile::tempdir().unwrap();
    let free = PLACE.replace("(:- (mtp-exclusive uav) nil)", "");
    let f = files(
        &dir,
        &[
            ("d.jshop", PLACE),
            ("free.jshop", &free),
            ("p.jshop", PLACE_PROBLEM),
        ],
    );
    assert_eq!(
        aerie(&["plan", "--mtp", &f[0], &f[2], "--format", "timed"]),
        "0.000: (fly u1 home site) [4.000]\n\
         0.000: (fly u2 home site) [4.000]\n\
         4.000: (place u1 b1) [3.000]\n\
         7.000: (place u1 b2) [3.000]\n\
         7.000: (inspect u2 b1) [2.000]\n\
         10.000: (fly u1 site home) [4.000]\n"
    );
    assert_eq!(
        aerie(&["plan", "--mtp", &f[1], &f[2], "--format", "timed"]),
        "0.000: (fly u1 home site) [4.000]\n\
         0.000: (fly u2 home site) [4.000]\n\
         4.000: (place u1 b1) [3.000]\n\
         4.000: (place u1 b2) [3.000]\n\
         7.000: (inspect u2 b1) [2.000]\n\
         7.000: (fly u1 site home) [4.000]\n"
    );
    // the overlapping plan is not one of the exclusive domain, and the validator names both steps
    let overlapping = dir.path().join("overlapping.txt");
    std::fs::write(
        &overlapping,
        aerie(&["plan", "--mtp", &f[1], &f[2], "--format", "jshop2"]),
    )
    .unwrap();
    Command::cargo_bin("aerie")
        .unwrap()
        .args(["validate", "--mtp", &f[0], &f[2]])
        .arg(&overlapping)
        .assert()
        .code(3)
        .stdout(contains("step 3"))
        .stdout(contains("exclusive resource u1"));
}

/// `aerie plan --mtp` on `domain` (text) and `problem` (a path or text), then `aerie validate
/// --mtp` of its plan; and the files `aerie mtp` emits plan the same (they are what JSHOP2
/// runs). Returns the timed plan.
fn plans_validate(domain: &str, problem: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let problem = match std::fs::read_to_string(problem) {
        Ok(text) => text,
        Err(_) => problem.to_string(),
    };
    let f = files(&dir, &[("d.jshop", domain), ("p.jshop", &problem)]);
    let (d, p) = (f[0].as_str(), f[1].as_str());
    let plan = dir.path().join("plan.txt");
    std::fs::write(&plan, aerie(&["plan", "--mtp", d, p, "--format", "jshop2"])).unwrap();
    let verdict = aerie(&["validate", "--mtp", d, p, plan.to_str().unwrap()]);
    assert!(verdict.starts_with("plan 1: valid"), "{verdict}");
    let (od, op) = (dir.path().join("od.jshop"), dir.path().join("op.jshop"));
    let (od, op) = (od.to_str().unwrap(), op.to_str().unwrap());
    aerie(&["mtp", d, "-o", od, "--problem", p, "--problem-output", op]);
    let timed = aerie(&["plan", "--mtp", d, p, "--format", "timed"]);
    assert_eq!(aerie(&["plan", od, op, "--format", "timed"]), timed);
    // the emitted domain is the one JSHOP2 runs: its conditional effects are forall effects
    let text = std::fs::read_to_string(od).unwrap();
    assert!(
        text.contains("(forall nil") || text.contains("(forall ()"),
        "{text}"
    );
    timed
}

#[test]
fn plans_of_exclusive_domains_validate() {
    plans_validate(PLACE, PLACE_PROBLEM);
    // the two trucks of the worked example, each declared exclusive: a truck no longer loads
    // one package while it unloads another
    let delivery = std::fs::read_to_string("domains/delivery.jshop").unwrap();
    let exclusive = delivery.replace(
        "(defdomain delivery (",
        "(defdomain delivery (\n  (:- (mtp-exclusive truck) nil)",
    );
    assert_ne!(delivery, exclusive);
    let timed = plans_validate(&exclusive, "problems/delivery.jshop");
    assert!(
        timed.contains("12.000: (unload p1 t1 b) [2.000]\n14.000: (load p3 t1 b) [2.000]\n"),
        "{timed}"
    );
    // the ARCAS mission: a UAV already does one thing at a time (every step changes its
    // battery), so declaring the quadrotors exclusive changes no time
    let uav = std::fs::read_to_string("domains/uav_assembly.jshop").unwrap();
    let exclusive = uav.replacen(
        "(:- (mtp-timeline battery) nil)",
        "(:- (mtp-timeline battery) nil)\n  (:- (mtp-exclusive quadrotor) nil)",
        1,
    );
    assert_ne!(uav, exclusive);
    let arcas = "tests/fixtures/uav_assembly/arcas11_paper.jshop";
    let timed = plans_validate(&exclusive, arcas);
    assert_eq!(
        timed,
        aerie(&[
            "plan",
            "--mtp",
            "domains/uav_assembly.jshop",
            arcas,
            "--format",
            "timed"
        ])
    );
}

#[test]
fn an_exclusive_type_must_be_fixed_facts() {
    let dir = tempfile::tempdir().unwrap();
    let changed = PLACE.replace(
        "((placed ?b)) 3)",
        "((placed ?b)) 3)\n  (:operator (!hire ?u) () () ((uav ?u)) 1)",
    );
    let f = files(&dir, &[("d.jshop", &changed), ("p.jshop", PLACE_PROBLEM)]);
    Command::cargo_bin("aerie")
        .unwrap()
        .args(["plan", "--mtp", &f[0], &f[1]])
        .assert()
        .code(1)
        .stderr(contains("aerie::mtp::cannot_transform"))
        .stderr(contains("`uav` is declared an exclusive resource type"))
        .stderr(contains("the operator `!hire` changes it"))
        .stderr(contains("d.jshop:5:"));
}
