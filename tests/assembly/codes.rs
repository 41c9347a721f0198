//! Errors of the assembly planner and of scenes that only a program building a scene or a plan
//! in code can meet (a scene file or plan file is refused earlier by its reader, with the
//! error at its key): each triggered through the public API, its code asserted.

use aerie::assembly::{self, AssemblyError};
use aerie::scene::{self, NotAMission, SceneError};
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
    // the code a scene file's error at the UAV's key would have
    assert_eq!(code(&e), "aerie::scene::bad_reference");
    let SceneError::Mission(NotAMission::NotAHome { uav, home }) = &e else {
        panic!("{e}")
    };
    assert_eq!((uav.as_str(), *home), ("uav1", stock));
    assert_eq!(
        e.to_string(),
        format!("UAV `uav1`: its home {stock} is not a home location")
    );
    let help = e.help().map(|h| h.to_string()).unwrap_or_default();
    assert!(help.contains("a location of the kind named"), "{help}");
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

#[test]
fn fleets_that_cannot_be_made_say_why() {
    let s = scene::arcas11_mission();
    let e = s.with_fleet(0).unwrap_err();
    assert!(matches!(e, SceneError::EmptyFleet), "{e}");
    assert_eq!(code(&e), "aerie::scene::empty_fleet");
    let e = s.with_fleet(scene::MAX_FLEET + 1).unwrap_err();
    assert!(
        matches!(e, SceneError::FleetTooLarge { uavs, max: scene::MAX_FLEET } if uavs == scene::MAX_FLEET + 1),
        "{e}"
    );
    assert_eq!(code(&e), "aerie::scene::fleet_too_large");
    let mut none = s.clone();
    none.uavs.clear();
    let e = none.with_fleet(3).unwrap_err();
    assert!(matches!(e, SceneError::NoUavsToCopy { uavs: 3 }), "{e}");
    assert_eq!(code(&e), "aerie::scene::no_uavs_to_copy");
    // homes numbered up to the largest id: two of the three new homes have no id left
    let mut last = s.clone();
    let top = last.locations.iter_mut().max_by_key(|l| l.id).unwrap();
    top.id = u32::MAX - 1;
    let e = last.with_fleet(last.uavs.len() + 3).unwrap_err();
    assert!(
        matches!(e, SceneError::NoLocationIds { homes: 3, largest } if largest == u32::MAX - 1),
        "{e}"
    );
    assert_eq!(code(&e), "aerie::scene::no_location_ids");
    assert_eq!(
        e.to_string(),
        "no location ids are left for the 3 new homes: the scene's largest id is 4294967294, \
         and ids go up to 4294967295"
    );
}
