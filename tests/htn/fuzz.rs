//! The planner's fuzz target's checks (`tests/support/fuzz_plan.rs`) on its seeds and on every
//! input the fuzzer broke (`tests/fixtures/fuzz_plan/`).

use std::path::Path;

fn inputs(dir: &str) -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_none_or(|x| x != "md"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_seed_and_every_input_the_fuzzer_broke_plans_cleanly() {
    let seeds = inputs("fuzz/seeds/plan");
    assert!(seeds.len() >= 20, "{} seeds", seeds.len());
    for path in seeds.iter().chain(&inputs("tests/fixtures/fuzz_plan")) {
        let bytes = std::fs::read(path).unwrap();
        let r = std::panic::catch_unwind(|| crate::support::fuzz_plan::check(&bytes));
        assert!(
            r.is_ok(),
            "{} fails the planner fuzz target",
            path.display()
        );
    }
}

#[test]
fn the_seeds_are_our_current_files() {
    // `delivery` and `airlift` held problems since renamed (`two_trucks`, `two_planes`) and
    // most feature domains had changed since the seeds were copied.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut sources: Vec<(String, std::path::PathBuf, std::path::PathBuf)> =
        inputs("tests/domains")
            .into_iter()
            .map(|d| {
                let name = d.file_name().unwrap().to_string_lossy().into_owned();
                (name, d.join("domain.jshop"), d.join("problem.jshop"))
            })
            .collect();
    for name in ["delivery", "airlift"] {
        let files = (
            root.join(format!("domains/{name}.jshop")),
            root.join(format!("problems/{name}.jshop")),
        );
        sources.push((name.to_string(), files.0, files.1));
    }
    assert!(sources.len() >= 20, "{} seeds from files", sources.len());
    for (name, domain, problem) in sources {
        let mut want = std::fs::read(&domain).unwrap();
        want.push(0);
        want.extend(std::fs::read(&problem).unwrap());
        let seed = root.join("fuzz/seeds/plan").join(&name);
        let have = std::fs::read(&seed).unwrap_or_default();
        assert!(
            have == want,
            "{} is not {} + NUL + {}: run scripts/fuzz-plan-seeds",
            seed.display(),
            domain.display(),
            problem.display()
        );
    }
}

#[test]
fn a_callers_variable_inside_an_axiom_query_list_is_not_the_axioms_own() {
    // `(wrap (?y))` with `?y` unbound bound the axiom's `?z` to a list holding the caller's
    // `?y`, whose slot then named the axiom's own `?w` (here: `(box ?z)` compared `(b)` with
    // `?w`'s `k`, no plan) or no slot at all (a panic: the fuzzer's
    // `tests/fixtures/fuzz_plan/axiom_query_list_variable`). Such a variable matches anything.
    use aerie::htn::{Domain, Planner, Problem};
    use aerie::syntax::Source;
    let domain = "(defdomain d (
      (:- (wrap ?z ?w) ((box ?z) (tag ?w)))
      (:method (check) ((v2 ?x) (wrap (?y) k)) ((!done ?x)))
      (:operator (!done ?x) () () ())))";
    let d = Domain::parse(&Source::new("d", domain)).unwrap();
    let problem = "(defproblem p d ((v2 a) (box (b)) (tag k)) ((check)))";
    let p = Problem::parse(&Source::new("p", problem), &d).unwrap();
    let sol = Planner::new(&d).solve(&p).unwrap();
    assert_eq!(sol.plans.len(), 1);
    let text = sol.plans[0].jshop2(p.names());
    assert!(text.contains("(!done a)"), "{text}");
}
