//! The three pictures of arcas11: well-formed, pinned by the outline of their structure, and
//! holding what the mission says (every location numbered, each UAV's legs, every part, one
//! frame per level); escaped names; the same bytes every time; a 91-part, 8-UAV mission.

use super::{arcas11, report_file};
use crate::support::svg::{attr, count, outline};
use aerie::report::{Colouring, ReportOptions, structure};
use std::collections::HashSet;

fn uav_options() -> ReportOptions {
    ReportOptions {
        colour: Colouring::Uav,
    }
}

#[test]
fn site_is_well_formed_and_pinned() {
    let m = arcas11();
    let svg = report_file(m, "site.svg", &ReportOptions::default());
    insta::assert_snapshot!("arcas11_site", outline(&svg));
    // Every location is numbered once (places shared by several ids list them all).
    let numbered: Vec<u32> = svg
        .split(r#"class="location" data-id=""#)
        .skip(1)
        .flat_map(|rest| {
            rest.split('"')
                .next()
                .unwrap()
                .split('/')
                .map(|id| id.parse::<u32>().unwrap())
                .collect::<Vec<_>>()
        })
        .collect();
    let mut ids: Vec<u32> = m.scene.locations.iter().map(|l| l.id).collect();
    ids.sort();
    let mut on_map = numbered.clone();
    on_map.sort();
    on_map.dedup();
    assert_eq!(on_map, ids, "every location is on the map");
    // Each UAV's legs are its move steps; the cooperative ones are the two-UAV moves.
    let s = &m.schedule.schedule;
    for u in &m.scene.uavs {
        let moves = s
            .steps
            .iter()
            .filter(|st| st.operator.starts_with("!move") && st.rows.contains(&u.name))
            .count();
        let coop = s
            .steps
            .iter()
            .filter(|st| st.operator == "!move2" && st.rows.contains(&u.name))
            .count();
        let route = svg
            .split(&format!(r#"class="route" data-uav="{}""#, u.name))
            .nth(1)
            .unwrap()
            .split("</g>")
            .next()
            .unwrap();
        assert_eq!(count(route, r#"class="leg"#), moves, "{}'s legs", u.name);
        assert_eq!(
            count(route, "leg cooperative"),
            coop,
            "{}'s cooperative legs",
            u.name
        );
        assert!(
            coop > 0,
            "every UAV of arcas11 carries a heavy part with another"
        );
    }
}

#[test]
fn structure_is_well_formed_and_pinned() {
    let m = arcas11();
    let svg = report_file(m, "structure.svg", &ReportOptions::default());
    insta::assert_snapshot!("arcas11_structure", outline(&svg));
    let view = svg.split(r#"<g class="strip">"#).next().unwrap();
    for p in &m.scene.parts {
        assert!(
            view.contains(&format!(r#"<g class="part" data-part="{}""#, p.name)),
            "{} drawn",
            p.name
        );
    }
    // Each part is named where it can be seen, or listed as hidden.
    let labels = count(view, r#"class="label""#);
    let hidden = view.split(r#"class="hidden-parts""#).nth(1).map_or(0, |t| {
        t.split("</text>").next().unwrap().matches(',').count() + 1
    });
    assert_eq!(labels + hidden, m.scene.parts.len());
    // One frame per level, each with the parts of that level and below.
    let levels = m.assembly.plan.levels();
    let frames: Vec<&str> = svg.split(r#"<g class="frame""#).skip(1).collect();
    assert_eq!(frames.len(), levels.len());
    for (k, frame) in frames.iter().enumerate() {
        let expected: usize = levels[..=k].iter().map(Vec::len).sum();
        assert_eq!(
            count(frame, r#"class="part""#),
            expected,
            "frame after level {k}"
        );
    }
}

#[test]
fn structure_by_uav_stripes_each_part_two_uavs_carry() {
    let m = arcas11();
    let svg = report_file(m, "structure.svg", &uav_options());
    insta::assert_snapshot!("arcas11_structure_by_uav", outline(&svg));
    let index = |name: &str| m.scene.uavs.iter().position(|u| u.name == name).unwrap();
    for p in &m.allocation.parts {
        let part = svg
            .split(&format!(r#"<g class="part" data-part="{}""#, p.part))
            .nth(1)
            .unwrap()
            .split("</g>")
            .next()
            .unwrap();
        match p.uavs.as_slice() {
            [a, b] => {
                let id = format!("structure-pair-{}-{}", index(a), index(b));
                assert!(
                    part.contains(&format!("url(#{id})")),
                    "{} striped {id}",
                    p.part
                );
                assert!(svg.contains(&format!(r#"<pattern id="{id}""#)));
            }
            [_] => assert!(!part.contains("url(#"), "{} in one colour", p.part),
            _ => panic!("{} has no UAV", p.part),
        }
    }
}

#[test]
fn the_page_holds_the_figures_and_the_replay_data() {
    let m = arcas11();
    let html = report_file(m, "report.html", &ReportOptions::default());
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("Content-Security-Policy") && html.contains("default-src 'none'"));
    for needle in [
        r#"<svg xmlns="http://www.w3.org/2000/svg" class="site""#,
        r#"class="structure""#,
        r#"class="dependencies""#,
        r#"id="mission-data""#,
        r#"id="time""#,
        r#"id="play""#,
    ] {
        assert!(html.contains(needle), "the page has {needle}");
    }
    assert!(
        html.contains(&m.gantt),
        "the Gantt chart as the mission drew it"
    );
    for word in ["http://", "https://", "src=", "href="] {
        let uses: Vec<&str> = html
            .match_indices(word)
            .map(|(i, _)| &html[i.saturating_sub(30)..(i + 40).min(html.len())])
            .filter(|c| !c.contains("http://www.w3.org/2000/svg"))
            .collect();
        assert!(uses.is_empty(), "nothing is loaded from anywhere: {uses:?}");
    }
    // Every inline SVG of the page is well-formed XML.
    for (i, _) in html.match_indices("<svg ") {
        let end = html[i..].find("</svg>").unwrap() + i + "</svg>".len();
        outline(&html[i..end]);
    }
    // The replay's data: every step of the schedule.
    let data = html
        .split(r#"<script type="application/json" id="mission-data">"#)
        .nth(1)
        .unwrap()
        .split("</script>")
        .next()
        .unwrap();
    let v: serde_json::Value = serde_json::from_str(data).unwrap();
    assert_eq!(
        v["steps"].as_array().unwrap().len(),
        m.schedule.schedule.steps.len()
    );
    assert_eq!(v["uavs"].as_array().unwrap().len(), 4);
}

#[test]
fn names_are_escaped() {
    let text = r#"
name = "a <scene> & 'more'"
[[part]]
name = "base & <top>"
shape = { box = [0.2, 0.2, 0.1] }
position = [0.0, 0.0, 0.05]
[[part]]
name = "top \"quoted\""
shape = { cylinder = { radius = 0.05, height = 0.1 } }
position = [0.0, 0.0, 0.15]
"#;
    let scene = aerie::scene::parse(text, "escaped.toml", ".".as_ref()).unwrap();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let solids = aerie::report::Solids::of(&scene).unwrap();
    let svg = structure::svg(&scene, &solids, &plan, None, &Default::default());
    let o = outline(&svg);
    assert!(o.contains(r#"data-part="base & <top>""#), "{o}");
    assert!(o.contains(r#"data-part="top \"quoted\"""#), "{o}");
    outline(&aerie::report::site::svg(
        &scene,
        &solids,
        &Default::default(),
        &Default::default(),
    ));
    outline(&aerie::report::graph::svg(&plan));
}

#[test]
fn the_same_mission_gives_the_same_bytes() {
    let m = arcas11();
    assert_eq!(
        m.report(&ReportOptions::default()).unwrap(),
        m.report(&ReportOptions::default()).unwrap()
    );
}

/// 91 parts, 8 UAVs: every picture is drawn, well-formed, with every part and location
/// (rendered and looked at for readability; see the report's note).
#[test]
fn a_large_mission_draws_every_part_and_location() {
    let scene = aerie::scene::load_mission(
        concat!(env!("CARGO_MANIFEST_DIR"), "/problems/pyramid91/scene.toml").as_ref(),
    )
    .unwrap();
    let options = aerie::mission::MissionOptions {
        uavs: Some(8),
        ..Default::default()
    };
    let m = aerie::mission::run(&scene, &options, &mut |_| {}).unwrap();
    let [(_, site), (_, structure), (_, page)] = m.report(&uav_options()).unwrap();
    outline(&site);
    outline(&structure);
    let ids: HashSet<u32> = site
        .split(r#"class="location" data-id=""#)
        .skip(1)
        .flat_map(|rest| {
            rest.split('"')
                .next()
                .unwrap()
                .split('/')
                .map(|id| id.parse::<u32>().unwrap())
                .collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(ids.len(), m.scene.locations.len());
    assert!(
        site.contains(r#"class="inset" data-kind="assembly""#),
        "the assembly locations are numbered in an inset"
    );
    assert_eq!(count(&site, r#"class="route""#), 8);
    assert_labels_clear(&site);
    for p in &m.scene.parts {
        assert!(structure.contains(&format!(r#"data-part="{}""#, p.name)));
    }
    assert!(
        page.len() < 4_000_000,
        "the page stays small: {} bytes",
        page.len()
    );
}

/// Every kind of part geometry: a box, cylinders, a hull, a mesh decomposed into two convex
/// pieces; each drawn with its faces, named, and the strip one frame per level. Written to
/// `target/tmp/report-shapes/structure.svg` to look at.
#[test]
fn boxes_cylinders_hulls_and_meshes_are_drawn() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/scenes/shapes/scene.toml"
    );
    let scene = aerie::scene::load(path.as_ref()).unwrap();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let solids = aerie::report::Solids::of(&scene).unwrap();
    let svg = structure::svg(&scene, &solids, &plan, None, &Default::default());
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report-shapes");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("structure.svg"), &svg).unwrap();
    insta::assert_snapshot!("shapes_structure", outline(&svg));
    let view = svg.split(r#"<g class="strip">"#).next().unwrap();
    let faces = |part: &str| {
        // One group per convex piece of the part.
        let start = format!(r#"<g class="part" data-part="{part}""#);
        view.split(&start)
            .skip(1)
            .map(|g| count(g.split("</g>").next().unwrap(), "polygon"))
            .sum::<usize>()
    };
    // Seen from above at an angle: a box shows 3 faces, a cylinder its cap and about half of
    // its 32 facets, the roof (a frustum hull) its top and the 3 slanted sides that face the
    // viewer; the L (split into convex pieces as the physics splits it, which order the
    // painting) is drawn as its own mesh: the 12 of its 20 triangles that face the viewer,
    // whichever piece each falls in, and its edges as lines (not the pieces' faces, which
    // left gaps between the pieces).
    assert_eq!(faces("slab"), 3);
    for c in ["column_a", "column_b", "column_c", "column_d"] {
        assert!((15..=18).contains(&faces(c)), "{c}: {} faces", faces(c));
    }
    assert_eq!(faces("roof"), 4);
    let pieces = count(view, r#"class="part" data-part="ell""#);
    assert!(pieces >= 2, "the L: {pieces} pieces");
    assert_eq!(faces("ell"), 12);
    let ell: Vec<&str> = view
        .split(r#"<g class="part" data-part="ell""#)
        .skip(1)
        .map(|g| g.split("</g>").next().unwrap())
        .collect();
    for g in &ell {
        for p in g.split("<polygon points=\"").skip(1) {
            let corners = p.split('"').next().unwrap().split(' ').count();
            assert_eq!(corners, 3, "a triangle of the mesh: {p}");
        }
    }
    assert!(
        ell.iter().any(|g| g.contains(r#"class="edges""#)),
        "its edges are drawn"
    );
    assert_eq!(count(&svg, r#"g class="frame""#), plan.levels().len());
}

/// Splitting a mesh for the pictures obeys the scene's time limit, what is left of it after
/// the work already done on the scene: past it, a limit error naming the part.
#[test]
fn a_mesh_split_for_the_pictures_obeys_the_scenes_time_limit() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/scenes/shapes/scene.toml"
    );
    let mut scene = aerie::scene::load(path.as_ref()).unwrap();
    scene.time_spent = std::time::Duration::from_secs_f64(scene.assembly.time_limit);
    let e = aerie::report::Solids::of(&scene).unwrap_err();
    assert_eq!(
        e.to_string(),
        "time_limit = 600 s reached while splitting part `ell`'s mesh into convex pieces to draw it"
    );
    let e = aerie::Error::from(e);
    assert_eq!(e.code(), "aerie::report::time_limit");
    assert_eq!(e.kind(), aerie::ErrorKind::Limit);
}

/// Boxes (`data-box`, x0 y0 x1 y1) with what they hold.
type Boxes = Vec<(String, [f64; 4])>;

/// The boxes of the site map's labels and of its location markers, each with what it shows
/// (the label's text, `location N` for a marker).
fn label_boxes(svg: &str) -> (Boxes, Boxes) {
    let (mut labels, mut markers) = (Vec::new(), Vec::new());
    for (k, tag) in svg.split('<').enumerate() {
        let Some(b) = attr(tag, "data-box") else {
            continue;
        };
        let v: Vec<f64> = b.split(' ').map(|x| x.parse().unwrap()).collect();
        let b = [v[0], v[1], v[2], v[3]];
        assert!(b[0] < b[2] && b[1] < b[3], "an empty box: {tag}");
        if tag.starts_with(r#"g class="location""#) {
            markers.push((format!("location {}", attr(tag, "data-id").unwrap()), b));
        } else if attr(tag, "class").is_some_and(|c| c.starts_with("label")) {
            // The text: this element's, or the first text inside the group.
            let text = svg.split('<').skip(k).find_map(|t| {
                let s = t.split_once('>')?.1;
                (!s.trim().is_empty()).then(|| s.to_string())
            });
            labels.push((text.unwrap_or_default(), b));
        }
    }
    (labels, markers)
}

/// No label covers another label or a marker (the boxes the layout gave them).
fn assert_labels_clear(svg: &str) {
    let overlaps =
        |a: &[f64; 4], b: &[f64; 4]| a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
    let (labels, markers) = label_boxes(svg);
    assert!(!labels.is_empty() && !markers.is_empty());
    for (i, (a, ab)) in labels.iter().enumerate() {
        for (b, bb) in labels[i + 1..].iter().chain(&markers) {
            assert!(!overlaps(ab, bb), "label {a:?} {ab:?} covers {b:?} {bb:?}");
        }
    }
}

#[test]
fn the_site_maps_labels_cover_no_label_and_no_marker() {
    let m = arcas11();
    let svg = report_file(m, "site.svg", &ReportOptions::default());
    assert_labels_clear(&svg);
    let (labels, markers) = label_boxes(&svg);
    // Every place numbered once (on the map or in the inset), the five area names, the names
    // of the UAVs at the four homes.
    let numbers = labels
        .iter()
        .filter(|(t, _)| t.chars().next().is_some_and(|c| c.is_ascii_digit()));
    assert_eq!(numbers.count(), 26);
    assert!(labels.iter().any(|(t, _)| t == "stock area A"));
    assert_eq!(
        labels.iter().filter(|(t, _)| t.starts_with("uav")).count(),
        4
    );
    let assembly = (m.scene.locations.iter())
        .filter(|l| l.kind == aerie::scene::LocationKind::Assembly)
        .count();
    assert_eq!(
        markers.len(),
        m.scene.locations.len() + assembly,
        "every location on the map, the assembly locations again in the inset"
    );
    // The picture fits a window about as high as it is wide.
    let size = |name: &str| -> f64 {
        svg.split(&format!(r#" {name}=""#))
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!(size("height") <= aerie::report::site::HEIGHT_PER_WIDTH * size("width"));
}
