//! The parts as the pictures draw them: convex solids with polygon faces, in world
//! coordinates. A box has its six faces, a cylinder 32 side facets and two caps, a hull (and a
//! mesh used by its convex hull) the faces of the hull, a mesh split into convex pieces the
//! pieces the physics engine uses (parry3d's convex decomposition).

use crate::scene::{Part, PartShape};
use nalgebra::{Point3, Vector3};
use parry3d::math::Vector as PVector;
use parry3d::shape::SharedShape;

/// Facets of a drawn cylinder.
const CYLINDER_SIDES: usize = 32;

/// One convex piece of a part.
#[derive(Debug, Clone)]
pub struct Solid {
    /// Index of the part in the scene.
    pub part: usize,
    pub points: Vec<Vector3<f64>>,
    pub faces: Vec<Face>,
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

/// The solids of every part, in scene order (a decomposed mesh gives several).
pub fn of_parts(parts: &[Part]) -> Vec<Solid> {
    parts
        .iter()
        .enumerate()
        .flat_map(|(i, p)| of_part(i, p))
        .collect()
}

/// The solids of one part at its final pose.
pub fn of_part(index: usize, part: &Part) -> Vec<Solid> {
    let local: Vec<(Vec<Vector3<f64>>, Vec<Face>)> = match &part.shape {
        PartShape::Box(size) => vec![cuboid(size / 2.0)],
        PartShape::Cylinder { radius, height } => vec![cylinder(*radius, *height)],
        PartShape::Hull(points) => hull(points).into_iter().collect(),
        PartShape::Mesh {
            mesh,
            decompose: false,
        } => hull(&mesh.vertices).into_iter().collect(),
        PartShape::Mesh {
            mesh,
            decompose: true,
        } => decomposition(&mesh.vertices, &mesh.triangles),
    };
    local
        .into_iter()
        .map(|(points, faces)| Solid {
            part: index,
            points: points
                .iter()
                .map(|p| (part.pose * Point3::from(*p)).coords)
                .collect(),
            faces: faces
                .into_iter()
                .map(|f| Face {
                    normal: part.pose.rotation * f.normal,
                    ..f
                })
                .collect(),
        })
        .collect()
}

fn face(corners: Vec<usize>, normal: Vector3<f64>, smooth: bool) -> Face {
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

/// The convex hull of `points` with its coplanar triangles merged into faces; `None` for
/// degenerate points (the scene reader has rejected those for parts already).
fn hull(points: &[Point3<f64>]) -> Option<(Vec<Vector3<f64>>, Vec<Face>)> {
    let pts: Vec<PVector> = points
        .iter()
        .map(|p| PVector::new(p.x as f32, p.y as f32, p.z as f32))
        .collect();
    if pts.len() < 4 {
        return None;
    }
    let (vertices, triangles) = parry3d::transformation::convex_hull(&pts);
    faces_of_triangles(&vertices, &triangles)
}

/// The convex pieces of a triangle mesh, as the physics engine decomposes it.
fn decomposition(
    points: &[Point3<f64>],
    triangles: &[[u32; 3]],
) -> Vec<(Vec<Vector3<f64>>, Vec<Face>)> {
    let pts: Vec<PVector> = points
        .iter()
        .map(|p| PVector::new(p.x as f32, p.y as f32, p.z as f32))
        .collect();
    let shape = SharedShape::convex_decomposition(&pts, triangles);
    let Some(compound) = shape.as_compound() else {
        return hull(points).into_iter().collect();
    };
    compound
        .shapes()
        .iter()
        .filter_map(|(pose, piece)| {
            let (v, t) = piece.as_convex_polyhedron()?.to_trimesh();
            let placed: Vec<PVector> = v.iter().map(|p| pose.transform_point(*p)).collect();
            faces_of_triangles(&placed, &t)
        })
        .collect()
}

/// Faces of a convex polyhedron given as triangles: triangles in one plane form one face,
/// its corners ordered around the face's centre.
fn faces_of_triangles(
    vertices: &[PVector],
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};

    fn part(shape: PartShape) -> Part {
        Part {
            name: "p".into(),
            shape,
            pose: Isometry3::from_parts(
                Translation3::new(1.0, 2.0, 3.0),
                UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2),
            ),
            mass: 1.0,
            friction: 0.5,
            grip: None,
            stock: None,
            assembly_location: None,
            span: None,
        }
    }

    /// Every face is planar, its normal points away from the solid's centre and its corners
    /// turn counter-clockwise seen from outside.
    fn check(solid: &Solid, faces: usize) {
        assert_eq!(solid.faces.len(), faces);
        let c = solid.centroid();
        for f in &solid.faces {
            let centre = solid.face_centre(f);
            assert!(f.normal.dot(&(centre - c)) > 0.0, "outward normal");
            for &i in &f.corners {
                assert!(
                    f.normal.dot(&(solid.points[i] - centre)).abs() < 1e-5,
                    "planar"
                );
            }
            let [a, b, d] = [0, 1, 2].map(|k| solid.points[f.corners[k]]);
            assert!(
                (b - a).cross(&(d - b)).dot(&f.normal) > 0.0,
                "counter-clockwise"
            );
        }
    }

    #[test]
    fn boxes_cylinders_and_hulls_have_their_faces() {
        let b = of_part(0, &part(PartShape::Box(Vector3::new(0.4, 0.2, 0.1))));
        check(&b[0], 6);
        // The pose turns the box by 90 degrees about z: its long side lies along y.
        let ys: Vec<f64> = b[0].points.iter().map(|p| p.y).collect();
        let span = ys.iter().cloned().fold(f64::MIN, f64::max)
            - ys.iter().cloned().fold(f64::MAX, f64::min);
        assert!((span - 0.4).abs() < 1e-9);
        let c = of_part(
            0,
            &part(PartShape::Cylinder {
                radius: 0.1,
                height: 0.3,
            }),
        );
        check(&c[0], CYLINDER_SIDES + 2);
        let corners: Vec<Point3<f64>> = (0..8)
            .map(|i| Point3::new((i & 1) as f64, ((i >> 1) & 1) as f64, (i >> 2) as f64))
            .collect();
        let h = of_part(0, &part(PartShape::Hull(corners)));
        check(&h[0], 6);
        assert!(
            h[0].faces.iter().all(|f| f.corners.len() == 4),
            "coplanar triangles merged"
        );
    }
}
