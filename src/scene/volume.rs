//! Volumes of part shapes, from which a part given by density gets its mass.

use super::PartShape;
use super::mesh::MeshData;
use nalgebra::Point3;
use parry3d::mass_properties::MassProperties;
use parry3d::math::Pose;
use parry3d::math::Vector;
use parry3d::shape::{ConvexPolyhedron, SharedShape};
use parry3d::transformation::vhacd::{VHACD, VHACDParameters};
use std::collections::{HashMap, HashSet};
use std::time::Instant;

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
    let (lo, hi) = bounds(&points);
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

/// The corners of the points' bounding box.
fn bounds(points: &[Vector]) -> (Vector, Vector) {
    points.iter().fold(
        (Vector::splat(f32::MAX), Vector::splat(f32::MIN)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    )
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

/// Meshes of more triangles than this are simplified (see [`simplified`]) before their convex
/// decomposition, which cannot be interrupted: its cost grows with the triangles it is given
/// (about 3 s for 250,000 on a loaded 2-core machine, 0.9 s for 22,500).
const MAX_DECOMPOSED_TRIANGLES: usize = 50_000;

/// Why a convex decomposition was not built.
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum Unbuilt {
    /// The deadline passed.
    Late,
    /// The mesh gave no convex piece (flat, open or empty).
    Empty,
}

/// A mesh split into convex pieces by parry3d's VHACD (64 voxels across), each piece the hull
/// of the mesh's own surface inside it. A mesh of more than [`MAX_DECOMPOSED_TRIANGLES`] is
/// first [`simplified`], which bounds the one step that cannot be interrupted; the deadline is
/// checked before and after that step and between the pieces.
pub(crate) fn decompose(
    points: &[Vector],
    triangles: &[[u32; 3]],
    deadline: Instant,
) -> Result<SharedShape, Unbuilt> {
    let late = || Instant::now() > deadline;
    if late() {
        return Err(Unbuilt::Late);
    }
    let (points, triangles) = simplified(points, triangles, MAX_DECOMPOSED_TRIANGLES);
    if late() {
        return Err(Unbuilt::Late);
    }
    let vhacd = VHACD::decompose(&VHACDParameters::default(), &points, &triangles, true);
    let mut pieces = Vec::new();
    for part in vhacd.voxel_parts() {
        if late() {
            return Err(Unbuilt::Late);
        }
        let (vertices, indices) = part.compute_exact_convex_hull(&points, &triangles);
        if let Some(convex) = SharedShape::convex_mesh(vertices, &indices) {
            pieces.push((Pose::IDENTITY, convex));
        }
    }
    if pieces.is_empty() {
        return Err(Unbuilt::Empty);
    }
    Ok(SharedShape::compound(pieces))
}

/// The mesh with at most `max` triangles (as given when it has no more): its vertices merged
/// per cell of the finest grid that brings it there (cells of 1/256 of its extent, doubled as
/// needed; the decomposition's voxels are 1/64), the triangles that collapse or repeat dropped.
pub(crate) fn simplified(
    points: &[Vector],
    triangles: &[[u32; 3]],
    max: usize,
) -> (Vec<Vector>, Vec<[u32; 3]>) {
    let (lo, hi) = bounds(points);
    let mut cell = (hi - lo).max_element() / 256.0;
    if triangles.len() <= max || !(cell.is_finite() && cell > 0.0) {
        return (points.to_vec(), triangles.to_vec());
    }
    loop {
        let mut index: HashMap<[i64; 3], u32> = HashMap::new();
        let mut kept = Vec::new();
        let merged: Vec<u32> = points
            .iter()
            .map(|p| {
                let key = ((*p - lo) / cell).to_array().map(|c| c.floor() as i64);
                *index.entry(key).or_insert_with(|| {
                    kept.push(*p);
                    (kept.len() - 1) as u32
                })
            })
            .collect();
        let mut seen = HashSet::new();
        let kept_triangles: Vec<[u32; 3]> = triangles
            .iter()
            .filter_map(|t| {
                let [a, b, c] = t.map(|i| merged.get(i as usize).copied());
                let t = [a?, b?, c?];
                let distinct = t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
                // The same triangle, whichever corner it starts from, is kept once.
                let first = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
                let key = [t[first], t[(first + 1) % 3], t[(first + 2) % 3]];
                (distinct && seen.insert(key)).then_some(t)
            })
            .collect();
        if kept_triangles.len() <= max {
            return (kept, kept_triangles);
        }
        cell *= 2.0;
    }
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
