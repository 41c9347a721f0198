//! What the planner's fuzz target checks on one input (`fuzz/fuzz_targets/plan.rs` includes
//! this file; `tests/htn/fuzz.rs` runs it on every input the fuzzer broke, kept in
//! `tests/fixtures/fuzz_plan/`): a domain and a problem that read are planned under small
//! limits (nodes, time, memory, depth) on the planner's deep stack, and planning, printing the
//! plans and rendering an error never panic, hang or run out of memory.
//!
//! The input is the domain's text, a NUL byte, then the problem's text.

use aerie::htn::{self, Domain, MemoryLimit, PlanCount, Planner, Problem};
use aerie::syntax::Source;
use std::time::Duration;

/// Runs the planner on `data` and panics on anything wrong.
pub fn check(data: &[u8]) {
    let Some(nul) = data.iter().position(|&b| b == 0) else {
        return;
    };
    let domain = String::from_utf8_lossy(&data[..nul]).into_owned();
    let problem = String::from_utf8_lossy(&data[nul + 1..]).into_owned();
    let done = htn::on_deep_stack(htn::DeepThread::Planner, move || plan(domain, problem));
    if let Err(e) = done {
        panic!("{e}");
    }
}

fn plan(domain: String, problem: String) {
    let Ok(d) = Domain::parse(&Source::new("domain", domain)) else {
        return;
    };
    let Ok(p) = Problem::parse(&Source::new("problem", problem), &d) else {
        return;
    };
    let mut planner = Planner::new(&d);
    planner
        .plans(PlanCount::First(2))
        .max_nodes(20_000)
        .max_depth(20_000)
        .time_limit(Duration::from_millis(500))
        .memory_limit(MemoryLimit::Bytes(256 << 20))
        .tree(true);
    match planner.solve(&p) {
        Ok(sol) => {
            for plan in &sol.plans {
                let text = plan.jshop2(p.names());
                assert!(text.starts_with("Plan cost: "), "{text}");
                assert_eq!(plan.steps.len(), text.lines().count() - 3, "{text}");
                assert!(
                    plan.tree_text(&d, p.names()).is_some(),
                    "a tree was asked for"
                );
            }
            let _ = sol.text(&d, &p);
        }
        Err(e) => {
            let shown = e.diagnostics(&d, Some(&p)).render();
            assert!(shown.contains(e.code()), "{shown}");
        }
    }
}
