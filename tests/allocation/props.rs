//! Random fleets and parts: the result never breaks a hard constraint, split parts go to two
//! distinct UAVs whose payloads carry them, and a part no pair carries is the error.

use super::*;

fn fleet() -> impl Strategy<Value = Vec<(f64, f64, [f64; 2])>> {
    prop::collection::vec(
        (0.3f64..1.5, 0.5f64..3.0, (-20.0f64..20.0, -20.0f64..20.0)),
        1..7,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|(payload, speed, (x, y))| (payload, speed, [x, y]))
            .collect()
    })
}

fn parts() -> impl Strategy<Value = Vec<(f64, [f64; 2], [f64; 2])>> {
    prop::collection::vec(
        (
            0.05f64..2.0,
            (-20.0f64..20.0, -20.0f64..20.0),
            (-20.0f64..20.0, -20.0f64..20.0),
        ),
        1..25,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|(w, (sx, sy), (ax, ay))| (w, [sx, sy], [ax, ay]))
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn allocations_keep_every_hard_constraint(
        fleet in fleet(), parts in parts(), seed in any::<u64>(), weight in 0.0f64..50.0
    ) {
        let names: Vec<String> = (0..fleet.len()).map(|i| format!("u{i}")).collect();
        let pnames: Vec<String> = (0..parts.len()).map(|i| format!("P{i}")).collect();
        let uavs: Vec<U> = fleet
            .iter()
            .zip(&names)
            .map(|(&(payload, speed, home), n)| (n.as_str(), home, payload, speed))
            .collect();
        let ps: Vec<P> = parts
            .iter()
            .zip(&pnames)
            .map(|(&(w, s, a), n)| (n.as_str(), w, s, a))
            .collect();
        let s = site(&uavs, &ps);
        let mut payloads: Vec<f64> = fleet.iter().map(|f| f.0).collect();
        payloads.sort_by(|a, b| b.total_cmp(a));
        let pair = payloads[0] + payloads.get(1).copied().unwrap_or(0.0);
        let model = match Model::new(&s, &in_order(&s)) {
            Err(e) => {
                let heaviest = parts.iter().map(|p| p.0).fold(0.0, f64::max);
                prop_assert!(heaviest > payloads[0]);
                match e {
                    AllocationError::TooHeavy { weight, first_payload, second_payload, .. } => {
                        prop_assert!(weight > pair);
                        prop_assert_eq!(first_payload + second_payload, pair);
                    }
                    AllocationError::NeedsPair { .. } => prop_assert_eq!(fleet.len(), 1),
                    other => prop_assert!(false, "unexpected {other}"),
                }
                return Ok(());
            }
            Ok(m) => m,
        };
        prop_assert!(parts.iter().all(|p| p.0 <= pair));
        let settings = Settings { seed, balance_weight: weight, step_limit: 3000, ..Settings::default() };
        let solved = allocation::solve(&model, &settings, None, &mut |_| {}).unwrap();
        let a = &solved.allocation;
        prop_assert_eq!(a.score.hard, 0);
        prop_assert!(a.score.le(&a.search.as_ref().unwrap().construction));
        let payload = |n: &str| fleet[names.iter().position(|x| x == n).unwrap()].0;
        for (pa, &(w, ..)) in a.parts.iter().zip(&parts) {
            if w <= payloads[0] {
                prop_assert_eq!(pa.uavs.len(), 1, "{} kg fits one UAV", w);
                prop_assert!(payload(&pa.uavs[0]) >= w);
            } else {
                prop_assert_eq!(pa.uavs.len(), 2);
                prop_assert_ne!(&pa.uavs[0], &pa.uavs[1]);
                prop_assert!(payload(&pa.uavs[0]) + payload(&pa.uavs[1]) >= w);
            }
        }
        let visits: usize = a.routes.iter().map(|r| r.visits.len()).sum();
        prop_assert_eq!(visits, model.tasks.len());
        let candidate = json::to_candidate(&model, a).unwrap();
        let again = allocation::evaluate(&model, &candidate, weight, None);
        prop_assert_eq!(again, a.score, "the score is that of the allocation written");
    }
}
