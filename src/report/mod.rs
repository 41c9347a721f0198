//! Reports drawn from a mission: the Gantt chart of its schedule (Fig. 3 of the paper), the site
//! with the UAVs' routes (Fig. 1, [`site`]), the structure in 3D (Fig. 2, [`structure`]), the
//! assembly plan's dependency graph ([`graph`]), and one HTML page that holds them all and
//! replays the mission in time ([`html`]).
//!
//! Every picture is a function of plain data that returns the document as text: the same data
//! gives the same bytes. Nothing here prints or writes files; [`read`] reads a mission's output
//! folder back.
//!
//! ```
//! use aerie::report::{self, MissionView, ReportOptions};
//! let scene = aerie::scene::arcas11();
//! let plan = aerie::assembly::plan(&scene).unwrap().plan;
//! # let model = aerie::allocation::Model::new(&scene, &plan).unwrap();
//! # let allocation = aerie::allocation::solve(&model, &Default::default(), None, &mut |_| {}).unwrap().allocation;
//! let schedule = aerie::temporal::Schedule::default();
//! let m = MissionView { scene: &scene, assembly: &plan, allocation: &allocation,
//!                   schedule: &schedule, uavs: &[], gantt: "<svg/>" };
//! let [(site, _), (structure, _), (page, html)] = report::figures(&m, &ReportOptions::default())?;
//! assert_eq!([site, structure, page], ["site.svg", "structure.svg", "report.html"]);
//! assert!(html.starts_with("<!DOCTYPE html>"));
//! # Ok::<(), aerie::report::ReportError>(())
//! ```

mod boxes;
pub mod gantt;
pub mod graph;
pub mod html;
mod labels;
mod paint;
mod projection;
pub mod read;
pub mod site;
mod skin;
mod solid;
pub mod structure;
mod svg;
pub mod track;

pub use read::ReportError;
pub use structure::Colouring;

use crate::allocation::Allocation;
use crate::assembly::AssemblyPlan;
use crate::scene::Scene;
use crate::temporal::Schedule;
use std::time::Instant;

/// A mission as the report draws it: the data of its output files.
#[derive(Debug, Clone, Copy)]
pub struct MissionView<'a> {
    /// The scene as flown (with the mission's fleet).
    pub scene: &'a Scene,
    pub assembly: &'a AssemblyPlan,
    pub allocation: &'a Allocation,
    /// The timed plan: rows are the UAVs, labels over assembly steps name their part.
    pub schedule: &'a Schedule,
    /// Per UAV: its figures (schedule.json's `uavs`).
    pub uavs: &'a [UavFigures],
    /// The Gantt chart (gantt.svg), shown in the page with a moving cursor.
    pub gantt: &'a str,
}

/// One UAV's figures over the mission, in seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct UavFigures {
    pub uav: String,
    /// The parts it carries.
    pub parts: Vec<String>,
    pub busy: f64,
    pub flight: f64,
    pub idle: f64,
    pub battery_used: f64,
}

/// How to draw the report.
#[derive(Debug, Clone, Copy, Default)]
pub struct ReportOptions {
    /// What the structure's colours say.
    pub colour: Colouring,
}

/// The scene's parts as the pictures draw them (`report::solid`), built once for all the pictures
/// of a report: a mesh split into convex pieces is split as the physics engine splits it.
#[derive(Debug, Clone)]
pub struct Solids(Vec<solid::Solid>);

impl Solids {
    /// The solids of the scene's parts. Splitting meshes into convex pieces obeys the scene's
    /// `[planner] time_limit` (what is left of it after [`Scene::time_spent`]), as in the
    /// assembly planner: past it, [`ReportError::Limit`] names the part.
    pub fn of(scene: &Scene) -> Result<Solids, ReportError> {
        let left = std::time::Duration::try_from_secs_f64(scene.assembly.time_limit)
            .unwrap_or_default()
            .saturating_sub(scene.time_spent);
        let now = Instant::now();
        let deadline = now
            .checked_add(left)
            .unwrap_or(now + std::time::Duration::from_secs(1 << 32));
        solid::of_parts(&scene.parts, deadline)
            .map(Solids)
            .map_err(|late| ReportError::Limit {
                part: scene.parts[late.part].name.clone(),
                limit: scene.assembly.time_limit,
            })
    }
}

/// The names of the report's three files ([`figures`]), in order.
pub const FIGURES: [&str; 3] = ["site.svg", "structure.svg", "report.html"];

/// The report's three files, by name ([`FIGURES`]): `site.svg`, `structure.svg`, `report.html`.
/// The parts' solids are built once for all of them ([`Solids::of`], which can fail on the
/// scene's time limit), and the site and the structure once for their files and the page.
pub fn figures(
    m: &MissionView<'_>,
    options: &ReportOptions,
) -> Result<[(&'static str, String); 3], ReportError> {
    let solids = Solids::of(m.scene)?;
    let structure = structure::StructureOptions {
        colour: options.colour,
        ..structure::StructureOptions::default()
    };
    let [site, drawing, page] = FIGURES;
    let site_svg = site::svg(m.scene, &solids, m.schedule, &site::SiteOptions::default());
    let structure_svg =
        structure::svg(m.scene, &solids, m.assembly, Some(m.allocation), &structure);
    let html = html::with_figures(m, &site_svg, &structure_svg);
    Ok([(site, site_svg), (drawing, structure_svg), (page, html)])
}
