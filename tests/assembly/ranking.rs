//! The order the planner removes parts in (`assembly::plan`: assembly by disassembly, the plan
//! its reverse), against a slow reference written here from the rule (problems/README.md):
//! a part may go up when nothing remaining stands over it; of those, the one whose removal
//! frees the most parts goes first, then the highest, then the first in the scene. On seeded
//! random walls of bricks where every such removal leaves the rest standing (each brick rests
//! on bricks covering its whole underside), the planner never backtracks, so its order is the
//! rule's, step by step, whatever it keeps up to date as parts go.

use aerie::assembly;
use aerie::scene::{self, Direction};

/// A brick: `len` cells of 0.1 m along x from cell `x`, in row `row` (0.1 m deep) of layer
/// `layer` (0.05 m high). Bricks side by side touch, as rows do; they slide along each other,
/// so what blocks a part's way up is only what stands over it.
#[derive(Debug, Clone, Copy)]
struct Brick {
    row: usize,
    layer: usize,
    x: usize,
    len: usize,
}

impl Brick {
    /// Whether `self` stands over `other`: higher, and their undersides share an area.
    fn over(&self, other: &Brick) -> bool {
        self.layer > other.layer
            && self.row == other.row
            && self.x < other.x + other.len
            && other.x < self.x + self.len
    }
}

/// SplitMix64.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) % n
    }
}

/// A wall of 2 rows, 6 cells and up to 4 layers: bricks of 1 to 3 cells, some cells left
/// empty, each brick only where the layer below fills every cell under it.
fn wall(seed: u64) -> Vec<Brick> {
    let (rows, cells, layers) = (2, 6, 4);
    let mut rng = Rng(seed);
    let mut bricks: Vec<Brick> = Vec::new();
    // The cells (layer, row, cell) a brick fills.
    let mut filled = std::collections::HashSet::new();
    for layer in 0..layers {
        for row in 0..rows {
            let mut x = 0;
            while x < cells {
                let supported = |c: usize| layer == 0 || filled.contains(&(layer - 1, row, c));
                let mut len = (1 + rng.below(3) as usize).min(cells - x);
                while len > 0 && !(x..x + len).all(supported) {
                    len -= 1;
                }
                if len == 0 || rng.below(5) == 0 {
                    x += 1;
                    continue;
                }
                filled.extend((x..x + len).map(|c| (layer, row, c)));
                bricks.push(Brick { row, layer, x, len });
                x += len;
            }
        }
    }
    // Listed in a shuffled order: the index the rule breaks ties with is the scene's.
    for i in (1..bricks.len()).rev() {
        bricks.swap(i, rng.below(i as u64 + 1) as usize);
    }
    bricks
}

fn scene_text(bricks: &[Brick]) -> String {
    bricks
        .iter()
        .enumerate()
        .map(|(i, b)| {
            format!(
                "[[part]]\nname = \"b{i}\"\nshape = {{ box = [{}, 0.1, 0.05] }}\nposition = [{}, {}, {}]\nmass = {}\n",
                0.1 * b.len as f64,
                0.1 * (b.x as f64 + b.len as f64 / 2.0),
                0.1 * b.row as f64,
                0.05 * b.layer as f64 + 0.025,
                0.2 * b.len as f64,
            )
        })
        .collect()
}

/// The removal order by the rule, every candidate ranked from scratch at every step.
fn by_the_rule(bricks: &[Brick]) -> Vec<usize> {
    let n = bricks.len();
    let mut remaining = vec![true; n];
    let free = |q: usize, remaining: &[bool], without: Option<usize>| {
        (0..n).all(|b| !remaining[b] || Some(b) == without || !bricks[b].over(&bricks[q]))
    };
    let mut order = Vec::new();
    while order.len() < n {
        let ranked = (0..n)
            .filter(|&p| remaining[p] && free(p, &remaining, None))
            .map(|p| {
                let frees = (0..n)
                    .filter(|&q| {
                        remaining[q]
                            && q != p
                            && !free(q, &remaining, None)
                            && free(q, &remaining, Some(p))
                    })
                    .count();
                // Most freed, then highest, then first.
                (
                    std::cmp::Reverse(frees),
                    std::cmp::Reverse(bricks[p].layer),
                    p,
                )
            })
            .min()
            .expect("a top brick is always free");
        remaining[ranked.2] = false;
        order.push(ranked.2);
    }
    order
}

#[test]
fn parts_are_removed_in_the_order_of_the_rule() {
    let mut freeing = 0;
    for seed in 0..12 {
        let bricks = wall(seed);
        let text = scene_text(&bricks);
        let s = scene::parse(&text, "wall.toml", ".".as_ref()).unwrap();
        let plan = assembly::plan(&s)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}\n{text}"))
            .plan;
        let planned: Vec<String> = plan
            .operations
            .iter()
            .rev()
            .map(|o| o.part.clone())
            .collect();
        let rule = by_the_rule(&bricks);
        let expected: Vec<String> = rule.iter().map(|i| format!("b{i}")).collect();
        assert_eq!(planned, expected, "seed {seed}:\n{text}");
        assert!(plan.operations.iter().all(|o| o.approach == Direction::Up));
        // The walls exercise the first key: a removal that frees a part is not always the
        // highest one.
        let highest_first = {
            let mut by_height = rule.clone();
            by_height.sort_by_key(|&i| (std::cmp::Reverse(bricks[i].layer), i));
            by_height
        };
        freeing += usize::from(rule != highest_first);
    }
    assert!(
        freeing >= 3,
        "only {freeing} walls where freeing parts changes the order"
    );
}
