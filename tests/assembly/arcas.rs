//! The paper's example (Listing 3 and 4), our own scenes in `problems/`, the random stack
//! generator, and the XML reader, all through the real planner and physics.

use aerie::assembly::{self, generate, xml};
use aerie::scene;
use std::collections::BTreeMap;

#[test]
fn arcas11_preconditions_are_listing_4() {
    let planned = assembly::plan(&scene::arcas11()).unwrap();
    let got: BTreeMap<String, Vec<String>> = planned
        .plan
        .operations
        .iter()
        .map(|o| {
            let mut p = o.preconditions.clone();
            p.sort();
            (o.part.clone(), p)
        })
        .collect();
    let listing4: BTreeMap<String, Vec<String>> = [
        ("Box001", vec![]),
        ("Box002", vec![]),
        ("Box003", vec!["Box008", "Box009", "Box010", "Box011"]),
        ("Box004", vec!["Box010", "Box011"]),
        ("Box005", vec!["Box010", "Box011"]),
        ("Box006", vec!["Box008", "Box009"]),
        ("Box007", vec!["Box008", "Box009"]),
        ("Box008", vec!["Box001"]),
        ("Box009", vec!["Box001"]),
        ("Box010", vec!["Box002"]),
        ("Box011", vec!["Box002"]),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v.into_iter().map(String::from).collect()))
    .collect();
    assert_eq!(got, listing4);
    assert_eq!(planned.stats.parts, 11);
    assert_eq!((planned.stats.levels, planned.stats.widest_level), (3, 5));
    assembly::replay(&scene::arcas11(), &planned.plan).unwrap();
}

#[test]
fn arcas11_xml_has_listing_3_form_and_reads_back() {
    let plan = assembly::plan(&scene::arcas11()).unwrap().plan;
    let text = xml::to_xml(&plan);
    let listing3_start = "<plans>\n  <assemblyPlan>\n    <assemblyOperation action=\"base\">\n      <effect><at part=\"Box002\"/></effect>\n    </assemblyOperation>\n";
    assert!(text.starts_with(listing3_start), "{text}");
    assert!(text.contains("<assemblyOperation action=\"connection\">\n      <precondition><at part=\"Box002\"/></precondition>\n      <effect><at part=\"Box011\"/></effect>"), "{text}");
    let names: Vec<String> = scene::arcas11()
        .parts
        .iter()
        .map(|p| p.name.clone())
        .collect();
    assert_eq!(
        xml::from_xml(&text, "plan.xml", Some(&names)).unwrap(),
        plan
    );
}

#[test]
fn arcas11_environment_is_the_papers() {
    let s = scene::arcas11();
    let count = |k| s.locations.iter().filter(|l| l.kind == k).count();
    assert_eq!(s.locations.len(), 26);
    assert_eq!(
        (
            count(scene::LocationKind::Stock),
            count(scene::LocationKind::Assembly),
            count(scene::LocationKind::Home)
        ),
        (11, 11, 4)
    );
    assert_eq!(s.uavs.len(), 4);
    let payload = s.uavs[0].payload;
    assert!((0.45..0.9).contains(&payload));
    let heavy: Vec<&str> = s
        .parts
        .iter()
        .filter(|p| p.mass > payload)
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(heavy, ["Box001", "Box002", "Box003"]);
}

#[test]
fn our_scenes_plan_and_replay() {
    for (name, parts, levels) in [("wall32", 32, 5), ("tower30", 30, 10), ("pyramid91", 91, 6)] {
        let path = format!("{}/problems/{name}/scene.toml", env!("CARGO_MANIFEST_DIR"));
        let s = scene::load(path.as_ref()).unwrap();
        let planned = assembly::plan(&s).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            (planned.stats.parts, planned.stats.levels),
            (parts, levels),
            "{name}"
        );
        assembly::replay(&s, &planned.plan).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn random_stacks_plan_and_replay() {
    for seed in [1, 2, 3] {
        let text = generate::random_stack(seed, 12);
        assert_eq!(
            text,
            generate::random_stack(seed, 12),
            "the generator is deterministic"
        );
        let s = scene::parse(&text, "random", ".".as_ref()).unwrap();
        let planned = assembly::plan(&s).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        assert_eq!(planned.plan.operations.len(), 12);
        assembly::replay(&s, &planned.plan).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    }
}

#[track_caller]
fn rejects_plan(text: &str, expected: &str) {
    let parts: Vec<String> = ["A", "B", "C"].map(String::from).to_vec();
    match xml::from_xml(text, "plan.xml", Some(&parts)) {
        Ok(p) => panic!("accepted: {p:?}"),
        Err(e) => assert!(
            e.to_string().contains(expected),
            "got `{e}`, expected `{expected}`"
        ),
    }
}

fn op(action: &str, pre: &[&str], part: &str) -> String {
    let pre = if pre.is_empty() {
        String::new()
    } else {
        format!(
            "<precondition>{}</precondition>",
            pre.iter()
                .map(|p| format!("<at part=\"{p}\"/>"))
                .collect::<String>()
        )
    };
    format!(
        "<assemblyOperation action=\"{action}\">{pre}<effect><at part=\"{part}\"/></effect></assemblyOperation>"
    )
}

fn plan_of(ops: &[String]) -> String {
    format!(
        "<plans>\n<assemblyPlan>\n{}\n</assemblyPlan>\n</plans>\n",
        ops.join("\n")
    )
}

#[test]
fn the_xml_reader_rejects_bad_plans() {
    rejects_plan(
        &plan_of(&[op("base", &[], "D")]),
        "plan.xml:3:42: unknown part `D`",
    );
    rejects_plan(
        &plan_of(&[op("connection", &["B"], "A")]),
        "dangling precondition: `A` needs `B`",
    );
    rejects_plan(
        &plan_of(&[op("connection", &["B"], "A"), op("connection", &["A"], "B")]),
        "cyclic preconditions: A needs B needs A",
    );
    rejects_plan(
        &plan_of(&[op("connection", &["B"], "A"), op("base", &[], "B")]),
        "`A` needs `B`, which is assembled later",
    );
    rejects_plan(
        &plan_of(&[op("base", &[], "A"), op("base", &[], "A")]),
        "part `A` is assembled twice",
    );
    rejects_plan(&plan_of(&[op("glue", &[], "A")]), "unknown action `glue`");
    rejects_plan(
        "<plans><assemblyPlan><step/></assemblyPlan></plans>",
        "unexpected <step> here (expected <assemblyOperation>)",
    );
    rejects_plan(
        "<plans>\n<assemblyPlan>",
        "plan.xml:2:15: <assemblyPlan> is not closed",
    );
    rejects_plan("", "no <plans> element");
    rejects_plan("<plans><assemblyPlan></plans>", "malformed XML");
}

#[test]
fn the_xml_readers_entity_and_attribute_errors_are_at_their_line_and_column() {
    // An entity of a DTD was said as "bad attribute: at 1..2: unrecognized entity `e`" at the
    // tag's `<` (quick-xml's range inside the value); now at the `&` itself, in words.
    let dtd =
        "<!DOCTYPE plans [<!ENTITY e \"A\">]>\n".to_string() + &plan_of(&[op("base", &[], "&e;")]);
    rejects_plan(&dtd, "plan.xml:4:52: unknown entity `&e;`");
    rejects_plan(&dtd, "no entity of a DTD");
    let bare = plan_of(&[op("base", &[], "A&B")]);
    rejects_plan(&bare, "plan.xml:3:53: a `&` without its `;`");
    let unquoted = "<plans>\n<assemblyPlan>\n<assemblyOperation action=base>";
    rejects_plan(
        unquoted,
        "plan.xml:3:27: bad attribute: an attribute's value must be in quotes",
    );
    // An element on a line of its own was placed at the end of the line before.
    rejects_plan(
        "<plans>\n<assemblyPlan>\n  <step/>",
        "plan.xml:3:3: unexpected <step> here",
    );
    // Entities XML defines still read.
    let amp = plan_of(&[op("base", &[], "A&amp;B")]);
    let plan = xml::from_xml(&amp, "plan.xml", None).unwrap();
    assert_eq!(plan.operations[0].part, "A&B");
}

#[test]
fn the_xml_reader_accepts_one_precondition_element_per_part() {
    let text = "<plans><assemblyPlan>".to_string()
        + &op("base", &[], "A")
        + &op("base", &[], "B")
        + "<assemblyOperation action=\"connection\"><precondition><at part=\"A\"/></precondition><precondition><at part=\"B\"/></precondition><effect><at part=\"C\"/></effect></assemblyOperation>"
        + "</assemblyPlan></plans>";
    let plan = xml::from_xml(&text, "plan.xml", None).unwrap();
    assert_eq!(plan.operation("C").unwrap().preconditions, ["A", "B"]);
}

#[track_caller]
fn rejects_scene(text: &str, expected: &str) {
    match scene::parse(text, "s.toml", ".".as_ref()) {
        Ok(_) => panic!("accepted"),
        Err(e) => assert!(
            e.to_string().contains(expected),
            "got `{e}`, expected `{expected}`"
        ),
    }
}

#[test]
fn scene_errors_name_file_line_and_key() {
    let part =
        "[[part]]\nname = \"a\"\nshape = { box = [0.1, 0.1, 0.1] }\nposition = [0.0, 0.0, 0.05]\n";
    rejects_scene(
        &format!("{part}colour = 3\n"),
        "s.toml:5:1: unknown field `colour`",
    );
    rejects_scene(
        &format!("{part}mass = -1.0\n"),
        "s.toml:5:8: `mass` = -1 is out of range",
    );
    rejects_scene(
        &format!("{part}stock = 7\n"),
        "s.toml:5:9: part `a` refers to location 7, which is not defined",
    );
    rejects_scene(
        &format!("{part}mass = 1.0\ndensity = 2.0\n"),
        "gives both `mass` and `density`",
    );
    rejects_scene(
        "[[part]]\nname = \"a\"\nshape = { box = [0.1, 0.0, 0.1] }\nposition = [0.0, 0.0, 0.05]\n",
        "s.toml:3:9: part `a`: box sizes",
    );
    rejects_scene(
        "[[part]]\nname = \"a\"\nshape = { mesh = { file = \"nowhere.obj\" } }\nposition = [0.0, 0.0, 0.05]\n",
        "nowhere.obj",
    );
    rejects_scene(
        &format!("{part}{part}"),
        "s.toml:6:8: part `a` is defined twice",
    );
    rejects_scene("name = \"empty\"\n", "the scene has no parts");
    rejects_scene(
        "[[part]]\nname = \"a\"\nshape = { box = [0.1, 0.1, 0.1] }\nposition = [nan, 0.0, 0.05]\n",
        "s.toml:4:12: `position` [NaN, 0.0, 0.05] must be finite",
    );
    rejects_scene(
        "[[location]]\nid = 1\nkind = \"dock\"\nposition = [0.0, 0.0, 0.0]\n",
        "s.toml:3:8: unknown location kind `dock`",
    );
    rejects_scene("[[part]\n", "s.toml:1:");
}

#[test]
fn an_obj_structure_stands_in_for_the_part_list() {
    let dir = tempfile::tempdir().unwrap();
    // Two unit-ish boxes, one on the other, as named OBJ objects.
    let mut obj = String::new();
    let mut base = 0;
    for (name, z0, z1) in [("lower", 0.0, 0.1), ("upper", 0.1, 0.2)] {
        obj += &format!("o {name}\n");
        for z in [z0, z1] {
            for (x, y) in [(-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1)] {
                obj += &format!("v {x} {y} {z}\n");
            }
        }
        for f in [
            [1, 2, 3, 4],
            [5, 6, 7, 8],
            [1, 2, 6, 5],
            [2, 3, 7, 6],
            [3, 4, 8, 7],
            [4, 1, 5, 8],
        ] {
            obj += &format!("f {}\n", f.map(|i| (i + base).to_string()).join(" "));
        }
        base += 8;
    }
    std::fs::write(dir.path().join("two.obj"), obj).unwrap();
    let scene_path = dir.path().join("scene.toml");
    std::fs::write(&scene_path, "[structure]\nobj = \"two.obj\"\ndensity = 500.0\n[[part]]\nname = \"upper\"\nfriction = 0.9\n").unwrap();
    let s = scene::load(&scene_path).unwrap();
    assert_eq!(
        s.parts.iter().map(|p| p.name.as_str()).collect::<Vec<_>>(),
        ["lower", "upper"]
    );
    let plan = assembly::plan(&s).unwrap().plan;
    assert_eq!(plan.operation("upper").unwrap().preconditions, ["lower"]);
    assert!(matches!(
        scene::parse(
            "[structure]\nobj = \"two.obj\"\n[[part]]\nname = \"nope\"\n",
            "s.toml",
            dir.path()
        ),
        Err(scene::SceneError::Input(_))
    ));
}

#[test]
fn part_masses_are_resolved_from_mass_or_density() {
    let text = "[[part]]\nname = \"given\"\nshape = { box = [0.2, 0.2, 0.1] }\nposition = [0.0, 0.0, 0.05]\nmass = 0.7\n\
                [[part]]\nname = \"dense\"\nshape = { box = [0.1, 0.1, 0.1] }\nposition = [1.0, 0.0, 0.05]\ndensity = 400.0\n\
                [[part]]\nname = \"water\"\nshape = { cylinder = { radius = 0.1, height = 0.1 } }\nposition = [2.0, 0.0, 0.05]\n";
    let s = scene::parse(text, "m.toml", ".".as_ref()).unwrap();
    let masses: Vec<f64> = s.parts.iter().map(|p| p.mass).collect();
    let expected = [0.7, 0.4, 1000.0 * std::f64::consts::PI * 0.001];
    for (got, want) in masses.iter().zip(expected) {
        assert!((got - want).abs() < 1e-9, "{masses:?} vs {expected:?}");
    }
}

#[test]
fn grip_points_default_to_the_top_centre() {
    let text = "[[part]]\nname = \"wedge\"\nshape = { hull = [[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [0.0, 0.1, 0.0], [0.2, 0.1, 0.0], [0.0, 0.0, 0.3], [0.0, 0.1, 0.3]] }\nposition = [0.0, 0.0, 0.0]\n\
                [[part]]\nname = \"block\"\nshape = { box = [0.2, 0.2, 0.1] }\nposition = [1.0, 0.0, 0.05]\ngrip = [0.05, 0.0, 0.05]\n";
    let s = scene::parse(text, "g.toml", ".".as_ref()).unwrap();
    assert_eq!(
        s.parts[0].grip_point(),
        nalgebra::Point3::new(0.1, 0.05, 0.3)
    );
    assert_eq!(
        s.parts[1].grip_point(),
        nalgebra::Point3::new(0.05, 0.0, 0.05)
    );
    assert_eq!(
        scene::arcas11().parts[2].grip_point(),
        nalgebra::Point3::new(0.0, 0.0, 0.03)
    );
}

#[test]
fn a_structure_at_site_coordinates_plans_the_same() {
    // Far from the origin f32 physics would lose millimetres; the planner works relative to the
    // structure's centre.
    let mut far = scene::arcas11();
    for p in &mut far.parts {
        p.pose.translation.vector += nalgebra::Vector3::new(400_000.0, 4_100_000.0, 0.0);
    }
    let near = assembly::plan(&scene::arcas11()).unwrap().plan;
    let far_plan = assembly::plan(&far).unwrap().plan;
    assert_eq!(far_plan, near);
    assembly::replay(&far, &far_plan).unwrap();
}
