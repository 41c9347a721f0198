//! The flight times of a model's legs, by the scene's rule ([`Location::travel_time`]: the
//! straight-line distance over the speed; a two-UAV carry at the slower UAV's).
//!
//! The search asks for the same legs millions of times, so they are kept in tables of times
//! while those stay small: the legs between parts per distinct speed of the fleet (speeds ×
//! parts²: 7.2 GB for 3,000 parts and 100 speeds, before this cap), the legs from and to home
//! per UAV (UAVs × parts). A table that would hold more than [`MAX_TABLE`] times is not built,
//! and its legs are computed when asked, from the positions, by the same division: the same
//! times either way, in memory linear in the parts and UAVs.

use super::UavInfo;
use crate::scene::{Location, distance};
use nalgebra::Vector3;

/// The most times one table of legs holds (32 MB); past it, its legs are computed when asked.
pub const MAX_TABLE: usize = 1 << 22;

#[derive(Debug, Clone)]
pub(super) struct Travel {
    /// Per part: its stock's and its assembly location's positions ...
    stock: Vec<Vector3<f64>>,
    assembly: Vec<Vector3<f64>>,
    /// ... and the distance it is carried between them.
    carry_distance: Vec<f64>,
    /// Per UAV: its home's position and its speed.
    home: Vec<Vector3<f64>>,
    speed: Vec<f64>,
    /// Index of each UAV's speed among the fleet's distinct speeds (in increasing order).
    speed_of: Vec<usize>,
    /// `carry[s * n + p]`: at distinct speed s, part p from its stock to its assembly
    /// location; empty past [`MAX_TABLE`].
    carry: Vec<f64>,
    /// `link[s * n * n + q * n + p]`: at distinct speed s, from part q's assembly location to
    /// part p's stock (n parts); empty past [`MAX_TABLE`].
    link: Vec<f64>,
    /// `start[u * n + p]`: UAV u from its home to part p's stock, and `finish[u * n + p]`
    /// from part p's assembly location home; empty past [`MAX_TABLE`].
    start: Vec<f64>,
    finish: Vec<f64>,
}

impl Travel {
    pub(super) fn new(
        uavs: &[UavInfo],
        homes: &[&Location],
        stock: &[&Location],
        assembly: &[&Location],
    ) -> Travel {
        let position = |ls: &[&Location]| ls.iter().map(|l| l.position).collect();
        let mut speeds: Vec<f64> = uavs.iter().map(|u| u.speed).collect();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
        let index = |v: f64| speeds.binary_search_by(|s| s.total_cmp(&v)).unwrap_or(0);
        let mut travel = Travel {
            stock: position(stock),
            assembly: position(assembly),
            carry_distance: stock
                .iter()
                .zip(assembly)
                .map(|(s, a)| distance(&s.position, &a.position))
                .collect(),
            home: position(homes),
            speed: uavs.iter().map(|u| u.speed).collect(),
            speed_of: uavs.iter().map(|u| index(u.speed)).collect(),
            carry: Vec::new(),
            link: Vec::new(),
            start: Vec::new(),
            finish: Vec::new(),
        };
        let (n, m) = (stock.len(), uavs.len());
        let fits = |a: usize, b: usize| a.checked_mul(b).is_some_and(|t| t <= MAX_TABLE);
        // per speed, one of its UAVs
        let mut first = vec![usize::MAX; speeds.len()];
        for (u, &s) in travel.speed_of.iter().enumerate().rev() {
            first[s] = u;
        }
        if fits(speeds.len(), n) {
            let t = &travel;
            let carry = first
                .iter()
                .flat_map(|&u| (0..n).map(move |p| t.compute_carry(u, None, p)))
                .collect();
            travel.carry = carry;
        }
        if fits(speeds.len(), n.saturating_mul(n)) {
            let link = first
                .iter()
                .flat_map(|&u| (0..n).flat_map(move |q| (0..n).map(move |p| (u, q, p))))
                .map(|(u, q, p)| travel.compute_link(u, q, p))
                .collect();
            travel.link = link;
        }
        if fits(m, n) {
            let per_uav = |f: &dyn Fn(usize, usize) -> f64| {
                (0..m)
                    .flat_map(|u| (0..n).map(move |p| (u, p)))
                    .map(|(u, p)| f(u, p))
                    .collect()
            };
            travel.start = per_uav(&|u, p| travel.compute_start(u, p));
            travel.finish = per_uav(&|u, p| travel.compute_finish(u, p));
        }
        travel
    }

    /// UAV `u` from its home to part `p`'s stock.
    #[inline(always)]
    pub(super) fn start(&self, u: usize, p: usize) -> f64 {
        match self.start.is_empty() {
            false => self.start[u * self.stock.len() + p],
            true => self.compute_start(u, p),
        }
    }

    /// UAV `u` from part `q`'s assembly location to part `p`'s stock.
    #[inline(always)]
    pub(super) fn link(&self, u: usize, q: usize, p: usize) -> f64 {
        let n = self.stock.len();
        match self.link.is_empty() {
            false => self.link[(self.speed_of[u] * n + q) * n + p],
            true => self.compute_link(u, q, p),
        }
    }

    /// UAV `u` from part `p`'s assembly location home.
    #[inline(always)]
    pub(super) fn finish(&self, u: usize, p: usize) -> f64 {
        match self.finish.is_empty() {
            false => self.finish[u * self.stock.len() + p],
            true => self.compute_finish(u, p),
        }
    }

    /// UAV `u`, with the UAV `partner` if any (at the slower one's speed), carrying part `p`
    /// from its stock to its assembly location.
    #[inline(always)]
    pub(super) fn carry(&self, u: usize, partner: Option<usize>, p: usize) -> f64 {
        if self.carry.is_empty() {
            return self.compute_carry(u, partner, p);
        }
        // the slower speed has the lower index
        let s = match partner {
            Some(v) => self.speed_of[u].min(self.speed_of[v]),
            None => self.speed_of[u],
        };
        self.carry[s * self.stock.len() + p]
    }

    /// UAV `u` over `metres`: a leg that long takes as long as [`Travel::link`] says.
    pub(super) fn over(&self, u: usize, metres: f64) -> f64 {
        metres / self.speed[u]
    }

    /// Per part p, the shortest distance to its stock from another part's assembly location
    /// (infinite in a one-part mission) and the longest from any part's, its own too: a time
    /// grows with the distance, so UAV u's shortest and longest such legs take
    /// [`Travel::over`] these (the same for every speed). Parts² steps, once.
    pub(super) fn legs_to_stock(&self) -> Vec<(f64, f64)> {
        let n = self.stock.len();
        (0..n)
            .map(|p| {
                let from = |q: usize| distance(&self.assembly[q], &self.stock[p]);
                let others = (0..n).filter(|&q| q != p);
                let shortest = others.map(from).fold(f64::INFINITY, f64::min);
                let longest = (0..n).map(from).fold(0.0, f64::max);
                (shortest, longest)
            })
            .collect()
    }

    fn compute_carry(&self, u: usize, partner: Option<usize>, p: usize) -> f64 {
        let speed = match partner {
            Some(v) => self.speed[u].min(self.speed[v]),
            None => self.speed[u],
        };
        self.carry_distance[p] / speed
    }

    fn compute_start(&self, u: usize, p: usize) -> f64 {
        distance(&self.home[u], &self.stock[p]) / self.speed[u]
    }

    fn compute_link(&self, u: usize, q: usize, p: usize) -> f64 {
        distance(&self.assembly[q], &self.stock[p]) / self.speed[u]
    }

    fn compute_finish(&self, u: usize, p: usize) -> f64 {
        distance(&self.assembly[p], &self.home[u]) / self.speed[u]
    }
}
