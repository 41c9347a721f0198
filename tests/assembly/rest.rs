//! The early rest stop of a stability check: a check ends once every part is at rest, never
//! while one is still on its way to a fall. Seen in what the planner reports: the simulation
//! steps it made, and whether the structure stands.

use aerie::assembly::{self, AssemblyError};
use aerie::scene;

fn plan(toml: &str) -> Result<assembly::PlannedAssembly, AssemblyError> {
    let scene = scene::parse(toml, "test.toml", ".".as_ref()).unwrap();
    assembly::plan(&scene)
}

#[test]
fn a_part_that_settles_at_once_ends_the_check_early() {
    // The default second of simulation is 60 steps; a box lying on the ground is at rest as
    // soon as the settle (0.25 s: 15 steps) and the 5 steps at rest a check needs are over.
    let planned = plan(
        "[[part]]\nname = \"box\"\nshape = { box = [0.2, 0.2, 0.2] }\n\
         position = [0.0, 0.0, 0.1]\n",
    )
    .unwrap();
    let stats = planned.stats;
    assert_eq!(stats.checks, 1);
    assert_eq!(stats.simulated_steps, 15 + 5, "stopped once at rest");
}

#[test]
fn a_part_that_tips_slowly_then_falls_is_not_stable() {
    // A slender column standing on one bottom edge, its centre of mass a hair (0.01°) beyond
    // that edge: it tips away from an unstable balance, slowly at first (its angle grows as
    // cosh(t/τ)), so that for many steps after the settle it is still within its tolerance,
    // and then falls. The stop must not take the slow start for rest.
    let (w, h) = (0.05f64, 0.5f64);
    let phi = (w / h).atan() + 0.01f64.to_radians();
    let z = w / 2.0 * phi.sin() + h / 2.0 * phi.cos();
    let e = plan(&format!(
        "[planner]\nsim_time = 3.0\n[[part]]\nname = \"column\"\n\
         shape = {{ box = [{w}, {w}, {h}] }}\nposition = [0.0, 0.0, {z}]\n\
         rotation = [0.0, {}, 0.0]\n",
        phi.to_degrees()
    ))
    .unwrap_err();
    let AssemblyError::Unstable { moved, .. } = &e else {
        panic!("{e:?}");
    };
    assert_eq!(moved, &["column"], "the column falls");
}
