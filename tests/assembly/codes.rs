//! Errors of the assembly planner and of scenes that only a program building a scene or a plan
//! in code can meet (a scene file or plan file is refused earlier by its reader, with the
//! error at its key): each triggered through the public API, its code asserted.

use aerie::assembly::{self, AssemblyError};
use aerie::scene::{self, SceneError};
use miette::Diagnostic;

fn code(e: &dyn Diagnostic) -> String {
    e.code().map(|c| c.to_string()).unwrap_or_default()
}

#[test]
fn a_part_name_xml_cannot_carry_is_refused_before_planning() {
    let mut s = scene::arcas11();
    s.parts[3].name = "Box\u{1}004".into();
    let e = assembly::plan(&s).unwrap_err();
    assert!(
        matches!(&e, AssemblyError::Name { name } if name == "Box\u{1}004"),
        "{e}"
    );
    assert_eq!(code(&e), "aerie::assembly::name");
}

#[test]
fn replaying_a_plan_of_an_unknown_part_names_it() {
    let s = scene::arcas11();
    let mut plan = assembly::plan(&s).unwrap().plan;
    plan.operations[0].part = "Box999".into();
    let e = assembly::replay(&s, &plan).unwrap_err();
    assert_eq!(code(&e), "aerie::assembly::unknown_part");
    assert_eq!(
        e.to_string(),
        "the plan assembles `Box999`, which is not in the scene"
    );
}

#[test]
fn replaying_a_plan_in_the_wrong_order_says_what_moved() {
    let s = scene::arcas11();
    let mut plan = assembly::plan(&s).unwrap().plan;
    // the top level first: it stands on nothing yet
    plan.operations.reverse();
    let top = plan.operations[0].part.clone();
    let e = assembly::replay(&s, &plan).unwrap_err();
    assert_eq!(code(&e), "aerie::assembly::replay");
    let AssemblyError::Replay { assembled, moved } = &e else {
        panic!("{e}")
    };
    assert_eq!(assembled, std::slice::from_ref(&top), "{e}");
    assert_eq!(moved, &[top], "{e}");
}

#[test]
fn a_scene_built_in_code_with_a_home_that_is_a_stock_is_not_a_mission() {
    let mut s = scene::arcas11_mission();
    let stock = s.parts[0].stock.unwrap();
    s.uavs[0].home = stock;
    let e = s.check_mission().unwrap_err();
    assert_eq!(code(&e), "aerie::scene::mission");
    let SceneError::Mission { code, message } = &e else {
        panic!("{e}")
    };
    assert_eq!(*code, "aerie::scene::bad_reference");
    assert_eq!(
        message,
        &format!("UAV `uav1`: its home {stock} is not a home location")
    );
}

#[test]
fn a_flat_hull_built_in_code_is_a_shape_error_naming_its_part() {
    let mut s = scene::arcas11();
    let flat = [[0.0, 0.0], [0.1, 0.0], [0.0, 0.1], [0.1, 0.1]];
    s.parts[0].shape = scene::PartShape::Hull(
        flat.iter()
            .map(|&[x, y]| nalgebra::Point3::new(x, y, 0.0))
            .collect(),
    );
    let e = assembly::plan(&s).unwrap_err();
    assert_eq!(code(&e), "aerie::assembly::shape");
    let name = &s.parts[0].name;
    assert!(
        e.to_string().contains(&format!(
            "part `{name}`: its shape has no volume (flat or empty)"
        )),
        "{e}"
    );
}
