//! The faces structure.svg draws of boxes, cylinders and hulls: each face once from one side
//! or the other (seen from two opposite directions, a solid shows every face exactly once: 6
//! for a box and for a hull of a cube's corners, whose coplanar triangles are merged into
//! squares; a cylinder its two caps and as many sides as a cap has corners), each planar (a
//! box's face drawn as a parallelogram), turned outward (seen from the front and above, a
//! flat box shows its top, not its bottom) and with its corners counter-clockwise as the
//! viewer sees them; a part's pose turns its faces.

use super::structure_from;
use crate::support::svg::{part_polygons, signed_area};
use aerie::scene;

/// A flat box, a beam turned 90° about z (its 0.4 m side along y), a cylinder and a hull of a
/// cube's eight corners.
const SCENE: &str = r#"
[[part]]
name = "slab"
shape = { box = [0.4, 0.4, 0.1] }
position = [0.0, 0.0, 0.05]
[[part]]
name = "beam"
shape = { box = [0.4, 0.2, 0.1] }
position = [1.0, 0.0, 0.05]
rotation = [0.0, 0.0, 90.0]
[[part]]
name = "post"
shape = { cylinder = { radius = 0.1, height = 0.3 } }
position = [2.0, 0.0, 0.15]
[[part]]
name = "cube"
shape = { hull = [[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [0.0, 0.2, 0.0], [0.2, 0.2, 0.0], [0.0, 0.0, 0.2], [0.2, 0.0, 0.2], [0.0, 0.2, 0.2], [0.2, 0.2, 0.2]] }
position = [3.0, 0.0, 0.0]
"#;

const PARTS: [&str; 4] = ["slab", "beam", "post", "cube"];

/// The polygons of each part (in `PARTS`' order) seen from `azimuth`, `elevation`.
fn drawn(azimuth: f64, elevation: f64) -> Vec<Vec<Vec<[f64; 2]>>> {
    let scene = scene::parse(SCENE, "faces.toml", ".".as_ref()).unwrap();
    let svg = structure_from(&scene, azimuth, elevation);
    PARTS.iter().map(|p| part_polygons(&svg, p)).collect()
}

/// Every polygon turns counter-clockwise as the viewer sees it: clockwise in SVG's y-down
/// coordinates, a negative shoelace area.
#[track_caller]
fn assert_seen_counter_clockwise(parts: &[Vec<Vec<[f64; 2]>>]) {
    for (name, polygons) in PARTS.iter().zip(parts) {
        for p in polygons {
            assert!(signed_area(p) < 0.0, "{name}: {p:?} turns the wrong way");
        }
    }
}

#[test]
fn every_face_is_drawn_once_from_one_side_or_the_other() {
    let (front, back) = (drawn(-58.0, 28.0), drawn(122.0, -28.0));
    assert_seen_counter_clockwise(&front);
    assert_seen_counter_clockwise(&back);
    let faces = |k: usize| front[k].len() + back[k].len();
    assert_eq!((front[0].len(), back[0].len()), (3, 3), "the slab");
    assert_eq!(faces(1), 6, "the beam");
    assert_eq!(faces(3), 6, "the cube's hull");
    assert!(
        front[3].iter().chain(&back[3]).all(|p| p.len() == 4),
        "the hull's coplanar triangles merged into squares"
    );
    // The cylinder: one cap from each side, and each side facet once.
    let caps: Vec<usize> = (front[2].iter().chain(&back[2]))
        .map(Vec::len)
        .filter(|&n| n > 4)
        .collect();
    assert_eq!(caps.len(), 2, "{caps:?}");
    assert!(caps[0] == caps[1] && caps[0] >= 16, "{caps:?}");
    assert_eq!(faces(2), caps[0] + 2);
    // A box's faces are planar: drawn as parallelograms (each corner to a tenth of a pixel).
    for (name, polygons) in PARTS.iter().zip(front.iter().chain(&back)) {
        if *name == "post" {
            continue;
        }
        for p in polygons {
            let side = |i: usize| {
                let (a, b) = (p[i], p[(i + 1) % 4]);
                [b[0] - a[0], b[1] - a[1]]
            };
            let (a, c) = (side(0), side(2));
            assert!(
                (a[0] + c[0]).abs() <= 0.2 && (a[1] + c[1]).abs() <= 0.2,
                "{name}: {p:?} is no parallelogram"
            );
        }
    }
}

fn height(p: &[[f64; 2]]) -> f64 {
    let ys = p.iter().map(|q| q[1]);
    ys.clone().fold(f64::MIN, f64::max) - ys.fold(f64::MAX, f64::min)
}

fn width(p: &[[f64; 2]]) -> f64 {
    let xs = p.iter().map(|q| q[0]);
    xs.clone().fold(f64::MIN, f64::max) - xs.fold(f64::MAX, f64::min)
}

fn mean_y(p: &[[f64; 2]]) -> f64 {
    p.iter().map(|q| q[1]).sum::<f64>() / p.len() as f64
}

#[test]
fn faces_turn_outward_and_a_pose_turns_them() {
    // From the front (-y), 30° up: a box shows its top (depth times sin 30°, over its front)
    // and its front (height times cos 30°). Turned inside out it would show its bottom and
    // back instead: the lower face the deep one.
    let parts = drawn(-90.0, 30.0);
    assert_seen_counter_clockwise(&parts);
    let (sin, cos) = (0.5, 3f64.sqrt() / 2.0);
    for (k, name, [w, depth, h]) in [(0, "slab", [0.4, 0.4, 0.1]), (1, "beam", [0.2, 0.4, 0.1])] {
        let mut faces = parts[k].clone();
        assert_eq!(faces.len(), 2, "{name}: {faces:?}");
        faces.sort_by(|a, b| mean_y(a).total_cmp(&mean_y(b)));
        let (top, front) = (&faces[0], &faces[1]);
        let ratio = height(top) / height(front);
        let expected = depth * sin / (h * cos);
        assert!(
            (ratio - expected).abs() < 0.02 * expected,
            "{name}: the upper face {ratio} times as high as the lower, not {expected}"
        );
        // Seen from the front the beam, turned, is 0.2 m wide and 0.4 m deep.
        let ratio = width(top) / height(top);
        let expected = w / (depth * sin);
        assert!(
            (ratio - expected).abs() < 0.02 * expected,
            "{name}: its top {ratio} times as wide as high, not {expected}"
        );
    }
}
