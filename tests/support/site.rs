//! A site and a fleet for a scene that has none (the scenes under problems/ but arcas11, and
//! generated stacks), for the allocation's tests and benchmark: part k's stock location in a
//! grid of 0.6 m, 10 m along +x from the structure, its assembly location 0.5 m above its final
//! position, and `uavs` UAVs at homes 1 m apart, 5 m along -x. Payload 0.6 kg (arcas11's UAV),
//! or 0.6 times the heaviest part when that is over 1.2 kg, so that the heaviest parts need two
//! UAVs; speeds 1, 1.25 and 1.5 m/s in turn. Included by path (`#[path = ".../support/site.rs"]`)
//! by tests/allocation and benches/allocation.rs.

use aerie::scene::{Location, LocationKind, Scene, Uav};
use nalgebra::Vector3;

pub fn with_site(mut s: Scene, uavs: usize) -> Scene {
    let mut locations = Vec::new();
    for (k, part) in s.parts.iter_mut().enumerate() {
        let (stock, at) = (2 * k as u32 + 1, 2 * k as u32 + 2);
        let grid = Vector3::new(10.0 + (k % 10) as f64 * 0.6, (k / 10) as f64 * 0.6, 0.0);
        let above = part.pose.translation.vector + Vector3::z() * 0.5;
        for (id, kind, position) in [
            (stock, LocationKind::Stock, grid),
            (at, LocationKind::Assembly, above),
        ] {
            locations.push(Location {
                id,
                kind,
                position,
                area: None,
            });
        }
        (part.stock, part.assembly_location) = (Some(stock), Some(at));
    }
    let heaviest = s.parts.iter().map(|p| p.mass).fold(0.0, f64::max);
    let payload = if heaviest > 1.2 { 0.6 * heaviest } else { 0.6 };
    s.uavs.clear();
    for u in 0..uavs {
        let id = 2 * s.parts.len() as u32 + 1 + u as u32;
        locations.push(Location {
            id,
            kind: LocationKind::Home,
            position: Vector3::new(-5.0, u as f64, 0.0),
            area: None,
        });
        s.uavs.push(Uav {
            name: format!("uav{}", u + 1),
            home: id,
            payload,
            speed: 1.0 + 0.25 * (u % 3) as f64,
            battery: 1000.0,
        });
    }
    s.locations = locations;
    s
}
