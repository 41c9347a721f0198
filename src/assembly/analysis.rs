//! Contact, support and blocking analysis with parry3d, without simulation.
//!
//! - Two parts are in contact when they are closer than the contact tolerance.
//! - A part *pushes into* another along a direction when, moved that way, it touches the other
//!   and, moved on from there, overlaps it deeper and deeper (a positive-measure overlap that
//!   grows with the motion). A part sliding along a face parallel to the motion never does:
//!   neither does one touching the other only along an edge, as two bricks of rows that touch
//!   do diagonally (a contact of zero measure, whose normal is any in between the two faces').
//! - A part *rests on* another when their contact normal points against gravity within 45°
//!   (a contact beside it does not carry it) and it pushes into it going down (it lies over
//!   it, not beside it); it rests on the ground when its lowest point is within the tolerance
//!   of the ground.
//! - A part is *blocked* by another along a removal direction (straight up by default;
//!   sideways along x or y if the scene allows) when it pushes into that part on its way out,
//!   before it clears the structure. Sideways, the parts resting on it block too.

use super::checker::memory_check;
use super::error::{AssemblyError, AssemblyLimit, AssemblyPhase};
use super::structure::{Body, Structure, to_vec};
use crate::memory::Meter;
use crate::scene::Direction;
use parry3d::bounding_volume::{Aabb, BoundingVolume};
use parry3d::math::{Pose, Vector};
use parry3d::partitioning::{Bvh, BvhBuildStrategy};
use parry3d::query::{self, ShapeCastOptions};
use parry3d::shape::Shape;
use std::time::Instant;

/// Contacts whose normal is within 45° of the vertical carry weight.
const SUPPORT_COS: f32 = std::f32::consts::FRAC_1_SQRT_2;
/// A part pushes into another when, moved on by the contact tolerance from where they first
/// touch, their overlap deepens by more than this fraction of the tolerance: the cosine of
/// the angle between a face's normal and the motion (84°) beyond which it slides along it.
const PUSH_COS: f32 = 0.1;
/// The relations are found part by part, each against the parts near it; the limits are
/// checked every this many parts.
const LIMITS_EVERY: usize = 32;

/// Static relations between the parts of a structure, indexed by part.
#[derive(Debug, Clone)]
pub struct Relations {
    /// Parts each part rests on.
    pub rests_on: Vec<Vec<usize>>,
    /// Whether each part rests on the ground.
    pub on_ground: Vec<bool>,
    /// Parts in contact with each part (any direction).
    pub touching: Vec<Vec<usize>>,
    /// `blocked_by[k][i]`: parts in the way of part `i` leaving along the `k`th removal
    /// direction of the settings.
    pub blocked_by: Vec<Vec<Vec<usize>>>,
    /// `blocks[p]`: the parts `p` is in the way of, along any removal direction.
    pub blocks: Vec<Vec<usize>>,
    /// Pairs of parts that overlap by more than the tolerance, with the depth: a design error.
    pub overlaps: Vec<(usize, usize, f32)>,
}

impl Relations {
    /// The first part in `p`'s way along the `k`th removal direction (out, or in the reverse
    /// way) that `present` holds; `None`: that way is clear. The one rule of both the search
    /// (a part leaves when nothing remaining blocks it) and the replay (a part comes in when
    /// nothing the plan may have placed blocks it).
    pub fn blocker(&self, k: usize, p: usize, present: impl Fn(usize) -> bool) -> Option<usize> {
        self.blocked_by[k][p].iter().copied().find(|&b| present(b))
    }

    /// The relations of the structure's parts, found within the planning run's limits (the
    /// deadline and the memory budget are checked every [`LIMITS_EVERY`] parts, and at the
    /// end). Each part is tested only against the parts whose bounding boxes a bounding volume
    /// hierarchy of all of them finds near it (or along its way out), so the work grows with
    /// the parts and their neighbours, not with the square of the parts.
    pub fn of(
        structure: &Structure,
        deadline: Instant,
        memory: Option<&Meter>,
    ) -> Result<Relations, AssemblyError> {
        let in_limits = |i: usize| {
            if !i.is_multiple_of(LIMITS_EVERY) {
                return Ok(());
            }
            if Instant::now() > deadline {
                return Err(AssemblyError::Limit {
                    checks: 0,
                    limit: AssemblyLimit::Time {
                        seconds: structure.settings.time_limit,
                        phase: AssemblyPhase::Relations {
                            parts: structure.len(),
                        },
                    },
                });
            }
            memory_check(memory, 0)
        };
        let n = structure.len();
        let tol = structure.settings.contact_tolerance as f32;
        let up = Vector::Z;
        let lo = structure
            .bodies
            .iter()
            .fold(Vector::splat(f32::MAX), |m, b| m.min(b.aabb.mins));
        let hi = structure
            .bodies
            .iter()
            .fold(Vector::splat(f32::MIN), |m, b| m.max(b.aabb.maxs));
        let mut r = Relations {
            rests_on: vec![Vec::new(); n],
            on_ground: structure
                .bodies
                .iter()
                .map(|b| b.aabb.mins.z <= structure.ground.height as f32 + tol)
                .collect(),
            touching: vec![Vec::new(); n],
            blocked_by: vec![vec![Vec::new(); n]; structure.settings.directions.len()],
            blocks: vec![Vec::new(); n],
            overlaps: Vec::new(),
        };
        let boxes = structure.bodies.iter().map(|b| b.aabb).enumerate();
        let bvh = Bvh::from_iter(BvhBuildStrategy::default(), boxes);
        for i in 0..n {
            in_limits(i)?;
            let a = &structure.bodies[i];
            let near = a.aabb.loosened(tol);
            for j in neighbours(structure, &bvh, &near, |j| j > i) {
                let b = &structure.bodies[j];
                let Ok(Some(c)) =
                    query::contact(&a.pose, a.shape.as_ref(), &b.pose, b.shape.as_ref(), tol)
                else {
                    continue;
                };
                if c.dist < -tol {
                    r.overlaps.push((i, j, -c.dist));
                }
                r.touching[i].push(j);
                r.touching[j].push(i);
                let vertical = contact_normal(&a.pose, a, b, tol)
                    .unwrap_or(c.normal1)
                    .dot(up);
                // On top within the tolerance: going down, the upper part meets the lower
                // one within twice the tolerance (a gap up to 45° off the vertical).
                let down = -up;
                if vertical <= -SUPPORT_COS && pushes_into(a, b, down, 2.0 * tol, tol) {
                    r.rests_on[i].push(j);
                } else if vertical >= SUPPORT_COS && pushes_into(b, a, down, 2.0 * tol, tol) {
                    r.rests_on[j].push(i);
                }
            }
        }
        // The parts resting on each part.
        let mut carried: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (q, below) in r.rests_on.iter().enumerate() {
            below.iter().for_each(|&p| carried[p].push(q));
        }
        for (k, d) in structure.settings.directions.iter().enumerate() {
            let dir = to_vec(&d.vector());
            for (i, resting) in carried.iter().enumerate() {
                in_limits(i)?;
                let blockers = blockers(structure, &bvh, i, dir, lo, hi, tol);
                // Sideways, the parts resting on it would be dragged along: they block too.
                let on_top = resting.iter().copied().filter(|_| *d != Direction::Up);
                let mut all: Vec<usize> = blockers.into_iter().chain(on_top).collect();
                all.sort_unstable();
                all.dedup();
                for &b in &all {
                    r.blocks[b].push(i);
                }
                r.blocked_by[k][i] = all;
            }
        }
        for b in &mut r.blocks {
            b.sort_unstable();
            b.dedup();
        }
        in_limits(0)?;
        Ok(r)
    }
}

/// The contact normal on `a` (at pose `pa`), pointing at `b`, when they are within `tol` of each
/// other. parry's GJK gives an arbitrary normal for shapes that touch exactly (for two stacked
/// cubes, (-0.90, 0.30, 0.30)), so the normal is taken with `b` moved away from `a` by `2 tol`
/// along the line from `a`'s centre of mass to `b`'s: convex shapes in contact have their
/// centres on either side of the contact plane, so this opens a gap along the normal and keeps
/// the faces that touch.
fn contact_normal(pa: &Pose, a: &Body, b: &Body, tol: f32) -> Option<Vector> {
    let centre = |p: &Pose, body: &Body| *p * body.mass_properties.local_com;
    let away = (centre(&b.pose, b) - centre(pa, a)).normalize_or_zero();
    let mut pb = b.pose;
    pb.translation += away * (2.0 * tol);
    match query::contact(pa, a.shape.as_ref(), &pb, b.shape.as_ref(), 4.0 * tol) {
        Ok(Some(c)) => Some(c.normal1),
        _ => None,
    }
}

/// The parts (ascending) whose boxes intersect `aabb`, among those `wanted`, found through
/// `bvh` (the hierarchy of the structure's parts' boxes).
fn neighbours(
    structure: &Structure,
    bvh: &Bvh,
    aabb: &Aabb,
    wanted: impl Fn(usize) -> bool,
) -> Vec<usize> {
    let mut near: Vec<usize> = bvh
        .intersect_aabb(aabb)
        .map(|j| j as usize)
        .filter(|&j| wanted(j) && aabb.intersects(&structure.bodies[j].aabb))
        .collect();
    near.sort_unstable();
    near
}

/// The parts part `i` pushes into moving along `dir` until it clears the box `lo..hi` of the
/// whole structure (among the parts whose boxes `bvh` finds in its swept box).
fn blockers(
    structure: &Structure,
    bvh: &Bvh,
    i: usize,
    dir: Vector,
    lo: Vector,
    hi: Vector,
    tol: f32,
) -> Vec<usize> {
    let a = &structure.bodies[i];
    // How far it must travel: from its trailing side to the structure's far side.
    let travel = (0..3)
        .map(|c| match dir[c] {
            x if x > 0.0 => hi[c] - a.aabb.mins[c],
            x if x < 0.0 => a.aabb.maxs[c] - lo[c],
            _ => 0.0,
        })
        .fold(0.0, f32::max)
        + tol;
    let mut swept = a.aabb;
    swept.mins = swept.mins.min(a.aabb.mins + dir * travel);
    swept.maxs = swept.maxs.max(a.aabb.maxs + dir * travel);
    neighbours(structure, bvh, &swept, |j| j != i)
        .into_iter()
        .filter(|&j| pushes_into(a, &structure.bodies[j], dir, travel, tol))
        .collect()
}

/// Whether part `a` moving along `dir` (a unit vector) by at most `travel` pushes into part
/// `b`: some convex piece of `a` touches one of `b` on the way (or does already), and moved on
/// by `tol` from there, overlaps it deeper by more than [`PUSH_COS`] times `tol`. Each pair of
/// pieces on its own: a compound's first touch may be a slide, and another piece's the push.
/// An overlap the parts start with (within the contact tolerance, as the design allows) is
/// not a push unless the motion deepens it.
fn pushes_into(a: &Body, b: &Body, dir: Vector, travel: f32, tol: f32) -> bool {
    let options = ShapeCastOptions {
        max_time_of_impact: travel,
        target_distance: 0.0,
        stop_at_penetration: true,
        compute_impact_geometry_on_penetration: false,
    };
    let pieces_b = pieces(b);
    pieces(a).into_iter().any(|(pa, sa)| {
        pieces_b.iter().any(|&(pb, sb)| {
            let Ok(Some(hit)) = query::cast_shapes(&pa, dir, sa, &pb, Vector::ZERO, sb, options)
            else {
                return false;
            };
            let depth = |s: f32| {
                let mut at = pa;
                at.translation += dir * s;
                match query::contact(&at, sa, &pb, sb, 0.0) {
                    Ok(Some(c)) => (-c.dist).max(0.0),
                    _ => 0.0,
                }
            };
            let start = hit.time_of_impact;
            depth(start + tol) - depth(start) > PUSH_COS * tol
        })
    })
}

/// The convex pieces of a part's shape at their world poses: a compound's own, or the shape.
fn pieces(body: &Body) -> Vec<(Pose, &dyn Shape)> {
    match body.shape.as_compound() {
        Some(compound) => (compound.shapes().iter())
            .map(|(pose, piece)| (body.pose * *pose, piece.as_ref()))
            .collect(),
        None => vec![(body.pose, body.shape.as_ref())],
    }
}
