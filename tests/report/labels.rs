//! Where the site map puts its labels (every label and marker carries its box, `data-box`): a
//! lone location's number above right of its marker; in a crowd of markers each number where
//! it covers no other label and no marker, inside the map, the crowded ones moved out with a
//! leader line from the marker's centre to the label's box; a label too large for any place
//! on the map still drawn, where it covers nothing.

use crate::support::svg::{Element, elements, world};
use aerie::report::{Solids, site};
use aerie::scene;

/// Boxes `[x0, y0, x1, y1]` that share more than an edge.
fn overlap(a: &[f64], b: &[f64]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// A site of stock locations in a `cols` x `rows` grid `d` metres apart, one more alone at
/// (6, 6), a home at (6, 0) with one UAV named `uav`, and a part at (3, 6).
fn site_of(cols: usize, rows: usize, d: f64, uav: &str) -> String {
    let mut text = String::from("name = \"labels\"\n");
    let mut id = 0;
    let mut location = |kind: &str, x: f64, y: f64| {
        id += 1;
        text +=
            &format!("[[location]]\nid = {id}\nkind = \"{kind}\"\nposition = [{x}, {y}, 0.0]\n");
    };
    for k in 0..cols * rows {
        location("stock", (k % cols) as f64 * d, (k / cols) as f64 * d);
    }
    location("stock", 6.0, 6.0);
    location("home", 6.0, 0.0);
    text +=
        "[[part]]\nname = \"p\"\nshape = { box = [0.2, 0.2, 0.1] }\nposition = [3.0, 6.0, 0.05]\n";
    text += &format!(
        "[[uav]]\nname = \"{uav}\"\nhome = {id}\npayload = 1.0\nspeed = 1.0\nbattery = 600.0\n"
    );
    let scene = scene::parse(&text, "labels.toml", ".".as_ref()).unwrap();
    let solids = Solids::of(&scene).unwrap();
    site::svg(&scene, &solids, &Default::default(), &Default::default())
}

/// A location's group and what it holds: its marker's box, its number's box and text, and
/// the leader line drawn to the number (x1 y1 x2 y2), if any.
struct Numbered {
    id: String,
    marker: Vec<f64>,
    number: Vec<f64>,
    leader: Option<Vec<f64>>,
}

fn numbered(svg: &[Element]) -> Vec<Numbered> {
    let mut out: Vec<Numbered> = Vec::new();
    for e in svg {
        if e.get("class") == Some("location") {
            out.push(Numbered {
                id: e.get("data-id").unwrap().to_string(),
                marker: e.numbers("data-box"),
                number: Vec::new(),
                leader: None,
            });
        } else if e.within("location") && !e.within("uav-names") {
            let last = out.last_mut().unwrap();
            match e.get("class") {
                Some("leader") => {
                    last.leader = Some(["x1", "y1", "x2", "y2"].map(|a| e.numbers(a)[0]).into())
                }
                Some("label") => {
                    assert_eq!(e.text, last.id, "the number of location {}", last.id);
                    last.number = e.numbers("data-box");
                }
                _ => {}
            }
        }
    }
    out
}

/// Boxes (`data-box`: x0 y0 x1 y1), each with what it holds.
type Boxes = Vec<(String, Vec<f64>)>;

/// Every box of a label (`class` starting with `label`) and of a location's marker.
fn boxes(svg: &[Element]) -> (Boxes, Boxes) {
    let (mut labels, mut markers) = (Vec::new(), Vec::new());
    for e in svg.iter().filter(|e| e.get("data-box").is_some()) {
        let b = e.numbers("data-box");
        assert!(b[0] < b[2] && b[1] < b[3], "an empty box: {e:?}");
        if e.get("class") == Some("location") {
            markers.push((e.get("data-id").unwrap().to_string(), b));
        } else if e.get("class").is_some_and(|c| c.starts_with("label")) {
            labels.push((format!("{:?}", e.text), b));
        }
    }
    (labels, markers)
}

/// The box of the map (labels stay within its height and the picture's width, less a margin).
fn map(svg: &[Element]) -> [f64; 4] {
    let m = svg
        .iter()
        .find(|e| e.get("class") == Some("map-frame"))
        .unwrap();
    let [x, y, w, h] = ["x", "y", "width", "height"].map(|a| m.numbers(a)[0]);
    [x, y, x + w, y + h]
}

#[test]
fn numbers_in_a_crowd_cover_nothing_and_the_crowded_ones_move_out_with_a_leader() {
    let svg = elements(&site_of(4, 3, 0.25, "uav1"));
    let [.., s] = world(&svg);
    // The grid's markers stand 18 to 26 pixels apart: on the map (not magnified in an inset),
    // too close for each number to stand above right of its own marker.
    assert!((18.0..26.0).contains(&(0.25 * s)), "{} px apart", 0.25 * s);
    assert!(svg.iter().all(|e| !e.within("inset")));
    let width: f64 = svg[0].get("width").unwrap().parse().unwrap();
    let [_, top, _, bottom] = map(&svg);
    let (labels, markers) = boxes(&svg);
    for (i, (a, ab)) in labels.iter().enumerate() {
        for (b, bb) in &labels[i + 1..] {
            assert!(!overlap(ab, bb), "label {a} {ab:?} covers label {b} {bb:?}");
        }
        for (m, mb) in &markers {
            assert!(
                !overlap(ab, mb),
                "label {a} {ab:?} covers location {m} {mb:?}"
            );
        }
        assert!(
            ab[0] >= 0.0 && ab[2] <= width && ab[1] >= top && ab[3] <= bottom,
            "label {a} {ab:?} outside the map (y {top} to {bottom}, width {width})"
        );
    }
    let places = numbered(&svg);
    assert_eq!(places.len(), 14);
    let grid = &places[..12];
    assert!(
        grid.iter().all(|p| p.number.len() == 4),
        "every location numbered"
    );
    let led: Vec<&Numbered> = grid.iter().filter(|p| p.leader.is_some()).collect();
    assert!(!led.is_empty(), "no number of the crowd moved out");
    for p in led {
        let (m, b, l) = (&p.marker, &p.number, p.leader.as_ref().unwrap());
        // From the marker's centre to the nearest point of the label's box (each a tenth).
        let centre = [(m[0] + m[2]) / 2.0, (m[1] + m[3]) / 2.0];
        let near = |a: f64, b: f64| (a - b).abs() <= 0.1 + 1e-9;
        assert!(
            near(l[0], centre[0]) && near(l[1], centre[1]),
            "{}: {l:?}",
            p.id
        );
        let to = [centre[0].clamp(b[0], b[2]), centre[1].clamp(b[1], b[3])];
        assert!(
            near(l[2], to[0]) && near(l[3], to[1]),
            "{}: {l:?} to {b:?}",
            p.id
        );
        // Moved out: not touching its marker.
        assert!(!overlap(
            b,
            &[m[0] - 2.0, m[1] - 2.0, m[2] + 2.0, m[3] + 2.0]
        ));
    }
    // The lone location: its number above right of its marker, no leader.
    let lone = &places[12];
    assert_eq!(lone.id, "13");
    let (m, b) = (&lone.marker, &lone.number);
    assert!(lone.leader.is_none(), "{:?}", lone.leader);
    assert!(b[0] > m[2] && b[1] < m[1], "number {b:?}, marker {m:?}");
}

#[test]
fn a_label_too_wide_for_the_map_is_drawn_where_it_covers_nothing() {
    let long = "a UAV whose name is far longer than the picture is wide ".repeat(3);
    let svg = elements(&site_of(2, 2, 0.25, long.trim()));
    let width: f64 = svg[0].get("width").unwrap().parse().unwrap();
    let names = svg
        .iter()
        .find(|e| e.get("class") == Some("label uav-names"))
        .unwrap();
    let b = names.numbers("data-box");
    assert!(b[2] - b[0] > width, "{b:?} in {width} px");
    let text = svg
        .iter()
        .find(|e| e.get("class") == Some("uav-name"))
        .unwrap();
    assert_eq!(text.text, long.trim());
    // No place fits it; of the places around its home, it takes one covering nothing.
    let (labels, markers) = boxes(&svg);
    for (what, other) in labels.iter().chain(&markers) {
        if other != &b {
            assert!(!overlap(&b, other), "it covers {what} {other:?}");
        }
    }
}
