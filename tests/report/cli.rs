//! `aerie mission` writes the report's three files next to its six; `aerie report OUT_DIR`
//! redraws them from the folder, the same bytes; `--colour uav`; a folder that is not a
//! mission's or a scene that is not the mission's fails with exit 1 and says why.

use assert_cmd::Command;
use std::path::Path;

const REPORT: [&str; 3] = ["site.svg", "structure.svg", "report.html"];

fn aerie() -> Command {
    Command::cargo_bin("aerie").expect("the binary builds")
}

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn report_redraws_what_the_mission_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    aerie()
        .arg("mission")
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .assert()
        .success();
    let drawn: Vec<Vec<u8>> = REPORT.iter().map(|f| read(&out, f)).collect();
    for f in REPORT {
        std::fs::remove_file(out.join(f)).unwrap();
    }
    let said = aerie()
        .arg("report")
        .arg(&out)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let said = String::from_utf8(said).unwrap();
    for (f, before) in REPORT.iter().zip(&drawn) {
        assert_eq!(&read(&out, f), before, "{f} redrawn byte for byte");
        assert!(
            said.contains(&format!("wrote {}", out.join(f).display())),
            "{said}"
        );
    }
    // By UAV: only the structure (and the page that holds it) change.
    aerie()
        .arg("report")
        .arg(&out)
        .args(["--colour", "uav", "--quiet"])
        .assert()
        .success()
        .stdout("");
    assert_eq!(read(&out, "site.svg"), drawn[0]);
    let by_uav = String::from_utf8(read(&out, "structure.svg")).unwrap();
    assert!(
        by_uav.contains("coloured by the UAVs that carry them"),
        "structure by UAV"
    );
    assert_ne!(read(&out, "report.html"), drawn[2]);
}

#[test]
fn report_names_what_is_wrong_with_the_folder_or_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let failed = aerie().arg("report").arg(&empty).assert().code(1);
    let err = String::from_utf8_lossy(&failed.get_output().stderr).to_string();
    assert!(
        err.contains("aerie::report::missing") && err.contains("not found"),
        "{err}"
    );

    let out = dir.path().join("out");
    aerie()
        .arg("mission")
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .assert()
        .success();
    let wall = concat!(env!("CARGO_MANIFEST_DIR"), "/problems/wall32/scene.toml");
    let failed = aerie()
        .arg("report")
        .arg(&out)
        .args(["--scene", wall])
        .assert()
        .code(1);
    let err = String::from_utf8_lossy(&failed.get_output().stderr).to_string();
    assert!(
        err.contains("aerie::report::other_scene") && err.contains("not on `wall32`"),
        "{err}"
    );
}
