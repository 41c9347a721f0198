//! The fleet's homes in a k-d tree, for [`super::check_reach`]: the UAVs that may fly a part's
//! trip on a full battery are found near the trip, without trying every UAV of the fleet.
//!
//! A UAV flies from its home `h` to the stock `s`, on to the assembly location `t` and home, so
//! it covers `|h-s| + |s-t| + |t-h|`, at least `2|h-m| + |s-t|` (`m` the midpoint of `s` and `t`,
//! by the triangle inequality); its battery, less take-off, landing, pick and place, covers
//! `(battery - fixed) × speed` metres. A node whose box is farther from `m` than the largest such
//! reach of its UAVs allows holds no UAV that flies the trip. The bounds are loosened by a
//! relative 1e-9 (of the battery, the durations and the coordinates), a million times the f64
//! rounding of the trip's own sum, so a UAV whose trip the exact check accepts is never cut off.

use crate::scene::{Durations, Location, Uav};
use nalgebra::Vector3;
use std::collections::HashMap;

/// The relative slack of the bounds over rounding.
const SLACK: f64 = 1e-9;
/// The most UAVs in a leaf.
const LEAF: usize = 8;

/// The homes of the fleet's UAVs in a k-d tree (median splits on the widest side of a box),
/// with the largest payload and reach of the UAVs under each node.
pub(super) struct HomeTree {
    /// The UAVs in the tree, each node's a contiguous range.
    entries: Vec<Entry>,
    /// The root first.
    nodes: Vec<Node>,
    /// The UAVs the bounds are not written for (a speed not finite and positive, a battery that
    /// is not a number, a home that is not a location with finite coordinates): tried on every
    /// trip, as before the tree. A fleet read from a scene file has none.
    others: Vec<usize>,
    /// Four times the largest coordinate of the scene's locations: the slack for the rounding
    /// of positions (the midpoint, the distance to a box).
    scale: f64,
}

struct Node {
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    /// The largest payload of its UAVs.
    payload: f64,
    /// The most metres any of its UAVs covers on a full battery, for a trip of one UAV and of a
    /// pair (their pick and place take longer), with the slack.
    reach: [f64; 2],
    start: usize,
    end: usize,
    /// Its two halves, or none for a leaf.
    children: Option<[usize; 2]>,
}

/// A UAV in the tree.
struct Entry {
    /// Its index in the fleet.
    uav: usize,
    home: Vector3<f64>,
    payload: f64,
    reach: [f64; 2],
}

impl HomeTree {
    /// The tree of `fleet`'s homes; `places` is the scene's `location_index`.
    pub(super) fn new(
        fleet: &[Uav],
        locations: &[Location],
        places: &HashMap<u32, &Location>,
        d: &Durations,
    ) -> HomeTree {
        let fixed = [
            (d.pick, d.assembly),
            (d.cooperative_pick, d.cooperative_assembly),
        ]
        .map(|(pick, place)| [d.take_off, pick, place, d.landing]);
        let mut entries = Vec::with_capacity(fleet.len());
        let mut others = Vec::new();
        for (i, u) in fleet.iter().enumerate() {
            let home = places.get(&u.home).map(|l| l.position);
            let reach = fixed.map(|f| {
                let (sum, size) = (
                    f.iter().sum::<f64>(),
                    f.iter().map(|x| x.abs()).sum::<f64>(),
                );
                (u.battery - sum + SLACK * (u.battery.abs() + size)) * u.speed
            });
            match home {
                Some(home)
                    if home.iter().all(|x| x.is_finite())
                        && u.speed.is_finite()
                        && u.speed > 0.0
                        && reach.iter().all(|r| !r.is_nan()) =>
                {
                    entries.push(Entry {
                        uav: i,
                        home,
                        payload: u.payload,
                        reach,
                    })
                }
                _ => others.push(i),
            }
        }
        let largest = locations
            .iter()
            .flat_map(|l| l.position.iter())
            .filter(|x| x.is_finite())
            .fold(0.0, |m, x| f64::max(m, x.abs()));
        let mut nodes = Vec::new();
        if !entries.is_empty() {
            build(&mut nodes, &mut entries, 0);
        }
        HomeTree {
            entries,
            nodes,
            others,
            scale: 4.0 * largest,
        }
    }

    /// The first UAV for which `flies` holds, tried on the UAVs whose bounds allow the trip from
    /// `stock` to `target` (by a pair when `pair`, else lifting `mass`), nearest boxes first;
    /// then on the UAVs outside the tree. `flies` is the exact check: the tree only passes over
    /// UAVs that cannot make the trip.
    pub(super) fn find(
        &self,
        (stock, target): (&Vector3<f64>, &Vector3<f64>),
        pair: bool,
        mass: f64,
        mut flies: impl FnMut(usize) -> bool,
    ) -> Option<usize> {
        let middle = (stock + target) / 2.0;
        let carry = (target - stock).norm();
        let gap = |n: &Node| {
            let outside = (n.lo - middle).sup(&(middle - n.hi)).sup(&Vector3::zeros());
            2.0 * outside.norm() + carry
        };
        // whether UAVs of at most `payload` and `reach` cannot make a trip of at least `gap`
        // metres (a NaN bound, from a NaN position, cuts nothing off)
        let out = |payload: f64, reach: [f64; 2], gap: f64| {
            (!pair && payload < mass)
                || gap * (1.0 - SLACK) - SLACK * self.scale > reach[pair as usize]
        };
        let mut stack = Vec::new();
        if !self.nodes.is_empty() {
            stack.push((0, gap(&self.nodes[0])));
        }
        while let Some((k, g)) = stack.pop() {
            let node = &self.nodes[k];
            if out(node.payload, node.reach, g) {
                continue;
            }
            match node.children {
                None => {
                    let mut leaf = self.entries[node.start..node.end].iter();
                    let gap = |e: &Entry| 2.0 * (e.home - middle).norm() + carry;
                    if let Some(e) = leaf.find(|e| !out(e.payload, e.reach, gap(e)) && flies(e.uav))
                    {
                        return Some(e.uav);
                    }
                }
                Some([a, b]) => {
                    let (ga, gb) = (gap(&self.nodes[a]), gap(&self.nodes[b]));
                    let (near, far) = if ga <= gb {
                        ((a, ga), (b, gb))
                    } else {
                        ((b, gb), (a, ga))
                    };
                    stack.push(far);
                    stack.push(near);
                }
            }
        }
        self.others.iter().copied().find(|&u| flies(u))
    }
}

/// Adds the node of `entries` (from `start` in the tree's order) and those below it to `nodes`,
/// putting `entries` in the tree's order; returns the node's index.
fn build(nodes: &mut Vec<Node>, entries: &mut [Entry], start: usize) -> usize {
    let lo = entries
        .iter()
        .fold(Vector3::repeat(f64::MAX), |lo, e| lo.inf(&e.home));
    let hi = entries
        .iter()
        .fold(Vector3::repeat(f64::MIN), |hi, e| hi.sup(&e.home));
    let payload = entries.iter().map(|e| e.payload).fold(f64::MIN, f64::max);
    let reach = [0, 1].map(|k| entries.iter().map(|e| e.reach[k]).fold(f64::MIN, f64::max));
    let node = nodes.len();
    nodes.push(Node {
        lo,
        hi,
        payload,
        reach,
        start,
        end: start + entries.len(),
        children: None,
    });
    if entries.len() > LEAF {
        let axis = (hi - lo).imax();
        let half = entries.len() / 2;
        entries.select_nth_unstable_by(half, |a, b| a.home[axis].total_cmp(&b.home[axis]));
        let (left, right) = entries.split_at_mut(half);
        let children = [build(nodes, left, start), build(nodes, right, start + half)];
        nodes[node].children = Some(children);
    }
    node
}
