//! The site map of a large generated mission stays readable: no label covers another label or
//! a marker however crowded the site (a label with no free place is left out, and the map or
//! the inset says how many were), the structure's footprint is drawn in the assembly area's
//! inset only, the routes of a large fleet stay by their legs and its key lists the first UAVs
//! and how many more there are; the structure of hundreds of parts names a part only where its
//! name covers no other name, and says how many names it left out.

use crate::support::svg::{Element, elements, world};
use aerie::report::{Solids, site};
use aerie::scene::{self, Scene};
use aerie::temporal::{Schedule, TimedStep};

/// A generated stack of `parts` boxes on the generated site (a stock and an assembly location
/// per part), with a fleet of `uavs`, each at a home of its own.
fn generated(parts: usize, uavs: usize) -> Scene {
    let mut text = aerie::assembly::generate::random_stack(1, parts);
    text.push_str(&format!(
        "\n[site]\n\n[fleet]\ncount = {uavs}\npayload = 4.0\nspeed = 1.0\nbattery = 1e6\n"
    ));
    scene::parse(&text, "crowded.toml", ".".as_ref()).unwrap()
}

fn overlap(a: &[f64], b: &[f64]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// The number of labels the notes `N label(s) left out` say were left out.
fn left_out(svg: &[Element]) -> usize {
    (svg.iter())
        .filter(|e| e.get("class") == Some("left-out"))
        .map(|e| {
            let n = e.text.trim_start_matches(": ").split(' ').next().unwrap();
            n.parse::<usize>()
                .unwrap_or_else(|_| panic!("{:?}", e.text))
        })
        .sum()
}

#[test]
fn a_site_of_2000_locations_draws_no_label_over_another_and_counts_those_left_out() {
    let scene = generated(1000, 20);
    assert!(scene.locations.len() >= 2000, "{}", scene.locations.len());
    let solids = Solids::of(&scene).unwrap();
    let svg = elements(&site::svg(
        &scene,
        &solids,
        &Schedule::default(),
        &Default::default(),
    ));
    let (mut labels, mut markers) = (Vec::new(), Vec::new());
    for e in svg.iter().filter(|e| e.get("data-box").is_some()) {
        let b = e.numbers("data-box");
        match e.get("class") {
            Some("location") => markers.push(b),
            Some(c) if c.starts_with("label") => labels.push((e.text.clone(), b)),
            _ => {}
        }
    }
    // Before, a label with no free place went where it covered least: thousands of numbers
    // piled over each other in the stock area's inset.
    for (i, (a, ab)) in labels.iter().enumerate() {
        for (b, bb) in &labels[i + 1..] {
            assert!(
                !overlap(ab, bb),
                "label {a:?} {ab:?} covers label {b:?} {bb:?}"
            );
        }
        for m in &markers {
            assert!(!overlap(ab, m), "label {a:?} {ab:?} covers a marker {m:?}");
        }
    }
    // What each place wants: a number (every place of an inset, and on the map those of the
    // areas without one), and its UAVs' names at a home; what it got, or was left out.
    let insets: Vec<&str> = (svg.iter())
        .filter(|e| e.get("class") == Some("inset"))
        .map(|e| e.get("data-kind").unwrap())
        .collect();
    assert!(insets.contains(&"stock"), "{insets:?}");
    let places: Vec<&Element> = (svg.iter())
        .filter(|e| e.get("class") == Some("location"))
        .collect();
    let numbers = (places.iter())
        .filter(|p| p.within("inset") || !insets.contains(&p.get("data-kind").unwrap()))
        .count();
    let homes = (places.iter())
        .filter(|p| p.get("data-kind") == Some("home"))
        .count();
    let drawn = (svg.iter())
        .filter(|e| {
            e.within("location")
                && matches!(e.get("class"), Some("label" | "label uav-names"))
                && e.get("data-box").is_some()
        })
        .count();
    let out = left_out(&svg);
    assert!(out > 0 && drawn > 0, "{drawn} drawn, {out} left out");
    assert_eq!(
        drawn + out,
        numbers + homes,
        "{drawn} drawn, {out} left out"
    );
    // The structure's footprint: on the map and in the assembly area's inset, not in the stock
    // area's (where it stood outside the frame).
    let footprints = (svg.iter())
        .filter(|e| e.get("class") == Some("footprint"))
        .count();
    let assembly = insets.iter().filter(|k| **k == "assembly").count();
    assert_eq!(footprints, 1 + assembly, "{insets:?}");
}

#[test]
fn a_fleet_of_a_hundred_flies_by_its_legs_and_its_key_lists_the_first_and_how_many_more() {
    let scene = generated(40, 100);
    let stock = (scene.locations.iter())
        .find(|l| l.kind == scene::LocationKind::Stock)
        .unwrap()
        .id;
    // Every UAV flies from its home to one stock location.
    let steps: Vec<TimedStep> = (scene.uavs.iter().enumerate())
        .map(|(i, u)| TimedStep {
            index: i,
            operator: "!move".into(),
            args: vec![u.name.clone(), u.home.to_string(), stock.to_string()],
            start: 0.0,
            duration: 10.0,
            end: 10.0,
            rows: vec![u.name.clone()],
            label: None,
            group: None,
        })
        .collect();
    let rows = scene.uavs.iter().map(|u| u.name.clone()).collect();
    let schedule = Schedule::new(rows, steps);
    let solids = Solids::of(&scene).unwrap();
    let svg = elements(&site::svg(&scene, &solids, &schedule, &Default::default()));
    let [a, b, s] = world(&svg);
    let legs: Vec<&Element> = (svg.iter())
        .filter(|e| e.get("class") == Some("leg"))
        .collect();
    assert_eq!(legs.len(), 100);
    // Each leg starts beside its UAV's home: offset sideways (so that shared legs stay apart)
    // by 8 pixels at most. Before, 2.2 pixels per UAV: the hundredth flew 109 pixels away.
    for leg in legs {
        let k: usize = leg.get("data-step").unwrap().parse().unwrap();
        let home = scene.location(scene.uavs[k].home).unwrap().position;
        let d = leg.numbers("d");
        let (x, y) = (a + s * home.x, b - s * home.y);
        let off = ((d[0] - x).powi(2) + (d[1] - y).powi(2)).sqrt();
        assert!(
            off <= 8.0 + 0.1,
            "{}: {off} px from home",
            scene.uavs[k].name
        );
    }
    let key: Vec<&str> = (svg.iter())
        .filter(|e| e.within("legend") && e.name == "text")
        .map(|e| e.text.as_str())
        .collect();
    let uavs = key.iter().filter(|t| t.starts_with("uav")).count();
    assert_eq!(uavs, 47, "{key:#?}");
    assert!(key.contains(&"and 53 more UAVs, each in a colour of its own"));
}

#[test]
fn a_structure_of_600_parts_names_them_without_one_name_over_another() {
    let scene = generated(600, 4);
    let svg = super::structure_from(&scene, -58.0, 28.0);
    // Each name drawn, in a box smaller than any font draws it (0.55 em a character, 8 px
    // high, around the text's middle and baseline): before, every visible part was named, and
    // hundreds of names covered each other.
    let names: Vec<(&str, [f64; 4])> = (svg.iter())
        .filter(|e| e.name == "text" && e.get("class") == Some("label"))
        .map(|e| {
            let [x, y] = ["x", "y"].map(|a| e.numbers(a)[0]);
            let half = 0.55 * 11.0 * e.text.chars().count() as f64 / 2.0;
            (e.text.as_str(), [x - half, y - 8.0, x + half, y])
        })
        .collect();
    for (i, (a, ab)) in names.iter().enumerate() {
        for (b, bb) in &names[i + 1..] {
            assert!(!overlap(ab, bb), "{a} {ab:?} covers {b} {bb:?}");
        }
    }
    // The parts named, left out (said under the view) and hidden from this angle (listed)
    // are all the parts.
    let hidden: usize = (svg.iter())
        .filter(|e| e.get("class") == Some("hidden-parts") || e.within("hidden-parts"))
        .map(|e| e.text.matches('P').count())
        .sum();
    let out = left_out(&svg);
    assert!(out > 0, "no name left out of {}", names.len());
    assert_eq!(names.len() + out + hidden, 600, "{hidden} hidden");
}
