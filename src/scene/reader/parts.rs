//! A scene's parts: the `[[part]]` tables and the objects of a `[structure]` OBJ file, their
//! shapes (meshes read within the scene's time limit) and masses.

use super::{Clock, Reader};
use crate::scene::error::SceneError;
use crate::scene::mesh::{self, MeshData};
use crate::scene::mission::PartKeys;
use crate::scene::{LocationKind, MAX_PARTS, Part, PartShape};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::PathBuf;
use toml::Spanned;

/// `[structure] obj = "file.obj"`: every named object of the OBJ file is a part.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawStructure {
    obj: Spanned<String>,
    density: Option<Spanned<f64>>,
    friction: Option<Spanned<f64>>,
    #[serde(default)]
    decompose: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPart {
    name: Spanned<String>,
    shape: Option<Spanned<RawShape>>,
    position: Option<Spanned<[f64; 3]>>,
    /// Roll, pitch, yaw in degrees (rotation about fixed x, then y, then z).
    rotation: Option<Spanned<[f64; 3]>>,
    mass: Option<Spanned<f64>>,
    density: Option<Spanned<f64>>,
    friction: Option<Spanned<f64>>,
    grip: Option<Spanned<[f64; 3]>>,
    stock: Option<Spanned<u32>>,
    assembly_location: Option<Spanned<u32>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
pub(super) enum RawShape {
    Box([f64; 3]),
    Cylinder {
        radius: f64,
        height: f64,
    },
    Hull(Vec<[f64; 3]>),
    Mesh {
        file: String,
        object: Option<String>,
        #[serde(default)]
        decompose: bool,
    },
}

/// A part's mass as the scene gives it, resolved once its shape is known.
#[derive(Clone, Copy)]
enum MassSpec {
    Mass(f64),
    Density(f64),
}

impl Reader<'_> {
    /// The parts, and the spans of their name, stock and assembly-location keys.
    pub(super) fn parts(
        &self,
        structure: Option<RawStructure>,
        raw: Vec<RawPart>,
        kinds: &HashMap<u32, LocationKind>,
        site: bool,
        clock: Clock,
    ) -> Result<(Vec<Part>, Vec<PartKeys>), SceneError> {
        // Parts of the OBJ structure first (in file order), then the listed ones not in it.
        let mut from_obj: Vec<(String, MeshData)> = Vec::new();
        let (mut density, mut friction, mut decompose) = (MassSpec::Density(1000.0), 0.6, false);
        if let Some(s) = &structure {
            let path = self.dir.join(s.obj.get_ref());
            from_obj = mesh::read_obj_objects(&path, clock.deadline)
                .map_err(|e| self.mesh_error(e, s.obj.span(), "", &path, clock))?;
            if let Some(d) = &s.density {
                density = MassSpec::Density(self.number(d, "density", 1e-3, 1e6)?);
            }
            if let Some(f) = &s.friction {
                friction = self.number(f, "friction", 0.0, 10.0)?;
            }
            decompose = s.decompose;
        }
        // Each part's mass as given and the span its errors point at, resolved at the end.
        let obj_span = structure.as_ref().map_or(0..0, |s| s.obj.span());
        let mut parts: Vec<Part> = Vec::new();
        let mut masses: Vec<(MassSpec, std::ops::Range<usize>)> = Vec::new();
        let mut spans: Vec<PartKeys> = Vec::new();
        for (name, mesh) in from_obj {
            self.check_name("part", &name, obj_span.clone())?;
            let centre = mesh.centroid();
            let hull = PartShape::Mesh {
                mesh: mesh.translated(-centre.coords),
                decompose,
            };
            let pose = Isometry3::from_parts(
                Translation3::from(centre.coords),
                UnitQuaternion::identity(),
            );
            parts.push(Part {
                name,
                shape: hull,
                pose,
                mass: 0.0,
                friction,
                grip: None,
                stock: None,
                assembly_location: None,
                span: Some(obj_span.clone()),
            });
            masses.push((density, obj_span.clone()));
            spans.push(PartKeys {
                name: obj_span.clone(),
                stock: None,
                assembly_location: None,
            });
        }
        let obj_count = parts.len();
        if obj_count > MAX_PARTS {
            let code = "aerie::scene::too_many_parts";
            return self.too_many(code, obj_span, "parts (objects of the OBJ file)", MAX_PARTS);
        }
        // Each name's part (the first of a name the OBJ file repeats, as a scan would find).
        let mut named: HashMap<String, usize> = HashMap::with_capacity(obj_count + raw.len());
        for (i, part) in parts.iter().enumerate() {
            named.entry(part.name.clone()).or_insert(i);
        }
        for p in raw {
            let name = p.name.get_ref().clone();
            self.check_name("part", &name, p.name.span())?;
            let index = named.get(&name).copied();
            if index.is_none() && parts.len() == MAX_PARTS {
                let code = "aerie::scene::too_many_parts";
                return self.too_many(code, p.name.span(), "parts", MAX_PARTS);
            }
            let what = format!("part `{name}`");
            if index.is_some_and(|i| i >= obj_count) {
                return self.err(p.name.span(), format!("{what} is defined twice"));
            }
            let (mut mass, span) = match (index, &p.shape) {
                (Some(i), _) => masses[i].clone(),
                (None, Some(shape)) => (density, shape.span()),
                (None, None) => (density, p.name.span()),
            };
            let mut part = match (index, &p.shape) {
                (Some(_), Some(shape)) => return self.err(shape.span(), format!("{what} comes from the structure's OBJ file and cannot have a `shape` too")),
                (Some(i), None) => parts[i].clone(),
                (None, None) => return self.err(p.name.span(), format!("{what} has no `shape` (and no object of that name in a `[structure]` OBJ file)")),
                (None, Some(shape)) => Part {
                    name: name.clone(),
                    shape: self.shape(shape, &name, clock)?,
                    pose: Isometry3::identity(),
                    mass: 0.0,
                    friction,
                    grip: None,
                    stock: None,
                    assembly_location: None,
                    span: None,
                },
            };
            part.span = Some(p.name.span());
            if let Some(pos) = &p.position {
                let pos = self.vector(pos, "position")?;
                part.pose.translation = Translation3::from(Vector3::from(pos));
            } else if index.is_none() {
                return self.err(p.name.span(), format!("{what} has no `position`"));
            }
            if let Some(rotation) = &p.rotation {
                let [r, pi, y] = self.vector(rotation, "rotation")?;
                part.pose.rotation = UnitQuaternion::from_euler_angles(
                    r.to_radians(),
                    pi.to_radians(),
                    y.to_radians(),
                );
            }
            mass = match (&p.mass, &p.density) {
                (Some(m), Some(_)) => {
                    return self.err(
                        m.span(),
                        format!("{what} gives both `mass` and `density`; keep one"),
                    );
                }
                (Some(m), None) => MassSpec::Mass(self.number(m, "mass", 1e-6, 1e6)?),
                (None, Some(d)) => MassSpec::Density(self.number(d, "density", 1e-3, 1e6)?),
                (None, None) => mass,
            };
            if let Some(f) = &p.friction {
                part.friction = self.number(f, "friction", 0.0, 10.0)?;
            }
            if let Some(g) = &p.grip {
                let g = self.vector(g, "grip")?;
                part.grip = Some(Point3::from(g));
            }
            if let Some(key) = p.stock.as_ref().or(p.assembly_location.as_ref())
                && site
            {
                return self.err(
                    key.span(),
                    format!("{what}: `[site]` generates the stock and assembly locations; remove this key or the `[site]` table"),
                );
            }
            if let Some(s) = &p.stock {
                part.stock = Some(self.location_ref(s, kinds, LocationKind::Stock, &what)?);
            }
            if let Some(a) = &p.assembly_location {
                part.assembly_location =
                    Some(self.location_ref(a, kinds, LocationKind::Assembly, &what)?);
            }
            let keys = PartKeys {
                name: p.name.span(),
                stock: p.stock.as_ref().map(Spanned::span),
                assembly_location: p.assembly_location.as_ref().map(Spanned::span),
            };
            match index {
                Some(i) => {
                    parts[i] = part;
                    masses[i] = (mass, span);
                    spans[i] = keys;
                }
                None => {
                    named.insert(name, parts.len());
                    parts.push(part);
                    masses.push((mass, span));
                    spans.push(keys);
                }
            }
        }
        for (part, (mass, span)) in parts.iter_mut().zip(masses) {
            let points = match &part.shape {
                PartShape::Hull(points) => &points[..],
                PartShape::Mesh { mesh, .. } => &mesh.vertices[..],
                PartShape::Box(_) | PartShape::Cylinder { .. } => &[],
            };
            let far = points
                .iter()
                .flat_map(|p| p.iter())
                .fold(0.0, |m: f64, c| m.max(c.abs()));
            if far > 1e7 {
                return self.err(
                    span,
                    format!(
                        "part `{}`: its shape has a point {far:e} m from its origin, beyond the 1e7 m coordinates may reach",
                        part.name
                    ),
                );
            }
            let volume = part.shape.volume();
            if !(volume.is_finite() && volume > 0.0) {
                return self.err(
                    span,
                    format!(
                        "part `{}`: its shape has no volume (flat or empty)",
                        part.name
                    ),
                );
            }
            part.mass = match mass {
                MassSpec::Mass(m) => m,
                MassSpec::Density(d) => d * volume,
            };
        }
        Ok((parts, spans))
    }

    fn shape(
        &self,
        shape: &Spanned<RawShape>,
        name: &str,
        clock: Clock,
    ) -> Result<PartShape, SceneError> {
        let bad = |m: String| self.err(shape.span(), format!("part `{name}`: {m}"));
        match shape.get_ref() {
            RawShape::Box(size) => {
                if size.iter().any(|s| !s.is_finite() || *s <= 0.0 || *s > 1e4) {
                    return bad(format!("box sizes {size:?} must be positive metres"));
                }
                Ok(PartShape::Box(Vector3::from(*size)))
            }
            RawShape::Cylinder { radius, height } => {
                if [radius, height]
                    .iter()
                    .any(|s| !s.is_finite() || **s <= 0.0 || **s > 1e4)
                {
                    return bad(format!(
                        "cylinder radius {radius} and height {height} must be positive metres"
                    ));
                }
                Ok(PartShape::Cylinder {
                    radius: *radius,
                    height: *height,
                })
            }
            RawShape::Hull(points) => {
                if points.len() < 4 || points.iter().flatten().any(|c| !c.is_finite()) {
                    return bad("a hull needs at least 4 finite points".into());
                }
                Ok(PartShape::Hull(
                    points.iter().map(|p| Point3::from(*p)).collect(),
                ))
            }
            RawShape::Mesh {
                file,
                object,
                decompose,
            } => {
                let path: PathBuf = self.dir.join(file);
                let mesh =
                    mesh::read_mesh(&path, object.as_deref(), clock.deadline).map_err(|e| {
                        self.mesh_error(e, shape.span(), &format!("part `{name}`: "), &path, clock)
                    })?;
                Ok(PartShape::Mesh {
                    mesh,
                    decompose: *decompose,
                })
            }
        }
    }
}
