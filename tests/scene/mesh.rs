//! Mesh files (`aerie::scene::mesh`): OBJ objects with their own vertices, STL in ASCII and
//! binary alike, errors at their line, and the scene's deadline.

use aerie::scene::mesh::{MeshError, parse_obj, parse_stl};
use std::time::{Duration, Instant};

/// A binary STL file of these triangles (normals zero).
fn binary_stl(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut bin = vec![0u8; 80];
    bin.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        bin.extend([0f32; 3].iter().flat_map(|f| f.to_le_bytes()));
        for p in t {
            bin.extend(p.iter().flat_map(|f| f.to_le_bytes()));
        }
        bin.extend([0u8; 2]);
    }
    bin
}

#[test]
fn obj_objects_keep_their_own_vertices() {
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\no A\nf 1 2 3\nf 1 2 4\no B\nf 2/1 3/1 4/1\n";
    let objects = parse_obj(text, None).unwrap();
    assert_eq!(objects.len(), 2);
    assert_eq!(
        (
            objects[0].0.as_str(),
            objects[0].1.vertices.len(),
            objects[0].1.triangles.len()
        ),
        ("A", 4, 2)
    );
    assert_eq!(objects[1].1.vertices.len(), 3);
}

#[test]
fn obj_errors_name_the_line() {
    assert_eq!(
        parse_obj("v 0 0 0\nf 1 2 3\n", None).unwrap_err(),
        MeshError::Invalid("2:1: face index 2 refers to no vertex".into())
    );
    assert!(matches!(
        parse_obj("v 0 0 x\n", None).unwrap_err(),
        MeshError::Invalid(m) if m.starts_with("1:1: bad vertex")
    ));
}

#[test]
fn stl_ascii_and_binary_agree() {
    let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    let a = parse_stl(ascii.as_bytes(), None).unwrap();
    let b = parse_stl(
        &binary_stl(&[[[0., 0., 0.], [1., 0., 0.], [0., 1., 0.]]]),
        None,
    )
    .unwrap();
    assert_eq!(a.vertices, b.vertices);
    assert_eq!(a.triangles, b.triangles);
}

#[test]
fn stl_corners_shared_by_triangles_are_one_vertex() {
    // Two triangles of a square, given corner by corner; -0 and 0 are one coordinate.
    let soup = [
        [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.]],
        [[1., 0., 0.], [1., 1., 0.], [-0.0, 1., 0.]],
    ];
    let mesh = parse_stl(&binary_stl(&soup), None).unwrap();
    assert_eq!(mesh.vertices.len(), 4);
    assert_eq!(mesh.triangles, [[0, 1, 2], [1, 3, 2]]);
    // The same in ASCII STL.
    let ascii: String = soup
        .iter()
        .map(|t| {
            let corners: String = t
                .iter()
                .map(|[x, y, z]| format!("vertex {x} {y} {z}\n"))
                .collect();
            format!("facet normal 0 0 1\nouter loop\n{corners}endloop\nendfacet\n")
        })
        .collect();
    let mesh = parse_stl(format!("solid s\n{ascii}endsolid s\n").as_bytes(), None).unwrap();
    assert_eq!(mesh.vertices.len(), 4);
    assert_eq!(mesh.triangles, [[0, 1, 2], [1, 3, 2]]);
}

#[test]
fn readers_stop_at_the_deadline() {
    let past = Some(Instant::now() - Duration::from_secs(1));
    let e = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", past).unwrap_err();
    assert_eq!(e, MeshError::Late);
    let triangle = [[[0., 0., 0.], [1., 0., 0.], [0., 1., 0.]]];
    assert_eq!(
        parse_stl(&binary_stl(&triangle), past).unwrap_err(),
        MeshError::Late
    );
    let ascii = "solid t\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendsolid t\n";
    assert_eq!(
        parse_stl(ascii.as_bytes(), past).unwrap_err(),
        MeshError::Late
    );
}
