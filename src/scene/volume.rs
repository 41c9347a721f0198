//! Volumes of part shapes, from which a part given by density gets its mass.

use super::PartShape;
use super::mesh::MeshData;
use nalgebra::Point3;
use parry3d::mass_properties::MassProperties;
use parry3d::math::Vector;
use parry3d::shape::{ConvexPolyhedron, SharedShape};
use std::collections::HashMap;

impl PartShape {
    /// The volume in cubic metres; zero for a flat or degenerate shape. A hull, and a mesh used
    /// by its convex hull, count the hull's volume; a mesh split into convex pieces counts the
    /// volume its triangles enclose.
    pub fn volume(&self) -> f64 {
        match self {
            PartShape::Box(size) => size.x * size.y * size.z,
            PartShape::Cylinder { radius, height } => {
                std::f64::consts::PI * radius * radius * height
            }
            PartShape::Hull(points) => hull_volume(points),
            PartShape::Mesh {
                mesh,
                decompose: false,
            } => hull_volume(&mesh.vertices),
            PartShape::Mesh {
                mesh,
                decompose: true,
            } => enclosed_volume(mesh),
        }
    }
}

/// The volume of the convex hull, as the physics engine builds it (f32, see [`hull`]).
fn hull_volume(points: &[Point3<f64>]) -> f64 {
    let pts: Vec<Vector> = points
        .iter()
        .map(|p| Vector::new(p.x as f32, p.y as f32, p.z as f32))
        .collect();
    hull(pts).map_or(0.0, |(_, props)| props.mass() as f64)
}

/// Hulls of more points than this are built from a thinned set (see [`hull_points`]): parry3d's
/// hull takes 10 s for 90,000 points.
const MAX_HULL_POINTS: usize = 16_384;

/// The points to build a hull of: all of them up to [`MAX_HULL_POINTS`]; beyond, one per cell
/// of the coarsest grid (cells of 1/256 of the points' extent, doubled until few enough) that
/// keeps at most that many, the one farthest from the centre. The hull then lies within one
/// cell of the exact one.
fn hull_points(points: Vec<Vector>) -> Vec<Vector> {
    if points.len() <= MAX_HULL_POINTS {
        return points;
    }
    let (lo, hi) = points.iter().fold(
        (Vector::splat(f32::MAX), Vector::splat(f32::MIN)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let centre = (lo + hi) * 0.5;
    let mut cell = (hi - lo).max_element() / 256.0;
    loop {
        let mut kept: HashMap<[i64; 3], Vector> = HashMap::new();
        for p in &points {
            let key = ((*p - lo) / cell).to_array().map(|c| c.floor() as i64);
            let best = kept.entry(key).or_insert(*p);
            if (*p - centre).length_squared() > (*best - centre).length_squared() {
                *best = *p;
            }
        }
        if kept.len() <= MAX_HULL_POINTS {
            let mut thinned: Vec<([i64; 3], Vector)> = kept.into_iter().collect();
            thinned.sort_unstable_by_key(|k| k.0);
            return thinned.into_iter().map(|k| k.1).collect();
        }
        cell *= 2.0;
    }
}

/// The convex hull of `points` (thinned by [`hull_points`]) and its mass properties at unit
/// density, from the hull's own triangles: parry3d's for a `ConvexPolyhedron` are wrong for
/// dense hulls (6% off for 10,000 points on a sphere, 0 from about 16,000).
pub(crate) fn hull(points: Vec<Vector>) -> Option<(SharedShape, MassProperties)> {
    let (vertices, triangles) =
        parry3d::transformation::try_convex_hull(&hull_points(points)).ok()?;
    let props = MassProperties::from_trimesh(1.0, &vertices, &triangles);
    let polyhedron = ConvexPolyhedron::from_convex_mesh(vertices, &triangles)?;
    Some((SharedShape::new(polyhedron), props))
}

/// The volume a closed triangle mesh encloses (the divergence theorem: signed tetrahedra from
/// the origin), whichever way its triangles turn.
fn enclosed_volume(mesh: &MeshData) -> f64 {
    let signed: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize].coords);
            a.dot(&b.cross(&c)) / 6.0
        })
        .sum();
    signed.abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn volumes_of_each_shape() {
        let close = |a: f64, b: f64| (a - b).abs() < 1e-6 * b.max(1e-9);
        assert!(close(
            PartShape::Box(Vector3::new(0.1, 0.2, 0.3)).volume(),
            0.006
        ));
        let cylinder = PartShape::Cylinder {
            radius: 0.1,
            height: 0.5,
        };
        assert!(close(cylinder.volume(), std::f64::consts::PI * 0.005));
        // A unit cube as 8 corners and 12 triangles, wound either way.
        let corners: Vec<Point3<f64>> = (0..8)
            .map(|i| Point3::new((i & 1) as f64, ((i >> 1) & 1) as f64, (i >> 2) as f64))
            .collect();
        let faces = [
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        let mesh = MeshData {
            vertices: corners.clone(),
            triangles: faces.to_vec(),
        };
        let reversed = MeshData {
            vertices: corners.clone(),
            triangles: faces.iter().map(|[a, b, c]| [*a, *c, *b]).collect(),
        };
        for (mesh, decompose) in [(mesh.clone(), false), (mesh, true), (reversed, true)] {
            assert!(close(PartShape::Mesh { mesh, decompose }.volume(), 1.0));
        }
        assert!(close(PartShape::Hull(corners).volume(), 1.0));
        let flat = (0..4)
            .map(|i| Point3::new((i & 1) as f64, (i >> 1) as f64, 0.0))
            .collect();
        assert_eq!(PartShape::Hull(flat).volume(), 0.0);
    }
}
