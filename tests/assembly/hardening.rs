//! The assembly stage against absurd or large inputs (issue 16) and its errors' positions
//! (issue 12); and plans judged by hand: small structures whose preconditions are worked out
//! on paper, and hand-written plans that replay (`assemble --check`) or do not.

use aerie::assembly::{self, AssemblyError, AssemblyLimit, AssemblyPhase, AssemblyPlan, xml};
use aerie::scene;
use std::collections::BTreeMap;

pub(super) fn parse(text: &str) -> Result<scene::Scene, scene::SceneError> {
    scene::parse(text, "s.toml", ".".as_ref())
}

pub(super) fn cube(name: &str, side: f64, [x, y, z]: [f64; 3]) -> String {
    format!(
        "[[part]]\nname = \"{name}\"\nshape = {{ box = [{side}, {side}, {side}] }}\nposition = [{x}, {y}, {z}]\nmass = 0.5\n"
    )
}

pub(super) fn preconditions(plan: &AssemblyPlan) -> BTreeMap<String, Vec<String>> {
    plan.operations
        .iter()
        .map(|o| {
            let mut p = o.preconditions.clone();
            p.sort();
            (o.part.clone(), p)
        })
        .collect()
}

pub(super) fn map(entries: &[(&str, &[&str])]) -> BTreeMap<String, Vec<String>> {
    entries
        .iter()
        .map(|(k, v)| (k.to_string(), v.iter().map(|s| s.to_string()).collect()))
        .collect()
}

#[test]
fn a_flat_layer_of_cubes_side_by_side_is_one_level() {
    // 1,000 cubes touching side by side, each on the ground: none rests on or blocks another,
    // so every one is a base operation with no precondition.
    let text: String = (0..1000)
        .map(|k| {
            cube(
                &format!("c{k}"),
                0.1,
                [0.1 * (k % 40) as f64, 0.1 * (k / 40) as f64, 0.05],
            )
        })
        .collect();
    let planned = assembly::plan(&parse(&text).unwrap()).unwrap();
    assert_eq!(
        (planned.stats.levels, planned.stats.widest_level),
        (1, 1000)
    );
    assert!(
        planned
            .plan
            .operations
            .iter()
            .all(|o| o.preconditions.is_empty() && o.action == assembly::Action::Base)
    );
}

#[test]
fn a_structure_high_above_the_origin_is_recentred_vertically() {
    // At z = 3e6 m an f32 has a 0.25 m step: without recentring, a cube 2 cm above the ground
    // would be put on it, and a stack would lose its layers.
    let at = |z0: f64, gap: f64| {
        format!("[ground]\nheight = {z0}\n")
            + &cube("bottom", 0.1, [0.0, 0.0, z0 + 0.05])
            + &cube("top", 0.1, [0.0, 0.0, z0 + 0.15 + gap])
    };
    let near = assembly::plan(&parse(&at(0.0, 0.0)).unwrap()).unwrap().plan;
    let far = parse(&at(3e6, 0.0)).unwrap();
    let far_plan = assembly::plan(&far).unwrap().plan;
    assert_eq!(far_plan, near);
    assembly::replay(&far, &far_plan).unwrap();
    match assembly::plan(&parse(&at(3e6, 0.02)).unwrap()) {
        Err(AssemblyError::Unstable { moved, .. }) => assert_eq!(moved, ["top"]),
        other => panic!("the floating cube must fall: {other:?}"),
    }
}

#[test]
fn the_ground_height_must_be_a_finite_site_coordinate() {
    for (height, column) in [("nan", 10), ("1e300", 10), ("-inf", 10)] {
        let text = format!(
            "[ground]\nheight = {height}\n{}",
            cube("a", 0.1, [0.0, 0.0, 0.05])
        );
        let e = parse(&text).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!("s.toml:2:{column}: `height` = ")) && e.contains("out of range"),
            "{e}"
        );
    }
}

#[test]
fn part_names_xml_cannot_carry_are_rejected_where_they_are_written() {
    let text = cube("a\u{0}b", 0.1, [0.0, 0.0, 0.05]).replace("a\u{0}b", "a\\u0000b");
    let e = parse(&text).unwrap_err().to_string();
    assert!(
        e.starts_with("s.toml:2:8: part name \"a\\0b\" must be printable"),
        "{e}"
    );
    // A scene built in code with such a name is not planned.
    let mut built = parse(&cube("a", 0.1, [0.0, 0.0, 0.05])).unwrap();
    built.parts[0].name = "a\u{1}".into();
    assert!(matches!(
        assembly::plan(&built),
        Err(AssemblyError::Name { .. })
    ));
    let plan = AssemblyPlan {
        operations: vec![assembly::Operation {
            part: "a".into(),
            action: assembly::Action::Base,
            preconditions: vec![],
            approach: scene::Direction::Up,
        }],
    };
    let e = xml::from_xml(
        "<plans><assemblyPlan><assemblyOperation action=\"base\"><effect><at part=\"a&#1;\"/></effect></assemblyOperation></assemblyPlan></plans>",
        "p.xml",
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("p.xml:1:"), "{e}");
    // Names with XML's special characters are escaped and read back.
    let mut odd = plan.clone();
    odd.operations[0].part = "<a & \"b\">".into();
    let text = xml::to_xml(&odd);
    assert_eq!(xml::from_xml(&text, "p.xml", None).unwrap(), odd);
}

#[test]
fn the_check_limit_counts_exactly() {
    let stack = cube("bottom", 0.2, [0.0, 0.0, 0.1]) + &cube("top", 0.1, [0.0, 0.0, 0.25]);
    let e = assembly::plan(&parse(&format!("[planner]\nmax_checks = 1\n{stack}")).unwrap())
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "the assembly planner stopped after 1 stability check: max_checks = 1 reached"
    );
}

#[test]
fn the_memory_budget_is_a_number_of_mib() {
    // Planning under it is tested on the binary (tests/cli/assemble.rs): the budget is
    // measured on the process, which a test binary shares with the tests beside it.
    let e = parse("[planner]\nmax_memory = 0.5\n")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("s.toml:2:14: `max_memory`"), "{e}");
    let s = parse(&format!(
        "[planner]\nmax_memory = 2\n{}",
        cube("a", 0.1, [0.0, 0.0, 0.05])
    ))
    .unwrap();
    assert_eq!(
        s.assembly.max_memory,
        aerie::memory::MemoryLimit::Bytes(2 << 20)
    );
}

#[test]
fn the_time_limit_bounds_reading_meshes_and_planning() {
    let dir = tempfile::tempdir().unwrap();
    // A 300,000-triangle binary STL (a fan of thin triangles: a flat but large file).
    let n = 300_000u32;
    let mut stl = vec![0u8; 80];
    stl.extend(n.to_le_bytes());
    for t in 0..n {
        stl.extend([0f32; 3].iter().flat_map(|f| f.to_le_bytes()));
        let a = t as f32 * 1e-5;
        for p in [[0.0, 0.0, 0.0], [0.1, a, 0.0], [0.1, a + 1e-5, 0.1]] {
            stl.extend(p.iter().flat_map(|f: &f32| f.to_le_bytes()));
        }
        stl.extend([0u8; 2]);
    }
    std::fs::write(dir.path().join("big.stl"), stl).unwrap();
    let text = "[planner]\ntime_limit = 0.001\n[[part]]\nname = \"big\"\nshape = { mesh = { file = \"big.stl\" } }\nposition = [0.0, 0.0, 0.0]\n";
    let e = scene::parse(text, "s.toml", dir.path()).unwrap_err();
    assert!(matches!(e, scene::SceneError::Limit(_)), "a limit: {e}");
    let said = format!(
        "s.toml:5:9: part `big`: the scene's time_limit = 0.001 s was reached while reading the mesh {}",
        dir.path().join("big.stl").display()
    );
    assert!(e.to_string().starts_with(&said), "{e}");
    // A device is not a mesh file (it would be read forever).
    std::os::unix::fs::symlink("/dev/zero", dir.path().join("zero.stl")).unwrap();
    let e = scene::parse(
        "[[part]]\nname = \"z\"\nshape = { mesh = { file = \"zero.stl\" } }\nposition = [0.0, 0.0, 0.0]\n",
        "s.toml",
        dir.path(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("s.toml:3:9:") && e.ends_with("not a regular file"),
        "{e}"
    );
    // Planning with the limit spent stops with the limit error, not a plan.
    let mut s = parse(&cube("a", 0.1, [0.0, 0.0, 0.05])).unwrap();
    s.assembly.time_limit = 1e-9;
    let e = assembly::plan(&s).unwrap_err();
    let AssemblyError::Limit {
        checks: 0,
        limit:
            AssemblyLimit::Time {
                seconds: 1e-9,
                phase: AssemblyPhase::Shapes,
            },
    } = &e
    else {
        panic!("{e:?}");
    };
    let e = e.to_string();
    assert!(
        e.ends_with("time_limit = 0.000000001 s reached while building the parts' shapes"),
        "{e}"
    );
    // Reading and planning share one limit: a scene whose reading took all of it is not
    // planned (each used to get the whole limit), one with time left is.
    let mut s = parse(&cube("a", 0.1, [0.0, 0.0, 0.05])).unwrap();
    s.assembly.time_limit = 30.0;
    s.time_spent = std::time::Duration::from_secs(30);
    let e = assembly::plan(&s).unwrap_err();
    assert!(matches!(e, AssemblyError::Limit { checks: 0, .. }), "{e}");
    s.time_spent = std::time::Duration::from_secs(29);
    assert_eq!(assembly::plan(&s).unwrap().plan.operations.len(), 1);
}

/// A binary STL of a ring (torus, radii 0.3 and 0.1 m) lying flat, of `n` x `n / 2` quads.
fn ring_stl(n: usize) -> Vec<u8> {
    let m = n / 2;
    let tau = std::f32::consts::TAU;
    let at = |i: usize, j: usize| {
        let (a, b) = (tau * i as f32 / n as f32, tau * j as f32 / m as f32);
        let r = 0.3 + 0.1 * b.cos();
        [r * a.cos(), r * a.sin(), 0.1 * b.sin()]
    };
    let mut stl = vec![0u8; 80];
    stl.extend(((2 * n * m) as u32).to_le_bytes());
    for i in 0..n {
        for j in 0..m {
            let quad = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            for t in [[0, 1, 2], [0, 2, 3]] {
                stl.extend([0u8; 12]);
                for k in t {
                    stl.extend(quad[k].iter().flat_map(|c| c.to_le_bytes()));
                }
                stl.extend([0u8; 2]);
            }
        }
    }
    stl
}

#[test]
fn a_large_mesh_split_into_convex_pieces_obeys_the_time_limit() {
    // 160,000 triangles: simplified before the (uninterruptible) decomposition, which then
    // keeps the ring's hole; the ring lies flat and stands.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("ring.stl"), ring_stl(400)).unwrap();
    let text = "[[part]]\nname = \"ring\"\nshape = { mesh = { file = \"ring.stl\", decompose = true } }\nposition = [0.0, 0.0, 0.1]\nmass = 2.0\n";
    let mut s = scene::parse(text, "s.toml", dir.path()).unwrap();
    let planned = assembly::plan(&s).unwrap();
    assert_eq!(planned.plan.operations.len(), 1);
    // With a time limit shorter than the decomposition, planning stops at it, naming the
    // part, its file and its size (the time reading took, which counts against the limit,
    // forgotten here so that the limit ends inside the decomposition).
    s.assembly.time_limit = 0.01;
    s.time_spent = std::time::Duration::ZERO;
    let e = assembly::plan(&s).unwrap_err();
    let file = dir.path().join("ring.stl");
    let AssemblyError::Limit {
        checks: 0,
        limit:
            AssemblyLimit::Time {
                phase:
                    AssemblyPhase::Decompose {
                        part,
                        file: Some(read),
                        triangles: 160_000,
                    },
                ..
            },
    } = &e
    else {
        panic!("{e:?}");
    };
    assert_eq!(
        (part.as_str(), read.as_str()),
        ("ring", &*file.display().to_string())
    );
    assert_eq!(
        e.to_string(),
        format!(
            "the assembly planner stopped after 0 stability checks: time_limit = 0.01 s reached while splitting part `ring`'s mesh ({}, 160000 triangles) into convex pieces",
            file.display()
        )
    );
}

#[test]
fn a_dense_mesh_keeps_its_volume() {
    // A sphere of radius 0.1 m sampled with 90,000 points, as an OBJ point cloud with faces.
    let (rings, per) = (300usize, 300usize);
    let mut obj = String::new();
    for i in 0..rings {
        let th = std::f64::consts::PI * (i as f64 + 0.5) / rings as f64;
        for j in 0..per {
            let ph = std::f64::consts::TAU * j as f64 / per as f64;
            obj += &format!(
                "v {} {} {}\n",
                0.1 * th.sin() * ph.cos(),
                0.1 * th.sin() * ph.sin(),
                0.1 * th.cos()
            );
        }
    }
    for k in 0..(rings * per - 2) {
        obj += &format!("f {} {} {}\n", k + 1, k + 2, k + 3);
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("ball.obj"), obj).unwrap();
    let text = "[[part]]\nname = \"ball\"\nshape = { mesh = { file = \"ball.obj\" } }\nposition = [0.0, 0.0, 0.1]\ndensity = 1000.0\n";
    let s = scene::parse(text, "s.toml", dir.path()).unwrap();
    match &s.parts[0].shape {
        scene::PartShape::Mesh { mesh, .. } => assert_eq!(mesh.vertices.len(), 90_000),
        _ => unreachable!(),
    }
    // It is a ball on the ground: it rolls or stands, but it is not "flat or empty".
    match assembly::plan(&s) {
        Ok(_) | Err(AssemblyError::Unstable { .. }) => {}
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn scene_errors_found_while_planning_name_the_part_line_and_column() {
    let text = cube("bottom", 0.2, [0.0, 0.0, 0.1]) + &cube("middle", 0.2, [0.0, 0.0, 0.28]);
    let e = assembly::plan(&parse(&text).unwrap())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "s.toml:7:8: parts `bottom` and `middle` overlap by 20.0 mm (more than the contact tolerance of 1.0 mm)"
    );
    let sunk = cube("sunk", 0.2, [0.0, 0.0, 0.05]);
    let e = assembly::plan(&parse(&sunk).unwrap())
        .unwrap_err()
        .to_string();
    assert_eq!(e, "s.toml:2:8: part `sunk` goes 50.0 mm into the ground");
}

/// Two 0.1 m cubes side by side under a 0.3 m slab; a small cube on the slab's middle.
fn bridge() -> String {
    cube("left", 0.1, [-0.1, 0.0, 0.05])
        + &cube("right", 0.1, [0.1, 0.0, 0.05])
        + "[[part]]\nname = \"slab\"\nshape = { box = [0.3, 0.1, 0.02] }\nposition = [0.0, 0.0, 0.11]\nmass = 0.3\n"
        + &cube("top", 0.05, [0.0, 0.0, 0.145])
}

#[test]
fn hand_judged_plans_of_small_structures() {
    // On paper: the slab rests on both cubes, the small cube on the slab; the two cubes stand
    // on the ground 10 cm apart and need nothing.
    let plan = assembly::plan(&parse(&bridge()).unwrap()).unwrap().plan;
    assert_eq!(
        preconditions(&plan),
        map(&[
            ("left", &[]),
            ("right", &[]),
            ("slab", &["left", "right"]),
            ("top", &["slab"]),
        ])
    );
    // A 2 x 2 block of cubes and one on top of the four: it rests on all of them.
    let text = cube("a", 0.1, [0.0, 0.0, 0.05])
        + &cube("b", 0.1, [0.1, 0.0, 0.05])
        + &cube("c", 0.1, [0.0, 0.1, 0.05])
        + &cube("d", 0.1, [0.1, 0.1, 0.05])
        + &cube("e", 0.1, [0.05, 0.05, 0.15]);
    let plan = assembly::plan(&parse(&text).unwrap()).unwrap().plan;
    assert_eq!(
        preconditions(&plan),
        map(&[
            ("a", &[]),
            ("b", &[]),
            ("c", &[]),
            ("d", &[]),
            ("e", &["a", "b", "c", "d"])
        ])
    );
    assert_eq!(plan.levels().len(), 2);
}

pub(super) fn plan_xml(ops: &[(&str, &[&str])]) -> String {
    let body: String = ops
        .iter()
        .map(|(part, pre)| {
            let action = if pre.is_empty() { "base" } else { "connection" };
            let pre: String = pre.iter().map(|p| format!("<at part=\"{p}\"/>")).collect();
            let pre = if pre.is_empty() { pre } else { format!("<precondition>{pre}</precondition>") };
            format!("<assemblyOperation action=\"{action}\">{pre}<effect><at part=\"{part}\"/></effect></assemblyOperation>\n")
        })
        .collect();
    format!("<plans><assemblyPlan>\n{body}</assemblyPlan></plans>\n")
}

#[test]
fn hand_written_plans_replay_or_fail_as_judged_on_paper() {
    let s = parse(&bridge()).unwrap();
    let names: Vec<String> = s.parts.iter().map(|p| p.name.clone()).collect();
    let replay = |ops: &[(&str, &[&str])]| {
        let plan = xml::from_xml(&plan_xml(ops), "hand.xml", Some(&names)).unwrap();
        assembly::replay(&s, &plan)
    };
    // Right: cubes first (either order), then the slab, then the small cube.
    replay(&[
        ("right", &[]),
        ("left", &[]),
        ("slab", &["left", "right"]),
        ("top", &["slab"]),
    ])
    .unwrap();
    // Wrong: the slab on one cube only tips off it (its centre is 5 cm past that cube's edge).
    match replay(&[
        ("left", &[]),
        ("slab", &["left"]),
        ("right", &[]),
        ("top", &["slab"]),
    ]) {
        Err(AssemblyError::Replay { assembled, moved }) => {
            assert_eq!(assembled, ["left", "slab"]);
            assert!(moved.contains(&"slab".to_string()), "{moved:?}");
        }
        other => panic!("the slab on one cube must tip: {other:?}"),
    }
    // Wrong preconditions: each prefix stands, but `top`'s partial structure (top + slab +
    // left) does not: the slab tips on `left` alone.
    match replay(&[
        ("left", &[]),
        ("right", &[]),
        ("slab", &["left"]),
        ("top", &["slab"]),
    ]) {
        Err(AssemblyError::Replay { assembled, .. }) => {
            assert_eq!(assembled, ["left", "slab"]);
        }
        other => panic!("the partial structure must fail: {other:?}"),
    }
}

#[test]
fn obj_vertices_shared_by_many_faces_are_read_once_per_object() {
    // 100,000 vertices in one strip of triangles: every vertex is used by three faces.
    let n = 100_000;
    let mut obj: String = (0..n)
        .map(|k| format!("v {} {} {}\n", k % 2, k / 2, (k % 3) as f64 * 0.5))
        .collect();
    obj += "o strip\n";
    for k in 1..n - 1 {
        obj += &format!("f {} {} {}\n", k, k + 1, k + 2);
    }
    let objects = scene::mesh::parse_obj(&obj, None).unwrap();
    assert_eq!(objects[0].1.vertices.len(), n);
    assert_eq!(objects[0].1.triangles.len(), n - 2);
}

/// A column of 2,000 cubes: building their shapes takes a few milliseconds, finding which
/// part blocks which on its way up (each is blocked by every cube above it) far longer than
/// the 0.1 s limit: planning stops in that phase, and says so.
#[test]
fn the_time_limit_stops_the_search_for_contacts_and_blockers() {
    let text: String = (0..2000)
        .map(|k| cube(&format!("c{k}"), 0.1, [0.0, 0.0, 0.05 + 0.1 * k as f64]))
        .collect();
    let mut s = parse(&text).unwrap();
    s.assembly.time_limit = 0.1;
    s.time_spent = std::time::Duration::ZERO;
    let e = assembly::plan(&s).unwrap_err();
    let AssemblyError::Limit {
        checks: 0,
        limit:
            AssemblyLimit::Time {
                seconds: 0.1,
                phase: AssemblyPhase::Relations { parts: 2000 },
            },
    } = &e
    else {
        panic!("{e:?}");
    };
    assert_eq!(
        e.to_string(),
        "the assembly planner stopped after 0 stability checks: time_limit = 0.1 s reached while finding the contacts and blockers of 2000 parts"
    );
    let e = aerie::Error::from(e);
    assert_eq!(e.code(), "aerie::assembly::limit");
    assert_eq!(e.kind(), aerie::ErrorKind::Limit);
}
