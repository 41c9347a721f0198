//! A mission's output folder read back (`aerie report OUT_DIR`): its schedule.json,
//! assembly_plan.xml, allocation.json, problem.jshop and gantt.svg, checked against the scene
//! the mission flew (the files hold no part geometry, so the scene is given again). Each
//! failure names the file and the item: a file missing, a field malformed, a scene that is not
//! the mission's.

use super::{MissionView, UavFigures};
use crate::allocation::{self, Allocation, AllocationError, Model};
use crate::assembly::{AssemblyError, AssemblyPlan, xml};
use crate::scene::{Scene, SceneError};
use crate::syntax::{self, Diagnostics, Source, ast};
use crate::temporal::{Schedule, ScheduleError};
use miette::Diagnostic;
use serde_json::Value;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The files read, in order.
pub const FILES: [&str; 5] = [
    "schedule.json",
    "assembly_plan.xml",
    "allocation.json",
    "problem.jshop",
    "gantt.svg",
];

#[derive(Debug, Error, Diagnostic)]
pub enum ReportError {
    /// A file of the mission is not in the folder.
    #[error("{file}: not found")]
    #[diagnostic(
        code(aerie::report::missing),
        help("give the folder `aerie mission --out DIR` wrote (it writes {})", FILES.join(", "))
    )]
    Missing { file: String },

    /// A file could not be read.
    #[error("{file}: {error}")]
    #[diagnostic(code(aerie::report::io))]
    Io {
        file: String,
        #[source]
        error: crate::input::OsError,
    },

    /// The mission folder named is a file.
    #[error("{file}: not a folder: give the folder `aerie mission --out DIR` wrote")]
    #[diagnostic(code(aerie::report::io))]
    NotAFolder { file: String },

    /// schedule.json lacks a field the report is drawn from, or has it of another type.
    #[error("{file}: `{field}` is missing or not {expected}")]
    #[diagnostic(
        code(aerie::report::field),
        help(
            "a mission's schedule.json has `scene` and, for each UAV of `uavs`, `uav`, `parts`, \
              `busy`, `flight`, `idle` and `battery_used`: give the folder `aerie mission --out \
              DIR` wrote"
        )
    )]
    Field {
        file: String,
        /// Its path in the document: `scene`, `uavs[2].busy`.
        field: String,
        /// What it must be: `a number`, `a list of part names`.
        expected: &'static str,
    },

    /// gantt.svg is not an SVG document.
    #[error("{file}: not an SVG document (`<svg ...>...</svg>`)")]
    #[diagnostic(
        code(aerie::report::not_svg),
        help("gantt.svg is the Gantt chart `aerie mission --out DIR` writes: give its folder")
    )]
    NotSvg { file: String },

    /// problem.jshop does not place a location of the scene.
    #[error("{file}: no `(position {location} X Y Z)` fact places the scene's location {location}")]
    #[diagnostic(
        code(aerie::report::no_position),
        help("give the scene the mission was run on: `aerie report DIR --scene SCENE`")
    )]
    NoPosition { file: String, location: u32 },

    /// The mission's schedule was flown on another scene (by its name).
    #[error("{file}: the mission was flown on scene `{mission}`, not on `{scene}`")]
    #[diagnostic(
        code(aerie::report::other_scene),
        help("give the scene the mission was run on: `aerie report DIR --scene SCENE`")
    )]
    OtherScene {
        file: String,
        mission: String,
        scene: String,
    },

    /// The mission's UAVs are not the scene's fleet (made to the mission's size).
    #[error("{file}: the mission's UAVs are {}; the scene's fleet is {}", .mission.join(", "), .scene.join(", "))]
    #[diagnostic(
        code(aerie::report::other_fleet),
        help("give the scene the mission was run on: `aerie report DIR --scene SCENE`")
    )]
    OtherFleet {
        file: String,
        mission: Vec<String>,
        scene: Vec<String>,
    },

    /// The mission's assembly plan leaves a part of the scene out.
    #[error("{file}: the plan does not assemble the scene's part `{part}`")]
    #[diagnostic(
        code(aerie::report::part_not_assembled),
        help("give the scene the mission was run on: `aerie report DIR --scene SCENE`")
    )]
    PartNotAssembled { file: String, part: String },

    /// A location of the scene is elsewhere in the mission's problem.
    #[error(
        "{file}: location {location} is at ({}, {}, {}) in the mission, at ({}, {}, {}) in the scene",
        .mission[0], .mission[1], .mission[2], .scene[0], .scene[1], .scene[2]
    )]
    #[diagnostic(
        code(aerie::report::location_moved),
        help("give the scene the mission was run on: `aerie report DIR --scene SCENE`")
    )]
    LocationMoved {
        file: String,
        location: u32,
        mission: [f64; 3],
        scene: [f64; 3],
    },

    /// A UAV's home in the mission's problem is not its home in the scene.
    #[error(
        "{file}: {uav}'s home is {} in the mission, {scene} in the scene",
        .mission.map_or("not given".to_string(), |h| h.to_string())
    )]
    #[diagnostic(
        code(aerie::report::home_moved),
        help("give the scene the mission was run on: `aerie report DIR --scene SCENE`")
    )]
    HomeMoved {
        file: String,
        uav: String,
        /// The home the problem gives (`None`: no `(home U L)` fact).
        mission: Option<f64>,
        scene: u32,
    },

    /// The scene's time limit passed while a part's mesh was being split into convex pieces
    /// to draw it.
    #[error(
        "time_limit = {limit} s reached while splitting part `{part}`'s mesh into convex pieces to draw it"
    )]
    #[diagnostic(
        code(aerie::report::time_limit),
        help("give the scene a larger `[planner] time_limit`")
    )]
    Limit { part: String, limit: f64 },

    #[error(transparent)]
    #[diagnostic(transparent)]
    Schedule(#[from] ScheduleError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Assembly(#[from] AssemblyError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Allocation(#[from] AllocationError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Scene(#[from] SceneError),

    /// problem.jshop does not read as a JSHOP2 problem. Converted into [`crate::Error`], it
    /// becomes [`crate::Error::Jshop2`] (drawn with [`crate::syntax::render`]).
    #[error(transparent)]
    Jshop2(Diagnostics),
}

/// A mission's data, read back from its folder.
#[derive(Debug, Clone)]
pub struct Folder {
    /// The scene with the mission's fleet.
    pub scene: Scene,
    pub assembly: AssemblyPlan,
    pub allocation: Allocation,
    pub schedule: Schedule,
    pub uavs: Vec<UavFigures>,
    pub gantt: String,
    /// The files read.
    pub files: Vec<PathBuf>,
}

impl Folder {
    pub fn mission(&self) -> MissionView<'_> {
        MissionView {
            scene: &self.scene,
            assembly: &self.assembly,
            allocation: &self.allocation,
            schedule: &self.schedule,
            uavs: &self.uavs,
            gantt: &self.gantt,
        }
    }
}

fn text(dir: &Path, name: &str) -> Result<(String, String), ReportError> {
    let path = dir.join(name);
    let shown = path.display().to_string();
    match std::fs::read_to_string(&path) {
        Ok(t) => Ok((t, shown)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            Err(ReportError::Missing { file: shown })
        }
        Err(e) => Err(ReportError::Io {
            file: shown,
            error: e.into(),
        }),
    }
}

/// Reads the mission in `dir`, flown on `scene` (the fleet is made to the mission's size with
/// [`Scene::with_fleet`]).
pub fn folder(dir: &Path, scene: &Scene) -> Result<Folder, ReportError> {
    if std::fs::metadata(dir).is_ok_and(|m| !m.is_dir()) {
        return Err(ReportError::NotAFolder {
            file: dir.display().to_string(),
        });
    }
    let (schedule_text, schedule_file) = text(dir, FILES[0])?;
    let schedule = Schedule::from_json(&schedule_file, &schedule_text, 1)?;
    let (name, uavs) = figures(&schedule_file, &schedule_text)?;
    if name != scene.name {
        return Err(ReportError::OtherScene {
            file: schedule_file,
            mission: name,
            scene: scene.name.clone(),
        });
    }
    let scene = if schedule.rows.len() == scene.uavs.len() {
        scene.clone()
    } else {
        scene.with_fleet(schedule.rows.len())?
    };
    let fleet: Vec<String> = scene.uavs.iter().map(|u| u.name.clone()).collect();
    if schedule.rows != fleet {
        return Err(ReportError::OtherFleet {
            file: schedule_file,
            mission: schedule.rows.clone(),
            scene: fleet,
        });
    }
    let (plan_text, plan_file) = text(dir, FILES[1])?;
    let names: Vec<String> = scene.parts.iter().map(|p| p.name.clone()).collect();
    let assembly = xml::from_xml(&plan_text, &plan_file, Some(&names))?;
    if let Some(p) = names.iter().find(|n| assembly.operation(n).is_none()) {
        return Err(ReportError::PartNotAssembled {
            file: plan_file,
            part: p.clone(),
        });
    }
    let (alloc_text, alloc_file) = text(dir, FILES[2])?;
    let model = Model::new(&scene, &assembly)?;
    let allocation = allocation::json::from_json(&alloc_text, &alloc_file, &model)?;
    let (problem_text, problem_file) = text(dir, FILES[3])?;
    check_problem(&scene, &problem_file, problem_text)?;
    let (gantt, gantt_file) = text(dir, FILES[4])?;
    if !gantt.trim_start().starts_with("<svg") || !gantt.trim_end().ends_with("</svg>") {
        return Err(ReportError::NotSvg { file: gantt_file });
    }
    Ok(Folder {
        scene,
        assembly,
        allocation,
        schedule,
        uavs,
        gantt,
        files: FILES.iter().map(|f| dir.join(f)).collect(),
    })
}

/// schedule.json's `scene` and per-UAV figures.
fn figures(file: &str, text: &str) -> Result<(String, Vec<UavFigures>), ReportError> {
    let bad = |field: String, expected: &'static str| ReportError::Field {
        file: file.to_string(),
        field,
        expected,
    };
    let v: Value = crate::input::json(text).map_err(|e| ScheduleError::not_json(file, text, &e))?;
    let name = v
        .get("scene")
        .and_then(Value::as_str)
        .ok_or_else(|| bad("scene".into(), "a string"))?;
    let list = v
        .get("uavs")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("uavs".into(), "a list"))?;
    let mut out = Vec::with_capacity(list.len());
    for (i, u) in list.iter().enumerate() {
        let item = |key: &str| format!("uavs[{i}].{key}");
        let number = |key: &str| {
            u.get(key)
                .and_then(Value::as_f64)
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(item(key), "a number"))
        };
        let uav = u
            .get("uav")
            .and_then(Value::as_str)
            .ok_or_else(|| bad(item("uav"), "a name"))?;
        let parts = u
            .get("parts")
            .and_then(Value::as_array)
            .and_then(|a| {
                a.iter()
                    .map(|p| p.as_str().map(str::to_string))
                    .collect::<Option<Vec<_>>>()
            })
            .ok_or_else(|| bad(item("parts"), "a list of part names"))?;
        out.push(UavFigures {
            uav: uav.to_string(),
            parts,
            busy: number("busy")?,
            flight: number("flight")?,
            idle: number("idle")?,
            battery_used: number("battery_used")?,
        });
    }
    Ok((name.to_string(), out))
}

/// problem.jshop must place every location and home where the scene does.
fn check_problem(scene: &Scene, file: &str, text: String) -> Result<(), ReportError> {
    let source = Source::new(file, text);
    let problem = syntax::parse_problem(&source).map_err(ReportError::Jshop2)?;
    let facts: Vec<&ast::PredAtom> = problem
        .pairs
        .iter()
        .flat_map(|p| &p.state)
        .filter_map(|a| match a {
            ast::Atom::Pred(p) => Some(p),
            _ => None,
        })
        .collect();
    let number = |t: &ast::TermAst| match t {
        ast::TermAst::Num { value, .. } => Some(*value),
        _ => None,
    };
    let symbol = |t: &ast::TermAst| match t {
        ast::TermAst::Const(n) => Some(n.name.to_ascii_lowercase()),
        _ => None,
    };
    // The first position given for each id and the first home for each name (read once, not
    // searched for per location and per UAV). An id is a number; -0 is 0.
    let id_key = |v: f64| (v + 0.0).to_bits();
    let mut positions: HashMap<u64, [f64; 3]> = HashMap::new();
    let mut homes: HashMap<String, f64> = HashMap::new();
    for f in &facts {
        match (f.pred.name.as_str(), f.args.as_slice()) {
            ("position", [id, x, y, z]) => {
                if let (Some(id), Some(x), Some(y), Some(z)) =
                    (number(id), number(x), number(y), number(z))
                {
                    positions.entry(id_key(id)).or_insert([x, y, z]);
                }
            }
            ("home", [name, id]) => {
                if let (Some(name), Some(id)) = (symbol(name), number(id)) {
                    homes.entry(name).or_insert(id);
                }
            }
            _ => {}
        }
    }
    for l in &scene.locations {
        let Some(&at) = positions.get(&id_key(f64::from(l.id))) else {
            return Err(ReportError::NoPosition {
                file: file.to_string(),
                location: l.id,
            });
        };
        let p = l.position;
        let far = (at[0] - p.x)
            .abs()
            .max((at[1] - p.y).abs())
            .max((at[2] - p.z).abs());
        if far > 1e-6 * (1.0 + p.norm()) {
            return Err(ReportError::LocationMoved {
                file: file.to_string(),
                location: l.id,
                mission: at,
                scene: [p.x, p.y, p.z],
            });
        }
    }
    for u in &scene.uavs {
        let home = homes.get(&u.name.to_ascii_lowercase()).copied();
        if home != Some(f64::from(u.home)) {
            return Err(ReportError::HomeMoved {
                file: file.to_string(),
                uav: u.name.clone(),
                mission: home,
                scene: u.home,
            });
        }
    }
    Ok(())
}
