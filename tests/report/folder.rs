//! A mission's folder read back (`aerie::report::read::folder`): the same pictures as the
//! mission drew, and a clear error naming the file and the item for a folder that is not a
//! mission's, a file missing or malformed, or a scene that is not the mission's.

use super::{arcas11, write_mission};
use aerie::report::{ReportError, read};
use miette::Diagnostic;

fn folder(name: &str) -> std::path::PathBuf {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("report-folder")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    write_mission(arcas11(), &dir)
}

fn code(e: &ReportError) -> String {
    e.code().map(|c| c.to_string()).unwrap_or_default()
}

#[test]
fn a_folder_read_back_draws_what_the_mission_drew() {
    let dir = folder("same");
    let f = read::folder(&dir, &aerie::scene::arcas11_mission()).unwrap();
    let again = aerie::report::figures(&f.mission(), &Default::default()).unwrap();
    assert_eq!(again, arcas11().report(&Default::default()).unwrap());
}

#[test]
fn a_missing_file_is_named() {
    let dir = folder("missing");
    std::fs::remove_file(dir.join("allocation.json")).unwrap();
    let e = read::folder(&dir, &aerie::scene::arcas11_mission()).unwrap_err();
    assert_eq!(code(&e), "aerie::report::missing");
    assert!(e.to_string().ends_with("allocation.json: not found"), "{e}");
}

#[test]
fn a_malformed_item_is_named() {
    let dir = folder("malformed");
    let path = dir.join("schedule.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let broken = text.replacen(r#""busy":"#, r#""busy":"soon","was":"#, 1);
    std::fs::write(&path, broken).unwrap();
    let e = read::folder(&dir, &aerie::scene::arcas11_mission()).unwrap_err();
    assert_eq!(code(&e), "aerie::report::field");
    assert!(
        e.to_string()
            .ends_with("schedule.json: `uavs[0].busy` is missing or not a number"),
        "{e}"
    );
    std::fs::write(&path, "{}").unwrap();
    let e = read::folder(&dir, &aerie::scene::arcas11_mission()).unwrap_err();
    assert_eq!(code(&e), "aerie::temporal::bad_schedule", "{e}");
}

#[test]
fn another_scene_is_refused() {
    let dir = folder("scene");
    let wall = aerie::scene::load_mission(
        concat!(env!("CARGO_MANIFEST_DIR"), "/problems/wall32/scene.toml").as_ref(),
    )
    .unwrap();
    let e = read::folder(&dir, &wall).unwrap_err();
    assert_eq!(code(&e), "aerie::report::other_scene");
    assert!(
        e.to_string()
            .contains("flown on scene `arcas11`, not on `wall32`"),
        "{e}"
    );
    // The same name but a location moved.
    let mut moved = aerie::scene::arcas11_mission();
    moved.locations[0].position.x += 1.0;
    let e = read::folder(&dir, &moved).unwrap_err();
    assert_eq!(code(&e), "aerie::report::location_moved");
    assert!(
        e.to_string()
            .contains("problem.jshop: location 1 is at (6, -1, 0) in the mission"),
        "{e}"
    );
}

#[test]
fn a_broken_gantt_chart_is_named() {
    let dir = folder("gantt");
    std::fs::write(dir.join("gantt.svg"), "not a chart").unwrap();
    let e = read::folder(&dir, &aerie::scene::arcas11_mission()).unwrap_err();
    assert_eq!(code(&e), "aerie::report::not_svg");
    assert!(
        e.to_string()
            .ends_with("gantt.svg: not an SVG document (`<svg ...>...</svg>`)"),
        "{e}"
    );
}

#[test]
fn an_unreadable_file_is_named() {
    let dir = folder("unreadable");
    // A folder where problem.jshop should be: there, but not a file to read.
    std::fs::remove_file(dir.join("problem.jshop")).unwrap();
    std::fs::create_dir(dir.join("problem.jshop")).unwrap();
    let e = read::folder(&dir, &aerie::scene::arcas11_mission()).unwrap_err();
    assert_eq!(code(&e), "aerie::report::io");
    assert!(e.to_string().contains("problem.jshop: "), "{e}");
}

#[test]
fn a_problem_that_does_not_read_carries_its_diagnostics() {
    let dir = folder("problem");
    std::fs::write(
        dir.join("problem.jshop"),
        "(defproblem arcas11 uav_assembly ((at",
    )
    .unwrap();
    let e = aerie::Error::from(read::folder(&dir, &aerie::scene::arcas11_mission()).unwrap_err());
    let d = e.diagnostics().expect("JSHOP2 diagnostics");
    assert!(!d.items.is_empty());
    assert!(
        e.render(false).contains("problem.jshop"),
        "{}",
        e.render(false)
    );
}

#[test]
fn another_fleet_part_or_home_is_refused() {
    let dir = folder("fleet");
    // the scene's UAVs named otherwise
    let mut renamed = aerie::scene::arcas11_mission();
    renamed.uavs[0].name = "drone1".into();
    let e = read::folder(&dir, &renamed).unwrap_err();
    assert_eq!(code(&e), "aerie::report::other_fleet");
    assert!(
        e.to_string().ends_with(
            "schedule.json: the mission's UAVs are uav1, uav2, uav3, uav4; the scene's fleet is \
             drone1, uav2, uav3, uav4"
        ),
        "{e}"
    );
    // a part the mission did not assemble
    let mut more = aerie::scene::arcas11_mission();
    let mut extra = more.parts[0].clone();
    extra.name = "Extra".into();
    more.parts.push(extra);
    let e = read::folder(&dir, &more).unwrap_err();
    assert_eq!(code(&e), "aerie::report::part_not_assembled");
    assert!(
        e.to_string()
            .ends_with("assembly_plan.xml: the plan does not assemble the scene's part `Extra`"),
        "{e}"
    );
    // a UAV at another home
    let mut homes = aerie::scene::arcas11_mission();
    let other = homes.uavs[1].home;
    homes.uavs[0].home = other;
    let e = read::folder(&dir, &homes).unwrap_err();
    assert_eq!(code(&e), "aerie::report::home_moved");
    assert!(
        e.to_string().ends_with(&format!(
            "problem.jshop: uav1's home is 23 in the mission, {other} in the scene"
        )),
        "{e}"
    );
}
