//! Parts whose faces touch, judged by hand from the rules of problems/README.md: a part rests
//! on the parts it lies over, and is blocked by the parts it would push into on its way out;
//! sliding along a neighbour's face, or meeting it only along an edge (a diagonal neighbour in
//! rows that touch), is neither. So rows of bricks that touch plan as rows with gaps between
//! them do, while an overlap (1 mm, the default contact tolerance) or a part over another still
//! counts. Each plan is replayed: every operation's partial structure stands.

use super::hardening::{cube, map, parse, plan_xml, preconditions};
use aerie::assembly::{self, Action, AssemblyError, AssemblyPlan, xml};

/// The planner's plan, checked by replaying it.
fn plan(text: &str) -> AssemblyPlan {
    let s = parse(text).unwrap();
    let plan = assembly::plan(&s)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
        .plan;
    assembly::replay(&s, &plan).unwrap_or_else(|e| panic!("replay: {e}\n{text}"));
    plan
}

/// Replays a plan written by hand (`(part, its preconditions)` in order) on a scene.
fn replay(text: &str, ops: &[(&str, &[&str])]) -> Result<usize, AssemblyError> {
    let s = parse(text).unwrap();
    let names: Vec<String> = s.parts.iter().map(|p| p.name.clone()).collect();
    let plan = xml::from_xml(&plan_xml(ops), "hand.xml", Some(&names)).unwrap();
    assembly::replay(&s, &plan)
}

/// Why a hand-written plan is refused: the step, the part and the part in its way in.
fn refused(text: &str, ops: &[(&str, &[&str])]) -> (usize, String, String) {
    match replay(text, ops) {
        Err(AssemblyError::ReplayBlocked {
            step,
            part,
            blocking,
            ..
        }) => (step, part, blocking),
        other => panic!("a way in through a part placed before it: {other:?}"),
    }
}

/// What `part` needs, sorted by name.
fn needs(plan: &AssemblyPlan, part: &str) -> Vec<String> {
    preconditions(plan)[part].clone()
}

#[test]
fn a_cube_on_one_of_two_touching_rows_needs_only_the_cube_under_it() {
    // A and B side by side on the ground, C on B. Rows touching (B's face on A's, at y = 0.05),
    // 0.5 mm apart (touching, within the tolerance) or 2 mm apart: C's underside meets A at
    // most along an edge, and A's way up slides along C's face. C needs B alone.
    for gap in [0.0, 0.0005, 0.002] {
        let y = 0.1 + gap;
        let text = cube("A", 0.1, [0.0, 0.0, 0.05])
            + &cube("B", 0.1, [0.0, y, 0.05])
            + &cube("C", 0.1, [0.0, y, 0.15]);
        let plan = plan(&text);
        assert_eq!(
            preconditions(&plan),
            map(&[("A", &[]), ("B", &[]), ("C", &["B"])]),
            "gap {gap}"
        );
        assert_eq!(plan.operation("A").unwrap().action, Action::Base);
        assert_eq!(plan.levels().len(), 2, "gap {gap}");
        // A may come last: it goes in beside C, along its face.
        replay(&text, &[("B", &[]), ("C", &["B"]), ("A", &[])])
            .unwrap_or_else(|e| panic!("gap {gap}: A slides in along C: {e}"));
    }
}

#[test]
fn a_wall_of_touching_rows_is_as_parallel_as_one_with_gaps() {
    // Three columns by two rows of stacks of three cubes, every cube on the one under it; the
    // columns and rows touching, 0.5 mm apart, or 2 mm apart. Each cube needs exactly the cube
    // under it, and the plan's levels are the layers, whatever the gaps.
    let name = |layer: usize, row: usize, col: usize| format!("c{layer}{row}{col}");
    let layer = |layer: usize| -> Vec<String> {
        let mut names: Vec<String> = (0..2)
            .flat_map(|row| (0..3).map(move |col| name(layer, row, col)))
            .collect();
        names.sort_unstable();
        names
    };
    let mut expected = std::collections::BTreeMap::new();
    for l in 0..3 {
        for part in layer(l) {
            let under = (l > 0).then(|| format!("c{}{}", l - 1, &part[2..]));
            expected.insert(part, under.into_iter().collect::<Vec<String>>());
        }
    }
    for gap in [0.0, 0.0005, 0.002] {
        let at = |k: usize| k as f64 * (0.1 + gap);
        let text: String = (0..3)
            .flat_map(|l| (0..2).flat_map(move |row| (0..3).map(move |col| (l, row, col))))
            .map(|(l, row, col)| {
                cube(
                    &name(l, row, col),
                    0.1,
                    [at(col), at(row), 0.05 + 0.1 * l as f64],
                )
            })
            .collect();
        let plan = plan(&text);
        assert_eq!(preconditions(&plan), expected, "gap {gap}");
        let levels: Vec<Vec<String>> = (plan.levels().into_iter())
            .map(|level| {
                let mut names: Vec<String> = level.into_iter().map(String::from).collect();
                names.sort_unstable();
                names
            })
            .collect();
        assert_eq!(levels, (0..3).map(layer).collect::<Vec<_>>(), "gap {gap}");
    }
}

#[test]
fn an_overlap_or_a_part_over_another_still_counts() {
    // C on B, over A's top by 1 mm (the contact tolerance): it rests on both.
    let over = cube("A", 0.1, [0.0, 0.0, 0.05])
        + &cube("B", 0.1, [0.0, 0.1, 0.05])
        + &cube("C", 0.1, [0.0, 0.099, 0.15]);
    assert_eq!(needs(&plan(&over), "C"), ["A", "B"]);

    // C on a 0.2 m column B, 0.1 m above A. Its underside over A by 1 mm: A's way up pushes
    // into it (C needs A: C's way in would block A's), and a plan bringing A in last is
    // refused. Flush with A's face, A slides past: C needs B alone, and A may come last.
    let column = |c_y: f64| {
        cube("A", 0.1, [0.0, 0.0, 0.05])
            + "[[part]]\nname = \"B\"\nshape = { box = [0.1, 0.1, 0.2] }\nposition = [0.0, 0.1, 0.1]\n"
            + &cube("C", 0.1, [0.0, c_y, 0.25])
    };
    let last: &[(&str, &[&str])] = &[("B", &[]), ("C", &["B"]), ("A", &[])];
    let (overhang, flush) = (column(0.099), column(0.1));
    assert_eq!(needs(&plan(&overhang), "C"), ["A", "B"]);
    assert_eq!(refused(&overhang, last), (3, "A".into(), "C".into()));
    assert_eq!(needs(&plan(&flush), "C"), ["B"]);
    replay(&flush, last).unwrap();

    // D across the joint of A and B, 3 cm over A (its centre over B, so it stands on B
    // alone): it rests on both, and a plan bringing A in under it is refused.
    let across = cube("A", 0.1, [0.0, 0.0, 0.05])
        + &cube("B", 0.1, [0.0, 0.1, 0.05])
        + &cube("D", 0.1, [0.0, 0.07, 0.15]);
    assert_eq!(needs(&plan(&across), "D"), ["A", "B"]);
    let under: &[(&str, &[&str])] = &[("B", &[]), ("D", &["B"]), ("A", &[])];
    assert_eq!(refused(&across, under), (3, "A".into(), "D".into()));
}
