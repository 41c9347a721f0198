//! Our own regression domains (`tests/domains/FEATURE/`), one feature each, pinning the
//! enumeration orders of JSHOP2-SPEC §7-14: every plan (`PlanCount::All`) printed as JSHOP2
//! prints it must equal `expected.txt`.

use aerie::htn::{Domain, PlanCount, Planner, Problem};
use aerie::syntax::Source;
use std::path::Path;

fn all_plans(dir: &Path) -> String {
    let d = Source::read(dir.join("domain.jshop")).unwrap();
    let p = Source::read(dir.join("problem.jshop")).unwrap();
    let domain = Domain::parse(&d).unwrap_or_else(|e| panic!("{}", e.render()));
    let problem = Problem::parse(&p, &domain).unwrap_or_else(|e| panic!("{}", e.render()));
    let mut planner = Planner::new(&domain);
    planner.plans(PlanCount::All);
    let sol = planner.solve(&problem).unwrap();
    sol.plans
        .iter()
        .map(|pl| pl.jshop2(problem.names()))
        .collect()
}

#[track_caller]
fn check(feature: &str) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/domains")
        .join(feature);
    let want = std::fs::read_to_string(dir.join("expected.txt")).unwrap();
    let got = all_plans(&dir);
    assert_eq!(got, want, "plans of tests/domains/{feature}");
}

macro_rules! features {
    ($($name:ident),* $(,)?) => { $( #[test] fn $name() { check(stringify!($name)); } )* };
}

features!(
    state_order,
    axiom_order,
    conjunction_order,
    sort_by,
    assign,
    unbound_call,
    method_branches,
    unordered,
    immediate,
    forall_effects,
    protection,
    operators,
    builtins,
    square_root,
    variable_atoms,
    downward_bindings,
    empty_plans,
    costs,
    reduction_focus,
    or_default,
    raw_matching,
);

/// Every folder under tests/domains is listed above (a new one cannot be forgotten).
#[test]
fn every_feature_folder_is_tested() {
    let src = include_str!("htn_regression.rs");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/domains");
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(
            src.contains(&format!("    {name},")),
            "tests/domains/{name} is not in features!"
        );
    }
}
