//! The assembly planner against real rapier3d/parry3d physics: small scenes whose outcome a
//! builder can predict, and every plan found is replayed (as `aerie assemble --check` does).

use aerie::assembly::{self, AssemblyError, AssemblyLimit, AssemblyPlan, StuckPart};
use aerie::scene::{self, Direction};

fn scene_of(text: &str) -> scene::Scene {
    scene::parse(text, "test.toml", ".".as_ref())
        .unwrap_or_else(|e| panic!("test scene does not read: {e}"))
}

/// Plans a scene and replays the plan in the physics engine.
#[track_caller]
fn planned(text: &str) -> AssemblyPlan {
    let scene = scene_of(text);
    let planned = assembly::plan(&scene).unwrap_or_else(|e| panic!("no plan: {e}"));
    assembly::replay(&scene, &planned.plan)
        .unwrap_or_else(|e| panic!("the plan does not replay: {e}"));
    planned.plan
}

#[track_caller]
fn fails(text: &str) -> AssemblyError {
    match assembly::plan(&scene_of(text)) {
        Ok(p) => panic!(
            "expected no plan, got {:?}",
            p.plan
                .operations
                .iter()
                .map(|o| &o.part)
                .collect::<Vec<_>>()
        ),
        Err(e) => e,
    }
}

fn position(plan: &AssemblyPlan, part: &str) -> usize {
    plan.operations
        .iter()
        .position(|o| o.part == part)
        .unwrap_or_else(|| panic!("{part} not in the plan"))
}

fn needs(plan: &AssemblyPlan, part: &str) -> Vec<String> {
    let mut p = plan.operation(part).unwrap().preconditions.clone();
    p.sort();
    p
}

const STACK: &str = r#"
[[part]]
name = "bottom"
shape = { box = [0.3, 0.3, 0.1] }
position = [0.0, 0.0, 0.05]
mass = 1.0
[[part]]
name = "middle"
shape = { box = [0.2, 0.2, 0.1] }
position = [0.0, 0.0, 0.15]
mass = 0.5
[[part]]
name = "top"
shape = { box = [0.1, 0.1, 0.1] }
position = [0.0, 0.0, 0.25]
mass = 0.2
"#;

#[test]
fn a_stack_is_built_bottom_up() {
    let plan = planned(STACK);
    let order: Vec<&str> = plan.operations.iter().map(|o| o.part.as_str()).collect();
    assert_eq!(order, ["bottom", "middle", "top"]);
    assert_eq!(plan.operations[0].action, assembly::Action::Base);
    assert_eq!(needs(&plan, "top"), ["middle"]);
}

#[test]
fn a_part_with_nothing_under_it_is_unstable() {
    let floating = r#"
[[part]]
name = "floating"
shape = { box = [0.1, 0.1, 0.1] }
position = [0.0, 0.0, 0.4]
mass = 0.2
"#;
    match fails(floating) {
        AssemblyError::Unstable { moved, .. } => assert_eq!(moved, ["floating"]),
        e => panic!("wrong error: {e}"),
    }
}

#[test]
fn a_stack_missing_its_middle_collapses() {
    let start = STACK.find("[[part]]\nname = \"middle\"").unwrap();
    let end = STACK.find("[[part]]\nname = \"top\"").unwrap();
    let gapped = format!("{}{}", &STACK[..start], &STACK[end..]);
    match fails(&gapped) {
        AssemblyError::Unstable { moved, .. } => assert_eq!(moved, ["top"]),
        e => panic!("wrong error: {e}"),
    }
}

/// A plank balanced on a narrow block: the load on its right end tips it unless the
/// counterweight on its left end is there first; the counterweight alone does not tip it.
const OVERHANG: &str = r#"
[[part]]
name = "block"
shape = { box = [0.2, 0.2, 0.1] }
position = [0.0, 0.0, 0.05]
mass = 2.0
[[part]]
name = "plank"
shape = { box = [0.6, 0.1, 0.04] }
position = [0.0, 0.0, 0.12]
mass = 0.2
[[part]]
name = "counterweight"
shape = { box = [0.1, 0.1, 0.1] }
position = [-0.12, 0.0, 0.19]
mass = 0.6
[[part]]
name = "load"
shape = { box = [0.1, 0.1, 0.1] }
position = [0.25, 0.0, 0.19]
mass = 0.5
"#;

#[test]
fn an_overhang_is_planned_after_its_counterweight() {
    let plan = planned(OVERHANG);
    assert!(position(&plan, "counterweight") < position(&plan, "load"));
    // The load rests on the plank only, but its partial structure stands only with the
    // counterweight: that is a precondition too (and implies the plank).
    assert_eq!(needs(&plan, "load"), ["counterweight"]);
    assert_eq!(needs(&plan, "counterweight"), ["plank"]);
}

#[test]
fn the_overhang_without_counterweight_falls() {
    let start = OVERHANG.find("[[part]]\nname = \"counterweight\"").unwrap();
    let end = OVERHANG.find("[[part]]\nname = \"load\"").unwrap();
    let without = format!("{}{}", &OVERHANG[..start], &OVERHANG[end..]);
    match fails(&without) {
        AssemblyError::Unstable { moved, .. } => assert!(
            moved.iter().all(|m| m == "load" || m == "plank"),
            "{moved:?}"
        ),
        e => panic!("wrong error: {e}"),
    }
}

/// A part between two walls under a lid that rests on the walls.
const BOXED: &str = r#"
[[part]]
name = "lid"
shape = { box = [0.5, 0.2, 0.05] }
position = [0.0, 0.0, 0.225]
mass = 0.3
[[part]]
name = "left"
shape = { box = [0.1, 0.2, 0.2] }
position = [-0.2, 0.0, 0.1]
mass = 0.5
[[part]]
name = "right"
shape = { box = [0.1, 0.2, 0.2] }
position = [0.2, 0.0, 0.1]
mass = 0.5
[[part]]
name = "inside"
shape = { box = [0.1, 0.1, 0.1] }
position = [0.0, 0.0, 0.05]
mass = 0.2
"#;

#[test]
fn a_part_boxed_in_from_above_goes_in_before_the_lid() {
    let boxed = BOXED;
    let plan = planned(boxed);
    // `inside` touches nothing but the ground, yet the lid would block its way in.
    assert!(position(&plan, "inside") < position(&plan, "lid"));
    assert_eq!(needs(&plan, "lid"), ["inside", "left", "right"]);
    assert_eq!(
        plan.operation("inside").unwrap().action,
        assembly::Action::Base
    );
}

/// Two halves leaning inwards, held apart by a wedge-shaped keystone resting on their
/// inclined top faces: the keystone is the only part free to go up, and without it the halves
/// fall in.
const ARCH: &str = include_str!("../fixtures/scenes/keystone_arch.toml");

#[test]
fn an_arch_held_by_its_keystone_has_no_sequence() {
    match fails(ARCH) {
        AssemblyError::NoSequence {
            dead_end: Some(stuck),
        } => {
            assert!(stuck.complete, "{stuck}");
            let moves =
                |p: &StuckPart| matches!(p, StuckPart::Moves { part, .. } if part == "keystone");
            assert!(stuck.parts.iter().any(moves), "{stuck}");
            let reason = stuck.to_string();
            assert!(reason.contains("from the complete structure"), "{reason}");
            assert!(reason.contains("removing keystone makes"), "{reason}");
            for half in ["left_half", "right_half"] {
                let from_above = |p: &StuckPart| match p {
                    StuckPart::Blocked { part, ways } => {
                        part == half
                            && ways.contains(&(Direction::Up, vec!["keystone".to_string()]))
                    }
                    _ => false,
                };
                assert!(stuck.parts.iter().any(from_above), "{stuck}");
                assert!(
                    reason.contains(&format!("{half} is blocked from above by keystone")),
                    "{reason}"
                );
            }
        }
        e => panic!("wrong error: {e}"),
    }
}

#[test]
fn stability_checks_are_deterministic() {
    let scene = scene_of(OVERHANG);
    let a = assembly::plan(&scene).unwrap();
    let b = assembly::plan(&scene).unwrap();
    assert_eq!(a.plan, b.plan);
    assert_eq!(a.stats.checks, b.stats.checks);
}

#[test]
fn cylinders_rotated_boxes_and_meshes_are_real_shapes() {
    let dir = tempfile::tempdir().unwrap();
    // A 0.2 m tetrahedron-topped wedge as ASCII STL: four triangles of a tetrahedron.
    let v = [
        [0.0, 0.0, 0.0],
        [0.1, 0.0, 0.0],
        [0.0, 0.1, 0.0],
        [0.0, 0.0, 0.05],
    ];
    let mut stl = String::from("solid t\n");
    for [a, b, c] in [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]] {
        stl += "facet normal 0 0 0\nouter loop\n";
        for k in [a, b, c] {
            stl += &format!("vertex {} {} {}\n", v[k][0], v[k][1], v[k][2]);
        }
        stl += "endloop\nendfacet\n";
    }
    std::fs::write(dir.path().join("tetra.stl"), stl + "endsolid t\n").unwrap();
    let text = r#"
[[part]]
name = "beam"
shape = { box = [0.1, 0.4, 0.05] }
position = [0.0, 0.0, 0.025]
rotation = [0.0, 0.0, 90.0]
mass = 1.0
[[part]]
name = "post"
shape = { cylinder = { radius = 0.03, height = 0.2 } }
position = [0.15, 0.0, 0.15]
mass = 0.3
[[part]]
name = "tetra"
shape = { mesh = { file = "tetra.stl" } }
position = [-0.15, -0.02, 0.05]
density = 800.0
"#;
    let s = scene::parse(text, "shapes.toml", dir.path()).unwrap();
    let plan = assembly::plan(&s).unwrap().plan;
    // The beam, turned 90° about z, lies along x: the post at x = 0.15 and the tetrahedron at
    // x = -0.15 stand on it (not on the ground next to it).
    assert_eq!(needs(&plan, "post"), ["beam"]);
    assert_eq!(needs(&plan, "tetra"), ["beam"]);
    assembly::replay(&s, &plan).unwrap();
}

#[test]
fn overlapping_parts_are_a_design_error() {
    let text = STACK.replace("position = [0.0, 0.0, 0.15]", "position = [0.0, 0.0, 0.13]");
    let e = fails(&text);
    assert_eq!(
        e.to_string(),
        "test.toml:8:8: parts `bottom` and `middle` overlap by 20.0 mm (more than the contact tolerance of 1.0 mm)"
    );
}

#[test]
fn the_search_obeys_its_check_limit() {
    let e = fails(&format!("[planner]\nmax_checks = 1\n{STACK}"));
    assert!(
        matches!(
            e,
            AssemblyError::Limit {
                limit: AssemblyLimit::Checks { max: 1 },
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("max_checks = 1 reached"), "{e}");
}

#[test]
fn replay_rejects_a_plan_out_of_order() {
    let scene = scene_of(STACK);
    let mut plan = assembly::plan(&scene).unwrap().plan;
    plan.operations.swap(1, 2); // top before middle: it floats
    match assembly::replay(&scene, &plan) {
        Err(AssemblyError::Replay { assembled, moved }) => {
            assert_eq!(assembled, ["bottom", "top"]);
            assert_eq!(moved, ["top"]);
        }
        other => panic!("expected a replay failure, got {other:?}"),
    }
}

#[test]
fn a_flat_part_is_a_design_error() {
    let flat = "[[part]]\nname = \"sheet\"\nshape = { hull = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]] }\nposition = [0.0, 0.0, 0.0]\nmass = 1.0\n";
    assert_eq!(
        scene::parse(flat, "flat.toml", ".".as_ref())
            .unwrap_err()
            .to_string(),
        "flat.toml:3:9: part `sheet`: its shape has no volume (flat or empty)"
    );
}

#[test]
fn sideways_removal_lets_a_boxed_part_go_in_last() {
    // Only sideways along +y: the lid slides off first, then the rest; `inside` comes in from
    // the +y side, so the lid no longer needs it.
    let plan = planned(&format!("[planner]\ndirections = [\"+y\"]\n{BOXED}"));
    assert_eq!(needs(&plan, "lid"), ["left", "right"]);
    assert!(
        plan.operations
            .iter()
            .all(|o| o.approach == scene::Direction::PlusY)
    );
    let text = assembly::xml::to_xml(&plan);
    assert!(
        text.contains("<assemblyOperation action=\"base\" approach=\"+y\">"),
        "{text}"
    );
    assert_eq!(assembly::xml::from_xml(&text, "p.xml", None).unwrap(), plan);
    let bad = scene::parse(
        &format!("[planner]\ndirections = [\"up\", \"sideways\"]\n{BOXED}"),
        "d.toml",
        ".".as_ref(),
    );
    assert!(
        bad.unwrap_err()
            .to_string()
            .starts_with("d.toml:2:21: unknown direction `sideways`")
    );
}
