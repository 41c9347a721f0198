//! Part volumes (`PartShape::volume`, what a part's mass is computed from when the scene gives a
//! density): each shape's, meshes wound either way.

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
