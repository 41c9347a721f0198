//! The parts as the pictures draw them: convex solids with polygon faces, in world
//! coordinates. A box has its six faces, a cylinder 32 side facets and two caps, a hull (and a
//! mesh used by its convex hull) the faces of the hull, built as the physics engine builds it
//! ([`crate::scene::hull`]: dense point sets thinned). A mesh split into convex pieces gives
//! the pieces the physics engine uses ([`crate::scene::decompose`]: simplified first, and
//! within the scene's time limit), which order the painting; each is drawn as the mesh's own
//! surface inside it (its [`Skin`]), not as the piece, so the picture shows the mesh.

use super::skin::{Skin, decomposition};
use crate::scene::{Part, PartShape, Unbuilt};
use nalgebra::{Point3, Vector3};
use parry3d::math::Vector;
use std::time::Instant;

/// Facets of a drawn cylinder.
const CYLINDER_SIDES: usize = 32;

/// One convex piece of a part.
#[derive(Debug, Clone)]
pub struct Solid {
    /// Index of the part in the scene.
    pub part: usize,
    pub points: Vec<Vector3<f64>>,
    pub faces: Vec<Face>,
    /// What is drawn of the piece when it is a piece of a decomposed mesh: the mesh's surface
    /// inside it (`None`: its faces).
    pub skin: Option<Skin>,
}

/// A planar convex face: its corners (indices into the solid's points) counter-clockwise seen
/// from outside.
#[derive(Debug, Clone)]
pub struct Face {
    pub corners: Vec<usize>,
    /// Outward unit normal.
    pub normal: Vector3<f64>,
    /// A facet of a curved surface (a cylinder's side): drawn without an outline.
    pub smooth: bool,
}

impl Solid {
    pub fn centroid(&self) -> Vector3<f64> {
        let sum = self.points.iter().fold(Vector3::zeros(), |s, p| s + p);
        sum / self.points.len().max(1) as f64
    }

    /// The centre of a face.
    pub fn face_centre(&self, face: &Face) -> Vector3<f64> {
        let sum = face
            .corners
            .iter()
            .fold(Vector3::zeros(), |s, &i| s + self.points[i]);
        sum / face.corners.len().max(1) as f64
    }
}

/// A part whose mesh could not be split into convex pieces before the deadline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Late {
    /// Index of the part in the scene.
    pub part: usize,
}

/// The solids of every part, in scene order (a decomposed mesh gives several); splitting a mesh
/// into convex pieces stops once `deadline` has passed.
pub fn of_parts(parts: &[Part], deadline: Instant) -> Result<Vec<Solid>, Late> {
    let mut solids = Vec::new();
    for (i, p) in parts.iter().enumerate() {
        solids.extend(of_part(i, p, deadline).map_err(|_| Late { part: i })?);
    }
    Ok(solids)
}

/// A solid in its part's frame: its points and faces, and its skin.
pub(super) type Local = (Vec<Vector3<f64>>, Vec<Face>, Option<Skin>);

/// The solids of one part at its final pose.
pub(super) fn of_part(index: usize, part: &Part, deadline: Instant) -> Result<Vec<Solid>, Unbuilt> {
    let plain = |(points, faces)| (points, faces, None);
    let local: Vec<Local> = match &part.shape {
        PartShape::Box(size) => vec![plain(cuboid(size / 2.0))],
        PartShape::Cylinder { radius, height } => vec![plain(cylinder(*radius, *height))],
        PartShape::Hull(points) => hull(points).map(plain).into_iter().collect(),
        PartShape::Mesh {
            mesh,
            decompose: false,
        } => hull(&mesh.vertices).map(plain).into_iter().collect(),
        PartShape::Mesh {
            mesh,
            decompose: true,
        } => match decomposition(&mesh.vertices, &mesh.triangles, deadline) {
            Err(Unbuilt::Empty) => hull(&mesh.vertices).map(plain).into_iter().collect(),
            pieces => pieces?,
        },
    };
    let place = |p: &Vector3<f64>| (part.pose * Point3::from(*p)).coords;
    let turn = |faces: Vec<Face>| -> Vec<Face> {
        faces
            .into_iter()
            .map(|f| Face {
                normal: part.pose.rotation * f.normal,
                ..f
            })
            .collect()
    };
    Ok(local
        .into_iter()
        .map(|(points, faces, skin)| Solid {
            part: index,
            points: points.iter().map(place).collect(),
            faces: turn(faces),
            skin: skin.map(|s| s.placed(&part.pose)),
        })
        .collect())
}

pub(super) fn face(corners: Vec<usize>, normal: Vector3<f64>, smooth: bool) -> Face {
    Face {
        corners,
        normal,
        smooth,
    }
}

/// A box of half-extents `h` centred on the origin.
fn cuboid(h: Vector3<f64>) -> (Vec<Vector3<f64>>, Vec<Face>) {
    let points = (0..8)
        .map(|i| {
            let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
            Vector3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
        })
        .collect();
    let faces = vec![
        face(vec![0, 4, 6, 2], -Vector3::x(), false),
        face(vec![1, 3, 7, 5], Vector3::x(), false),
        face(vec![0, 1, 5, 4], -Vector3::y(), false),
        face(vec![2, 6, 7, 3], Vector3::y(), false),
        face(vec![0, 2, 3, 1], -Vector3::z(), false),
        face(vec![4, 5, 7, 6], Vector3::z(), false),
    ];
    (points, faces)
}

/// A cylinder along z centred on the origin: bottom ring, then top ring.
fn cylinder(radius: f64, height: f64) -> (Vec<Vector3<f64>>, Vec<Face>) {
    let n = CYLINDER_SIDES;
    let angle = |k: usize| std::f64::consts::TAU * k as f64 / n as f64;
    let mut points = Vec::with_capacity(2 * n);
    for z in [-height / 2.0, height / 2.0] {
        points.extend(
            (0..n).map(|k| Vector3::new(radius * angle(k).cos(), radius * angle(k).sin(), z)),
        );
    }
    let mut faces: Vec<Face> = (0..n)
        .map(|k| {
            let j = (k + 1) % n;
            let mid = (angle(k) + angle(k + 1)) / 2.0;
            face(
                vec![k, j, n + j, n + k],
                Vector3::new(mid.cos(), mid.sin(), 0.0),
                true,
            )
        })
        .collect();
    faces.push(face((0..n).rev().collect(), -Vector3::z(), false));
    faces.push(face((n..2 * n).collect(), Vector3::z(), false));
    (points, faces)
}

pub(super) fn to_parry(points: &[Point3<f64>]) -> Vec<Vector> {
    points
        .iter()
        .map(|p| Vector::new(p.x as f32, p.y as f32, p.z as f32))
        .collect()
}

/// The convex hull of `points` as the physics engine builds it, with its coplanar triangles
/// merged into faces; `None` for degenerate points (the scene reader has rejected those for
/// parts already).
fn hull(points: &[Point3<f64>]) -> Option<(Vec<Vector3<f64>>, Vec<Face>)> {
    let (shape, _) = crate::scene::hull(to_parry(points))?;
    let (vertices, triangles) = shape.as_convex_polyhedron()?.to_trimesh();
    faces_of_triangles(&vertices, &triangles)
}

/// Faces of a convex polyhedron given as triangles: triangles in one plane form one face,
/// its corners ordered around the face's centre.
pub(super) fn faces_of_triangles(
    vertices: &[Vector],
    triangles: &[[u32; 3]],
) -> Option<(Vec<Vector3<f64>>, Vec<Face>)> {
    let points: Vec<Vector3<f64>> = vertices
        .iter()
        .map(|v| Vector3::new(v.x as f64, v.y as f64, v.z as f64))
        .collect();
    if triangles.is_empty() {
        return None;
    }
    let (lo, hi) = points.iter().fold(
        (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN)),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    );
    let size = (hi - lo).norm().max(1e-9);
    let mut planes: Vec<(Vector3<f64>, f64, Vec<usize>)> = Vec::new();
    for t in triangles {
        let [a, b, c] = t.map(|i| points[i as usize]);
        let n = (b - a).cross(&(c - a));
        if n.norm() < 1e-12 * size * size {
            continue;
        }
        let n = n.normalize();
        let d = n.dot(&a);
        let found = planes
            .iter_mut()
            .find(|(m, e, _)| (m - n).norm() < 1e-3 && (e - d).abs() < 1e-4 * size);
        let corners = t.iter().map(|&i| i as usize);
        match found {
            Some((_, _, cs)) => cs.extend(corners),
            None => planes.push((n, d, corners.collect())),
        }
    }
    let faces = planes
        .into_iter()
        .map(|(normal, _, mut corners)| {
            corners.sort_unstable();
            corners.dedup();
            let centre =
                corners.iter().fold(Vector3::zeros(), |s, &i| s + points[i]) / corners.len() as f64;
            let u = (points[corners[0]] - centre).normalize();
            let v = normal.cross(&u);
            let angle = |i: &usize| {
                let p = points[*i] - centre;
                p.dot(&v).atan2(p.dot(&u))
            };
            corners.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
            face(corners, normal, false)
        })
        .collect();
    Some((points, faces))
}
