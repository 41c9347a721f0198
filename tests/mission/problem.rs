//! Problem generation: Listing 4 for arcas11, fact for fact; read back with no warnings.

use super::paper_allocation;
use aerie::mission::problem::{generate, problem_name};
use aerie::syntax::ast::{Atom, ProblemAst, TermAst};
use aerie::syntax::{Source, parse_problem, print};

/// The facts of a problem, each printed; the items of a `depends` list sorted (Listing 4 does
/// not write its lists in one order, the generator does: see `aerie::mission::problem`).
fn facts(p: &ProblemAst) -> Vec<String> {
    p.pairs[0]
        .state
        .iter()
        .map(|a| {
            let mut a = a.clone();
            if let Atom::Pred(f) = &mut a
                && f.pred.name == "depends"
                && let Some(TermAst::List { items, .. }) = f.args.get_mut(1)
            {
                items.sort_by_key(print::term);
            }
            print::atom(&a)
        })
        .collect()
}

fn arcas11_problem() -> (String, ProblemAst) {
    let scene = aerie::scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let ast = generate(&scene, &plan, &paper_allocation(), "uav_assembly").unwrap();
    let text = print::problem(&ast);
    let read = parse_problem(&Source::new("problem.jshop", text.clone())).unwrap();
    (text, read)
}

#[test]
fn arcas11_with_the_papers_allocation_is_the_listing_4_fixture() {
    let (text, generated) = arcas11_problem();
    let fixture =
        std::fs::read_to_string("tests/fixtures/uav_assembly/arcas11_paper.jshop").unwrap();
    let fixture = parse_problem(&Source::new("arcas11_paper.jshop", fixture)).unwrap();
    assert_eq!(generated.name.name, fixture.name.name);
    assert_eq!(generated.domain.name, fixture.domain.name);
    // the same facts in the same order
    assert_eq!(facts(&generated), facts(&fixture));
    assert_eq!(
        print::task_list(&generated.pairs[0].tasks),
        print::task_list(&fixture.pairs[0].tasks)
    );
    // Listing 4 literally, with the part names as written
    for line in [
        "(at Box001 1)",
        "(at Box011 21)",
        "(assembly_location Box011 22)",
        "(at uav1 23)",
        "(battery uav1 1200)",
        "(remaining_tasks 11)",
        "(depends Box001 nil)",
        "(depends Box003 (Box008 Box009 Box010 Box011))",
        "(assigned Box003 uav1)",
    ] {
        assert!(text.contains(line), "{line} in\n{text}");
    }
    assert!(text.contains("((mission assemble))"));
}

#[test]
fn the_generated_problem_checks_without_warnings() {
    let (text, _) = arcas11_problem();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("problem.jshop");
    std::fs::write(&path, text).unwrap();
    let out = assert_cmd::Command::cargo_bin("aerie")
        .unwrap()
        .args([
            "check",
            "domains/uav_assembly.jshop",
            path.to_str().unwrap(),
        ])
        .assert()
        .success();
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(stderr.contains("0 errors, 0 warnings"), "{stderr}");
}

#[test]
fn problem_names_are_java_identifiers() {
    assert_eq!(problem_name("arcas11"), "arcas11");
    assert_eq!(problem_name("my scene-2"), "my_scene_2");
    assert_eq!(problem_name("3d"), "mission_3d");
}

/// The code of a mission error.
fn code(e: &aerie::mission::MissionError) -> String {
    miette::Diagnostic::code(e)
        .map(|c| c.to_string())
        .unwrap_or_default()
}

// A plan or an allocation of another scene reaches `generate` only from a library caller:
// `aerie mission` plans and allocates its own scene.

#[test]
fn an_assembly_plan_of_another_structure_does_not_fit_the_scene() {
    let scene = aerie::scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let fails = |edit: &dyn Fn(&mut aerie::assembly::AssemblyPlan)| {
        let mut plan = plan.clone();
        edit(&mut plan);
        let e = generate(&scene, &plan, &paper_allocation(), "uav_assembly").unwrap_err();
        (code(&e), e.to_string())
    };
    let last = plan.operations.last().unwrap().part.clone();
    assert_eq!(
        fails(&|p| {
            p.operations.pop();
        }),
        (
            "aerie::mission::plan_missing_part".into(),
            format!("the assembly plan does not assemble `{last}`, a part of the scene")
        )
    );
    assert_eq!(
        fails(&|p| p.operations[0].part = "Box099".into()),
        (
            "aerie::mission::plan_unknown_part".into(),
            "the assembly plan assembles `Box099`, which is not a part of the scene".into()
        )
    );
    let first = plan.operations[0].part.clone();
    assert_eq!(
        fails(&|p| p.operations[1].part = first.clone()),
        (
            "aerie::mission::plan_part_twice".into(),
            format!("the assembly plan assembles `{first}` twice")
        )
    );
    let top = plan.operations.last().unwrap().part.clone();
    assert_eq!(
        fails(&|p| p
            .operations
            .last_mut()
            .unwrap()
            .preconditions
            .push("Box099".into())),
        (
            "aerie::mission::plan_unknown_dependency".into(),
            format!("`{top}` depends on `Box099`, which is not a part of the scene")
        )
    );
}

#[test]
fn an_allocation_of_another_fleet_does_not_fit_the_scene() {
    let scene = aerie::scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let fails = |edit: &dyn Fn(&mut Vec<aerie::mission::problem::Assignment>)| {
        let mut a = paper_allocation();
        edit(&mut a);
        let e = generate(&scene, &plan, &a, "uav_assembly").unwrap_err();
        (code(&e), e.to_string())
    };
    assert_eq!(
        fails(&|a| a[0].0 = "uav9".into()),
        (
            "aerie::mission::allocation_unknown_uav".into(),
            "the allocation gives parts to UAV `uav9`, which is not in the fleet".into()
        )
    );
    assert_eq!(
        fails(&|a| a[1].1.push("Box099".into())),
        (
            "aerie::mission::allocation_unknown_part".into(),
            format!(
                "the allocation gives `Box099` to {}, and it is not a part of the scene",
                paper_allocation()[1].0
            )
        )
    );
    assert_eq!(
        fails(&|a| a[1].0 = a[0].0.clone()),
        (
            "aerie::mission::allocation_uav_twice".into(),
            format!(
                "the allocation lists UAV `{}` twice",
                paper_allocation()[0].0
            )
        )
    );
    assert_eq!(
        fails(&|a| a[0].1.retain(|p| p != "Box008")),
        (
            "aerie::mission::allocation_unassigned_part".into(),
            "the allocation gives `Box008` to no UAV".into()
        )
    );
}
