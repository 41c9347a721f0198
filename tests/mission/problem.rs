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
    assert!(stderr.contains("0 error(s), 0 warning(s)"), "{stderr}");
}

#[test]
fn problem_names_are_java_identifiers() {
    assert_eq!(problem_name("arcas11"), "arcas11");
    assert_eq!(problem_name("my scene-2"), "my_scene_2");
    assert_eq!(problem_name("3d"), "mission_3d");
}

#[test]
fn an_allocation_that_does_not_fit_is_an_error() {
    let scene = aerie::scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let mut a = paper_allocation();
    a[0].1.retain(|p| p != "Box008");
    let e = generate(&scene, &plan, &a, "uav_assembly").unwrap_err();
    assert!(
        e.to_string().contains("`Box008` is assigned to no UAV"),
        "{e}"
    );
    let mut a = paper_allocation();
    a[1].0 = "uav9".into();
    let e = generate(&scene, &plan, &a, "uav_assembly").unwrap_err();
    assert!(
        e.to_string().contains("UAV `uav9` is not in the fleet"),
        "{e}"
    );
}

/// The code of a mission error.
fn code(e: &aerie::mission::MissionError) -> String {
    miette::Diagnostic::code(e)
        .map(|c| c.to_string())
        .unwrap_or_default()
}

#[test]
fn an_assembly_plan_of_another_structure_does_not_fit_the_scene() {
    let scene = aerie::scene::arcas11_mission();
    let mut plan = aerie::assembly::plan(&scene).unwrap().plan;
    plan.operations.pop();
    let e = generate(&scene, &plan, &paper_allocation(), "uav_assembly").unwrap_err();
    assert_eq!(code(&e), "aerie::mission::plan_mismatch");
    assert!(
        e.to_string().starts_with(
            "the assembly plan does not fit the scene: the assembly plan does not assemble `Box"
        ),
        "{e}"
    );
}

#[test]
fn an_allocation_naming_a_uav_outside_the_fleet_does_not_fit_the_scene() {
    let scene = aerie::scene::arcas11_mission();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let mut assigned = paper_allocation();
    assigned[0].0 = "uav9".into();
    let e = generate(&scene, &plan, &assigned, "uav_assembly").unwrap_err();
    assert_eq!(code(&e), "aerie::mission::allocation_mismatch");
    assert_eq!(
        e.to_string(),
        "the allocation does not fit the scene: UAV `uav9` is not in the fleet"
    );
}
