//! The shape a part is simulated with: its own shape, plus extra convex pieces where parry3d's
//! contacts would otherwise miss part of a face.
//!
//! parry3d builds a contact between polyhedra from the two touching faces, but keeps only the
//! first four vertices of a face (`ConvexPolyhedron::local_support_feature`). A many-sided
//! prism standing on its 100-gon then touches the ground along a sliver of its rim and tips
//! over. So every face with more than four vertices is cut into quadrilaterals around its
//! centre, each the base of a pyramid whose apex is the part's centroid; the part is simulated
//! as a compound of its hull and these pyramids. The pyramids lie inside the hull, so the
//! compound has the same surface; their contacts with one plane are merged by rapier into one
//! manifold of at most four well-spread points. Mass properties stay those of the real shape
//! (the pieces overlap), and the contact, support and blocking analysis uses the real shape.

use parry3d::math::{Pose, Vector};
use parry3d::shape::{ConvexPolyhedron, SharedShape};

/// Faces with more vertices than this lose contact points in parry3d.
const FEATURE_VERTICES: usize = 4;

/// The shape to simulate `shape` with (a clone of it when nothing is lost).
pub fn contact_shape(shape: &SharedShape) -> SharedShape {
    if let Some(hull) = shape.as_convex_polyhedron() {
        let pieces = face_pyramids(hull);
        if pieces.is_empty() {
            return shape.clone();
        }
        let mut all = vec![(Pose::IDENTITY, shape.clone())];
        all.extend(pieces.into_iter().map(|p| (Pose::IDENTITY, p)));
        return SharedShape::compound(all);
    }
    if let Some(compound) = shape.as_compound() {
        let mut all = Vec::new();
        let mut split = false;
        for (pose, piece) in compound.shapes() {
            all.push((*pose, piece.clone()));
            if let Some(hull) = piece.as_convex_polyhedron() {
                let pieces = face_pyramids(hull);
                split |= !pieces.is_empty();
                all.extend(pieces.into_iter().map(|p| (*pose, p)));
            }
        }
        if split {
            return SharedShape::compound(all);
        }
    }
    shape.clone()
}

/// Pyramids from the hull's centroid over quadrilaterals tiling each face with more than four
/// vertices (none when every face has four or fewer).
fn face_pyramids(hull: &ConvexPolyhedron) -> Vec<SharedShape> {
    let points = hull.points();
    let apex = points.iter().fold(Vector::ZERO, |s, p| s + *p) / points.len() as f32;
    let adjacent = hull.vertices_adj_to_face();
    let mut pieces = Vec::new();
    for face in hull.faces() {
        let n = face.num_vertices_or_edges as usize;
        if n <= FEATURE_VERTICES {
            continue;
        }
        let first = face.first_vertex_or_edge as usize;
        let mut ring: Vec<Vector> = adjacent[first..first + n]
            .iter()
            .map(|&v| points[v as usize])
            .collect();
        let centre = ring.iter().fold(Vector::ZERO, |s, p| s + *p) / n as f32;
        // Order the ring by angle around the face's centre (parry keeps it in order, but the
        // tiling must not depend on that).
        let u = (ring[0] - centre).normalize_or_zero();
        let v = face.normal.cross(u);
        ring.sort_by(|a, b| {
            let angle = |p: &Vector| (*p - centre).dot(v).atan2((*p - centre).dot(u));
            angle(a).total_cmp(&angle(b))
        });
        // Quadrilaterals (centre, three consecutive vertices); an odd ring's last one wraps
        // round onto the first, which only overlaps it.
        for k in (0..n).step_by(2) {
            let pts = [centre, ring[k], ring[(k + 1) % n], ring[(k + 2) % n], apex];
            if let Some(piece) = SharedShape::convex_hull(&pts) {
                pieces.push(piece);
            }
        }
    }
    pieces
}
