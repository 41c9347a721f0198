//! Seeded random candidates of an allocation model (the same ones on every run): for the tests
//! that compare the timing model with the planner and for `benches/candidates.rs`. Its [`Rng`]
//! is also the random source of the tests that draw states and queries (`tests/htn/`).

use aerie::allocation::{Candidate, Model};

/// A seeded xorshift.
pub struct Rng(pub u64);

impl Rng {
    pub fn below(&mut self, k: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % k as u64) as usize
    }
}

/// A random allocation that keeps the payloads (a part's two halves on two distinct UAVs),
/// with a random priority order of the parts when `with_order`.
pub fn candidate(model: &Model, rng: &mut Rng, with_order: bool) -> Candidate {
    let m = model.uavs.len();
    let mut assignment = vec![0; model.tasks.len()];
    for part in &model.parts {
        match part.tasks[..] {
            [t] => loop {
                let u = rng.below(m);
                if model.can_carry(t, u, None) {
                    assignment[t] = u;
                    break;
                }
            },
            [t, s] => loop {
                let (u, w) = (rng.below(m), rng.below(m));
                if u != w && model.can_carry(t, u, Some(w)) {
                    assignment[t] = u;
                    assignment[s] = w;
                    break;
                }
            },
            _ => unreachable!("a part has one or two tasks"),
        }
    }
    let order = with_order.then(|| {
        let mut order: Vec<usize> = (0..model.parts.len()).collect();
        for k in (1..order.len()).rev() {
            order.swap(k, rng.below(k + 1));
        }
        order
    });
    Candidate { assignment, order }
}
