//! Parts' outlines as the pictures draw them: the site map's footprints (each part's convex
//! outline seen from above: its extreme points only, a point inside dropped), and parts that
//! touch drawn touching, never overlapping, while a part standing on two others is drawn over
//! both. Overlap is judged here on the drawn polygons, by a separating axis written in the
//! test (`support::svg::convex_overlap`).

use super::structure_from;
use crate::support::svg::{Element, convex_overlap, elements, part_polygons, signed_area, world};
use aerie::report::{Solids, site};
use aerie::scene;

/// Two 0.4 m cubes side by side (`left`, `right`: their faces meet at x = 0.2), a third on top
/// of both (`upper`), and a square pyramid (`pyramid`: its apex above the middle of its base).
const SCENE: &str = r#"
[[part]]
name = "left"
shape = { box = [0.4, 0.4, 0.4] }
position = [0.0, 0.0, 0.2]
[[part]]
name = "right"
shape = { box = [0.4, 0.4, 0.4] }
position = [0.4, 0.0, 0.2]
[[part]]
name = "upper"
shape = { box = [0.4, 0.4, 0.4] }
position = [0.2, 0.0, 0.6]
[[part]]
name = "pyramid"
shape = { hull = [[-0.2, -0.2, 0.0], [0.2, -0.2, 0.0], [0.2, 0.2, 0.0], [-0.2, 0.2, 0.0], [0.0, 0.0, 0.3]] }
position = [2.0, 1.0, 0.0]
"#;

fn scene() -> scene::Scene {
    scene::parse(SCENE, "outlines.toml", ".".as_ref()).unwrap()
}

/// Each part's footprint on the site map, in world coordinates (read back through the map's
/// frame, `data-world`).
fn footprints(svg: &[Element]) -> Vec<(String, Vec<[f64; 2]>)> {
    let [a, b, s] = world(svg);
    svg.iter()
        .filter(|e| e.within("footprint") && e.name == "polygon")
        .map(|e| {
            let world = e
                .corners()
                .iter()
                .map(|p| [(p[0] - a) / s, (b - p[1]) / s])
                .collect();
            (e.get("data-part").unwrap().to_string(), world)
        })
        .collect()
}

#[test]
fn a_footprint_is_the_convex_outline_of_the_part_from_above() {
    let scene = scene();
    let solids = Solids::of(&scene).unwrap();
    let svg = elements(&site::svg(
        &scene,
        &solids,
        &Default::default(),
        &Default::default(),
    ));
    let [.., s] = world(&svg);
    // Drawn to a tenth of a pixel.
    let tol = 0.05 / s + 1e-9;
    let feet = footprints(&svg);
    let foot = |name: &str| &feet.iter().find(|(n, _)| n == name).unwrap().1;
    let expect = |name: &str, centre: [f64; 2]| {
        let drawn = foot(name);
        // Its four corners, in turn (either way round), the apex inside dropped.
        assert_eq!(drawn.len(), 4, "{name}: {drawn:?}");
        for (dx, dy) in [(-0.2, -0.2), (0.2, -0.2), (0.2, 0.2), (-0.2, 0.2)] {
            let c = [centre[0] + dx, centre[1] + dy];
            assert!(
                drawn
                    .iter()
                    .any(|p| (p[0] - c[0]).abs() <= tol && (p[1] - c[1]).abs() <= tol),
                "{name}: no corner at {c:?} in {drawn:?}"
            );
        }
        assert!(
            (signed_area(drawn).abs() - 2.0 * 0.16).abs() < 8.0 * tol,
            "{name}: corners not in turn: {drawn:?}"
        );
    };
    expect("pyramid", [2.0, 1.0]);
    expect("left", [0.0, 0.0]);
    expect("right", [0.4, 0.0]);
    expect("upper", [0.2, 0.0]);
    // The cubes side by side share an edge and do not overlap; the one on top covers half of
    // each.
    let (left, right, upper) = (foot("left"), foot("right"), foot("upper"));
    let shared = left.iter().filter(|p| right.contains(p)).count();
    assert_eq!(shared, 2, "{left:?} {right:?}");
    assert!(!convex_overlap(left, right, 0.0));
    assert!(convex_overlap(left, upper, 0.1) && convex_overlap(right, upper, 0.1));
}

#[test]
fn parts_that_touch_are_drawn_touching_and_one_on_top_covers_them() {
    // From the front (-y), 20° up: the cubes' front and top faces, their sides edge-on.
    let svg = structure_from(&scene(), -90.0, 20.0);
    let [left, right, upper] = ["left", "right", "upper"].map(|p| part_polygons(&svg, p));
    assert_eq!((left.len(), right.len(), upper.len()), (2, 2, 2));
    for a in &left {
        for b in &right {
            assert!(!convex_overlap(a, b, 0.1), "{a:?} overlaps {b:?}");
        }
    }
    // Each face of one meets a face of the other along the plane x = 0.2: two corners shared.
    let near =
        |p: &[f64; 2], q: &[f64; 2]| (p[0] - q[0]).abs() <= 0.1 && (p[1] - q[1]).abs() <= 0.1;
    for a in &left {
        let touching = right
            .iter()
            .any(|b| a.iter().filter(|p| b.iter().any(|q| near(p, q))).count() == 2);
        assert!(touching, "{a:?} touches no face of the right cube");
    }
    // The top cube's front face hides the back half of both top faces.
    let overlaps = |below: &[Vec<[f64; 2]>]| {
        below
            .iter()
            .any(|a| upper.iter().any(|b| convex_overlap(a, b, 1.0)))
    };
    assert!(overlaps(&left) && overlaps(&right));
}
