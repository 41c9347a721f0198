//! The errors of scenes and of the assembly planner, each triggered by a real scene or plan file
//! through the binary (`aerie assemble`, `aerie allocate`, `aerie mission`): its code, its
//! message and the file:line:column it points at (tests/files/codes.rs checks that every code
//! of `src/` has such a test).

use super::run::{Arg, aerie, fails, write};
use std::process::Output;

/// A mission scene of two stacked boxes and one UAV; the tests edit it.
const MISSION: &str = include_str!("../fixtures/scenes/two_boxes.toml");

/// [`MISSION`] with `from` (which must occur) replaced by `to`.
fn edit(from: &str, to: &str) -> String {
    assert!(MISSION.contains(from), "{from}");
    MISSION.replacen(from, to, 1)
}

/// `aerie mission s.toml --out OUT` in a fresh folder: the output, and whether OUT exists.
fn mission(scene: &str) -> (Output, bool) {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.toml", scene);
    let out = dir.path().join("out");
    let args: [Arg; 4] = [&"mission", &s, &"--out", &out];
    let o = aerie(&args);
    (o, out.exists())
}

/// A refused mission scene: exit 1, the code, the message and `s.toml:AT`, nothing written.
#[track_caller]
fn refused(scene: &str, code: &str, message: &str, at: &str) {
    let (out, written) = mission(scene);
    fails(&out, 1, &[code, message, &format!("s.toml:{at}")]);
    assert!(!written, "the output folder was made");
}

#[test]
fn a_mission_scene_without_uavs_is_refused() {
    let no_uav = MISSION.split("[[uav]]").next().unwrap().to_string()
        + &MISSION[MISSION.find("[[part]]").unwrap()..];
    refused(
        &no_uav,
        "aerie::scene::no_uavs",
        "the scene has no UAVs",
        "1:1",
    );
}

#[test]
fn a_mission_scene_without_durations_is_refused() {
    let start = MISSION.find("[durations]").unwrap();
    let end = MISSION.find("[[location]]").unwrap();
    let text = format!("{}{}", &MISSION[..start], &MISSION[end..]);
    refused(
        &text,
        "aerie::scene::no_durations",
        "the scene has no `[durations]` table",
        "1:1",
    );
}

#[test]
fn a_part_without_a_stock_is_refused_at_its_name() {
    refused(
        &edit("stock = 3\n", ""),
        "aerie::scene::no_location",
        "part `Top` has no `stock`",
        "43:8",
    );
}

#[test]
fn a_part_name_that_is_not_an_identifier_is_refused_at_it() {
    refused(
        &edit("name = \"Top\"", "name = \"2top\""),
        "aerie::scene::bad_name",
        "part name `2top` is not a JSHOP2 identifier",
        "43:8",
    );
}

#[test]
fn names_equal_once_lower_cased_are_refused_at_the_second() {
    refused(
        &edit("name = \"uav1\"", "name = \"TOP\""),
        "aerie::scene::name_collision",
        "UAV `TOP` and part `Top` are the same name to",
        "31:8",
    );
}

#[test]
fn a_scene_that_is_not_toml_is_refused_at_the_error() {
    refused(
        "name = \"two\n",
        "aerie::scene::input",
        "invalid basic string",
        "1:",
    );
}

#[test]
fn a_missing_scene_is_named() {
    let out = aerie(&[&"assemble", &"no/such/scene.toml"]);
    fails(
        &out,
        1,
        &["aerie::scene::io", "no/such/scene.toml: no such file"],
    );
}

/// `aerie assemble s.toml` for a scene text.
fn assemble(scene: &str) -> Output {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.toml", scene);
    aerie(&[&"assemble", &s])
}

#[test]
fn a_scene_without_parts_is_refused() {
    let out = assemble("name = \"empty\"\n[ground]\nheight = 0.0\n");
    fails(
        &out,
        1,
        &["aerie::scene::no_parts", "s.toml: the scene has no parts"],
    );
}

const CUBE_A: &str = "[[part]]\nname = \"a\"\nshape = { box = [0.2, 0.2, 0.2] }\n";

#[test]
fn overlapping_parts_are_a_design_error_at_the_second() {
    let out = assemble(&format!(
        "{CUBE_A}position = [0.0, 0.0, 0.1]\n\
         [[part]]\nname = \"b\"\nshape = {{ box = [0.2, 0.2, 0.2] }}\nposition = [0.05, 0.0, 0.1]\n"
    ));
    fails(
        &out,
        1,
        &[
            "aerie::assembly::overlap",
            "parts `a` and `b` overlap by 150.0 mm",
            "s.toml:6:",
        ],
    );
}

#[test]
fn a_part_in_the_ground_is_a_design_error_at_it() {
    let out = assemble(&format!("{CUBE_A}position = [0.0, 0.0, 0.05]\n"));
    fails(
        &out,
        1,
        &[
            "aerie::assembly::below_ground",
            "part `a` goes 50.0 mm into the ground",
            "s.toml:2:",
        ],
    );
}

#[test]
fn a_floating_part_makes_the_structure_unstable() {
    let out = assemble(&format!(
        "{CUBE_A}position = [0.0, 0.0, 0.1]\n\
         [[part]]\nname = \"b\"\nshape = {{ box = [0.2, 0.2, 0.2] }}\nposition = [0.0, 0.0, 1.1]\n"
    ));
    fails(
        &out,
        1,
        &[
            "aerie::assembly::unstable",
            "the structure is not stable as designed: b moved under gravity",
        ],
    );
}

#[test]
fn an_arch_held_by_its_keystone_has_no_sequence() {
    let out = aerie(&[&"assemble", &"tests/fixtures/scenes/keystone_arch.toml"]);
    fails(
        &out,
        3,
        &[
            "aerie::assembly::no_sequence",
            "no assembly sequence exists",
        ],
    );
}

#[test]
fn max_checks_stops_the_assembly_planner_with_the_limit_code() {
    let cube = |name: &str, z: f64| {
        format!(
            "[[part]]\nname = \"{name}\"\nshape = {{ box = [0.2, 0.2, 0.2] }}\nposition = [0.0, 0.0, {z}]\n"
        )
    };
    let out = assemble(&format!(
        "[planner]\nmax_checks = 1\n{}{}{}",
        cube("a", 0.1),
        cube("b", 0.3),
        cube("c", 0.5)
    ));
    fails(
        &out,
        4,
        &[
            "aerie::assembly::limit",
            "the assembly planner stopped after 1 stability check:",
        ],
    );
}

#[test]
fn an_assembly_plan_naming_an_unknown_part_is_refused_at_it() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.toml", MISSION);
    let plan = write(
        dir.path(),
        "plan.xml",
        "<plans>\n  <assemblyPlan>\n    <assemblyOperation action=\"base\">\n      \
         <effect><at part=\"Nope\"/></effect>\n    </assemblyOperation>\n  </assemblyPlan>\n</plans>\n",
    );
    let out = aerie(&[&"allocate", &s, &"--assembly", &plan]);
    fails(
        &out,
        1,
        &[
            "aerie::assembly::plan_input",
            "unknown part `Nope` (not in the scene)",
            "plan.xml:4:",
        ],
    );
}

#[test]
fn mission_options_out_of_range_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    // a bad command line: exit 2, the time limit read as `aerie plan --time-limit` reads it
    for (extra, needles) in [
        (
            ["--plan-time-limit=-1", "--quiet"],
            &["`-1` is not a number of seconds"][..],
        ),
        (
            ["--plan-time-limit=1e30", "--quiet"],
            &["longer than the longest time limit"],
        ),
        (
            ["--domain-order", "--objective=travel-balance"],
            &[
                "aerie::usage::domain_order",
                "makespan objective searches",
                "help: give `--objective makespan`",
            ],
        ),
    ] {
        let mut args: Vec<Arg> = vec![&"mission", &"--out", &out];
        args.extend(extra.iter().map(|a| a as Arg));
        fails(&aerie(&args), 2, needles);
        assert!(!out.exists());
    }
    // an output folder that is a file, or would be made under one: exit 1 as any output that
    // cannot be written, named, before the work
    let file = write(dir.path(), "file.txt", "not a folder");
    for out in [file.clone(), file.join("sub")] {
        let args: [Arg; 3] = [&"mission", &"--out", &out];
        let shown = format!("{}: not a folder", file.display());
        fails(&aerie(&args), 1, &["aerie::output::not_a_folder", &shown]);
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");
}
