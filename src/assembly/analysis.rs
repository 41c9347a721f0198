//! Contact, support and blocking analysis with parry3d, without simulation.
//!
//! - Two parts are in contact when they are closer than the contact tolerance.
//! - A part *rests on* another when their contact normal points against gravity within 45°
//!   (a contact beside it does not carry it); it rests on the ground when its lowest point is
//!   within the tolerance of the ground.
//! - A part is *blocked* by another when shape-casting it along its removal direction (straight
//!   up) hits that part before it clears the top of the structure. A contact it slides along
//!   (normal across the motion) does not block; one it would push into does.

use super::structure::Structure;
use parry3d::bounding_volume::BoundingVolume;
use parry3d::math::Vector;
use parry3d::query::{self, ShapeCastOptions};

/// Contacts whose normal is within 45° of the vertical carry weight.
const SUPPORT_COS: f32 = std::f32::consts::FRAC_1_SQRT_2;
/// A contact at the start of a cast blocks only if the motion pushes into it this much.
const PUSH_COS: f32 = 0.1;

/// Static relations between the parts of a structure, indexed by part.
#[derive(Debug, Clone)]
pub struct Relations {
    /// Parts each part rests on.
    pub rests_on: Vec<Vec<usize>>,
    /// Whether each part rests on the ground.
    pub on_ground: Vec<bool>,
    /// Parts in contact with each part (any direction).
    pub touching: Vec<Vec<usize>>,
    /// Parts in the way of each part's upward removal.
    pub blocked_by: Vec<Vec<usize>>,
    /// Pairs of parts that overlap by more than the tolerance, with the depth: a design error.
    pub overlaps: Vec<(usize, usize, f32)>,
}

impl Relations {
    pub fn of(structure: &Structure) -> Relations {
        let n = structure.len();
        let tol = structure.settings.contact_tolerance as f32;
        let up = Vector::Z;
        let top = structure
            .bodies
            .iter()
            .map(|b| b.aabb.maxs.z)
            .fold(f32::MIN, f32::max);
        let mut r = Relations {
            rests_on: vec![Vec::new(); n],
            on_ground: structure
                .bodies
                .iter()
                .map(|b| b.aabb.mins.z <= structure.ground.height as f32 + tol)
                .collect(),
            touching: vec![Vec::new(); n],
            blocked_by: vec![Vec::new(); n],
            overlaps: Vec::new(),
        };
        for i in 0..n {
            let a = &structure.bodies[i];
            for j in i + 1..n {
                let b = &structure.bodies[j];
                if !a.aabb.loosened(tol).intersects(&b.aabb) {
                    continue;
                }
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
                let vertical = c.normal1.dot(up);
                if vertical <= -SUPPORT_COS {
                    r.rests_on[i].push(j);
                } else if vertical >= SUPPORT_COS {
                    r.rests_on[j].push(i);
                }
            }
        }
        for i in 0..n {
            let a = &structure.bodies[i];
            let travel = top - a.aabb.mins.z + tol;
            let mut swept = a.aabb;
            swept.maxs.z += travel;
            for j in (0..n).filter(|&j| j != i) {
                let b = &structure.bodies[j];
                if !swept.intersects(&b.aabb) {
                    continue;
                }
                let options = ShapeCastOptions {
                    max_time_of_impact: travel,
                    target_distance: 0.0,
                    stop_at_penetration: false,
                    compute_impact_geometry_on_penetration: false,
                };
                // Cast from a pose lifted by the tolerance: parts it rests on are then clear
                // of it, and parts touching it from above or beside overlap at the start.
                let mut lifted = a.pose;
                lifted.translation += up * tol;
                let Ok(Some(hit)) = query::cast_shapes(
                    &lifted,
                    up,
                    a.shape.as_ref(),
                    &b.pose,
                    Vector::ZERO,
                    b.shape.as_ref(),
                    options,
                ) else {
                    continue;
                };
                // Overlapping at the start: blocking only if the contact faces up (a part on
                // top), not across (a neighbour it slides along). Contact normals are reliable
                // where shape-cast normals of overlapping shapes are not.
                let blocks = hit.time_of_impact > 0.0
                    || matches!(query::contact(&lifted, a.shape.as_ref(), &b.pose, b.shape.as_ref(), 0.0), Ok(Some(c)) if c.normal1.dot(up) > PUSH_COS);
                if blocks {
                    r.blocked_by[i].push(j);
                }
            }
        }
        r
    }
}
