//! Stability by simulation with rapier3d: put a set of parts at their design poses on the
//! ground, let gravity act, and see whether any part moves or turns, relative to what it rests
//! on, beyond a tolerance scaled to its size.
//!
//! A check first settles the parts for a quarter of a second (the solver's compliance lets a
//! stack sink a few millimetres, and a falling part must not hide in that slack: during the
//! settle a part may move at most twice the tolerance), takes the settled poses as
//! reference and then simulates the rest of `sim_time`, failing as soon as a part leaves its
//! reference by more than the tolerance. It ends early once every part has come to rest: for
//! [`REST_STEPS`] steps in a row no part is more than [`REST_SHARE`] of its tolerance from its
//! reference, nor moves fast enough to cover [`REST_SPEED`] of it in the time left (a part
//! that is to fall, slide or tip moves faster and faster; one at rest stays so, its contact
//! forces those of the end: the same loads). Rapier runs single-threaded per world and steps in a
//! fixed order, so a check is deterministic; independent checks run on rayon's threads.
//!
//! A part has moved when it has left its reference pose and also the parts it rests on (the
//! ground for a part on the ground or with nothing under it in the set): the solver lets a
//! tall stack compress and sway as a whole by an amount that grows with its height (a column
//! of 32 cubes sways 9 cm at the top with rapier's 4 iterations), while a part that falls,
//! slides or tips leaves what it rests on, and the lowest part of a falling pile leaves the
//! ground. Motions are taken at the parts' centres of mass. For the same reason a group of parts resting on each other in more than
//! 16 layers gets one solver iteration per 4 layers (at least the scene's `solver_iterations`).

use super::analysis::Relations;
use super::structure::Structure;
use rapier3d::prelude::*;
use std::time::Instant;

/// Simulation time step in seconds.
const DT: f32 = 1.0 / 60.0;
/// Settling time before the reference poses are taken.
const SETTLE: f32 = 0.25;
/// During the settle, parts may move this many times the tolerance.
const SETTLE_SLACK: f64 = 2.0;
/// Natural frequency of the contact springs (rapier's default is 30 Hz; 120 Hz jitters).
const CONTACT_HZ: f32 = 60.0;
/// Layers of parts per solver iteration in a tall stack.
const LAYERS_PER_ITERATION: usize = 4;

/// Steps in a row the parts must be at rest for a simulation to end early.
const REST_STEPS: usize = 5;
/// At rest: no part farther from its reference than this share of its tolerance ...
const REST_SHARE: f64 = 0.5;
/// ... nor moving fast enough to cover this share of it in the time left.
const REST_SPEED: f64 = 0.1;

/// The outcome of one stability check: the parts (indices into the structure) that moved.
pub type Moved = Vec<usize>;

/// Pairs of parts (indices into the structure) pressing on each other.
pub type Loads = Vec<(usize, usize)>;

/// A contact carries load when its force is above this fraction of the lighter part's weight.
const LOAD_FRACTION: f32 = 0.02;

/// What one stability check found: `Ok` if no part moved, with the pairs of parts in contact
/// that press on each other at the end (or once at rest), and how many steps it simulated (of
/// `sim_time` / [`DT`]: fewer when it ended early, the parts at rest, or at a part's fall).
pub struct Simulation {
    pub verdict: Result<Loads, Moved>,
    pub steps: usize,
}

/// Simulates the parts `subset` of `structure` under gravity ([`Simulation`]). `None` if
/// `deadline` passed before the end.
pub fn check(
    structure: &Structure,
    rel: &Relations,
    subset: &[usize],
    deadline: Instant,
) -> Option<Simulation> {
    if subset.is_empty() {
        return Some(Simulation {
            verdict: Ok(Vec::new()),
            steps: 0,
        });
    }
    let settings = &structure.settings;
    let supports = supports_in(rel, subset);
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
    world.integration_parameters.num_solver_iterations = settings
        .solver_iterations
        .max(layers(&supports).div_ceil(LAYERS_PER_ITERATION));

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

    let handles: Vec<(RigidBodyHandle, ColliderHandle)> = subset
        .iter()
        .map(|&i| {
            let b = &structure.bodies[i];
            let body = RigidBodyBuilder::dynamic().pose(b.pose).can_sleep(false);
            let collider = ColliderBuilder::new(b.sim_shape.clone())
                .mass_properties(b.mass_properties)
                .friction(b.friction)
                .restitution(0.0);
            world.insert(body, collider)
        })
        .collect();

    let steps = (settings.sim_time as f32 / DT).ceil() as usize;
    let settle_steps = ((SETTLE / DT).ceil() as usize).min(steps / 2);
    let mut reference: Vec<Pose> = subset
        .iter()
        .map(|&i| at_centre(structure, i, &structure.bodies[i].pose))
        .collect();
    let mut at_rest = 0;
    let mut simulated = 0;
    for step in 1..=steps {
        if Instant::now() > deadline {
            return None;
        }
        world.step();
        simulated = step;
        let slack = if step <= settle_steps {
            SETTLE_SLACK
        } else {
            1.0
        };
        let now: Vec<Pose> = handles
            .iter()
            .zip(subset)
            .map(|(h, &i)| at_centre(structure, i, world.bodies[h.0].position()))
            .collect();
        // Part `k`'s pose now and in the reference, relative to its support `s` (the ground
        // for `None`).
        let relative = |k: usize, s: Option<usize>| match s {
            None => (now[k], reference[k]),
            Some(s) => (
                now[s].inverse() * now[k],
                reference[s].inverse() * reference[k],
            ),
        };
        let moved: Moved = (0..subset.len())
            .filter(|&k| {
                let leaves =
                    |(now, then): (Pose, Pose)| share(structure, subset[k], &now, &then) > slack;
                leaves(relative(k, None)) && supports[k].iter().any(|&s| leaves(relative(k, s)))
            })
            .map(|k| subset[k])
            .collect();
        if !moved.is_empty() {
            return Some(Simulation {
                verdict: Err(moved),
                steps: simulated,
            });
        }
        if step > settle_steps {
            let left = (steps - step) as f64 * DT as f64;
            let rests = |k: usize| {
                let off = |s: Option<usize>| {
                    let (now, then) = relative(k, s);
                    share(structure, subset[k], &now, &then)
                };
                let from_supports = supports[k].iter().map(|&s| off(s)).fold(0.0, f64::max);
                let body = &world.bodies[handles[k].0];
                from_supports.min(off(None)) <= REST_SHARE
                    && speed(structure, subset[k], body) * left <= REST_SPEED
            };
            at_rest = if (0..subset.len()).all(rests) {
                at_rest + 1
            } else {
                0
            };
            if at_rest == REST_STEPS {
                break;
            }
        }
        if step == settle_steps {
            reference = now;
        }
    }
    Some(Simulation {
        verdict: Ok(loads(structure, subset, &world, &handles)),
        steps: simulated,
    })
}

/// The pairs of parts whose contact force exceeds [`LOAD_FRACTION`] of the lighter one's weight.
fn loads(
    structure: &Structure,
    subset: &[usize],
    world: &PhysicsWorld,
    handles: &[(RigidBodyHandle, ColliderHandle)],
) -> Loads {
    let index: std::collections::HashMap<ColliderHandle, usize> =
        handles.iter().zip(subset).map(|(h, &i)| (h.1, i)).collect();
    let part = |c: ColliderHandle| index.get(&c).copied();
    let weight = |i: usize| structure.bodies[i].mass_properties.mass() * structure.gravity as f32;
    world
        .narrow_phase
        .contact_pairs()
        .filter_map(|pair| {
            let (i, j) = (part(pair.collider1)?, part(pair.collider2)?);
            let force = pair.total_impulse_magnitude() / DT;
            (force > LOAD_FRACTION * weight(i).min(weight(j))).then_some((i.min(j), i.max(j)))
        })
        .collect()
}

/// For each part of `subset` (by position in it), what its motion is measured against: the
/// parts of the subset it rests on (`Some(position)`) and the ground (`None`) if it is on the
/// ground or rests on nothing in the subset.
fn supports_in(rel: &Relations, subset: &[usize]) -> Vec<Vec<Option<usize>>> {
    // By a map, not a table of all the parts: a check costs what its subset does.
    let at: std::collections::HashMap<usize, usize> =
        subset.iter().enumerate().map(|(k, &i)| (i, k)).collect();
    subset
        .iter()
        .map(|&i| {
            let mut s: Vec<Option<usize>> = rel.rests_on[i]
                .iter()
                .filter_map(|j| at.get(j).map(|&k| Some(k)))
                .collect();
            if s.is_empty() || rel.on_ground[i] {
                s.push(None);
            }
            s
        })
        .collect()
}

/// The number of layers of the tallest pile in the set: 1 for parts on the ground only.
fn layers(supports: &[Vec<Option<usize>>]) -> usize {
    let mut depth = vec![1usize; supports.len()];
    // Supports lie below, so this settles after as many rounds as there are layers; the bound
    // keeps a (geometrically impossible) cycle of supports from looping.
    for _ in 0..supports.len() {
        let mut changed = false;
        for k in 0..supports.len() {
            let d = 1 + supports[k]
                .iter()
                .flatten()
                .map(|&s| depth[s])
                .max()
                .unwrap_or(0);
            if d > depth[k] {
                depth[k] = d.min(supports.len());
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    depth.into_iter().max().unwrap_or(0)
}

/// The frame of part `i` at `pose`, moved to its centre of mass: relative motions are then the
/// same wherever the part's origin lies.
fn at_centre(structure: &Structure, i: usize, pose: &Pose) -> Pose {
    let centre = *pose * structure.bodies[i].mass_properties.local_com;
    Pose::from_parts(centre, pose.rotation)
}

/// How far a part at `now` is from `reference`: the shift of its centre (m) and its turn (°).
fn motion(now: &Pose, reference: &Pose) -> (f64, f64) {
    let shift = (now.translation - reference.translation).length() as f64;
    let turn = now.rotation.angle_between(reference.rotation).to_degrees() as f64;
    (shift, turn)
}

/// How far part `i` at `now` is from `reference`, in tolerances (the larger of its shift and
/// its turn, each over its tolerance).
fn share(structure: &Structure, i: usize, now: &Pose, reference: &Pose) -> f64 {
    let s = &structure.settings;
    let (shift, turn) = motion(now, reference);
    (shift / (s.move_tolerance * structure.bodies[i].size)).max(turn / s.turn_tolerance)
}

/// How fast part `i` moves, in tolerances per second (the larger of its speed and its turning
/// rate, each over its tolerance).
fn speed(structure: &Structure, i: usize, body: &RigidBody) -> f64 {
    let s = &structure.settings;
    let linear = body.linvel().length() as f64 / (s.move_tolerance * structure.bodies[i].size);
    let turning = (body.angvel().length() as f64).to_degrees() / s.turn_tolerance;
    linear.max(turning)
}
