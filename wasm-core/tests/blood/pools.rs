//! A front that stops at a minimum fills the basin around it; a full basin
//! spills at its lowest rim point; turning the organ drains a pool.

use super::meshes::bowl;
use super::{count, run_balanced, steady};
use bloodstream_core::flow::{SourceFlow, ML_PER_MIN};
use bloodstream_core::stream::{Bleeding, EventKind, StreamOptions};
use bloodstream_core::walk::Stop;
use glam::DVec3;

#[test]
fn a_pool_at_the_bottom_of_a_bowl_has_the_level_of_its_volume() {
    let a = 20.0;
    let s = bowl(a, 0.05, 60);
    let mut b = steady(30.0);
    let id = b.add_source(&s, DVec3::new(0.03, 1.0, 0.01)).unwrap();
    let events = run_balanced(&mut b, &s, 60.0, 1.0 / 30.0);
    assert_eq!(b.droplet(id).unwrap().stop, Some(Stop::Minimum));
    assert_eq!(count(&events, EventKind::Pool), 1);
    let pool = b.pool(id).unwrap().expect("a pool");
    let ledger = b.ledger();
    assert!(
        (pool.volume - ledger.pools).abs() < 1e-9,
        "{pool:?} {ledger:?}"
    );
    // Paraboloid: V(h) = π h² / (2a), so h = √(2aV/π) (V in m³).
    let h = (2.0 * a * pool.volume * 1e-6 / std::f64::consts::PI).sqrt();
    assert!(
        (pool.level - h).abs() < 0.03 * h,
        "level {} vs {h}",
        pool.level
    );
    assert!(!pool.full && pool.area > 0.0);
}

#[test]
fn a_full_tilted_bowl_spills_at_its_lowest_rim_point_and_a_front_runs_on() {
    let s = bowl(2.0, 0.05, 40);
    let gravity = DVec3::new(0.06, -1.0, 0.02);
    let mut b = Bleeding::new(StreamOptions {
        gravity,
        flow: SourceFlow {
            rate: 600.0 * ML_PER_MIN,
            clot_half_life: f64::INFINITY,
            ..SourceFlow::default()
        },
        ..StreamOptions::default()
    })
    .unwrap();
    let id = b.add_source(&s, DVec3::new(-0.03, 1.0, 0.0)).unwrap();
    let events = run_balanced(&mut b, &s, 10.0, 1.0 / 30.0);
    let spill = events.iter().find(|e| e.kind == EventKind::Spill);
    let spill = spill.unwrap_or_else(|| panic!("no spill: {:?} {:?}", b.pool(id), b.ledger()));
    assert!(b.pool(id).unwrap().expect("the first pool").full);
    // The lowest rim point along gravity, by brute force over the boundary vertices.
    let up = -gravity.normalize();
    let lowest = (0..s.vertex_count())
        .filter(|&v| s.is_boundary_vertex(v))
        .map(|v| s.position(v))
        .min_by(|p, q| p.dot(up).total_cmp(&q.dot(up)))
        .unwrap();
    let at = DVec3::from(spill.position);
    assert!(
        at.distance(lowest) < 0.003,
        "spilled at {at}, lowest rim {lowest}"
    );
    assert!(spill.stream != id);
    assert!(b.ledger().on_tissue + b.ledger().lost + b.ledger().in_flight > 0.0);
}

#[test]
fn turning_a_bowl_with_a_pool_by_90_degrees_drains_it_as_a_moving_front() {
    let s = bowl(20.0, 0.05, 40);
    let mut b = steady(30.0);
    let id = b.add_source(&s, DVec3::new(0.03, 1.0, 0.01)).unwrap();
    run_balanced(&mut b, &s, 20.0, 1.0 / 30.0);
    let before = b.ledger();
    assert!(before.pools > 0.5, "{before:?}");
    b.set_gravity(&s, DVec3::new(1.0, 0.0, 0.0)).unwrap();
    let drained = b.take_events();
    assert_eq!(count(&drained, EventKind::Drain), 1);
    let after = b.ledger();
    assert_eq!(after.pools, 0.0);
    assert!(
        (after.fronts - (before.fronts + before.pools)).abs() < 1e-9,
        "{before:?} → {after:?}"
    );
    assert!(after.imbalance() < 1e-9);
    b.step(&s, 1.0 / 30.0).unwrap();
    assert!(
        b.droplet(id).unwrap().speed > 0.0,
        "the pool runs as a front"
    );
}
