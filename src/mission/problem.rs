//! Problem generation: a scene, its assembly plan and an allocation become the JSHOP2 problem of
//! the mission, in the form of the paper's Listing 4 plus the facts the domain's schema asks for
//! (`domains/uav_assembly.jshop`, `domains/README.md`).
//!
//! The problem is built as a syntax tree ([`crate::syntax::ast`]) and printed by the syntax
//! printer; the mission stage reads the printed text back, so that any later diagnostic points
//! into the file the user sees. The facts, in this order:
//!
//! | facts | one per |
//! |---|---|
//! | `(quadrotor U)` | UAV, in the fleet's order |
//! | `(location L)` | location, by id |
//! | `(object P)`, then `(at P STOCK)`, `(depends P (D...))`, `(assembly_location P L)` | part, in the scene's order; `depends` lists the assembly plan's preconditions in the scene's order of parts, `nil` for none |
//! | `(assigned P U)` | task: per UAV in the fleet's order, its parts in the order given |
//! | `(battery U B)`, then `(at U HOME)`, `(landed U)` | UAV |
//! | `(remaining_tasks N)` | the number of parts |
//! | `(home U HOME)`, then `(speed U V)`, `(battery_capacity U B)` | UAV |
//! | `(position L X Y Z)` | location, by id |
//! | `(duration KEY S)` | each key of `[durations]` ([`crate::scene::Durations::iter`]) |
//!
//! and the task `(mission assemble)`. Names are written as the scene writes them (`Box001`;
//! JSHOP2 reads them lower-cased, which is why the scene rejects names that collide when
//! lower-cased) and location ids as the scene numbers them: the arcas11 scene numbers its
//! locations as the paper does (part k's stock 2k-1, its assembly location 2k, homes 23-26), so
//! its problem carries Listing 4's facts literally, but for the order inside two `depends`
//! lists: Listing 4 writes Box004's and Box005's as `(Box011 Box010)`, against the order of
//! its other lists (`(Box008 Box009 Box010 Box011)` for Box003), and the generator writes
//! every list in one order, the scene's.

use super::MissionError;
use crate::assembly::AssemblyPlan;
use crate::scene::Scene;
use crate::syntax::ast::{
    Atom, Name, PredAtom, ProblemAst, ProblemPair, Span, TaskAtom, TaskItem, TaskList, TermAst,
};
use std::collections::{HashMap, HashSet};

/// The parts one UAV carries: `(UAV, parts)`. A list of them gives the `assigned` facts in its
/// order (a part carried by two UAVs appears under both; the UAV listed first comes first in
/// the two-UAV steps).
pub type Assignment = (String, Vec<String>);

/// The mission's problem as a syntax tree, for the domain named `domain`.
pub fn generate(
    scene: &Scene,
    plan: &AssemblyPlan,
    assigned: &[Assignment],
    domain: &str,
) -> Result<ProblemAst, MissionError> {
    scene.check_mission()?;
    let depends = dependencies(scene, plan)?;
    let assigned = ordered(scene, assigned)?;
    let durations = scene.durations.unwrap_or_default();
    let mut facts: Vec<Atom> = Vec::new();
    let mut add = |pred: &str, args: Vec<TermAst>| facts.push(fact(pred, args));
    let uavs = &scene.uavs;
    let parts = &scene.parts;
    let mut locations: Vec<_> = scene.locations.iter().collect();
    locations.sort_by_key(|l| l.id);
    // Listing 4's facts, in its order
    uavs.iter()
        .for_each(|u| add("quadrotor", vec![sym(&u.name)]));
    locations
        .iter()
        .for_each(|l| add("location", vec![id(l.id)]));
    parts.iter().for_each(|p| add("object", vec![sym(&p.name)]));
    for p in parts {
        add("at", vec![sym(&p.name), id(p.stock.unwrap_or_default())]);
    }
    for (p, deps) in parts.iter().zip(&depends) {
        let list = match deps.is_empty() {
            true => TermAst::Nil(Span::default()),
            false => TermAst::List {
                items: deps.iter().map(|d| sym(d)).collect(),
                tail: None,
                span: Span::default(),
            },
        };
        add("depends", vec![sym(&p.name), list]);
    }
    for p in parts {
        let target = p.assembly_location.unwrap_or_default();
        add("assembly_location", vec![sym(&p.name), id(target)]);
    }
    for (uav, parts) in &assigned {
        parts
            .iter()
            .for_each(|p| add("assigned", vec![sym(p), sym(uav)]));
    }
    uavs.iter()
        .for_each(|u| add("battery", vec![sym(&u.name), num(u.battery)]));
    uavs.iter()
        .for_each(|u| add("at", vec![sym(&u.name), id(u.home)]));
    uavs.iter().for_each(|u| add("landed", vec![sym(&u.name)]));
    add("remaining_tasks", vec![num(parts.len() as f64)]);
    // what the domain needs besides: homes, speeds, capacities, positions, durations
    uavs.iter()
        .for_each(|u| add("home", vec![sym(&u.name), id(u.home)]));
    uavs.iter()
        .for_each(|u| add("speed", vec![sym(&u.name), num(u.speed)]));
    for u in uavs {
        add("battery_capacity", vec![sym(&u.name), num(u.battery)]);
    }
    for l in &locations {
        let p = l.position;
        add("position", vec![id(l.id), num(p.x), num(p.y), num(p.z)]);
    }
    for (key, seconds) in durations.iter() {
        add("duration", vec![sym(key), num(seconds)]);
    }
    let task = TaskAtom {
        immediate: false,
        name: name("mission"),
        args: vec![sym("assemble")],
        span: Span::default(),
    };
    Ok(ProblemAst {
        name: name(&problem_name(&scene.name)),
        domain: name(domain),
        pairs: vec![ProblemPair {
            state: facts,
            tasks: TaskList::List {
                unordered: false,
                items: vec![TaskItem::Task(task)],
                span: Span::default(),
            },
            span: Span::default(),
        }],
        span: Span::default(),
    })
}

/// The problem's name: the scene's name made a JSHOP2 identifier that JSHOP2 can compile into
/// a Java class (letters, digits and `_`, not starting with a digit): `my scene-2` gives
/// `my_scene_2`.
pub fn problem_name(scene: &str) -> String {
    let mut s: String = scene
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic()) {
        s.insert_str(0, "mission_");
    }
    s
}

/// Each scene part's preconditions in the assembly plan (in the scene's order of parts); the
/// plan must assemble exactly the scene's parts.
fn dependencies(scene: &Scene, plan: &AssemblyPlan) -> Result<Vec<Vec<String>>, MissionError> {
    let index: HashMap<&str, usize> = scene
        .parts
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i))
        .collect();
    let mut out: Vec<Option<Vec<String>>> = vec![None; scene.parts.len()];
    for op in &plan.operations {
        let part = || op.part.clone();
        let i = *index
            .get(op.part.as_str())
            .ok_or_else(|| MissionError::PlanUnknownPart { part: part() })?;
        if out[i].is_some() {
            return Err(MissionError::PlanPartTwice { part: part() });
        }
        if let Some(d) = op
            .preconditions
            .iter()
            .find(|d| !index.contains_key(d.as_str()))
        {
            let needs = d.clone();
            return Err(MissionError::PlanUnknownDependency {
                part: part(),
                needs,
            });
        }
        let mut deps: Vec<&String> = op.preconditions.iter().collect();
        deps.sort_by_key(|d| index[d.as_str()]);
        deps.dedup();
        out[i] = Some(deps.into_iter().cloned().collect());
    }
    out.into_iter()
        .zip(&scene.parts)
        .map(|(d, p)| {
            d.ok_or_else(|| MissionError::PlanMissingPart {
                part: p.name.clone(),
            })
        })
        .collect()
}

/// The assignments in the fleet's order, every UAV and part known, every part assigned.
fn ordered<'a>(
    scene: &Scene,
    assigned: &'a [Assignment],
) -> Result<Vec<(&'a str, &'a [String])>, MissionError> {
    // Looked up by name: a fleet of 10,000 has as many lists.
    let uavs: HashSet<&str> = scene.uavs.iter().map(|u| u.name.as_str()).collect();
    let parts: HashSet<&str> = scene.parts.iter().map(|p| p.name.as_str()).collect();
    let mut lists: HashMap<&str, Vec<&'a Assignment>> = HashMap::new();
    for a in assigned {
        let (uav, carried) = a;
        if !uavs.contains(uav.as_str()) {
            return Err(MissionError::AllocationUnknownUav { uav: uav.clone() });
        }
        if let Some(p) = carried.iter().find(|p| !parts.contains(p.as_str())) {
            return Err(MissionError::AllocationUnknownPart {
                part: p.clone(),
                uav: uav.clone(),
            });
        }
        lists.entry(uav.as_str()).or_default().push(a);
    }
    let mut out = Vec::with_capacity(scene.uavs.len());
    for u in &scene.uavs {
        match lists.get(u.name.as_str()).map(Vec::as_slice) {
            Some([(name, _), _, ..]) => {
                return Err(MissionError::AllocationUavTwice { uav: name.clone() });
            }
            Some([(name, carried)]) => out.push((name.as_str(), carried.as_slice())),
            _ => {}
        }
    }
    let carried: HashSet<&str> = assigned
        .iter()
        .flat_map(|(_, parts)| parts.iter().map(String::as_str))
        .collect();
    if let Some(p) = scene
        .parts
        .iter()
        .find(|p| !carried.contains(p.name.as_str()))
    {
        let part = p.name.clone();
        return Err(MissionError::AllocationUnassignedPart { part });
    }
    Ok(out)
}

fn name(s: &str) -> Name {
    Name {
        name: s.to_string(),
        span: Span::default(),
    }
}

fn sym(s: &str) -> TermAst {
    TermAst::Const(name(s))
}

fn num(value: f64) -> TermAst {
    TermAst::Num {
        value,
        span: Span::default(),
    }
}

fn id(location: u32) -> TermAst {
    num(f64::from(location))
}

fn fact(pred: &str, args: Vec<TermAst>) -> Atom {
    Atom::Pred(PredAtom {
        pred: name(pred),
        args,
        span: Span::default(),
    })
}

/// Appends a `(priority P N)` fact for each part of `order` (N = its position: lower first),
/// the order the domain's precedence rule then follows where the dependencies allow.
pub fn add_priority(problem: &mut ProblemAst, order: &[String]) {
    if let Some(pair) = problem.pairs.first_mut() {
        for (n, part) in order.iter().enumerate() {
            pair.state
                .push(fact("priority", vec![sym(part), num(n as f64)]));
        }
    }
}
