//! The search over priority orders (`Settings::orders`): its moves shift one part in the order
//! and are undone when rejected, and the routes and their times are kept up to date as they go
//! (only the routes whose visit order changes are re-sorted and timed again). What the search
//! reports for its result, after any number of such moves, is what a fresh evaluation of that
//! allocation gives.

use super::*;
use std::sync::OnceLock;

/// arcas11's model with 4 UAVs (with parts of two tasks, two-UAV carries and routes of several
/// visits).
fn arcas11() -> &'static Model {
    static ONCE: OnceLock<Model> = OnceLock::new();
    ONCE.get_or_init(|| {
        let s = scene::arcas11_mission();
        let plan = assembly::plan(&s).expect("arcas11 plans").plan;
        Model::new(&s, &plan).expect("arcas11's model")
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// After 1 to 40 steps (moves tried, shifts among them, some undone) from the first
    /// allocation, and after a long search: the best allocation's score is a fresh one's, and
    /// its priority order is the order the mission assembles the parts in.
    #[test]
    fn shifted_orders_keep_the_routes_a_fresh_evaluation_has(
        seed in any::<u64>(), steps in 1u64..40, balance_weight in 0.0f64..20.0
    ) {
        let model = arcas11();
        for step_limit in [steps, 2000] {
            let settings = Settings {
                seed,
                step_limit,
                balance_weight,
                orders: true,
                ..Settings::default()
            };
            let solved = allocation::solve(model, &settings, None, &mut |_| {}).unwrap();
            let fresh = allocation::evaluate(model, &solved.candidate, balance_weight, None);
            prop_assert_eq!(solved.allocation.score, fresh);
            let order = solved.candidate.order.as_deref();
            prop_assert!(order.is_some(), "the search carries an order");
            prop_assert_eq!(order.unwrap(), &model.plan_order(order)[..]);
            let search = solved.allocation.search.as_ref().unwrap();
            prop_assert!(search.steps <= step_limit);
        }
    }
}
