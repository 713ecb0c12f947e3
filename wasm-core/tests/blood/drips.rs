//! Fronts that reach an underside hang, drop, fall and land where a ray along
//! gravity from the drop first meets the mesh; a new stream starts there.

use super::meshes::{box_over_plate, brute_force_ray, sphere};
use super::{bleeding, count, run_balanced};
use bloodstream_core::stream::{Bleeding, EventKind, Floor, StreamOptions};
use bloodstream_core::walk::Stop;
use glam::DVec3;

#[test]
fn a_front_reaching_a_ceiling_hangs_drips_and_the_drop_lands_below() {
    let s = box_over_plate();
    let mut b = bleeding();
    let first = b.add_source(&s, DVec3::new(0.06, 0.12, 0.01)).unwrap();
    let events = run_balanced(&mut b, &s, 30.0, 1.0 / 60.0);
    assert_eq!(b.droplet(first).unwrap().stop, Some(Stop::Overhang));
    let drips: Vec<_> = events
        .iter()
        .filter(|e| e.kind == EventKind::Drip)
        .collect();
    let lands: Vec<_> = events
        .iter()
        .filter(|e| e.kind == EventKind::Land)
        .collect();
    assert!(!drips.is_empty(), "no drip in 30 s: {:?}", b.ledger());
    assert!(
        lands.len() >= drips.len().saturating_sub(1),
        "{} drips, {} landings",
        drips.len(),
        lands.len()
    );
    for (drip, land) in drips.iter().zip(&lands) {
        let from = DVec3::from(drip.position);
        let expected = brute_force_ray(&s, from, DVec3::NEG_Y).expect("the plate is below");
        let landed = DVec3::from(land.position);
        assert!(
            landed.distance(expected) < 1e-6,
            "landed at {landed}, the ray says {expected}"
        );
        assert!(landed.y.abs() < 1e-9, "on the plate: {landed}");
        assert!(land.stream > first, "a new stream starts where it lands");
        assert!((land.volume - drip.volume).abs() < 1e-12);
    }
    let landed = lands.first().map(|l| l.stream).unwrap_or(first);
    let on_plate = b.droplet(landed).unwrap();
    assert!(
        on_plate.stop.is_some(),
        "a flat plate stops the landed blood"
    );
    assert!(count(&events, EventKind::Lost) == 0);
}

#[test]
fn a_front_running_round_a_sphere_hangs_past_the_equator_and_drips_onto_the_floor() {
    let centre = DVec3::new(0.0, 0.2, 0.0);
    let s = sphere(0.05, centre, 48, 64);
    for f in 0..s.face_count() {
        let c = s.corners(f).iter().sum::<DVec3>() / 3.0;
        assert!(s.face_normal(f).dot(c - centre) > 0.0, "outward normals");
    }
    let floor = Floor {
        point: DVec3::ZERO,
        normal: DVec3::Y,
    };
    let mut b = Bleeding::new(StreamOptions {
        floor: Some(floor),
        ..StreamOptions::default()
    })
    .unwrap();
    let id = b
        .add_source(&s, centre + DVec3::new(0.02, 0.045, 0.0))
        .unwrap();
    let events = run_balanced(&mut b, &s, 40.0, 1.0 / 30.0);
    let d = b.droplet(id).unwrap();
    assert_eq!(d.stop, Some(Stop::Overhang));
    let below = (d.position - centre).normalize().y;
    assert!(
        below < -0.15 && below > -0.35,
        "hangs just past the equator: {below}"
    );
    let floors: Vec<_> = events
        .iter()
        .filter(|e| e.kind == EventKind::Floor)
        .collect();
    assert!(!floors.is_empty(), "drops reach the floor");
    for f in &floors {
        let p = DVec3::from(f.position);
        assert!(
            p.y.abs() < 1e-9
                && DVec3::new(p.x, 0.0, p.z).distance(DVec3::new(d.position.x, 0.0, d.position.z))
                    < 1e-3
        );
    }
    let ledger = b.ledger();
    assert!(ledger.on_floor > 0.0 && ledger.lost == 0.0, "{ledger:?}");
}

#[test]
fn a_drop_from_an_open_edge_with_nothing_below_is_lost() {
    // A 45° plane ending in the air: its lower edge drips.
    let p = |x: f64, z: f64| DVec3::new(x, 0.5 - z, z);
    let s = super::common::surface(&super::common::soup(
        &[
            p(-0.05, -0.05),
            p(0.05, -0.05),
            p(0.05, 0.05),
            p(-0.05, 0.05),
        ],
        &[[0, 2, 1], [0, 3, 2]],
    ));
    let mut b = bleeding();
    let id = b.add_source(&s, p(0.0, -0.04)).unwrap();
    let events = run_balanced(&mut b, &s, 60.0, 0.05);
    assert_eq!(b.droplet(id).unwrap().stop, Some(Stop::Boundary));
    assert!(count(&events, EventKind::Drip) > 0);
    assert_eq!(
        count(&events, EventKind::Drip),
        count(&events, EventKind::Lost) + b.falling_drops().len()
    );
    assert!(b.ledger().lost > 0.0);
}
