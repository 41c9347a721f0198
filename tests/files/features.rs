//! Our own regression domains (`tests/domains/FEATURE/`), each pinning one of JSHOP2's
//! enumeration orders: every plan (`PlanCount::All`) printed as JSHOP2 prints it must equal
//! `expected.txt`. One test per folder, `features::FEATURE`.

use aerie::htn::{Domain, PlanCount, Planner, Problem};
use aerie::syntax::Source;
use libtest_mimic::Trial;
use std::path::{Path, PathBuf};

pub fn trials() -> Vec<Trial> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/domains");
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    assert!(dirs.len() >= 20, "the folders of tests/domains");
    dirs.into_iter()
        .map(|dir| {
            let name = dir.file_name().unwrap().to_string_lossy().into_owned();
            Trial::test(format!("features::{name}"), move || {
                let want = std::fs::read_to_string(dir.join("expected.txt")).unwrap();
                assert_eq!(all_plans(&dir), want, "plans of tests/domains/{name}");
                Ok(())
            })
        })
        .collect()
}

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
