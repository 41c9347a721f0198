//! The IPC-2002 Satellite encoding retracts a task's nodes with a `forall` delete over the
//! predicate it iterates: under JSHOP2's live semantics only every other node goes and plans
//! take images twice; with `snapshot_forall` every `have_image` goal is achieved exactly once.
//! Skipped, with a message, when `../shared/benchmarks/ipc2002` is absent.

use aerie::htn::{Domain, Planner, Problem, Term};
use aerie::syntax::Source;
use std::collections::HashMap;
use std::path::Path;

/// For each (direction, mode) goal, how many `!take_image` steps take it.
fn images(
    stem: &str,
    snapshot: bool,
) -> Option<(Vec<(String, String)>, HashMap<(String, String), usize>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/benchmarks/ipc2002/satellite-simpletime");
    if !dir.is_dir() {
        eprintln!("skipped: {} is absent", dir.display());
        return None;
    }
    let domain = Domain::parse(&Source::read(dir.join("domain.jshop")).unwrap()).unwrap();
    let psrc = Source::read(dir.join(format!("{stem}.jshop"))).unwrap();
    let problem = Problem::parse(&psrc, &domain).unwrap();
    let goals: Vec<(String, String)> = psrc
        .text
        .split("(have_image ")
        .skip(1)
        .map(|s| {
            let mut w = s.split(|c: char| c == ')' || c.is_whitespace());
            (
                w.next().unwrap().to_lowercase(),
                w.next().unwrap().to_lowercase(),
            )
        })
        .collect();
    let mut planner = Planner::new(&domain);
    planner.snapshot_forall(snapshot);
    let sol = planner.solve(&problem).unwrap();
    let names = problem.names();
    let mut taken = HashMap::new();
    for s in &sol.plans[0].steps {
        if names.symbols.name(s.name) == "!take_image" {
            let name = |t: &Term| aerie::htn::term::Show(t, names).to_string();
            *taken
                .entry((name(&s.args[1]), name(&s.args[3])))
                .or_insert(0) += 1;
        }
    }
    Some((goals, taken))
}

#[test]
fn snapshot_forall_takes_every_image_once() {
    for stem in ["easy-p02", "easy-p05"] {
        let Some((goals, live)) = images(stem, false) else {
            return;
        };
        assert!(
            live.values().any(|&n| n > 1),
            "{stem}: JSHOP2's semantics repeat an image"
        );
        let (_, snap) = images(stem, true).unwrap();
        assert!(!goals.is_empty());
        for g in &goals {
            assert_eq!(snap.get(g), Some(&1), "{stem}: goal {g:?}");
        }
        assert_eq!(snap.len(), goals.len(), "{stem}: only the goals are imaged");
    }
}
