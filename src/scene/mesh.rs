//! Small readers for the two mesh formats CAD tools export: Wavefront OBJ (vertices, faces,
//! named objects `o NAME`) and STL (binary or ASCII). Only geometry is read: parts are used by
//! their convex hull or a convex decomposition, so normals, texture coordinates and materials
//! are skipped. No crate is used: the formats are a few lines each, and the crates available
//! read far more (materials, textures) than a part list needs.

use nalgebra::{Point3, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How often (in lines or triangles) the readers look at the clock.
const CLOCK_EVERY: usize = 1 << 14;

/// Vertices and triangles of one mesh (indices into `vertices`).
#[derive(Debug, Clone, Default)]
pub struct MeshData {
    pub vertices: Vec<Point3<f64>>,
    pub triangles: Vec<[u32; 3]>,
    /// The file it was read from (for messages); `None` for a mesh built in code.
    pub file: Option<PathBuf>,
}

impl MeshData {
    /// The mean of the vertices.
    pub fn centroid(&self) -> Point3<f64> {
        let sum = self
            .vertices
            .iter()
            .fold(Vector3::zeros(), |s, v| s + v.coords);
        Point3::from(sum / self.vertices.len().max(1) as f64)
    }

    pub fn translated(mut self, by: Vector3<f64>) -> Self {
        self.vertices.iter_mut().for_each(|v| *v += by);
        self
    }
}

/// Why a mesh was not read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MeshError {
    /// The deadline (the scene's `time_limit`) passed while reading it: a limit, not a fault
    /// of the file.
    Late,
    /// The file cannot be read or is no mesh; the message says where (`line:column: ...`).
    Invalid(String),
}

impl From<String> for MeshError {
    fn from(message: String) -> MeshError {
        MeshError::Invalid(message)
    }
}

impl MeshError {
    /// The message of an invalid mesh rewritten by `f` (to say which file); `Late` stays.
    fn context(self, f: impl FnOnce(String) -> String) -> MeshError {
        match self {
            MeshError::Invalid(m) => MeshError::Invalid(f(m)),
            MeshError::Late => MeshError::Late,
        }
    }
}

/// Stops a reader when the deadline has passed.
fn in_time(deadline: Option<Instant>) -> Result<(), MeshError> {
    match deadline {
        Some(d) if Instant::now() > d => Err(MeshError::Late),
        _ => Ok(()),
    }
}

/// The bytes of a mesh file, which must be a regular file (not a device or a pipe) under the
/// input size limit ([`crate::input`]).
fn read_file(path: &Path) -> Result<Vec<u8>, MeshError> {
    crate::input::read(path).map_err(|e| MeshError::Invalid(e.to_string()))
}

/// Reads a mesh file (`.obj` or `.stl`); with `object`, only that named OBJ object. Reading
/// stops with an error once `deadline` has passed.
pub fn read_mesh(
    path: &Path,
    object: Option<&str>,
    deadline: Option<Instant>,
) -> Result<MeshData, MeshError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "obj" => {
            let objects = read_obj_objects(path, deadline)?;
            match object {
                None if objects.len() == 1 => {
                    Ok(objects.into_iter().next().map(|o| o.1).unwrap_or_default())
                }
                None => Err(MeshError::Invalid(format!(
                    "{} holds {} objects; name one with `object`",
                    path.display(),
                    objects.len()
                ))),
                Some(name) => objects
                    .into_iter()
                    .find(|o| o.0 == name)
                    .map(|o| o.1)
                    .ok_or_else(|| {
                        MeshError::Invalid(format!("{} has no object `{name}`", path.display()))
                    }),
            }
        }
        "stl" => {
            let bytes = read_file(path)?;
            let mesh = parse_stl(&bytes, deadline)
                .map_err(|e| e.context(|m| format!("{}: {m}", path.display())))?;
            Ok(MeshData {
                file: Some(path.to_path_buf()),
                ..mesh
            })
        }
        _ => Err(MeshError::Invalid(format!(
            "{}: unknown mesh format (expected .obj or .stl)",
            path.display()
        ))),
    }
}

/// Reads every named object of an OBJ file, in file order.
pub fn read_obj_objects(
    path: &Path,
    deadline: Option<Instant>,
) -> Result<Vec<(String, MeshData)>, MeshError> {
    let bytes = read_file(path)?;
    let text = String::from_utf8(bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    let objects =
        parse_obj(&text, deadline).map_err(|e| e.context(|m| format!("{}:{m}", path.display())))?;
    Ok(objects
        .into_iter()
        .map(|(name, mesh)| {
            let file = Some(path.to_path_buf());
            (name, MeshData { file, ..mesh })
        })
        .collect())
}

/// An object being read: its name, global vertex index to local index, its mesh.
type ObjObject = (String, HashMap<usize, u32>, MeshData);

/// Parses OBJ text into named objects; errors start with `line:column: `.
pub fn parse_obj(
    text: &str,
    deadline: Option<Instant>,
) -> Result<Vec<(String, MeshData)>, MeshError> {
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    let mut objects: Vec<ObjObject> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if n % CLOCK_EVERY == 0 {
            in_time(deadline)?;
        }
        let line = line.split('#').next().unwrap_or("");
        let mut words = line.split_whitespace();
        let at = |msg: String| format!("{}:1: {msg}", n + 1);
        match words.next() {
            Some("v") => {
                let c: Vec<f64> = words
                    .take(3)
                    .map(str::parse)
                    .collect::<Result<_, _>>()
                    .map_err(|e| at(format!("bad vertex: {e}")))?;
                if c.len() != 3 || c.iter().any(|x| !x.is_finite()) {
                    return Err(at("a vertex needs three finite coordinates".into()).into());
                }
                vertices.push(Point3::new(c[0], c[1], c[2]));
            }
            Some("o") | Some("g") => {
                let name = words.collect::<Vec<_>>().join(" ");
                if name.is_empty() {
                    return Err(at("an object needs a name".into()).into());
                }
                match objects.iter().position(|o| o.0 == name) {
                    Some(i) => {
                        let o = objects.remove(i);
                        objects.push(o);
                    }
                    None => objects.push((name, HashMap::new(), MeshData::default())),
                }
            }
            Some("f") => {
                if objects.is_empty() {
                    objects.push(("object".into(), HashMap::new(), MeshData::default()));
                }
                let Some((_, map, mesh)) = objects.last_mut() else {
                    continue;
                };
                let mut face = Vec::new();
                for w in words {
                    let i: i64 = w
                        .split('/')
                        .next()
                        .unwrap_or("")
                        .parse()
                        .map_err(|_| at(format!("bad face index `{w}`")))?;
                    let global = if i > 0 {
                        i as usize - 1
                    } else {
                        (vertices.len() as i64 + i).max(-1) as usize
                    };
                    if i == 0 || global >= vertices.len() {
                        return Err(at(format!("face index {i} refers to no vertex")).into());
                    }
                    let local = *map.entry(global).or_insert_with(|| {
                        mesh.vertices.push(vertices[global]);
                        (mesh.vertices.len() - 1) as u32
                    });
                    face.push(local);
                }
                if face.len() < 3 {
                    return Err(at("a face needs at least three vertices".into()).into());
                }
                for k in 1..face.len() - 1 {
                    mesh.triangles.push([face[0], face[k], face[k + 1]]);
                }
            }
            _ => {}
        }
    }
    let objects: Vec<(String, MeshData)> = objects
        .into_iter()
        .filter(|o| !o.2.triangles.is_empty())
        .map(|o| (o.0, o.2))
        .collect();
    if objects.is_empty() {
        return Err(MeshError::Invalid("1:1: no faces in the file".into()));
    }
    Ok(objects)
}

/// Parses binary or ASCII STL.
pub fn parse_stl(bytes: &[u8], deadline: Option<Instant>) -> Result<MeshData, MeshError> {
    let binary_len = |n: usize| 84 + 50 * n;
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() == binary_len(n) {
            let mut points = Vec::with_capacity(3 * n);
            for t in 0..n {
                if t % CLOCK_EVERY == 0 {
                    in_time(deadline)?;
                }
                let base = 84 + 50 * t + 12;
                for v in 0..3 {
                    let c = |k: usize| {
                        let o = base + 12 * v + 4 * k;
                        f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]])
                            as f64
                    };
                    points.push(Point3::new(c(0), c(1), c(2)));
                }
            }
            return from_triangle_soup(points, deadline);
        }
    }
    let text = std::str::from_utf8(bytes)
        .map_err(|_| "neither binary STL (size mismatch) nor ASCII STL".to_string())?;
    let mut points = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if n % CLOCK_EVERY == 0 {
            in_time(deadline)?;
        }
        let mut words = line.split_whitespace();
        if words.next() == Some("vertex") {
            let c: Vec<f64> = words
                .map(str::parse)
                .collect::<Result<_, _>>()
                .map_err(|e| format!("line {}: bad vertex: {e}", n + 1))?;
            if c.len() != 3 || c.iter().any(|x| !x.is_finite()) {
                return Err(MeshError::Invalid(format!(
                    "line {}: a vertex needs three finite coordinates",
                    n + 1
                )));
            }
            points.push(Point3::new(c[0], c[1], c[2]));
        }
    }
    from_triangle_soup(points, deadline)
}

/// Triangles given corner by corner (as STL does), with the corners shared between triangles
/// merged into one vertex (hashed by their exact coordinates).
fn from_triangle_soup(
    points: Vec<Point3<f64>>,
    deadline: Option<Instant>,
) -> Result<MeshData, MeshError> {
    if points.len() < 3 || !points.len().is_multiple_of(3) {
        return Err(MeshError::Invalid(format!(
            "{} vertices do not make whole triangles",
            points.len()
        )));
    }
    let mut index: HashMap<[u64; 3], u32> = HashMap::with_capacity(points.len() / 4);
    let mut vertices = Vec::new();
    let mut corners = Vec::with_capacity(points.len());
    for (k, p) in points.iter().enumerate() {
        if k % CLOCK_EVERY == 0 {
            in_time(deadline)?;
        }
        // +0.0 turns -0.0 into 0.0, so both hash alike.
        let key = [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
        corners.push(*index.entry(key).or_insert_with(|| {
            vertices.push(*p);
            (vertices.len() - 1) as u32
        }));
    }
    let triangles = corners
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();
    Ok(MeshData {
        vertices,
        triangles,
        file: None,
    })
}
