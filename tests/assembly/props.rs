//! Properties of the planner on seeded random stable stacks (real physics): a plan exists,
//! every operation's preconditions come earlier, the plan replays stably, XML round-trips.

use aerie::assembly::{self, generate, xml};
use aerie::scene;
use proptest::prelude::*;
use std::collections::HashSet;

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn random_stacks_give_valid_plans(seed in any::<u64>(), parts in 1usize..16) {
        let text = generate::random_stack(seed, parts);
        let s = scene::parse(&text, "random", ".".as_ref()).unwrap();
        let planned = assembly::plan(&s).unwrap();
        let plan = &planned.plan;
        prop_assert_eq!(plan.operations.len(), parts);
        let mut placed = HashSet::new();
        for op in &plan.operations {
            for p in &op.preconditions {
                prop_assert!(placed.contains(p), "{} needs {} which comes later", op.part, p);
            }
            placed.insert(op.part.clone());
        }
        let names: Vec<String> = s.parts.iter().map(|p| p.name.clone()).collect();
        prop_assert_eq!(&xml::from_xml(&xml::to_xml(plan), "p.xml", Some(&names)).unwrap(), plan);
        prop_assert!(assembly::replay(&s, plan).is_ok());
    }
}
