//! The mission's pictures (`aerie::report`): site.svg (Fig. 1), structure.svg (Fig. 2) and
//! report.html for arcas11 on the paper's allocation, pinned by snapshots of their structure,
//! parsed as XML and checked against the mission's data; the page driven in headless Chromium;
//! a mission's folder read back, and what reading a broken one says; `aerie report`.

mod browser;
mod chromium;
mod cli;
mod crowded;
mod faces;
mod figures;
mod folder;
mod labels;
mod meshes;
mod numbers;
mod outlines;
mod painting;
mod track;

use aerie::mission::{self, Allocator, Mission, MissionOptions};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The arcas11 mission on Listing 4's allocation (fixed by the paper, so the pictures change
/// only when the planner or the drawing does).
fn arcas11() -> &'static Mission {
    static M: OnceLock<Mission> = OnceLock::new();
    M.get_or_init(|| {
        let given = aerie::allocation::paper::ARCAS11
            .iter()
            .map(|(u, parts)| (u.to_string(), parts.iter().map(|p| p.to_string()).collect()))
            .collect();
        let options = MissionOptions {
            allocator: Allocator::Given(given),
            ..MissionOptions::default()
        };
        mission::run(&aerie::scene::arcas11_mission(), &options, &mut |_| {})
            .unwrap_or_else(|e| panic!("{:?}", miette::Report::new(e)))
    })
}

/// A file of the report drawn from a mission.
fn report_file(m: &Mission, name: &str, options: &aerie::report::ReportOptions) -> String {
    m.report(options)
        .unwrap()
        .into_iter()
        .find(|(f, _)| *f == name)
        .map(|(_, text)| text)
        .unwrap_or_else(|| panic!("no {name} in the report"))
}

/// Writes every file of a mission (the six and the report's three) into `dir`.
fn write_mission(m: &Mission, dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let report = m.report(&Default::default()).unwrap();
    for (name, text) in m.files().into_iter().chain(report) {
        std::fs::write(dir.join(name), text).unwrap();
    }
    dir.to_path_buf()
}

/// structure.svg of `scene` seen from `azimuth`, `elevation` (without the strip of frames), on
/// a plan written by hand (every part a base, put in from above), read into its elements.
fn structure_from(
    scene: &aerie::scene::Scene,
    azimuth: f64,
    elevation: f64,
) -> Vec<crate::support::svg::Element> {
    use aerie::assembly::{Action, AssemblyPlan, Operation};
    let solids = aerie::report::Solids::of(scene).unwrap();
    let plan = AssemblyPlan {
        operations: (scene.parts.iter())
            .map(|p| Operation {
                part: p.name.clone(),
                action: Action::Base,
                preconditions: Vec::new(),
                approach: aerie::scene::Direction::Up,
            })
            .collect(),
    };
    let options = aerie::report::structure::StructureOptions {
        azimuth,
        elevation,
        strip: false,
        ..Default::default()
    };
    crate::support::svg::elements(&aerie::report::structure::svg(
        scene, &solids, &plan, None, &options,
    ))
}
