//! Stability by simulation with rapier3d: put a set of parts at their design poses on the
//! ground, let gravity act, and see whether any part moves or turns beyond a tolerance scaled to
//! its size.
//!
//! A check first settles the parts for a quarter of a second (the solver's compliance lets a
//! stack sink a few millimetres, and a falling part must not hide in that slack: during the
//! settle a part may move at most twice the tolerance), takes the settled poses as
//! reference and then simulates the rest of `sim_time`, failing as soon as a part leaves its
//! reference by more than the tolerance. Rapier runs single-threaded per world and steps in a
//! fixed order, so a check is deterministic; independent checks run on rayon's threads.

use super::structure::Structure;
use rapier3d::prelude::*;

/// Simulation time step in seconds.
const DT: f32 = 1.0 / 60.0;
/// Settling time before the reference poses are taken.
const SETTLE: f32 = 0.25;
/// During the settle, parts may move this many times the tolerance.
const SETTLE_SLACK: f64 = 2.0;
/// Natural frequency of the contact springs (rapier's default is 30 Hz; 120 Hz jitters).
const CONTACT_HZ: f32 = 60.0;

/// The outcome of one stability check: the parts (indices into the structure) that moved.
pub type Moved = Vec<usize>;

/// Simulates the parts `subset` of `structure` under gravity; `Ok` if none moves.
pub fn check(structure: &Structure, subset: &[usize]) -> Result<(), Moved> {
    if subset.is_empty() {
        return Ok(());
    }
    let settings = &structure.settings;
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -structure.gravity as f32),
        ..Default::default()
    };
    world.integration_parameters.dt = DT;
    // Rapier's slop and margins scale with its length unit (default 1 m: 5 mm of allowed
    // penetration per contact, which lets a stack of 10 cm parts sink visibly).
    world.integration_parameters.length_unit = structure.length_unit as f32;
    // Contacts twice as stiff as rapier's defaults (30 Hz between bodies, 60 Hz on fixed
    // ground): a 5-course wall then sinks 1.6% of a brick's size instead of 6%.
    world
        .integration_parameters
        .contact_softness
        .natural_frequency = CONTACT_HZ;
    world
        .integration_parameters
        .static_contact_softness
        .natural_frequency = 2.0 * CONTACT_HZ;
    world.integration_parameters.num_solver_iterations = settings.solver_iterations;

    // The ground: a fixed slab under the whole structure, its top at the ground height.
    let mut lo = Vector::splat(f32::MAX);
    let mut hi = Vector::splat(f32::MIN);
    for &i in subset {
        lo = lo.min(structure.bodies[i].aabb.mins);
        hi = hi.max(structure.bodies[i].aabb.maxs);
    }
    let centre = (lo + hi) * 0.5;
    let half = (hi - lo) * 0.5 + Vector::splat(10.0);
    let ground_top = structure.ground.height as f32;
    world.insert(
        RigidBodyBuilder::fixed().translation(Vector::new(centre.x, centre.y, ground_top - 1.0)),
        ColliderBuilder::cuboid(half.x, half.y, 1.0).friction(structure.ground.friction as f32),
    );

    let handles: Vec<RigidBodyHandle> = subset
        .iter()
        .map(|&i| {
            let b = &structure.bodies[i];
            let body = RigidBodyBuilder::dynamic().pose(b.pose).can_sleep(false);
            let collider = ColliderBuilder::new(b.shape.clone())
                .mass(b.mass as f32)
                .friction(b.friction)
                .restitution(0.0);
            world.insert(body, collider).0
        })
        .collect();

    let steps = (settings.sim_time as f32 / DT).ceil() as usize;
    let settle_steps = ((SETTLE / DT).ceil() as usize).min(steps / 2);
    let mut reference: Vec<Pose> = subset.iter().map(|&i| structure.bodies[i].pose).collect();
    for step in 1..=steps {
        world.step();
        let slack = if step <= settle_steps {
            SETTLE_SLACK
        } else {
            1.0
        };
        let moved: Moved = subset
            .iter()
            .zip(&handles)
            .zip(&reference)
            .filter(|((i, h), r)| beyond(structure, **i, world.bodies[**h].position(), r, slack))
            .map(|((i, _), _)| *i)
            .collect();
        if !moved.is_empty() {
            return Err(moved);
        }
        if step == settle_steps {
            reference = handles
                .iter()
                .map(|h| *world.bodies[*h].position())
                .collect();
        }
    }
    Ok(())
}

/// Whether part `i` at `now` has left `reference` by more than `slack` tolerances.
fn beyond(structure: &Structure, i: usize, now: &Pose, reference: &Pose, slack: f64) -> bool {
    let s = &structure.settings;
    let shift = (now.translation - reference.translation).length() as f64;
    let turn = now.rotation.angle_between(reference.rotation).to_degrees() as f64;
    shift > slack * s.move_tolerance * structure.bodies[i].size || turn > slack * s.turn_tolerance
}
