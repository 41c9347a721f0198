//! Simple shapes that must stand and must fall, each verdict worked out by hand from statics
//! (where the centre of mass lies over the support, friction against the slope), not taken
//! from the planner. The planner judges a complete structure by simulation: `plan` fails with
//! `Unstable` when it falls.

use aerie::assembly::{self, AssemblyError};
use aerie::scene;
use std::f64::consts::TAU;

fn verdict(text: &str) -> Result<(), Vec<String>> {
    let s = scene::parse(text, "statics.toml", ".".as_ref())
        .unwrap_or_else(|e| panic!("test scene does not read: {e}"));
    match assembly::plan(&s) {
        Ok(_) => Ok(()),
        Err(AssemblyError::Unstable { moved, .. }) => Err(moved),
        // An arch (or anything only complete stands) has no sequence but stands complete.
        Err(AssemblyError::NoSequence { .. }) => Ok(()),
        Err(e) => panic!("neither a plan nor an instability: {e}"),
    }
}

#[track_caller]
fn stands(what: &str, text: &str) {
    if let Err(moved) = verdict(text) {
        panic!("{what} should stand, but {moved:?} moved");
    }
}

#[track_caller]
fn falls(what: &str, text: &str, mover: &str) {
    match verdict(text) {
        Ok(()) => panic!("{what} should fall"),
        Err(moved) => assert!(moved.iter().any(|m| m == mover), "{what}: {moved:?} moved"),
    }
}

fn part(name: &str, shape: &str, position: [f64; 3], extra: &str) -> String {
    let [x, y, z] = position;
    format!("[[part]]\nname = \"{name}\"\nshape = {shape}\nposition = [{x}, {y}, {z}]\n{extra}\n")
}

fn cube(name: &str, side: f64, position: [f64; 3], mass: f64) -> String {
    part(
        name,
        &format!("{{ box = [{side}, {side}, {side}] }}"),
        position,
        &format!("mass = {mass}"),
    )
}

/// A regular prism standing on one of its `sides`-gons: radius `r`, height `h`, base at z = 0.
fn prism(sides: usize, r: f64, h: f64) -> String {
    let points: Vec<String> = (0..sides)
        .flat_map(|k| {
            let a = TAU * k as f64 / sides as f64;
            [0.0, h].map(|z| format!("[{:.6}, {:.6}, {z}]", r * a.cos(), r * a.sin()))
        })
        .collect();
    part(
        "prism",
        &format!("{{ hull = [{}] }}", points.join(", ")),
        [0.0, 0.0, 0.0],
        "mass = 1.0",
    )
}

fn column(cubes: usize) -> String {
    (0..cubes)
        .map(|k| {
            cube(
                &format!("c{k}"),
                0.1,
                [0.0, 0.0, 0.05 + 0.1 * k as f64],
                0.5,
            )
        })
        .collect()
}

#[test]
fn a_box_and_an_upright_cylinder_stand() {
    stands(
        "a box on the ground",
        &cube("box", 0.2, [0.0, 0.0, 0.1], 1.0),
    );
    stands(
        "a cylinder on its end",
        &part(
            "post",
            "{ cylinder = { radius = 0.05, height = 0.3 } }",
            [0.0, 0.0, 0.15],
            "mass = 0.5",
        ),
    );
}

#[test]
fn prisms_stand_on_their_base_whatever_the_number_of_sides() {
    // The centre of mass is over the middle of the base polygon: every prism stands, short or
    // slender (height 5 times the diameter still has its centre well inside the base).
    for sides in [3, 5, 8, 32, 100, 200] {
        for (r, h) in [(0.1, 0.2), (0.05, 0.5), (0.5, 0.1)] {
            stands(
                &format!("a {sides}-sided prism r = {r} h = {h}"),
                &prism(sides, r, h),
            );
        }
    }
}

#[test]
fn aligned_columns_of_cubes_stand() {
    // Each cube's centre is exactly over the one below: the column stands at any height.
    for cubes in [2, 8, 16, 32] {
        stands(&format!("a column of {cubes} cubes"), &column(cubes));
    }
}

#[test]
fn a_part_standing_over_its_support_stands_and_one_past_the_edge_falls() {
    // A 0.1 m cube on a 0.1 m cube: its centre 4 cm off the axis is 1 cm inside the edge;
    // 7 cm off is 2 cm outside it.
    let base = cube("base", 0.1, [0.0, 0.0, 0.05], 1.0);
    stands(
        "a cube shifted 4 cm",
        &(base.clone() + &cube("top", 0.1, [0.04, 0.0, 0.15], 0.5)),
    );
    falls(
        "a cube shifted 7 cm",
        &(base + &cube("top", 0.1, [0.07, 0.0, 0.15], 0.5)),
        "top",
    );
}

#[test]
fn a_floating_part_falls() {
    falls(
        "a cube 5 cm above the ground",
        &cube("cube", 0.1, [0.0, 0.0, 0.1], 0.5),
        "cube",
    );
}

/// A 0.6 m plank (0.2 kg) across a 0.2 m wide block, a 0.5 kg load at its right end; the
/// block's right edge is at x = 0.1.
fn cantilever(counterweight: Option<(f64, f64)>) -> String {
    let mut text = part(
        "block",
        "{ box = [0.2, 0.2, 0.1] }",
        [0.0, 0.0, 0.05],
        "mass = 2.0",
    );
    text += &part(
        "plank",
        "{ box = [0.6, 0.1, 0.04] }",
        [0.0, 0.0, 0.12],
        "mass = 0.2",
    );
    text += &cube("load", 0.1, [0.25, 0.0, 0.19], 0.5);
    if let Some((x, mass)) = counterweight {
        text += &cube("counterweight", 0.1, [x, 0.0, 0.19], mass);
    }
    text
}

#[test]
fn a_cantilever_stands_with_its_counterweight_and_falls_without() {
    // Moments about the block's right edge (x = 0.1): the load tips it with
    // 0.5 kg × 0.15 m = 0.075 kg m against the plank's 0.2 kg × 0.1 m = 0.02 kg m.
    falls(
        "the cantilever without counterweight",
        &cantilever(None),
        "plank",
    );
    // With 1 kg at x = -0.2: 1.0 × 0.3 = 0.3 kg m more on the block's side: it stands.
    stands(
        "the cantilever with a counterweight",
        &cantilever(Some((-0.2, 1.0))),
    );
    // A 0.1 kg counterweight at x = -0.05: 0.1 × 0.15 = 0.015, 0.035 in all < 0.075: it falls.
    falls(
        "the cantilever with too light a counterweight",
        &cantilever(Some((-0.05, 0.1))),
        "plank",
    );
}

#[test]
fn a_leaning_box_on_its_edge_falls() {
    // A 0.1 × 0.1 × 0.3 box turned 30° about y rests on one bottom edge; its centre is
    // 0.15 sin 30° - 0.05 cos 30° = 3.2 cm beside that edge: it falls.
    let (a, hx, hz) = (30f64.to_radians(), 0.05, 0.15);
    let z = hz * a.cos() + hx * a.sin();
    falls(
        "a box leaning on its edge",
        &part(
            "leaner",
            "{ box = [0.1, 0.1, 0.3] }",
            [0.0, 0.0, z],
            "mass = 0.5\nrotation = [0.0, 30.0, 0.0]",
        ),
        "leaner",
    );
}

/// A wedge whose top face rises by `slope` degrees along x, and a cube resting on that face.
fn on_a_slope(slope: f64, friction: f64) -> String {
    let t = slope.to_radians().tan();
    let l = 0.6;
    let wedge = format!(
        "{{ hull = [[-0.3, -0.15, 0.0], [0.3, -0.15, 0.0], [-0.3, 0.15, 0.0], [0.3, 0.15, 0.0], [-0.3, -0.15, 0.02], [-0.3, 0.15, 0.02], [0.3, -0.15, {h}], [0.3, 0.15, {h}]] }}",
        h = 0.02 + l * t
    );
    let mut text = part(
        "wedge",
        &wedge,
        [0.0, 0.0, 0.0],
        &format!("mass = 5.0\nfriction = {friction}"),
    );
    // The cube's bottom face centre on the slope at x = 0: height 0.02 + 0.3 tan.
    let (c, s) = (slope.to_radians().cos(), slope.to_radians().sin());
    let (x, z) = (-0.05 * s, 0.02 + 0.3 * t + 0.05 * c);
    text += &part(
        "cube",
        "{ box = [0.1, 0.1, 0.1] }",
        [x, 0.0, z],
        &format!(
            "mass = 0.5\nfriction = {friction}\nrotation = [0.0, {}, 0.0]",
            -slope
        ),
    );
    text
}

#[test]
fn a_cube_holds_on_a_gentle_slope_and_slides_down_a_steep_one() {
    // It holds while tan(slope) is below the friction coefficient: tan 10° = 0.18 < 0.6, and
    // slides when above: tan 35° = 0.70 > 0.3.
    stands(
        "a cube on a 10° slope, friction 0.6",
        &on_a_slope(10.0, 0.6),
    );
    falls(
        "a cube on a 35° slope, friction 0.3",
        &on_a_slope(35.0, 0.3),
        "cube",
    );
}

const ARCH: &str = include_str!("../fixtures/scenes/keystone_arch.toml");

#[test]
fn an_arch_stands_with_its_keystone_and_its_halves_fall_without() {
    stands("the arch", ARCH);
    let without = ARCH
        .split("[[part]]")
        .filter(|p| !p.contains("\"keystone\""))
        .collect::<Vec<_>>()
        .join("[[part]]");
    // Each half's centre of mass lies inside its foot (x from 0.32 to 0.40) only if it
    // leans on the other through the keystone: alone, the top overhangs inwards and it falls.
    falls("the arch without its keystone", &without, "left_half");
}

#[test]
fn a_cube_on_a_many_sided_prism_stands_inside_its_rim_and_falls_past_it() {
    // A 100-sided prism, radius 0.1 m, 0.2 m high; on its top a 0.1 m cube whose centre is
    // 8 cm from the axis (2 cm inside the rim, the cube overhanging it) stands, whichever way
    // it is moved; 12 cm out (2 cm past the rim), it falls.
    for (dx, dy) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
        let on_top = |d: f64| prism(100, 0.1, 0.2) + &cube("top", 0.1, [d * dx, d * dy, 0.25], 0.5);
        stands(&format!("a cube 8 cm towards ({dx}, {dy})"), &on_top(0.08));
        falls(
            &format!("a cube 12 cm towards ({dx}, {dy})"),
            &on_top(0.12),
            "top",
        );
    }
}
