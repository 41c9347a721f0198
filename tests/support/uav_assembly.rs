//! The mission checks of issue 13 for plans of `domains/uav_assembly.jshop`, on the timed
//! schedule (start and duration of every step), never on the plan order:
//!
//! * every part is assembled exactly once, and no assembly starts before every dependency's
//!   assembly has ended;
//! * each part is picked, carried and placed by exactly the UAVs it is assigned: one UAV picks,
//!   moves and places it; two UAVs each take part in one pick, one carry and one placing of it,
//!   and the two UAVs' steps start at the same instants (and last as long);
//! * no UAV is in two steps at once;
//! * replaying each UAV's steps in time order from its `battery` fact (every step draws its
//!   duration, waits draw nothing, a swap refills to `battery_capacity`), the charge never goes
//!   below zero;
//! * every UAV that flew ends landed.
//!
//! Use from a test binary that includes `tests/support/mod.rs`:
//!
//! ```ignore
//! use crate::support::uav_assembly::{Facts, check};
//! let facts = Facts::of(&aerie::syntax::parse_problem(&source).unwrap());
//! let schedule = aerie::temporal::Schedule::from_json("schedule.json", &text, 1).unwrap();
//! let summary = check(&facts, &schedule).unwrap_or_else(|e| panic!("{}", e.join("\n")));
//! ```

use aerie::syntax::ast::{Atom, ProblemAst, TermAst};
use aerie::temporal::{Schedule, TimedStep};
use std::collections::BTreeMap;
use std::fmt::Write;

/// What the checks need from a problem's initial state (its first part). Names are lower-cased,
/// as JSHOP2 prints them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Facts {
    /// `(quadrotor U)`, in order.
    pub uavs: Vec<String>,
    /// `(object P)`, in order.
    pub parts: Vec<String>,
    /// `(depends P (D ...))`.
    pub depends: BTreeMap<String, Vec<String>>,
    /// `(assigned P U)`, in order.
    pub assigned: BTreeMap<String, Vec<String>>,
    /// `(battery U B)`.
    pub battery: BTreeMap<String, f64>,
    /// `(battery_capacity U C)`.
    pub capacity: BTreeMap<String, f64>,
}

fn name(t: &TermAst) -> Option<String> {
    match t {
        TermAst::Const(n) => Some(n.name.to_lowercase()),
        _ => None,
    }
}

fn number(t: &TermAst) -> Option<f64> {
    match t {
        TermAst::Num { value, .. } => Some(*value),
        _ => None,
    }
}

fn names(t: &TermAst) -> Option<Vec<String>> {
    match t {
        TermAst::Nil(_) => Some(vec![]),
        TermAst::List {
            items, tail: None, ..
        } => items.iter().map(name).collect(),
        _ => None,
    }
}

impl Facts {
    /// The facts of the problem's first state; panics on a fact of the schema that is malformed.
    pub fn of(problem: &ProblemAst) -> Facts {
        let mut f = Facts::default();
        for atom in &problem.pairs[0].state {
            let Atom::Pred(a) = atom else { continue };
            let bad = || -> ! { panic!("malformed fact ({} ...)", a.pred.name) };
            let arg = |i: usize| name(&a.args[i]).unwrap_or_else(|| bad());
            let num = |i: usize| number(&a.args[i]).unwrap_or_else(|| bad());
            match (a.pred.name.as_str(), a.args.len()) {
                ("quadrotor", 1) => f.uavs.push(arg(0)),
                ("object", 1) => f.parts.push(arg(0)),
                ("depends", 2) => {
                    let deps = names(&a.args[1]).unwrap_or_else(|| bad());
                    f.depends.insert(arg(0), deps);
                }
                ("assigned", 2) => f.assigned.entry(arg(0)).or_default().push(arg(1)),
                ("battery", 2) => {
                    f.battery.insert(arg(0), num(1));
                }
                ("battery_capacity", 2) => {
                    f.capacity.insert(arg(0), num(1));
                }
                _ => {}
            }
        }
        f
    }
}

/// Figures of a schedule that passed the checks.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub makespan: f64,
    /// Per UAV: the time in steps, and the charge at the end.
    pub busy: BTreeMap<String, f64>,
    pub battery_left: BTreeMap<String, f64>,
    /// Per part: the start and end of its assembly.
    pub assembly: BTreeMap<String, (f64, f64)>,
}

/// What a step does to a part.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Role {
    Pick,
    Carry,
    Place,
}

fn role(op: &str) -> Option<Role> {
    match op {
        "!pick" | "!pick2" => Some(Role::Pick),
        "!move2" => Some(Role::Carry),
        "!assemble" | "!assemble2" => Some(Role::Place),
        _ => None,
    }
}

const EPS: f64 = 1e-9;

/// Checks a schedule against the facts; `Err` lists every violation found.
pub fn check(facts: &Facts, schedule: &Schedule) -> Result<Summary, Vec<String>> {
    let mut errors = Vec::new();
    let in_step = |s: &TimedStep, of: &[String]| -> Vec<String> {
        of.iter().filter(|x| s.args.contains(x)).cloned().collect()
    };
    // each UAV's steps in time order (plan order among equal starts)
    let mut by_uav: BTreeMap<&str, Vec<&TimedStep>> = BTreeMap::new();
    for s in &schedule.steps {
        for u in in_step(s, &facts.uavs) {
            let u = facts.uavs.iter().find(|x| **x == u).unwrap();
            by_uav.entry(u).or_default().push(s);
        }
    }
    for steps in by_uav.values_mut() {
        steps.sort_by(|a, b| a.start.total_cmp(&b.start).then(a.index.cmp(&b.index)));
    }

    // one UAV at a time
    for (u, steps) in &by_uav {
        for w in steps.windows(2) {
            if w[1].start + EPS < w[0].end {
                errors.push(format!(
                    "{u} is in two steps at once: {} [{}, {}] and {} [{}, {}]",
                    w[0].action(),
                    w[0].start,
                    w[0].end,
                    w[1].action(),
                    w[1].start,
                    w[1].end
                ));
            }
        }
    }

    // assemblies: once per part, after the dependencies
    let mut assembly: BTreeMap<String, (f64, f64)> = BTreeMap::new();
    for s in schedule
        .steps
        .iter()
        .filter(|s| role(&s.operator) == Some(Role::Place))
    {
        for p in in_step(s, &facts.parts) {
            if assembly.insert(p.clone(), (s.start, s.end)).is_some() {
                errors.push(format!("{p} is assembled more than once"));
            }
        }
    }
    for p in &facts.parts {
        let Some(&(start, _)) = assembly.get(p) else {
            errors.push(format!("{p} is never assembled"));
            continue;
        };
        for d in facts.depends.get(p).into_iter().flatten() {
            match assembly.get(d) {
                Some(&(_, end)) if start + EPS < end => errors.push(format!(
                    "{p} is assembled from {start}, before its dependency {d} is (until {end})"
                )),
                None => errors.push(format!("{p} depends on {d}, which is never assembled")),
                _ => {}
            }
        }
    }

    // carriers: exactly the assigned UAVs, together
    for p in &facts.parts {
        let assigned = facts.assigned.get(p).cloned().unwrap_or_default();
        // (UAV, role) -> (start, duration) of each step of the part
        let mut seen: BTreeMap<(String, Role), Vec<(f64, f64)>> = BTreeMap::new();
        for s in &schedule.steps {
            let Some(r) = role(&s.operator) else { continue };
            if !s.args.contains(p) {
                continue;
            }
            for u in in_step(s, &facts.uavs) {
                if !assigned.contains(&u) {
                    errors.push(format!(
                        "{p} is handled by {u}, not assigned to it: {}",
                        s.action()
                    ));
                }
                seen.entry((u, r)).or_default().push((s.start, s.duration));
            }
        }
        let roles: &[Role] = if assigned.len() == 2 {
            &[Role::Pick, Role::Carry, Role::Place]
        } else {
            &[Role::Pick, Role::Place]
        };
        if assigned.is_empty() || assigned.len() > 2 {
            errors.push(format!("{p} has {} assigned UAVs", assigned.len()));
        }
        for r in roles {
            let times: Vec<Option<&Vec<(f64, f64)>>> = assigned
                .iter()
                .map(|u| seen.get(&(u.clone(), *r)))
                .collect();
            for (u, t) in assigned.iter().zip(&times) {
                if t.is_none_or(|t| t.len() != 1) {
                    let n = t.map_or(0, |t| t.len());
                    errors.push(format!("{u} takes part in {n} {r:?} steps of {p}, not 1"));
                }
            }
            if let [Some(a), Some(b)] = times.as_slice()
                && a.len() == 1
                && b.len() == 1
                && ((a[0].0 - b[0].0).abs() > EPS || (a[0].1 - b[0].1).abs() > EPS)
            {
                errors.push(format!(
                    "the {r:?} of {p}: {} at {:?}, {} at {:?}",
                    assigned[0], a[0], assigned[1], b[0]
                ));
            }
        }
        // one UAV: pick, then a move, then the placing, nothing in between
        if let [u] = assigned.as_slice()
            && let Some(steps) = by_uav.get(u.as_str())
            && let Some(i) = steps
                .iter()
                .position(|s| role(&s.operator) == Some(Role::Pick) && s.args.contains(p))
        {
            let next: Vec<&str> = steps[i + 1..]
                .iter()
                .take(2)
                .map(|s| s.operator.as_str())
                .collect();
            let placed = steps.get(i + 2).is_some_and(|s| s.args.contains(p));
            if next != ["!move", "!assemble"] || !placed {
                errors.push(format!(
                    "{u} does not carry {p} straight from its pick to its placing: {next:?}"
                ));
            }
        }
    }

    // battery, and landing at the end
    let mut busy = BTreeMap::new();
    let mut battery_left = BTreeMap::new();
    for (u, steps) in &by_uav {
        let mut b = facts.battery.get(*u).copied().unwrap_or_else(|| {
            errors.push(format!("{u} has no battery fact"));
            0.0
        });
        for s in steps {
            match s.operator.as_str() {
                "!swap_battery" => match facts.capacity.get(*u) {
                    Some(c) => b = *c,
                    None => errors.push(format!("{u} swaps its battery but has no capacity")),
                },
                "!synchro_wait" | "!synchro_wait_v" => {}
                _ => b -= s.duration,
            }
            if b < 0.0 {
                errors.push(format!("{u}'s battery is {b} after {}", s.action()));
            }
        }
        if steps.last().is_some_and(|s| s.operator != "!land") {
            errors.push(format!("{u} does not end landed"));
        }
        busy.insert(u.to_string(), steps.iter().map(|s| s.duration).sum());
        battery_left.insert(u.to_string(), b);
    }
    if errors.is_empty() {
        Ok(Summary {
            makespan: schedule.makespan,
            busy,
            battery_left,
            assembly,
        })
    } else {
        Err(errors)
    }
}

/// `parts` parts in layers of `w` = ceil(sqrt(parts)); part `k` of a layer rests on parts `k`
/// and `k + 1` (mod `w`) of the layer below; its stock is on a 20-wide grid 5 m away, its assembly
/// location above its place; every seventh part is carried by two UAVs, the others by one, in
/// turn; the arcas11 durations, 1 m/s, a 1200 s battery.
pub fn layered_problem(parts: usize, uavs: usize) -> String {
    let w = (parts as f64).sqrt().ceil() as usize;
    let mut s = String::from("(defproblem layered uav_assembly\n  (");
    for u in 1..=uavs {
        let h = 2 * parts + u;
        write!(
            s,
            "(quadrotor uav{u}) (at uav{u} {h}) (landed uav{u}) (home uav{u} {h}) "
        )
        .unwrap();
        write!(
            s,
            "(speed uav{u} 1) (battery uav{u} 1200) (battery_capacity uav{u} 1200) "
        )
        .unwrap();
        writeln!(s, "(location {h}) (position {h} {} -30 0)", 30 + u).unwrap();
    }
    for k in 0..parts {
        let (layer, j) = (k / w, k % w);
        let (stock, target) = (2 * k + 1, 2 * k + 2);
        let deps: Vec<String> = if layer == 0 {
            vec![]
        } else {
            let below = [(layer - 1) * w + j, (layer - 1) * w + (j + 1) % w];
            let mut d: Vec<usize> = below.into_iter().filter(|&b| b < parts).collect();
            d.dedup();
            d.iter().map(|b| format!("p{b}")).collect()
        };
        let deps = if deps.is_empty() {
            "nil".into()
        } else {
            format!("({})", deps.join(" "))
        };
        write!(
            s,
            "(object p{k}) (at p{k} {stock}) (assembly_location p{k} {target}) "
        )
        .unwrap();
        write!(
            s,
            "(depends p{k} {deps}) (assigned p{k} uav{}) ",
            k % uavs + 1
        )
        .unwrap();
        if k % 7 == 3 {
            write!(s, "(assigned p{k} uav{}) ", (k + 1) % uavs + 1).unwrap();
        }
        write!(s, "(location {stock}) (location {target}) ").unwrap();
        write!(
            s,
            "(position {stock} {} {} 0) ",
            5 + k % 20,
            -5 - (k / 20) as i64
        )
        .unwrap();
        writeln!(
            s,
            "(position {target} {:.1} 0 {:.1})",
            j as f64 * 0.3,
            0.5 + layer as f64 * 0.2
        )
        .unwrap();
    }
    for (d, v) in [
        ("take_off", 5),
        ("landing", 5),
        ("pick", 8),
        ("assembly", 10),
        ("cooperative_pick", 12),
        ("cooperative_assembly", 15),
        ("battery_swap", 30),
    ] {
        write!(s, "(duration {d} {v}) ").unwrap();
    }
    writeln!(s, "(remaining_tasks {parts}))\n  ((mission assemble)))").unwrap();
    s
}
