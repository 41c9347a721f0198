//! A caller chains the stages and converts each one's error with `?`: what `aerie::Error`
//! keeps of each (its variant, code, file and help) and how it renders.

use aerie::Error;
use aerie::htn::{Domain, Planner, Problem};
use aerie::syntax::Source;
use std::path::Path;

/// Runs the stages a caller chains, each error converted by `?`.
fn plan_and_schedule(domain: &str, scene: &str) -> Result<usize, Error> {
    let domain = Domain::parse(&Source::new("d.jshop", domain))?;
    let problem = Problem::parse(
        &Source::new("p.jshop", "(defproblem p d () ((!go)))"),
        &domain,
    )?;
    let solution = Planner::new(&domain)
        .solve(&problem)
        .map_err(|e| e.diagnostics(&domain, Some(&problem)))?;
    aerie::scene::parse(scene, "scene.toml", Path::new("."))?;
    aerie::temporal::Schedule::from_json("schedule.json", "[]", 1)?;
    Ok(solution.plans.len())
}

#[test]
fn a_jshop2_error_is_drawn_against_its_file() {
    let e = plan_and_schedule("(defdomain d (\n  (:operator (!go) ?x () ())))", "").unwrap_err();
    assert!(matches!(e, Error::Jshop2(_)));
    assert!(e.code().starts_with("aerie::"), "{}", e.code());
    let shown = e.render(false);
    assert!(shown.contains("d.jshop:2:"), "{shown}");
    assert!(!shown.contains('\u{1b}'), "no colour: {shown}");
}

#[test]
fn a_scene_error_keeps_its_code_place_and_help() {
    let domain = "(defdomain d ((:operator (!go) () () ())))";
    let e = plan_and_schedule(domain, "[[part]]\nname = 3\n").unwrap_err();
    assert!(matches!(e, Error::Scene(_)), "{e:?}");
    assert!(e.code().starts_with("aerie::scene::"), "{}", e.code());
    let shown = e.render(false);
    assert!(shown.contains("scene.toml"), "{shown}");
    assert!(shown.contains(&e.code()), "{shown}");
}

#[test]
fn an_empty_scene_says_what_to_add() {
    let domain = "(defdomain d ((:operator (!go) () () ())))";
    let e = plan_and_schedule(domain, "").unwrap_err();
    assert_eq!(e.code(), "aerie::scene::no_parts");
    let shown = e.render(false);
    assert!(shown.contains("the scene has no parts"), "{shown}");
    assert!(shown.contains("[[part]]"), "the help: {shown}");
}

#[test]
fn a_schedule_error_converts_too() {
    let domain = "(defdomain d ((:operator (!go) () () ())))";
    let e = plan_and_schedule(domain, aerie::scene::ARCAS11).unwrap_err();
    assert!(matches!(e, Error::Schedule(_)), "{e:?}");
    assert!(e.code().starts_with("aerie::temporal::"), "{}", e.code());
}
