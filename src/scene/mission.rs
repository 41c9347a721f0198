//! What a mission needs from a scene: the checks that it is complete enough to fly.

use super::error::{NotAMission, SceneError};
use super::{LocationKind, Scene};
use crate::error::InputError;
use std::collections::HashMap;
use std::ops::Range;

impl Scene {
    /// Checks that the scene can run as a mission: it has UAVs and a `[durations]` table;
    /// every part has a stock and an assembly location, no two parts share an assembly
    /// location; part and UAV names are JSHOP2 identifiers ([`is_identifier`]) and no two of
    /// them are equal when lower-cased (JSHOP2 lower-cases names). [`super::parse_mission`]
    /// makes the same checks with each error at its key in the file.
    pub fn check_mission(&self) -> Result<(), SceneError> {
        check(self, None)
    }
}

/// Where one part's keys are in the scene file.
#[derive(Clone)]
pub(super) struct PartKeys {
    pub name: Range<usize>,
    pub stock: Option<Range<usize>>,
    pub assembly_location: Option<Range<usize>>,
}

/// Where the parts' and UAVs' keys are in the scene file, for the errors of [`check`].
pub(super) struct Spans {
    /// Per part, in the scene's order.
    pub parts: Vec<PartKeys>,
    /// Per UAV: its name.
    pub uavs: Vec<Range<usize>>,
}

/// The file a scene was read from, with the spans of its keys.
pub(super) struct Origin<'a> {
    pub file: &'a str,
    pub text: &'a str,
    pub spans: &'a Spans,
}

/// JSHOP2 reserves these words (grammar/jshop2.ebnf); no name may be one of them.
const RESERVED: [&str; 13] = [
    "and",
    "assign",
    "call",
    "defdomain",
    "defproblem",
    "def-problem-set",
    "forall",
    "imply",
    "member",
    "nil",
    "not",
    "or",
    "stdlib",
];

/// A name the mission can write into a JSHOP2 problem that JSHOP2 compiles: an ASCII letter or
/// `_`, then letters, digits, `_` or `-`, and not a reserved word (`nil`, `and`, ...).
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        && !RESERVED.contains(&name.to_ascii_lowercase().as_str())
}

pub(super) fn check(scene: &Scene, origin: Option<&Origin<'_>>) -> Result<(), SceneError> {
    let Err((f, span)) = failure(scene, origin.map(|o| o.spans)) else {
        return Ok(());
    };
    Err(match origin {
        Some(o) => SceneError::Input(Box::new(InputError::new(
            f.static_code(),
            o.file,
            o.text,
            span.unwrap_or(0..0),
            f.to_string(),
        ))),
        None => SceneError::Mission(f),
    })
}

/// The first failed check, with the span of the key it is about (if known).
fn failure(
    scene: &Scene,
    spans: Option<&Spans>,
) -> Result<(), (NotAMission, Option<Range<usize>>)> {
    let part_span = |i: usize, which: usize| {
        spans.and_then(|s| {
            let keys = s.parts.get(i)?;
            match which {
                1 => keys.stock.clone(),
                2 => keys.assembly_location.clone(),
                _ => Some(keys.name.clone()),
            }
        })
    };
    let uav_span = |i: usize| spans.and_then(|s| s.uavs.get(i).cloned());
    if scene.uavs.is_empty() {
        return Err((NotAMission::NoUavs, None));
    }
    if scene.durations.is_none() {
        return Err((NotAMission::NoDurations, None));
    }
    // Names: identifiers, and distinct when lower-cased (parts and UAVs together).
    let mut seen: HashMap<String, (&'static str, &str)> = HashMap::new();
    let names = scene
        .parts
        .iter()
        .enumerate()
        .map(|(i, p)| (&p.name, "part", part_span(i, 0)))
        .chain(
            scene
                .uavs
                .iter()
                .enumerate()
                .map(|(i, u)| (&u.name, "UAV", uav_span(i))),
        );
    for (name, what, span) in names {
        if !is_identifier(name) {
            let name = name.clone();
            return Err((NotAMission::BadName { what, name }, span));
        }
        let folded = name.to_ascii_lowercase();
        if let Some((first_what, first)) = seen.insert(folded, (what, name)) {
            let collision = NotAMission::NameCollision {
                what,
                name: name.clone(),
                first_what,
                first: first.to_string(),
            };
            return Err((collision, span));
        }
    }
    let mut targets: HashMap<u32, &str> = HashMap::new();
    for (i, p) in scene.parts.iter().enumerate() {
        let no_location = |key| {
            let part = p.name.clone();
            Err((NotAMission::NoLocation { part, key }, part_span(i, 0)))
        };
        if p.stock.is_none() {
            return no_location("stock");
        }
        let Some(target) = p.assembly_location else {
            return no_location("assembly_location");
        };
        if let Some(first) = targets.insert(target, &p.name) {
            let shared = NotAMission::SharedAssemblyLocation {
                first: first.to_string(),
                part: p.name.clone(),
                location: target,
            };
            return Err((shared, part_span(i, 2).or(part_span(i, 0))));
        }
    }
    // What the reader checks already, for scenes built in code.
    let places = scene.location_index();
    let kind_of = |id: u32| places.get(&id).map(|l| l.kind);
    for (i, u) in scene.uavs.iter().enumerate() {
        if kind_of(u.home) != Some(LocationKind::Home) {
            let uav = u.name.clone();
            return Err((NotAMission::NotAHome { uav, home: u.home }, uav_span(i)));
        }
    }
    for (i, p) in scene.parts.iter().enumerate() {
        for (id, kind, which) in [
            (p.stock, LocationKind::Stock, 1),
            (p.assembly_location, LocationKind::Assembly, 2),
        ] {
            if let Some(location) = id.filter(|&id| kind_of(id) != Some(kind)) {
                let wrong = NotAMission::WrongLocation {
                    part: p.name.clone(),
                    location,
                    kind,
                };
                return Err((wrong, part_span(i, which)));
            }
        }
    }
    Ok(())
}
