//! The mission's side of scenes: checks with spans, site and fleet rules, fleets of N.

use aerie::scene::*;
use nalgebra::Vector3;

/// Two stacked boxes and one UAV (shared with the CLI's scene-code tests); the tests edit it.
const BASE: &str = include_str!("../fixtures/scenes/two_boxes.toml");

fn mission(text: &str) -> Result<Scene, SceneError> {
    parse_mission(text, "s.toml", ".".as_ref())
}

/// The scene text with `from` replaced by `to` (which must occur).
fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from}");
    BASE.replacen(from, to, 1)
}

/// The scene must fail with `code` at the line of the last `at` (line 1 for `""`), naming
/// `message`.
#[track_caller]
fn rejects(text: &str, code: &str, at: &str, message: &str) {
    let e = mission(text).expect_err("the scene is not a mission");
    let SceneError::Input(i) = &e else {
        panic!("not an input error: {e:?}")
    };
    let end = if at.is_empty() {
        0
    } else {
        text.rfind(at).unwrap()
    };
    let line = text[..end].matches('\n').count() + 1;
    assert_eq!((i.code, i.line), (code, line), "{e}");
    assert!(i.message.contains(message), "{e}");
}

#[test]
fn a_complete_scene_is_a_mission() {
    let s = mission(BASE).unwrap();
    assert_eq!(s.uavs.len(), 1);
    assert_eq!(s.durations.unwrap().battery_swap, 30.0);
    // 3-4-5 triangle: 5 m at 2 m/s
    assert_eq!(s.travel_time(3, 5, 2.0), Some(2.5));
    assert_eq!(s.travel_time(3, 99, 2.0), None);
    s.check_mission().unwrap();
    // the same text is a plain scene too, and without UAVs only a mission needs them
    let no_uav =
        BASE.split("[[uav]]").next().unwrap().to_string() + &BASE[BASE.find("[[part]]").unwrap()..];
    let plain = parse(&no_uav, "s.toml", ".".as_ref()).unwrap();
    let SceneError::Mission(e) = plain.check_mission().unwrap_err() else {
        panic!()
    };
    assert_eq!(e, NotAMission::NoUavs);
    let code = miette::Diagnostic::code(&e).unwrap().to_string();
    assert_eq!(code, "aerie::scene::no_uavs");
}

#[test]
fn incomplete_scenes_are_errors_at_their_keys() {
    let no_uav =
        BASE.split("[[uav]]").next().unwrap().to_string() + &BASE[BASE.find("[[part]]").unwrap()..];
    rejects(&no_uav, "aerie::scene::no_uavs", "", "no UAVs");
    let no_durations = BASE.replace("[durations]", "[ground]").replace(
        "take_off = 5.0\npick = 8.0\nassembly = 10.0\nlanding = 5.0\ncooperative_pick = 12.0\ncooperative_assembly = 15.0\nbattery_swap = 30.0\n",
        "",
    );
    rejects(
        &no_durations,
        "aerie::scene::no_durations",
        "",
        "`[durations]`",
    );
    rejects(
        &edit("stock = 3\n", ""),
        "aerie::scene::no_location",
        "\"Top\"",
        "part `Top` has no `stock`",
    );
    rejects(
        &edit("assembly_location = 4", "assembly_location = 2"),
        "aerie::scene::shared_assembly_location",
        "assembly_location = 2",
        "parts `Base` and `Top` share the assembly location 2",
    );
    rejects(
        &edit("name = \"Top\"", "name = \"2top\""),
        "aerie::scene::bad_name",
        "\"2top\"",
        "part name `2top` is not a JSHOP2 identifier",
    );
    rejects(
        &edit("name = \"Top\"", "name = \"nil\""),
        "aerie::scene::bad_name",
        "\"nil\"",
        "reserved word",
    );
    rejects(
        &edit("name = \"Top\"", "name = \"base\""),
        "aerie::scene::name_collision",
        "\"base\"",
        "part `base` and part `Base` are the same name to JSHOP2",
    );
    rejects(
        &edit("name = \"uav1\"", "name = \"TOP\""),
        "aerie::scene::name_collision",
        "\"TOP\"",
        "UAV `TOP` and part `Top`",
    );
    // a [durations] table missing a key is a TOML error at the table
    let e = mission(&edit("battery_swap = 30.0\n", "")).unwrap_err();
    assert!(e.to_string().contains("battery_swap"), "{e}");
}

#[test]
fn arcas11_is_numbered_as_the_paper() {
    let s = arcas11_mission();
    for (k, p) in s.parts.iter().enumerate() {
        let k = k as u32 + 1;
        assert_eq!(p.name, format!("Box{k:03}"));
        assert_eq!(
            (p.stock, p.assembly_location),
            (Some(2 * k - 1), Some(2 * k))
        );
    }
    let homes: Vec<u32> = s.uavs.iter().map(|u| u.home).collect();
    assert_eq!(homes, [23, 24, 25, 26]);
    assert_eq!(s.locations.len(), 26);
    // assembly locations are 0.5 m above each part's grip point
    for p in &s.parts {
        let grip = p.pose * p.grip_point();
        let target = s.location(p.assembly_location.unwrap()).unwrap().position;
        assert!(
            (target - grip.coords - Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-9,
            "{}",
            p.name
        );
    }
}

#[test]
fn site_and_fleet_rules_generate_a_mission() {
    let text = BASE.split("[[location]]").next().unwrap().to_string()
        + "[site]\nstock_spacing = 1.0\nstock_columns = 1\n[fleet]\ncount = 3\npayload = 0.5\nspeed = 1.5\nbattery = 900.0\n"
        + &BASE[BASE.find("[[part]]").unwrap()..]
            .replace("stock = 1\nassembly_location = 2\n", "")
            .replace("stock = 3\nassembly_location = 4\n", "");
    let s = mission(&text).unwrap();
    let ids: Vec<(u32, LocationKind)> = s.locations.iter().map(|l| (l.id, l.kind)).collect();
    use LocationKind::*;
    assert_eq!(
        ids,
        [
            (1, Stock),
            (2, Assembly),
            (3, Stock),
            (4, Assembly),
            (5, Home),
            (6, Home),
            (7, Home)
        ]
    );
    assert_eq!(
        (s.parts[1].stock, s.parts[1].assembly_location),
        (Some(3), Some(4))
    );
    // one column: the second stock location 1 m towards -y; 3 m beyond the structure's +x side
    let (a, b) = (
        s.location(1).unwrap().position,
        s.location(3).unwrap().position,
    );
    assert_eq!(b - a, Vector3::new(0.0, -1.0, 0.0));
    assert!((a.x - 3.1).abs() < 1e-12, "{a:?}");
    assert!((s.location(4).unwrap().position.z - 0.7).abs() < 1e-12);
    let names: Vec<(&str, u32)> = s.uavs.iter().map(|u| (u.name.as_str(), u.home)).collect();
    assert_eq!(names, [("uav1", 5), ("uav2", 6), ("uav3", 7)]);
    assert_eq!(
        (s.uavs[2].payload, s.uavs[2].speed, s.uavs[2].battery),
        (0.5, 1.5, 900.0)
    );
    // rules and explicit tables do not mix
    let both = text.replace(
        "[site]\n",
        "[site]\n[[location]]\nid = 9\nkind = \"home\"\nposition = [0.0, 0.0, 0.0]\n",
    );
    assert!(mission(&both).is_err());
    let e = mission(&text.replace(
        "[[part]]\nname = \"Top\"",
        "[[part]]\nname = \"Top\"\nstock = 1",
    ))
    .unwrap_err();
    assert!(
        e.to_string().contains("`[site]` generates the stock"),
        "{e}"
    );
    let e = mission(&text.replace("[site]\n", "[site]\nhomes = 2\n")).unwrap_err();
    assert!(
        e.to_string()
            .contains("asks for 3 UAVs but the scene has 2 homes"),
        "{e}"
    );
}

#[test]
fn fleets_of_n_are_made_from_the_scene_fleet() {
    let s = arcas11_mission();
    let two = s.with_fleet(2).unwrap();
    assert_eq!(
        two.uavs.iter().map(|u| u.name.as_str()).collect::<Vec<_>>(),
        ["uav1", "uav2"]
    );
    assert_eq!(two.locations.len(), 26);
    let seven = s.with_fleet(7).unwrap();
    seven.check_mission().unwrap();
    let added: Vec<(&str, u32)> = seven.uavs[4..]
        .iter()
        .map(|u| (u.name.as_str(), u.home))
        .collect();
    assert_eq!(added, [("uav5", 27), ("uav6", 28), ("uav7", 29)]);
    // the homes span 1 m: two per row, in rows 1 m under the scene's homes (y = -10)
    let at = |id| seven.location(id).unwrap().position;
    assert_eq!(at(27), Vector3::new(12.0, -11.0, 0.0));
    assert_eq!(at(28), Vector3::new(13.0, -11.0, 0.0));
    assert_eq!(at(29), Vector3::new(12.0, -12.0, 0.0));
}

#[test]
fn every_scene_of_problems_is_a_mission() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path().join("scene.toml");
        if path.exists() {
            let s = load_mission(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(
                s.uavs.len() >= 4 && s.durations.is_some(),
                "{}",
                path.display()
            );
            count += 1;
        }
    }
    assert_eq!(count, 4);
}

#[test]
fn identifiers_are_what_jshop2_compiles() {
    for ok in ["Box001", "L0_00", "_x", "uav-1"] {
        assert!(is_identifier(ok), "{ok}");
    }
    for bad in ["", "1box", "box 1", "box.1", "NIL", "and", "b?x", "bé"] {
        assert!(!is_identifier(bad), "{bad}");
    }
}

#[test]
fn a_scene_listing_more_uavs_or_parts_than_are_planned_is_refused_at_the_first_too_many() {
    // 10,001 `[[uav]]` tables were read (each name compared with every one before it) and
    // flown; `[[part]]` tables likewise, up to allocation tables of the parts squared.
    let uav = |k: usize| {
        format!(
            "[[uav]]\nname = \"u{k}\"\nhome = 5\npayload = 0.6\nspeed = 2.0\nbattery = 1200.0\n"
        )
    };
    let mut text = BASE.to_string();
    text.extend((2..=MAX_FLEET + 1).map(uav));
    let last = format!("name = \"u{}\"", MAX_FLEET + 1);
    rejects(
        &text,
        "aerie::scene::too_many_uavs",
        &last,
        "more than 10000 UAVs",
    );
    // Exactly the limit reads (the first UAV is the base's).
    let text = text.replacen(&uav(MAX_FLEET + 1), "", 1);
    let read = parse(&text, "s.toml", ".".as_ref()).unwrap();
    assert_eq!(read.uavs.len(), MAX_FLEET);

    let part = |k: usize| {
        format!(
            "[[part]]\nname = \"p{k}\"\nshape = {{ box = [0.1, 0.1, 0.1] }}\nposition = [{k}.0, 5.0, 0.05]\n"
        )
    };
    let mut text = BASE.to_string();
    text.extend((3..=MAX_PARTS + 1).map(part));
    let last = format!("name = \"p{}\"", MAX_PARTS + 1);
    let e = parse(&text, "s.toml", ".".as_ref()).expect_err("too many parts");
    let SceneError::Input(i) = &e else {
        panic!("not an input error: {e:?}")
    };
    let line = text[..text.rfind(&last).unwrap()].matches('\n').count() + 1;
    assert_eq!(
        (i.code, i.line),
        ("aerie::scene::too_many_parts", line),
        "{e}"
    );
    assert!(i.message.contains("more than 10000 parts"), "{e}");
}
