//! `aerie report DIR` on a mission folder with one file edited: each way an allocation.json
//! does not fit the scene, and each way the report's own reading of schedule.json, gantt.svg
//! and problem.jshop fails, exits 1 with its code, the file and the offending item.

use super::run::{self, fails};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The folder of `aerie mission` on the embedded arcas11 scene, written once.
fn mission() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("codes-report/mission");
        let _ = std::fs::remove_dir_all(&dir);
        let out = run::aerie(&[&"mission", &"--out", &dir, &"--quiet"]);
        assert!(out.status.success(), "{out:?}");
        dir
    })
}

/// A copy of the mission's folder named `case`, with `edit` applied to its file `name`.
fn edited(case: &str, name: &str, edit: impl FnOnce(String) -> String) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("codes-report/{case}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for f in std::fs::read_dir(mission()).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, dir.join(f.file_name().unwrap())).unwrap();
    }
    let path = dir.join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, edit(text)).unwrap();
    dir
}

/// `edited` for a JSON file, changed as a document.
fn edited_json(case: &str, name: &str, edit: impl FnOnce(&mut Value)) -> PathBuf {
    edited(case, name, |text| {
        let mut v: Value = serde_json::from_str(&text).unwrap();
        edit(&mut v);
        serde_json::to_string_pretty(&v).unwrap()
    })
}

/// `aerie report DIR` fails with exit 1, the code (the last needle) and the message (the
/// others, looked for in the message as one line: the rendering wraps it at 80 columns).
#[track_caller]
fn refused(dir: &Path, needles: &[&str]) {
    let (code, message) = needles.split_last().unwrap();
    let said = fails(&run::aerie(&[&"report", &dir, &"--quiet"]), 1, &[code]);
    run::says(&said, message);
}

#[test]
fn an_allocation_that_does_not_fit_the_scene_is_refused_naming_the_item() {
    let parts = |v: &mut Value| v["parts"].as_array_mut().unwrap().clone();
    let dir = edited_json("unknown_part", "allocation.json", |v| {
        v["parts"][0]["part"] = json!("Box099");
    });
    refused(
        &dir,
        &[
            "allocation.json: `parts` names part `Box099`, which is not in the scene's assembly plan",
            "aerie::allocation::allocated_unknown_part",
        ],
    );
    let dir = edited_json("unknown_order", "allocation.json", |v| {
        v["order"] = json!(["Box001", "Box099"]);
    });
    refused(
        &dir,
        &[
            "`order` names part `Box099`",
            "aerie::allocation::allocated_unknown_part",
        ],
    );
    let dir = edited_json("unknown_uav", "allocation.json", |v| {
        v["parts"][2]["uavs"][0] = json!("uav9");
    });
    let part = json_text(&dir, |v| v["parts"][2]["part"].clone());
    refused(
        &dir,
        &[
            &format!("allocation.json: part `{part}`: UAV `uav9` is not in the scene"),
            "aerie::allocation::allocated_unknown_uav",
        ],
    );
    let dir = edited_json("twice", "allocation.json", |v| {
        let first = parts(v)[0].clone();
        v["parts"].as_array_mut().unwrap()[1] = first;
    });
    let part = json_text(&dir, |v| v["parts"][0]["part"].clone());
    refused(
        &dir,
        &[
            &format!("allocation.json: part `{part}` is allocated twice"),
            "aerie::allocation::allocated_twice",
        ],
    );
    // A part one UAV carries, given a second.
    let dir = edited_json("count", "allocation.json", |v| {
        let i = parts(v)
            .iter()
            .position(|p| p["uavs"].as_array().unwrap().len() == 1)
            .unwrap();
        v["parts"][i]["uavs"]
            .as_array_mut()
            .unwrap()
            .push(json!("uav1"));
    });
    refused(
        &dir,
        &[
            "needs 1 UAV (",
            "kg), the allocation gives 2",
            "aerie::allocation::uav_count",
        ],
    );
    let dir = edited_json("left_out", "allocation.json", |v| {
        v["parts"].as_array_mut().unwrap().pop();
    });
    let part = json_text(mission(), |v| {
        v["parts"].as_array().unwrap().last().unwrap()["part"].clone()
    });
    refused(
        &dir,
        &[
            &format!("allocation.json: part `{part}` has no UAV"),
            "aerie::allocation::not_allocated",
        ],
    );
}

/// A string of `dir`'s allocation.json.
fn json_text(dir: &Path, pick: impl FnOnce(&Value) -> Value) -> String {
    let text = std::fs::read_to_string(dir.join("allocation.json")).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    pick(&v).as_str().unwrap().to_string()
}

#[test]
fn a_report_file_that_is_not_the_missions_is_refused_naming_the_item() {
    let dir = edited_json("field", "schedule.json", |v| {
        v["uavs"][1]["flight"] = json!("far");
    });
    refused(
        &dir,
        &[
            "schedule.json: `uavs[1].flight` is missing or not a number",
            "aerie::report::field",
        ],
    );
    let dir = edited_json("no_scene", "schedule.json", |v| {
        v.as_object_mut().unwrap().remove("scene");
    });
    refused(
        &dir,
        &[
            "schedule.json: `scene` is missing or not a string",
            "aerie::report::field",
        ],
    );
    let dir = edited("not_svg", "gantt.svg", |_| "a chart, honestly\n".into());
    refused(
        &dir,
        &["gantt.svg: not an SVG document", "aerie::report::not_svg"],
    );
    let dir = edited("no_position", "problem.jshop", |text| {
        let kept: Vec<&str> = text
            .lines()
            .filter(|l| !l.trim_start().starts_with("(position 3 "))
            .collect();
        assert!(kept.len() < text.lines().count(), "location 3 is placed");
        kept.join("\n")
    });
    refused(
        &dir,
        &[
            "problem.jshop: no `(position 3 X Y Z)` fact places the scene's location 3",
            "aerie::report::no_position",
        ],
    );
}
