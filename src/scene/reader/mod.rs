//! The raw TOML form of a scene (serde, with spans) and its validation into a [`Scene`]: the
//! scene's own keys, its ground and `[planner]` settings here; its parts (shapes, meshes and
//! masses) in `parts`, its locations and UAVs in `places` (the generated `[site]` and
//! `[fleet]` are `scene::site`'s).

mod parts;
mod places;

use super::error::{SceneError, input_error, limit_error};
use super::mesh::MeshError;
use super::mission::{Origin, Spans};
use super::site::{RawFleet, RawSite};
use super::{AssemblySettings, Direction, Durations, Ground, LocationKind, Scene};
use crate::error::InputError;
use crate::memory::{self, MemoryLimit};
use parts::{RawPart, RawStructure};
use places::{RawLocation, RawUav};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::Path;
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

    /// The error of a scene that lists more UAVs or parts than are planned ([`super::MAX_FLEET`],
    /// [`super::MAX_PARTS`]), at the first one past the limit (`code`: `aerie::scene::too_many_uavs`
    /// or `aerie::scene::too_many_parts`).
    pub(super) fn too_many<T>(
        &self,
        code: &'static str,
        span: std::ops::Range<usize>,
        what: &str,
        max: usize,
    ) -> Result<T, SceneError> {
        let message = format!("more than {max} {what}: a scene may list at most {max}");
        let error = InputError::new(code, self.file, self.text, span, message);
        Err(SceneError::Input(Box::new(error)))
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
            e => input_error(self.file, self.text, span, format!("{whose}{e}")),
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
}
