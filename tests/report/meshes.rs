//! A mesh split into convex pieces, as structure.svg draws it (`decompose = true`): its own
//! surface, not its pieces' faces: each triangle once whichever piece it falls in (seen from
//! two opposite directions, every triangle is drawn exactly once), turned outward and wound
//! counter-clockwise as the viewer sees it however the file winds it, its silhouette the
//! mesh's, the edges between coplanar triangles not drawn. A large mesh is drawn from a
//! simplified one: at most 4,096 triangles and at least an eighth of that, every corner one of
//! the mesh's own vertices (all on the ring: none fills its hole); a smaller one as it is.

use super::structure_from;
use crate::support::ring_obj;
use crate::support::svg::{Element, part_polygons, signed_area};
use aerie::scene::{self, Scene};
use std::path::Path;

/// The scene in `dir` with the mesh file `mesh` as part `mesh` (split into convex pieces) at
/// the origin, standing on the ground, and a 0.1 m cube `cube` at (`cube_x`, 0).
fn scene(dir: &Path, mesh: &str, z: f64, cube_x: f64) -> Scene {
    let text = format!(
        "[[part]]\nname = \"mesh\"\nshape = {{ mesh = {{ file = \"{mesh}\", decompose = true }} }}\n\
         position = [0.0, 0.0, {z}]\nmass = 1.0\n\
         [[part]]\nname = \"cube\"\nshape = {{ box = [0.1, 0.1, 0.1] }}\nposition = [{cube_x}, 0.0, 0.05]\n"
    );
    scene::parse(&text, "meshes.toml", dir).unwrap()
}

/// The triangles drawn of the mesh from two opposite directions, generic ones (no triangle
/// edge-on), each checked to be a triangle wound counter-clockwise as the viewer sees it.
fn triangles_both_ways(scene: &Scene) -> usize {
    [(-58.3, 27.1), (121.7, -27.1)]
        .iter()
        .map(|&(az, el)| {
            let t = part_polygons(&structure_from(scene, az, el), "mesh");
            for p in &t {
                assert_eq!(p.len(), 3, "a triangle of the mesh: {p:?}");
                // Unless it is so nearly edge-on that rounding its corners to a tenth of a
                // pixel could turn it.
                let perimeter: f64 = (0..3)
                    .map(|i| (p[i][0] - p[(i + 1) % 3][0]).hypot(p[i][1] - p[(i + 1) % 3][1]))
                    .sum();
                assert!(
                    signed_area(p) < 0.0 || signed_area(p).abs() <= 0.1 * perimeter,
                    "turned away from the viewer: {p:?}"
                );
            }
            t.len()
        })
        .sum()
}

/// The number of convex pieces drawn of the mesh (one group each).
fn pieces(svg: &[Element]) -> usize {
    (svg.iter())
        .filter(|e| e.within("view") && e.get("class") == Some("part"))
        .filter(|e| e.get("data-part") == Some("mesh"))
        .count()
}

#[test]
fn a_split_mesh_is_drawn_as_its_own_surface_turned_outward() {
    // The L of the shapes scene (0.3 x 0.1 x 0.1 with a 0.1 x 0.1 x 0.2 leg, 20 triangles),
    // every third triangle wound the wrong way in the file.
    let ell = include_str!("../fixtures/scenes/shapes/ell.obj");
    let mut k = 0;
    let flipped: String = ell
        .lines()
        .map(|line| match line.strip_prefix("f ") {
            Some(f) => {
                k += 1;
                let v: Vec<&str> = f.split(' ').collect();
                if k % 3 == 1 {
                    format!("f {} {} {}\n", v[0], v[2], v[1])
                } else {
                    format!("{line}\n")
                }
            }
            None => format!("{line}\n"),
        })
        .collect();
    assert_eq!(k, 20);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("ell.obj"), flipped).unwrap();
    let scene = scene(dir.path(), "ell.obj", 0.0, 0.5);
    assert_eq!(triangles_both_ways(&scene), 20);
    // From the front (-y), level: the front of the L (4 triangles) and of the cube, nothing
    // else. The L's drawn area is five times the cube's face (0.05 and 0.01 m²); its edges
    // drawn are the six sides of the L, not those between its coplanar triangles.
    let front = structure_from(&scene, -90.0, 0.0);
    assert!(
        pieces(&front) >= 2,
        "the L split: {} pieces",
        pieces(&front)
    );
    let ell = part_polygons(&front, "mesh");
    let cube = part_polygons(&front, "cube");
    assert_eq!((ell.len(), cube.len()), (4, 1));
    let area = |p: &[Vec<[f64; 2]>]| p.iter().map(|p| signed_area(p).abs() / 2.0).sum::<f64>();
    let ratio = area(&ell) / area(&cube);
    assert!(
        (ratio - 5.0).abs() < 0.02,
        "the L's front is {ratio} times the cube's"
    );
    let sides: usize = (front.iter())
        .filter(|e| e.get("class") == Some("edges"))
        .map(|e| e.get("d").unwrap().matches('M').count())
        .sum();
    assert_eq!(sides, 6, "the six sides of the L");
}

#[test]
fn a_large_mesh_is_drawn_from_a_simplified_one_of_its_own_vertices() {
    let dir = tempfile::tempdir().unwrap();
    // A ring (torus, radii 0.3 and 0.1 m) lying flat: 1,600 triangles are drawn as they are,
    // 160,000 from at most 4,096 (and no fewer than 512) of them.
    std::fs::write(dir.path().join("small.obj"), ring_obj(40)).unwrap();
    std::fs::write(dir.path().join("large.obj"), ring_obj(400)).unwrap();
    let small = scene(dir.path(), "small.obj", 0.1, 1.0);
    assert_eq!(triangles_both_ways(&small), 1600);
    let large = scene(dir.path(), "large.obj", 0.1, 1.0);
    let drawn_triangles = triangles_both_ways(&large);
    assert!(
        (512..=4096).contains(&drawn_triangles),
        "{drawn_triangles} triangles drawn"
    );
    // From above: the cube's top (0.1 m wide) gives the scale, the ring's centre is 1 m left
    // of the cube's. Every corner drawn is a vertex of the ring, 0.2 to 0.4 m from its axis,
    // and no triangle covers the hole.
    let svg = structure_from(&large, -90.0, 89.0);
    assert!(pieces(&svg) >= 4, "the ring split: {} pieces", pieces(&svg));
    let cube = part_polygons(&svg, "cube");
    let top = cube
        .iter()
        .max_by(|a, b| signed_area(a).abs().total_cmp(&signed_area(b).abs()))
        .unwrap();
    let xs = top.iter().map(|p| p[0]);
    let (lo, hi) = (
        xs.clone().fold(f64::MAX, f64::min),
        xs.fold(f64::MIN, f64::max),
    );
    let scale = (hi - lo) / 0.1;
    let cy = top.iter().map(|p| p[1]).sum::<f64>() / top.len() as f64;
    let centre = [(lo + hi) / 2.0 - scale, cy];
    let ring = part_polygons(&svg, "mesh");
    assert!(!ring.is_empty());
    for t in &ring {
        for p in t {
            let r = (p[0] - centre[0]).hypot(p[1] - centre[1]) / scale;
            assert!((0.196..=0.404).contains(&r), "a corner {r} m from the axis");
        }
        let side = |a: [f64; 2], b: [f64; 2]| {
            (b[0] - a[0]) * (centre[1] - a[1]) - (b[1] - a[1]) * (centre[0] - a[0])
        };
        let s = [side(t[0], t[1]), side(t[1], t[2]), side(t[2], t[0])];
        assert!(
            !(s.iter().all(|v| *v > 0.0) || s.iter().all(|v| *v < 0.0)),
            "{t:?} covers the hole"
        );
    }
}
