//! Part volumes (`PartShape::volume`, what a part's mass is computed from when the scene gives a
//! density): each shape's, meshes wound either way; and a mesh split into convex pieces
//! (`decompose = true`) keeps its shape.

use crate::support::ring_obj;
use aerie::scene::PartShape;
use aerie::scene::mesh::MeshData;
use nalgebra::{Point3, Vector3};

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
        file: None,
    };
    let reversed = MeshData {
        vertices: corners.clone(),
        triangles: faces.iter().map(|[a, b, c]| [*a, *c, *b]).collect(),
        file: None,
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

/// A ring split into convex pieces keeps its hole: a peg standing in it, clear of the ring by
/// 15 cm all round, overlaps nothing and both stand. At 14,400 triangles the ring is split as
/// it is; at 160,000, from its simplified form (the planner's time limit on the split:
/// `tests/assembly/hardening.rs`).
#[test]
fn a_decomposition_keeps_the_hole() {
    for n in [120, 400] {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("ring.obj"), ring_obj(n)).unwrap();
        let text = "[[part]]\nname = \"ring\"\n\
             shape = { mesh = { file = \"ring.obj\", decompose = true } }\n\
             position = [0.0, 0.0, 0.1]\nmass = 2.0\n\
             [[part]]\nname = \"peg\"\nshape = { cylinder = { radius = 0.05, height = 0.4 } }\n\
             position = [0.0, 0.0, 0.2]\n";
        let scene = aerie::scene::parse(text, "s.toml", dir.path()).unwrap();
        let planned =
            aerie::assembly::plan(&scene).unwrap_or_else(|e| panic!("{n} x {}: {e}", n / 2));
        assert_eq!(planned.plan.operations.len(), 2);
    }
}
