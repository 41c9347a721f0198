//! The UAVs' flights read from a schedule (`aerie::report::track`), which the report's page
//! animates: each UAV's legs between locations, cooperative or not, and where it is at a time.

use crate::support::timed_step;
use aerie::report::track::tracks;
use aerie::temporal::Schedule;

#[test]
fn uavs_fly_their_legs_and_wait_between_them() {
    let scene = aerie::scene::arcas11();
    let s = Schedule::new(
        vec!["uav1".into(), "uav4".into()],
        vec![
            timed_step(0, "!take_off", &["uav1", "23.0"], 0.0, 5.0, &["uav1"]),
            timed_step(0, "!move", &["uav1", "23.0", "1.0"], 5.0, 10.0, &["uav1"]),
            timed_step(
                0,
                "!pick2",
                &["uav1", "uav4", "box001", "1.0"],
                15.0,
                12.0,
                &["uav1", "uav4"],
            ),
            timed_step(
                0,
                "!move2",
                &["uav1", "uav4", "box001", "1.0", "2.0"],
                27.0,
                6.0,
                &["uav1", "uav4"],
            ),
        ],
    );
    let t = tracks(&scene, &s);
    assert_eq!(t.len(), 4);
    assert_eq!(t[0].legs.len(), 2);
    assert!(!t[0].legs[0].cooperative && t[0].legs[1].cooperative);
    assert_eq!(t[3].legs.len(), 1, "uav4 flies the cooperative leg only");
    let home = scene.location(23).unwrap().position;
    let stock = scene.location(1).unwrap().position;
    let p = t[0].position(&scene, 2.0);
    assert_eq!(p, [home.x, home.y, home.z]);
    let p = t[0].position(&scene, 10.0);
    assert!((p[0] - (home.x + stock.x) / 2.0).abs() < 1e-9);
    assert_eq!(t[0].position(&scene, 20.0), [stock.x, stock.y, stock.z]);
    let target = scene.location(2).unwrap().position;
    assert_eq!(t[3].position(&scene, 99.0), [target.x, target.y, target.z]);
}
