//! Sites and fleets made by rule: the `[site]` table generates the stock, assembly and home
//! locations of a scene, `[fleet]` its UAVs, and [`Scene::with_fleet`] resizes a fleet (what
//! `aerie mission --uavs N` flies). `problems/README.md` documents the rules.

use super::error::SceneError;
use super::reader::Reader;
use super::{Location, LocationKind, Part, PartShape, Scene, Uav};
use nalgebra::{Point3, Vector3};
use serde::Deserialize;
use std::collections::HashSet;
use toml::Spanned;

/// `[site]`: every location generated (see [`SiteRule`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSite {
    stock_origin: Option<Spanned<[f64; 3]>>,
    stock_spacing: Option<Spanned<f64>>,
    stock_columns: Option<Spanned<usize>>,
    assembly_clearance: Option<Spanned<f64>>,
    home_origin: Option<Spanned<[f64; 3]>>,
    home_spacing: Option<Spanned<f64>>,
    homes: Option<Spanned<usize>>,
}

/// `[fleet]`: `count` UAVs alike (see [`FleetRule`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFleet {
    pub count: Spanned<usize>,
    payload: Spanned<f64>,
    speed: Spanned<f64>,
    battery: Spanned<f64>,
}

/// How a site is laid out: `None` fields take the default the rule computes from the structure.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SiteRule {
    /// The first stock location (default: 3 m beyond the structure's `+x` side, level with its
    /// `-y` side, on the ground).
    pub stock_origin: Option<Vector3<f64>>,
    /// Metres between stock locations (default: the widest part's footprint diagonal + 0.2 m).
    pub stock_spacing: Option<f64>,
    /// Stock locations per row, rows along `+x`, successive rows towards `-y` (default: the
    /// square root of the number of parts, rounded up).
    pub stock_columns: Option<usize>,
    /// A part's assembly location is this far above its grip point in its final pose (default
    /// 0.5 m, as in arcas11).
    pub assembly_clearance: Option<f64>,
    /// The first home (default: 3 m beyond the stock area's `+x` side, level with its `-y` side).
    pub home_origin: Option<Vector3<f64>>,
    /// Metres between homes (default 1 m), laid out like the stock locations.
    pub home_spacing: Option<f64>,
    /// How many homes (default: one per UAV).
    pub homes: Option<usize>,
}

/// A fleet of `count` UAVs alike: `uav1` .. `uavN`, UAV k at the scene's k-th home (by id).
#[derive(Debug, Clone, PartialEq)]
pub struct FleetRule {
    pub count: usize,
    pub payload: f64,
    pub speed: f64,
    pub battery: f64,
}

const CLEARANCE: f64 = 0.5;
const MARGIN: f64 = 3.0;
const HOME_SPACING: f64 = 1.0;

impl Scene {
    /// Generates every location of the scene by `rule` and sets each part's stock and assembly
    /// location: part k (1-based, in the scene's order) gets stock location 2k-1 and assembly
    /// location 2k, as the paper numbers arcas11; the homes follow (2n+1 ..). The scene's own
    /// locations are replaced.
    pub fn generate_site(&mut self, rule: &SiteRule, homes: usize) {
        let n = self.parts.len();
        let bounds: Vec<(Point3<f64>, Point3<f64>)> = self.parts.iter().map(bounds).collect();
        let (lo, hi) = bounds.iter().fold(
            (
                Point3::from(Vector3::repeat(f64::MAX)),
                Point3::from(Vector3::repeat(f64::MIN)),
            ),
            |(lo, hi), (a, b)| (lo.inf(a), hi.sup(b)),
        );
        let footprint = bounds
            .iter()
            .map(|(a, b)| (b.x - a.x).hypot(b.y - a.y))
            .fold(0.0, f64::max);
        let spacing = rule.stock_spacing.unwrap_or(footprint + 0.2);
        let columns = rule
            .stock_columns
            .unwrap_or_else(|| (n as f64).sqrt().ceil() as usize)
            .max(1);
        let ground = self.ground.height;
        let stock0 = rule
            .stock_origin
            .unwrap_or(Vector3::new(hi.x + MARGIN, lo.y, ground));
        let clearance = rule.assembly_clearance.unwrap_or(CLEARANCE);
        let grid = |origin: Vector3<f64>, spacing: f64, columns: usize, i: usize| {
            origin + Vector3::new((i % columns) as f64, -((i / columns) as f64), 0.0) * spacing
        };
        let mut locations = Vec::with_capacity(2 * n + homes);
        for (k, part) in self.parts.iter_mut().enumerate() {
            let id = 2 * k as u32 + 1;
            locations.push(Location {
                id,
                kind: LocationKind::Stock,
                position: grid(stock0, spacing, columns, k),
                area: Some("stock".into()),
            });
            let grip = part.pose * part.grip_point();
            locations.push(Location {
                id: id + 1,
                kind: LocationKind::Assembly,
                position: grip.coords + Vector3::new(0.0, 0.0, clearance),
                area: Some("assembly".into()),
            });
            part.stock = Some(id);
            part.assembly_location = Some(id + 1);
        }
        let stock_right = stock0.x + (columns.min(n).max(1) - 1) as f64 * spacing;
        let home0 =
            rule.home_origin
                .unwrap_or(Vector3::new(stock_right + MARGIN, stock0.y, ground));
        let home_spacing = rule.home_spacing.unwrap_or(HOME_SPACING);
        let home_columns = (homes as f64).sqrt().ceil().max(1.0) as usize;
        for h in 0..homes {
            locations.push(Location {
                id: (2 * n + h + 1) as u32,
                kind: LocationKind::Home,
                position: grid(home0, home_spacing, home_columns, h),
                area: Some("homes".into()),
            });
        }
        self.locations = locations;
    }

    /// The scene with a fleet of `n` UAVs made from its own (`aerie mission --uavs N`): its
    /// first `n` UAVs; for more, copies of its UAVs in turn (UAV m+j copies UAV ((j-1) mod m)+1's
    /// payload, speed and battery), named `uavK` for the first free K from m+1, each at a new home
    /// added in rows under the scene's homes (1 m apart, as many per row as the homes span in
    /// metres plus one), with ids after the scene's last location.
    pub fn with_fleet(&self, n: usize) -> Result<Scene, SceneError> {
        let m = self.uavs.len();
        if n > MAX_FLEET {
            return Err(SceneError::FleetTooLarge {
                uavs: n,
                max: MAX_FLEET,
            });
        }
        if n == 0 {
            return Err(SceneError::EmptyFleet);
        }
        if m == 0 {
            return Err(SceneError::NoUavsToCopy { uavs: n });
        }
        let mut out = self.clone();
        out.uavs.truncate(n);
        if n <= m {
            return Ok(out);
        }
        let homes: Vec<&Location> = self
            .locations
            .iter()
            .filter(|l| l.kind == LocationKind::Home)
            .collect();
        let (lo, hi) = homes.iter().fold(
            (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN)),
            |(lo, hi), l| (lo.inf(&l.position), hi.sup(&l.position)),
        );
        let columns = ((hi.x - lo.x) / HOME_SPACING).round() as usize + 1;
        let largest = self.locations.iter().map(|l| l.id).max().unwrap_or(0);
        let mut next_id = largest;
        let mut k = m;
        let mut taken: HashSet<String> = out
            .uavs
            .iter()
            .map(|u| u.name.to_ascii_lowercase())
            .collect();
        for j in 0..n - m {
            next_id = next_id.checked_add(1).ok_or(SceneError::NoLocationIds {
                homes: n - m,
                largest,
            })?;
            let position = Vector3::new(
                lo.x + (j % columns) as f64 * HOME_SPACING,
                lo.y - (1 + j / columns) as f64 * HOME_SPACING,
                lo.z,
            );
            out.locations.push(Location {
                id: next_id,
                kind: LocationKind::Home,
                position,
                area: Some("homes".into()),
            });
            let name = loop {
                k += 1;
                let name = format!("uav{k}");
                if taken.insert(name.clone()) {
                    break name;
                }
            };
            let model = &self.uavs[j % m];
            out.uavs.push(Uav {
                name,
                home: next_id,
                ..model.clone()
            });
        }
        Ok(out)
    }
}

/// A part's axis-aligned bounds in its final pose (a cylinder by its bounding box).
fn bounds(part: &Part) -> (Point3<f64>, Point3<f64>) {
    let corners = |h: Vector3<f64>| -> Vec<Point3<f64>> {
        (0..8)
            .map(|i| {
                let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
            })
            .collect()
    };
    let local: Vec<Point3<f64>> = match &part.shape {
        PartShape::Box(size) => corners(size / 2.0),
        PartShape::Cylinder { radius, height } => {
            corners(Vector3::new(*radius, *radius, height / 2.0))
        }
        PartShape::Hull(points) => points.clone(),
        PartShape::Mesh { mesh, .. } => mesh.vertices.clone(),
    };
    local.iter().map(|p| part.pose * p).fold(
        (
            Point3::from(Vector3::repeat(f64::MAX)),
            Point3::from(Vector3::repeat(f64::MIN)),
        ),
        |(lo, hi), p| (lo.inf(&p), hi.sup(&p)),
    )
}

impl Reader<'_> {
    /// The rule of a `[site]` table, its numbers checked.
    pub(super) fn site_rule(&self, raw: &RawSite) -> Result<SiteRule, SceneError> {
        let vector = |v: &Option<Spanned<[f64; 3]>>, key| -> Result<_, SceneError> {
            v.as_ref()
                .map(|v| self.vector(v, key).map(Vector3::from))
                .transpose()
        };
        let number = |v: &Option<Spanned<f64>>, key, lo, hi| -> Result<_, SceneError> {
            v.as_ref().map(|v| self.number(v, key, lo, hi)).transpose()
        };
        let count = |v: &Option<Spanned<usize>>, key, lo: usize, hi: usize| match v {
            Some(c) if !(lo..=hi).contains(c.get_ref()) => {
                self.err(c.span(), format!("`{key}` must be between {lo} and {hi}"))
            }
            c => Ok(c.as_ref().map(|c| *c.get_ref())),
        };
        Ok(SiteRule {
            stock_origin: vector(&raw.stock_origin, "stock_origin")?,
            stock_spacing: number(&raw.stock_spacing, "stock_spacing", 1e-3, 1e4)?,
            stock_columns: count(&raw.stock_columns, "stock_columns", 1, 1 << 20)?,
            assembly_clearance: number(&raw.assembly_clearance, "assembly_clearance", 0.0, 1e3)?,
            home_origin: vector(&raw.home_origin, "home_origin")?,
            home_spacing: number(&raw.home_spacing, "home_spacing", 1e-3, 1e4)?,
            homes: count(&raw.homes, "homes", 0, MAX_FLEET)?,
        })
    }

    /// The rule of a `[fleet]` table, its numbers checked.
    pub(super) fn fleet_rule(&self, raw: &RawFleet) -> Result<FleetRule, SceneError> {
        if !(1..=MAX_FLEET).contains(raw.count.get_ref()) {
            return self.err(
                raw.count.span(),
                format!("`count` must be between 1 and {MAX_FLEET}"),
            );
        }
        Ok(FleetRule {
            count: *raw.count.get_ref(),
            payload: self.number(&raw.payload, "payload", 1e-6, 1e6)?,
            speed: self.number(&raw.speed, "speed", 1e-6, 1e4)?,
            battery: self.number(&raw.battery, "battery", 0.0, 1e12)?,
        })
    }
}

/// The largest fleet a scene may ask for (or list).
pub const MAX_FLEET: usize = 10_000;

/// The most parts a scene may list: the allocation's lower bound takes steps that grow with
/// the square of the parts (its travel tables, capped, no longer do).
pub const MAX_PARTS: usize = 10_000;

impl FleetRule {
    /// The UAVs of the rule, at the scene's homes in id order; `None` if there are fewer homes
    /// than UAVs.
    pub fn uavs(&self, locations: &[Location]) -> Option<Vec<Uav>> {
        let mut homes: Vec<u32> = locations
            .iter()
            .filter(|l| l.kind == LocationKind::Home)
            .map(|l| l.id)
            .collect();
        homes.sort_unstable();
        if homes.len() < self.count {
            return None;
        }
        Some(
            homes[..self.count]
                .iter()
                .enumerate()
                .map(|(k, &home)| Uav {
                    name: format!("uav{}", k + 1),
                    home,
                    payload: self.payload,
                    speed: self.speed,
                    battery: self.battery,
                })
                .collect(),
        )
    }
}
