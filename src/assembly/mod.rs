//! The assembly planner: from a structure (a [`scene::Scene`]) to a stability-checked,
//! partially ordered assembly plan ([`AssemblyPlan`], the XML of the paper's Listing 3).
//!
//! Assembly by disassembly: the search removes one part at a time (unblocked on its way out,
//! leaving a structure that stands in a rapier3d simulation), backtracking on dead ends; the
//! reversed removal order is the assembly order, and each operation's preconditions come from
//! contacts, blocking and stability. `problems/README.md` documents the scene format and the
//! planner's rules.
//!
//! ```
//! let scene = aerie::scene::arcas11();
//! let planned = aerie::assembly::plan(&scene)?;
//! let box003 = planned.plan.operation("Box003").unwrap();
//! assert_eq!(box003.preconditions.len(), 4);
//! # Ok::<(), aerie::assembly::AssemblyError>(())
//! ```

mod analysis;
mod checker;
mod contact_shape;
pub mod error;
pub mod generate;
mod physics;
mod precedence;
mod ranking;
mod search;
mod sequence;
mod structure;
pub mod xml;

pub use error::{AssemblyError, AssemblyLimit, AssemblyPhase, ShapeProblem, StuckPart, StuckState};
pub use sequence::{Action, AssemblyPlan, Operation};

use crate::memory::Meter;
use crate::scene;
use analysis::Relations;
use checker::{Checker, memory_check};
use std::time::Instant;
use structure::{Structure, located};

/// A plan and how it was found.
#[derive(Debug, Clone)]
pub struct PlannedAssembly {
    pub plan: AssemblyPlan,
    pub stats: AssemblyStats,
}

/// Figures of one planning run.
#[derive(Debug, Clone, Default)]
pub struct AssemblyStats {
    pub parts: usize,
    pub levels: usize,
    pub widest_level: usize,
    /// Stability simulations made (search and preconditions).
    pub checks: usize,
    /// Median wall time of one simulation, seconds.
    pub median_check: f64,
    /// Simulation steps (1/60 s each) of all the checks: a check ends early once every part
    /// is at rest, or when one moves, so this is below `checks` times `sim_time` x 60.
    pub simulated_steps: u64,
    /// Wall time of the whole planning, seconds.
    pub seconds: f64,
}

/// Plans the assembly of a scene's structure.
pub fn plan(scene: &scene::Scene) -> Result<PlannedAssembly, AssemblyError> {
    plan_until(scene, None)
}

/// [`plan`], stopping at `until` too when it comes before the scene's `time_limit` (a
/// caller's own limit, as `aerie allocate --time-limit`): the stop is the same
/// [`AssemblyLimit::Time`], which the caller tells from the scene's by its own clock.
pub fn plan_until(
    scene: &scene::Scene,
    until: Option<Instant>,
) -> Result<PlannedAssembly, AssemblyError> {
    let start = Instant::now();
    if let Some(p) = scene
        .parts
        .iter()
        .find(|p| !p.name.chars().all(xml::xml_char))
    {
        return Err(AssemblyError::Name {
            name: p.name.clone(),
        });
    }
    let deadline = deadline(start, scene, until);
    let memory = Meter::start(scene.assembly.max_memory);
    let structure = Structure::from_scene(scene, deadline)?;
    memory_check(memory.as_ref(), 0)?;
    let relations = Relations::of(&structure, deadline, memory.as_ref())?;
    design_errors(scene, &structure, &relations)?;
    let mut checker = Checker::new(&structure, &relations, deadline, memory);
    let removal = search::disassemble(&structure, &relations, &mut checker)?;
    let order: Vec<usize> = removal.iter().rev().map(|r| r.0).collect();
    let mut direction = vec![0; structure.len()];
    removal.iter().for_each(|&(p, d)| direction[p] = d);
    let pre = precedence::preconditions(&relations, &order, &direction, &mut checker)?;
    let operations = order
        .iter()
        .map(|&p| {
            let grounded = relations.on_ground[p] && relations.rests_on[p].is_empty();
            Operation {
                part: structure.bodies[p].name.clone(),
                action: if grounded {
                    Action::Base
                } else {
                    Action::Connection
                },
                preconditions: structure.names(pre[p].iter().copied()),
                approach: structure.settings.directions[direction[p]],
            }
        })
        .collect();
    let plan = AssemblyPlan { operations };
    let levels = plan.levels();
    let stats = AssemblyStats {
        parts: structure.len(),
        levels: levels.len(),
        widest_level: levels.iter().map(Vec::len).max().unwrap_or(0),
        checks: checker.checks(),
        median_check: checker.median(),
        simulated_steps: checker.steps,
        seconds: start.elapsed().as_secs_f64(),
    };
    Ok(PlannedAssembly { plan, stats })
}

/// When the scene's `time_limit` ends for work starting at `start`: the time already spent on
/// the scene (reading it, [`scene::Scene::time_spent`]) counted against it, so that reading and
/// planning share one limit; far in the future if that overflows. `until`, if earlier, ends it.
fn deadline(start: Instant, scene: &scene::Scene, until: Option<Instant>) -> Instant {
    let limit = std::time::Duration::try_from_secs_f64(scene.assembly.time_limit)
        .unwrap_or_default()
        .saturating_sub(scene.time_spent);
    let own = start
        .checked_add(limit)
        .unwrap_or(start + std::time::Duration::from_secs(1 << 32));
    until.map_or(own, |until| own.min(until))
}

/// Parts that overlap each other or go into the ground: the design is wrong, not unstable.
/// The error points at the later part's place in the scene.
fn design_errors(
    scene: &scene::Scene,
    structure: &Structure,
    relations: &Relations,
) -> Result<(), AssemblyError> {
    let tol = structure.settings.contact_tolerance;
    if let Some(&(i, j, depth)) = relations.overlaps.first() {
        let (a, b) = (&structure.bodies[i].name, &structure.bodies[j].name);
        let error = AssemblyError::Overlap {
            first: a.clone(),
            second: b.clone(),
            depth: depth.into(),
            tolerance: tol,
        };
        return Err(located(scene, j, "aerie::assembly::overlap", error));
    }
    for (i, b) in structure.bodies.iter().enumerate() {
        let depth = structure.ground.height - b.aabb.mins.z as f64;
        if depth > tol {
            let error = AssemblyError::BelowGround {
                part: b.name.clone(),
                depth,
            };
            return Err(located(scene, i, "aerie::assembly::below_ground", error));
        }
    }
    Ok(())
}

/// Replays a plan: in the physics engine every prefix of its order, and every operation's own
/// partial structure (the part with all it needs, transitively), must stand
/// ([`AssemblyError::Replay`]); then every operation's way in (the reverse of its approach)
/// must be clear of the parts the plan may place before it ([`AssemblyError::ReplayBlocked`]).
/// Returns the number of simulations made.
pub fn replay(scene: &scene::Scene, plan: &AssemblyPlan) -> Result<usize, AssemblyError> {
    replay_until(scene, plan, None)
}

/// [`replay`], stopping at `until` too, as [`plan_until`].
pub fn replay_until(
    scene: &scene::Scene,
    plan: &AssemblyPlan,
    until: Option<Instant>,
) -> Result<usize, AssemblyError> {
    let deadline = deadline(Instant::now(), scene, until);
    let memory = Meter::start(scene.assembly.max_memory);
    let mut structure = Structure::from_scene(scene, deadline)?;
    // The blockers along every approach the plan takes, also one the scene does not prefer.
    for op in &plan.operations {
        if !structure.settings.directions.contains(&op.approach) {
            structure.settings.directions.push(op.approach);
        }
    }
    memory_check(memory.as_ref(), 0)?;
    let parts: std::collections::HashMap<&str, usize> = (structure.bodies.iter())
        .enumerate()
        .map(|(i, b)| (b.name.as_str(), i))
        .collect();
    let index = |name: &str| parts.get(name).copied();
    let mut order = Vec::with_capacity(plan.operations.len());
    for op in &plan.operations {
        order.push(index(&op.part).ok_or_else(|| AssemblyError::UnknownPart {
            part: op.part.clone(),
        })?);
    }
    let mut needs: Vec<Vec<usize>> = vec![Vec::new(); structure.len()];
    for (op, &p) in plan.operations.iter().zip(&order) {
        needs[p] = op.preconditions.iter().filter_map(|q| index(q)).collect();
    }
    let relations = Relations::of(&structure, deadline, memory.as_ref())?;
    let mut checker = Checker::new(&structure, &relations, deadline, memory);
    let all: Vec<usize> = (0..structure.len()).collect();
    if let Err(moved) = checker.learn(&all)? {
        return Err(AssemblyError::Replay {
            assembled: structure.names(all),
            moved: structure.names(moved),
        });
    }
    let fall = match checker.first_prefix_fall(&order)? {
        Some((k, moved)) => Some((order[..k].to_vec(), moved)),
        None => {
            let partial = order.iter().map(|&p| precedence::closure(&needs, p));
            checker
                .first_fall(partial)?
                .map(|(k, moved)| (precedence::closure(&needs, order[k]), moved))
        }
    };
    if let Some((set, moved)) = fall {
        return Err(AssemblyError::Replay {
            assembled: structure.names(set),
            moved: structure.names(moved),
        });
    }
    insertion_paths(&structure, &relations, plan, &order, &needs)?;
    Ok(checker.checks())
}

/// Every operation's way in must be clear of every part the plan may place before it: each
/// part that does not need it, directly or through others (some order of the plan places all
/// of those first: they are closed under needs). The search's rule, `Relations::blocker`,
/// along the operation's approach; the parts before it in the plan's own order are among them.
fn insertion_paths(
    structure: &Structure,
    relations: &Relations,
    plan: &AssemblyPlan,
    order: &[usize],
    needs: &[Vec<usize>],
) -> Result<(), AssemblyError> {
    let mut planned = vec![false; structure.len()];
    order.iter().for_each(|&p| planned[p] = true);
    for (step, (op, &p)) in plan.operations.iter().zip(order).enumerate() {
        let k = (structure.settings.directions.iter())
            .position(|d| *d == op.approach)
            .expect("replay adds every approach of the plan to the directions");
        let may_come_first = |b: usize| planned[b] && !needs_transitively(needs, b, p);
        if let Some(b) = relations.blocker(k, p, may_come_first) {
            return Err(AssemblyError::ReplayBlocked {
                step: step + 1,
                part: op.part.clone(),
                approach: op.approach,
                blocking: structure.bodies[b].name.clone(),
            });
        }
    }
    Ok(())
}

/// Whether part `b` needs part `p`, directly or through others.
fn needs_transitively(needs: &[Vec<usize>], b: usize, p: usize) -> bool {
    let mut seen = std::collections::HashSet::from([b]);
    let mut stack = vec![b];
    while let Some(q) = stack.pop() {
        for &r in &needs[q] {
            if r == p {
                return true;
            }
            if seen.insert(r) {
                stack.push(r);
            }
        }
    }
    false
}
