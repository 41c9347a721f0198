//! How structure.svg paints the parts (`aerie::report::structure::svg`): farther solids first,
//! so that a nearer one covers them (by a separating plane where centroid depths would order
//! them wrongly), and each part's label where the part can be seen.

use aerie::report::Solids;
use aerie::report::structure::{self, StructureOptions};
use aerie::scene;

/// structure.svg of a scene of boxes (name, size, position), seen from azimuth -60°, 30° up.
fn structure_svg(boxes: &[(&str, [f64; 3], [f64; 3])]) -> String {
    let text: String = boxes
        .iter()
        .map(|(name, [sx, sy, sz], [x, y, z])| {
            format!(
                "[[part]]\nname = \"{name}\"\nshape = {{ box = [{sx}, {sy}, {sz}] }}\nposition = [{x}, {y}, {z}]\n"
            )
        })
        .collect();
    let scene = scene::parse(&text, "s.toml", ".".as_ref()).unwrap();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let solids = Solids::of(&scene).unwrap();
    let options = StructureOptions {
        azimuth: -60.0,
        elevation: 30.0,
        strip: false,
        ..StructureOptions::default()
    };
    structure::svg(&scene, &solids, &plan, None, &options)
}

/// The value of attribute `name` in the tag starting `tag`.
fn attr<'a>(tag: &'a str, name: &str) -> &'a str {
    let at = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
    &tag[at..at + tag[at..].find('"').unwrap()]
}

/// The parts in the order they are painted.
fn painted(svg: &str) -> Vec<&str> {
    svg.split("<g class=\"part\"")
        .skip(1)
        .map(|g| attr(g, "data-part"))
        .collect()
}

/// The polygons painted for `part`, as points.
fn polygons(svg: &str, part: &str) -> Vec<Vec<[f64; 2]>> {
    svg.split("<g class=\"part\"")
        .skip(1)
        .filter(|g| attr(g, "data-part") == part)
        .flat_map(|g| {
            let g = &g[..g.find("</g>").unwrap()];
            g.split("<polygon").skip(1).map(|p| {
                attr(p, "points")
                    .split(' ')
                    .map(|xy| {
                        let (x, y) = xy.split_once(',').unwrap();
                        [x.parse().unwrap(), y.parse().unwrap()]
                    })
                    .collect()
            })
        })
        .collect()
}

/// Where `part`'s label is.
fn label(svg: &str, part: &str) -> [f64; 2] {
    let tag = svg
        .split("<text class=\"label\"")
        .skip(1)
        .find(|t| attr(t, "data-part") == part)
        .unwrap_or_else(|| panic!("no label of {part}"));
    [
        attr(tag, "x").parse().unwrap(),
        attr(tag, "y").parse().unwrap(),
    ]
}

/// Whether `p` is inside the convex polygon `poly` (either winding), off its edges.
fn inside(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let sides: Vec<f64> = (0..poly.len())
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        })
        .collect();
    sides.iter().all(|s| *s > 0.0) || sides.iter().all(|s| *s < 0.0)
}

#[test]
fn the_nearer_solid_is_painted_last() {
    // A cube on a cube (the upper one given first): the upper one is nearer where they
    // overlap (seen from above).
    let svg = structure_svg(&[
        ("high", [1.0; 3], [0.0, 0.0, 1.5]),
        ("low", [1.0; 3], [0.0, 0.0, 0.5]),
    ]);
    assert_eq!(painted(&svg), ["low", "high"]);
    // The lower cube's top is hidden: its label is on a side it shows, not under the upper
    // cube.
    let at = label(&svg, "low");
    assert!(
        polygons(&svg, "high").iter().all(|p| !inside(p, at)),
        "the label of `low` at {at:?} is under `high`"
    );
    label(&svg, "high");

    // A long bar behind a small cube in front of its left end: by centroid depths the bar is
    // nearer (the viewer looks from +x) and would be painted over the cube; the separating
    // plane (y) puts the bar first.
    let (bar, front) = ([0.0, 1.0, 0.5], [-3.5, -0.5, 0.5]);
    let (az, el) = ((-60f64).to_radians(), 30f64.to_radians());
    let towards_viewer = [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()];
    let nearness = |p: [f64; 3]| (0..3).map(|i| p[i] * towards_viewer[i]).sum::<f64>();
    assert!(nearness(front) < nearness(bar));
    let svg = structure_svg(&[("front", [1.0; 3], front), ("bar", [8.0, 1.0, 1.0], bar)]);
    assert_eq!(painted(&svg), ["bar", "front"]);
    // Their pictures overlap (a corner of one inside the other): the order matters.
    let (bar, front) = (polygons(&svg, "bar"), polygons(&svg, "front"));
    let corner_in = |a: &[Vec<[f64; 2]>], b: &[Vec<[f64; 2]>]| {
        a.iter().flatten().any(|&q| b.iter().any(|p| inside(p, q)))
    };
    assert!(corner_in(&front, &bar) || corner_in(&bar, &front));
}
