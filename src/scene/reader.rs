//! The raw TOML form of a scene (serde, with spans) and its validation into a [`Scene`].

use super::error::{SceneError, input_error, limit_error};
use super::mesh::{self, MeshData, MeshError};
use super::mission::{Origin, PartKeys, Spans};
use super::site::{RawFleet, RawSite};
use super::{
    AssemblySettings, Direction, Durations, Ground, Location, LocationKind, Part, PartShape, Scene,
    Uav,
};
use crate::memory::{self, MemoryLimit};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use toml::Spanned;

/// Reads a scene; with `mission`, also makes the mission's checks (`Scene::check_mission`).
/// Reading counts against the scene's `[planner] time_limit`: the scene records how long it took
/// ([`Scene::time_spent`]) and the assembly planner has what is left.
pub(super) fn read(text: &str, file: &str, dir: &Path, mission: bool) -> Result<Scene, SceneError> {
    let started = Instant::now();
    let raw: RawScene = toml::from_str(text).map_err(|e| {
        input_error(
            file,
            text,
            e.span().unwrap_or(0..0),
            e.message().to_string(),
        )
    })?;
    let reader = Reader {
        text,
        file,
        dir,
        started,
    };
    let (mut scene, spans) = reader.scene(raw)?;
    if mission {
        let origin = Origin {
            file,
            text,
            spans: &spans,
        };
        super::mission::check(&scene, Some(&origin))?;
    }
    scene.time_spent = started.elapsed();
    Ok(scene)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    name: Option<Spanned<String>>,
    gravity: Option<Spanned<f64>>,
    ground: Option<RawGround>,
    planner: Option<RawPlanner>,
    durations: Option<RawDurations>,
    site: Option<Spanned<RawSite>>,
    fleet: Option<Spanned<RawFleet>>,
    structure: Option<RawStructure>,
    #[serde(default)]
    location: Vec<RawLocation>,
    #[serde(default)]
    uav: Vec<RawUav>,
    #[serde(default)]
    part: Vec<RawPart>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGround {
    height: Option<Spanned<f64>>,
    friction: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlanner {
    contact_tolerance: Option<Spanned<f64>>,
    move_tolerance: Option<Spanned<f64>>,
    turn_tolerance: Option<Spanned<f64>>,
    sim_time: Option<Spanned<f64>>,
    max_checks: Option<Spanned<usize>>,
    time_limit: Option<Spanned<f64>>,
    max_memory: Option<Spanned<f64>>,
    directions: Option<Spanned<Vec<Spanned<String>>>>,
    solver_iterations: Option<Spanned<usize>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDurations {
    take_off: Spanned<f64>,
    pick: Spanned<f64>,
    assembly: Spanned<f64>,
    landing: Spanned<f64>,
    cooperative_pick: Spanned<f64>,
    cooperative_assembly: Spanned<f64>,
    battery_swap: Spanned<f64>,
}

/// `[structure] obj = "file.obj"`: every named object of the OBJ file is a part.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStructure {
    obj: Spanned<String>,
    density: Option<Spanned<f64>>,
    friction: Option<Spanned<f64>>,
    #[serde(default)]
    decompose: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLocation {
    id: Spanned<u32>,
    kind: Spanned<String>,
    position: Spanned<[f64; 3]>,
    area: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawUav {
    name: Spanned<String>,
    home: Spanned<u32>,
    payload: Spanned<f64>,
    speed: Spanned<f64>,
    battery: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPart {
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
enum RawShape {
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

pub(super) struct Reader<'a> {
    text: &'a str,
    file: &'a str,
    dir: &'a Path,
    /// When reading began: the scene's time limit counts from here.
    started: Instant,
}

/// When reading must stop: the scene's time limit counted from the start of reading.
#[derive(Clone, Copy)]
struct Clock {
    deadline: Option<Instant>,
    limit: f64,
}

impl Reader<'_> {
    pub(super) fn err<T>(
        &self,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> Result<T, SceneError> {
        Err(input_error(self.file, self.text, span, message))
    }

    /// The error of a mesh that did not read, at the key naming it (`whose`, such as "part
    /// `x`: ", starts the message): a limit error when the scene's time limit passed.
    fn mesh_error(
        &self,
        e: MeshError,
        span: std::ops::Range<usize>,
        whose: &str,
        path: &Path,
        clock: Clock,
    ) -> SceneError {
        match e {
            MeshError::Invalid(m) => input_error(self.file, self.text, span, format!("{whose}{m}")),
            MeshError::Late => limit_error(
                self.file,
                self.text,
                span,
                format!(
                    "{whose}the scene's time_limit = {} s was reached while reading the mesh {} \
                     (reading counts against `[planner] time_limit`: give a larger one)",
                    clock.limit,
                    path.display()
                ),
            ),
        }
    }

    /// A number that must be finite and within `lo..=hi`.
    pub(super) fn number(
        &self,
        value: &Spanned<f64>,
        key: &str,
        lo: f64,
        hi: f64,
    ) -> Result<f64, SceneError> {
        let v = *value.get_ref();
        if !v.is_finite() || v < lo || v > hi {
            // 1e-300 as such, not as 300 digits.
            let short = |x: f64| match x.abs() {
                a if a != 0.0 && !(1e-4..1e9).contains(&a) => format!("{x:e}"),
                _ => format!("{x}"),
            };
            return self.err(
                value.span(),
                format!("`{key}` = {} is out of range ({lo} to {hi})", short(v)),
            );
        }
        Ok(v)
    }

    /// Three coordinates that must be finite; 1e7 m covers site coordinates (UTM northings)
    /// as well as local frames.
    pub(super) fn vector(
        &self,
        value: &Spanned<[f64; 3]>,
        key: &str,
    ) -> Result<[f64; 3], SceneError> {
        let v = *value.get_ref();
        if v.iter().any(|c| !c.is_finite() || c.abs() > 1e7) {
            return self.err(
                value.span(),
                format!("`{key}` {v:?} must be finite and within 1e7"),
            );
        }
        Ok(v)
    }

    fn scene(&self, raw: RawScene) -> Result<(Scene, Spans), SceneError> {
        let gravity = match &raw.gravity {
            Some(g) => self.number(g, "gravity", 0.01, 1000.0)?,
            None => 9.81,
        };
        let ground = match raw.ground {
            Some(g) => Ground {
                height: match &g.height {
                    Some(h) => self.number(h, "height", -1e7, 1e7)?,
                    None => 0.0,
                },
                friction: match &g.friction {
                    Some(f) => self.number(f, "friction", 0.0, 10.0)?,
                    None => 0.8,
                },
            },
            None => Ground {
                height: 0.0,
                friction: 0.8,
            },
        };
        let assembly = self.assembly_settings(raw.planner)?;
        let durations = match &raw.durations {
            Some(d) => {
                let n = |v, key| self.number(v, key, 0.0, 1e6);
                Some(Durations {
                    take_off: n(&d.take_off, "take_off")?,
                    pick: n(&d.pick, "pick")?,
                    assembly: n(&d.assembly, "assembly")?,
                    landing: n(&d.landing, "landing")?,
                    cooperative_pick: n(&d.cooperative_pick, "cooperative_pick")?,
                    cooperative_assembly: n(&d.cooperative_assembly, "cooperative_assembly")?,
                    battery_swap: n(&d.battery_swap, "battery_swap")?,
                })
            }
            None => None,
        };
        let mut locations = self.locations(raw.location)?;
        if let (Some(site), false) = (&raw.site, locations.is_empty()) {
            return self.err(
                site.span(),
                "`[site]` generates every location: remove it or the `[[location]]` tables",
            );
        }
        let kinds: HashMap<u32, LocationKind> = locations.iter().map(|l| (l.id, l.kind)).collect();
        // Reading meshes is part of the work the time limit bounds.
        let clock = Clock {
            deadline: self
                .started
                .checked_add(Duration::from_secs_f64(assembly.time_limit)),
            limit: assembly.time_limit,
        };
        let (parts, part_spans) =
            self.parts(raw.structure, raw.part, &kinds, raw.site.is_some(), clock)?;
        if parts.is_empty() {
            return Err(SceneError::NoParts {
                file: self.file.to_string(),
            });
        }
        let fleet = raw
            .fleet
            .as_ref()
            .map(|f| Ok::<_, SceneError>((self.fleet_rule(f.get_ref())?, f)))
            .transpose()?;
        let mut scene = Scene {
            file: self.file.to_string(),
            text: self.text.to_string(),
            name: match raw.name {
                Some(n) => {
                    self.check_name("scene", n.get_ref(), n.span())?;
                    n.into_inner()
                }
                None => "scene".into(),
            },
            gravity,
            ground,
            assembly,
            durations,
            locations: Vec::new(),
            uavs: Vec::new(),
            parts,
            time_spent: Duration::ZERO,
        };
        if let Some(site) = &raw.site {
            let rule = self.site_rule(site.get_ref())?;
            let default_homes = fleet.as_ref().map_or(raw.uav.len(), |(f, _)| f.count);
            scene.generate_site(&rule, rule.homes.unwrap_or(default_homes));
            locations = std::mem::take(&mut scene.locations);
        }
        let kinds: HashMap<u32, LocationKind> = locations.iter().map(|l| (l.id, l.kind)).collect();
        let uav_spans: Vec<_> = raw.uav.iter().map(|u| u.name.span()).collect();
        scene.uavs = match fleet {
            Some((_, f)) if !raw.uav.is_empty() => {
                return self.err(
                    f.span(),
                    "`[fleet]` generates every UAV: remove it or the `[[uav]]` tables",
                );
            }
            Some((rule, f)) => match rule.uavs(&locations) {
                Some(uavs) => uavs,
                None => {
                    let homes = kinds.values().filter(|k| **k == LocationKind::Home).count();
                    return self.err(
                        f.get_ref().count.span(),
                        format!(
                            "`[fleet]` asks for {} UAVs but the scene has {homes} homes",
                            rule.count
                        ),
                    );
                }
            },
            None => self.uavs(raw.uav, &kinds)?,
        };
        scene.locations = locations;
        let fleet_span = raw.fleet.as_ref().map(|f| f.span());
        let spans = Spans {
            parts: part_spans,
            uavs: match fleet_span {
                Some(span) => vec![span; scene.uavs.len()],
                None => uav_spans,
            },
        };
        Ok((scene, spans))
    }

    fn assembly_settings(&self, raw: Option<RawPlanner>) -> Result<AssemblySettings, SceneError> {
        let mut s = AssemblySettings::default();
        let Some(p) = raw else { return Ok(s) };
        if let Some(v) = &p.contact_tolerance {
            s.contact_tolerance = self.number(v, "contact_tolerance", 1e-6, 0.1)?;
        }
        if let Some(v) = &p.move_tolerance {
            s.move_tolerance = self.number(v, "move_tolerance", 1e-4, 1.0)?;
        }
        if let Some(v) = &p.turn_tolerance {
            s.turn_tolerance = self.number(v, "turn_tolerance", 0.01, 90.0)?;
        }
        if let Some(v) = &p.sim_time {
            s.sim_time = self.number(v, "sim_time", 0.05, 60.0)?;
        }
        if let Some(v) = &p.max_checks {
            if *v.get_ref() == 0 {
                return self.err(v.span(), "`max_checks` must be at least 1");
            }
            s.max_checks = *v.get_ref();
        }
        if let Some(v) = &p.time_limit {
            s.time_limit = self.number(v, "time_limit", 0.001, 1e6)?;
        }
        if let Some(v) = &p.max_memory {
            let mib = self.number(v, "max_memory", 1.0, memory::MAX_MIB as f64)?;
            s.max_memory = MemoryLimit::Bytes((mib * 1024.0 * 1024.0) as u64);
        }
        if let Some(v) = &p.solver_iterations {
            if !(1..=64).contains(v.get_ref()) {
                return self.err(v.span(), "`solver_iterations` must be between 1 and 64");
            }
            s.solver_iterations = *v.get_ref();
        }
        if let Some(names) = &p.directions {
            s.directions.clear();
            for name in names.get_ref() {
                let Some(d) = Direction::from_name(name.get_ref()) else {
                    return self.err(
                        name.span(),
                        format!(
                            "unknown direction `{}` (expected up, +x, -x, +y or -y)",
                            name.get_ref()
                        ),
                    );
                };
                if s.directions.contains(&d) {
                    return self.err(
                        name.span(),
                        format!("direction `{}` is listed twice", name.get_ref()),
                    );
                }
                s.directions.push(d);
            }
            if s.directions.is_empty() {
                return self.err(names.span(), "`directions` needs at least one direction");
            }
        }
        Ok(s)
    }

    fn locations(&self, raw: Vec<RawLocation>) -> Result<Vec<Location>, SceneError> {
        let mut seen = HashMap::new();
        let mut out = Vec::with_capacity(raw.len());
        for l in raw {
            let kind = match l.kind.get_ref().as_str() {
                "stock" => LocationKind::Stock,
                "assembly" => LocationKind::Assembly,
                "home" => LocationKind::Home,
                other => {
                    return self.err(
                        l.kind.span(),
                        format!(
                            "unknown location kind `{other}` (expected stock, assembly or home)"
                        ),
                    );
                }
            };
            if seen.insert(*l.id.get_ref(), ()).is_some() {
                return self.err(
                    l.id.span(),
                    format!("location {} is defined twice", l.id.get_ref()),
                );
            }
            let position = self.vector(&l.position, "position")?;
            if let Some(a) = &l.area {
                self.check_name("area", a.get_ref(), a.span())?;
            }
            out.push(Location {
                id: *l.id.get_ref(),
                kind,
                position: Vector3::from(position),
                area: l.area.map(Spanned::into_inner),
            });
        }
        Ok(out)
    }

    fn location_ref(
        &self,
        id: &Spanned<u32>,
        kinds: &HashMap<u32, LocationKind>,
        want: LocationKind,
        what: &str,
    ) -> Result<u32, SceneError> {
        match kinds.get(id.get_ref()) {
            None => self.err(
                id.span(),
                format!(
                    "{what} refers to location {}, which is not defined",
                    id.get_ref()
                ),
            ),
            Some(k) if *k != want => self.err(
                id.span(),
                format!(
                    "{what} refers to location {}, which is a {k:?} location, not a {want:?} one",
                    id.get_ref()
                ),
            ),
            Some(_) => Ok(*id.get_ref()),
        }
    }

    fn uavs(
        &self,
        raw: Vec<RawUav>,
        kinds: &HashMap<u32, LocationKind>,
    ) -> Result<Vec<Uav>, SceneError> {
        let mut out: Vec<Uav> = Vec::with_capacity(raw.len());
        for u in raw {
            self.check_name("UAV", u.name.get_ref(), u.name.span())?;
            if out.iter().any(|o| o.name == *u.name.get_ref()) {
                return self.err(
                    u.name.span(),
                    format!("UAV `{}` is defined twice", u.name.get_ref()),
                );
            }
            out.push(Uav {
                home: self.location_ref(
                    &u.home,
                    kinds,
                    LocationKind::Home,
                    &format!("UAV `{}`", u.name.get_ref()),
                )?,
                payload: self.number(&u.payload, "payload", 1e-6, 1e6)?,
                speed: self.number(&u.speed, "speed", 1e-6, 1e4)?,
                battery: self.number(&u.battery, "battery", 0.0, 1e12)?,
                name: u.name.into_inner(),
            });
        }
        Ok(out)
    }

    /// The parts, and the spans of their name, stock and assembly-location keys.
    fn parts(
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
        for p in raw {
            let name = p.name.get_ref().clone();
            self.check_name("part", &name, p.name.span())?;
            let index = parts.iter().position(|q| q.name == name);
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

    /// Names (of the scene, its parts, UAVs and areas) go into the plan's XML, the mission's
    /// files and the summaries printed on a terminal: no control characters, and none of the
    /// invisible ones that reorder or hide the text around them ([`crate::input::invisible`]:
    /// a bidirectional override would show `Box001` for another name).
    fn check_name(
        &self,
        what: &str,
        name: &str,
        span: std::ops::Range<usize>,
    ) -> Result<(), SceneError> {
        let hidden = |c: char| c.is_control() || crate::input::invisible(c);
        if name.trim().is_empty() || name.chars().any(hidden) {
            return self.err(
                span,
                format!(
                    "{what} name {name:?} must be printable text (no control or invisible characters), not blank"
                ),
            );
        }
        Ok(())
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
