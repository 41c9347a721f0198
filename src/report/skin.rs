//! A mesh split into convex pieces, as the pictures draw it: the pieces the physics engine uses
//! ([`crate::scene::decompose`]: simplified first, within the scene's time limit) order the
//! painting, and each is drawn as the mesh's own surface inside it, its [`Skin`]: the mesh's
//! triangles (simplified for the picture, turned outward) that fall in the piece, and the edges
//! that show as lines (creases, open borders, the outline).

use super::solid::{Face, Local, face, faces_of_triangles, to_parry};
use crate::scene::{Unbuilt, decompose, simplified};
use nalgebra::{Isometry3, Point3, Vector3};
use parry3d::math::Vector;
use std::collections::HashMap;
use std::time::Instant;

/// Triangles of a decomposed mesh's drawn surface: a finer mesh is simplified to this many
/// (as the decomposition's input is), enough for a picture of a few hundred pixels.
const MAX_DRAWN_TRIANGLES: usize = 4096;

/// Two triangles of a drawn mesh meeting at more than this angle (cosine) have their edge
/// drawn as a line: 30 degrees.
const CREASE_COS: f64 = 0.866;

/// The triangles of a mesh inside one of its convex pieces, outward and drawn without outlines,
/// and the mesh's edges there that are drawn as lines where they show.
#[derive(Debug, Clone)]
pub struct Skin {
    pub points: Vec<Vector3<f64>>,
    pub triangles: Vec<Face>,
    pub edges: Vec<SkinEdge>,
}

/// An edge of a drawn mesh: between a triangle of this piece (normal `own`) and the triangle
/// across it (`other`; `None` at an open border of the mesh), which `shared` says is of the
/// same piece.
#[derive(Debug, Clone)]
pub struct SkinEdge {
    pub ends: [usize; 2],
    own: Vector3<f64>,
    other: Option<Vector3<f64>>,
    shared: bool,
}

impl SkinEdge {
    /// Whether the edge is drawn for a viewer for whom `facing` tells the triangles seen from
    /// outside: at a crease or an open border between triangles seen, and on the outline (a
    /// triangle seen beside one that is not). An edge between two pieces is drawn with the
    /// piece whose triangle is seen.
    pub fn shows(&self, facing: impl Fn(&Vector3<f64>) -> bool) -> bool {
        let own = facing(&self.own);
        let Some(other) = self.other else {
            return own;
        };
        let seen = facing(&other);
        let crease = self.own.dot(&other) < CREASE_COS;
        if self.shared {
            (own || seen) && (crease || own != seen)
        } else {
            own && (crease || !seen)
        }
    }
}

impl Skin {
    /// The skin moved from its part's frame to the part's pose.
    pub(super) fn placed(self, pose: &Isometry3<f64>) -> Skin {
        let turn = |n: Vector3<f64>| pose.rotation * n;
        Skin {
            points: self
                .points
                .iter()
                .map(|p| (pose * Point3::from(*p)).coords)
                .collect(),
            triangles: self
                .triangles
                .into_iter()
                .map(|f| Face {
                    normal: turn(f.normal),
                    ..f
                })
                .collect(),
            edges: self
                .edges
                .into_iter()
                .map(|e| SkinEdge {
                    own: turn(e.own),
                    other: e.other.map(turn),
                    ..e
                })
                .collect(),
        }
    }
}

/// The convex pieces of a triangle mesh as the physics engine decomposes it, each with the
/// mesh's surface inside it.
pub(super) fn decomposition(
    points: &[Point3<f64>],
    triangles: &[[u32; 3]],
    deadline: Instant,
) -> Result<Vec<Local>, Unbuilt> {
    let pts = to_parry(points);
    let shape = decompose(&pts, triangles, deadline)?;
    let compound = shape.as_compound().ok_or(Unbuilt::Empty)?;
    let pieces: Vec<(Vec<Vector3<f64>>, Vec<Face>)> = compound
        .shapes()
        .iter()
        .filter_map(|(pose, piece)| {
            let (v, t) = piece.as_convex_polyhedron()?.to_trimesh();
            let placed: Vec<Vector> = v.iter().map(|p| pose.transform_point(*p)).collect();
            faces_of_triangles(&placed, &t)
        })
        .collect();
    if pieces.is_empty() {
        return Err(Unbuilt::Empty);
    }
    let (drawn, drawn_triangles) = simplified(&pts, triangles, MAX_DRAWN_TRIANGLES);
    let drawn: Vec<Vector3<f64>> = drawn
        .iter()
        .map(|v| Vector3::new(v.x as f64, v.y as f64, v.z as f64))
        .collect();
    let skins = skins(&pieces, &drawn, &drawn_triangles);
    Ok(pieces
        .into_iter()
        .zip(skins)
        .map(|((points, faces), skin)| (points, faces, Some(skin)))
        .collect())
}

/// How far `p` lies outside a convex piece (negative inside): the largest distance past the
/// plane of one of its faces.
fn outside(piece: &(Vec<Vector3<f64>>, Vec<Face>), p: &Vector3<f64>) -> f64 {
    let (points, faces) = piece;
    faces
        .iter()
        .map(|f| f.normal.dot(&(p - points[f.corners[0]])))
        .fold(f64::MIN, f64::max)
}

/// The triangles turned alike: each connected patch so that neighbours cross their shared
/// edge in opposite directions, then turned outward (the volume it encloses positive). A mesh
/// file's own winding may be inconsistent; the picture needs outward normals to know which
/// triangles face the viewer.
fn oriented(points: &[Vector3<f64>], triangles: &[[u32; 3]]) -> Vec<[u32; 3]> {
    let key = |u: u32, v: u32| (u.min(v), u.max(v));
    let mut around: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (k, t) in triangles.iter().enumerate() {
        for e in 0..3 {
            around.entry(key(t[e], t[(e + 1) % 3])).or_default().push(k);
        }
    }
    let mut out = triangles.to_vec();
    let mut done = vec![false; out.len()];
    for first in 0..out.len() {
        if done[first] {
            continue;
        }
        done[first] = true;
        let mut patch = vec![first];
        let mut next = 0;
        while next < patch.len() {
            let t = out[patch[next]];
            next += 1;
            for e in 0..3 {
                let (u, v) = (t[e], t[(e + 1) % 3]);
                for &n in &around[&key(u, v)] {
                    if done[n] {
                        continue;
                    }
                    done[n] = true;
                    let m = out[n];
                    // Across the edge the neighbour must run v -> u.
                    if (0..3).any(|k| m[k] == u && m[(k + 1) % 3] == v) {
                        out[n] = [m[0], m[2], m[1]];
                    }
                    patch.push(n);
                }
            }
        }
        let volume: f64 = patch
            .iter()
            .map(|&k| {
                let [a, b, c] = out[k].map(|i| points[i as usize]);
                a.dot(&b.cross(&c))
            })
            .sum();
        if volume < 0.0 {
            patch
                .iter()
                .for_each(|&k| out[k] = [out[k][0], out[k][2], out[k][1]]);
        }
    }
    out
}

/// The mesh's triangles (turned outward, see [`oriented`]) shared out among the convex pieces,
/// each to the piece its centre lies deepest in, with the edges each piece draws.
fn skins(
    pieces: &[(Vec<Vector3<f64>>, Vec<Face>)],
    points: &[Vector3<f64>],
    triangles: &[[u32; 3]],
) -> Vec<Skin> {
    // Each kept triangle: its corners, its outward unit normal and its piece.
    let mut kept: Vec<([u32; 3], Vector3<f64>, usize)> = Vec::new();
    for t in oriented(points, triangles) {
        let [a, b, c] = t.map(|i| points[i as usize]);
        let Some(n) = (b - a).cross(&(c - a)).try_normalize(1e-18) else {
            continue;
        };
        let centre = (a + b + c) / 3.0;
        let piece = (0..pieces.len())
            .min_by(|&i, &j| outside(&pieces[i], &centre).total_cmp(&outside(&pieces[j], &centre)))
            .unwrap_or(0);
        kept.push((t, n, piece));
    }
    // The triangles on each side of every edge.
    let mut sides: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (k, (t, _, _)) in kept.iter().enumerate() {
        for e in 0..3 {
            let (u, v) = (t[e], t[(e + 1) % 3]);
            sides.entry((u.min(v), u.max(v))).or_default().push(k);
        }
    }
    let mut skins: Vec<Skin> = (0..pieces.len())
        .map(|_| Skin {
            points: Vec::new(),
            triangles: Vec::new(),
            edges: Vec::new(),
        })
        .collect();
    let mut local: Vec<HashMap<u32, usize>> = vec![HashMap::new(); pieces.len()];
    let mut at = |piece: usize, v: u32, skins: &mut Vec<Skin>| {
        *local[piece].entry(v).or_insert_with(|| {
            skins[piece].points.push(points[v as usize]);
            skins[piece].points.len() - 1
        })
    };
    for (t, n, piece) in &kept {
        let corners = t.iter().map(|&v| at(*piece, v, &mut skins)).collect();
        skins[*piece].triangles.push(face(corners, *n, true));
    }
    let mut edges: Vec<(&(u32, u32), &Vec<usize>)> = sides.iter().collect();
    edges.sort_unstable_by_key(|e| *e.0);
    for ((u, v), around) in edges {
        // An edge of one or two triangles; more (a non-manifold edge) is drawn per triangle.
        let pairs: Vec<(usize, Option<usize>)> = match around.as_slice() {
            [a] => vec![(*a, None)],
            [a, b] => vec![(*a, Some(*b)), (*b, Some(*a))],
            many => many.iter().map(|&a| (a, None)).collect(),
        };
        let mut drawn_shared = false;
        for (a, b) in pairs {
            let (_, own, piece) = kept[a];
            let shared = b.is_some_and(|b| kept[b].2 == piece);
            if shared && std::mem::replace(&mut drawn_shared, true) {
                continue;
            }
            let ends = [at(piece, *u, &mut skins), at(piece, *v, &mut skins)];
            skins[piece].edges.push(SkinEdge {
                ends,
                own,
                other: b.map(|b| kept[b].1),
                shared,
            });
        }
    }
    skins
}
