//! Every millilitre bled is somewhere: on the tissue, in flight, on the floor or
//! lost, within 1 % at every step, for any dt, on real organs.

use super::common::load_by_path;
use super::count;
use bloodstream_core::flow::{SourceFlow, ML_PER_MIN};
use bloodstream_core::stream::{Bleeding, EventKind, StreamOptions};
use bloodstream_core::surface::{Surface, SurfaceOptions};
use bloodstream_core::units::UnitChoice;
use glam::DVec3;

const CORPUS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/corpus/organs/");

fn organ(path: &str) -> Surface {
    let bytes = std::fs::read(format!("{CORPUS}{path}")).expect("corpus organ");
    let soup = load_by_path(&bytes, |_| None).unwrap();
    let options = SurfaceOptions {
        units: UnitChoice::Auto,
        ..SurfaceOptions::default()
    };
    Surface::new(&soup, &options).unwrap()
}

/// Ten simulated minutes: four wounds (two pulsing), gravity turned twice.
fn ten_minutes(s: &Surface, dt: f64) -> (Bleeding, usize) {
    let mut b = Bleeding::new(StreamOptions::default()).unwrap();
    let [min, max] = [s.info().bbox.min, s.info().bbox.max].map(DVec3::from);
    let at = |u: f64, v: f64| min + (max - min) * DVec3::new(u, 1.0, v);
    let arterial = SourceFlow {
        rate: 5.0 * ML_PER_MIN,
        pulse: 0.8,
        ..SourceFlow::default()
    };
    b.add_source(s, at(0.3, 0.4)).unwrap();
    b.add_source_with(s, at(0.6, 0.5), arterial).unwrap();
    let (mut t, mut steps, mut events) = (0.0f64, 0, Vec::new());
    while t < 600.0 {
        if (t - 100.0).abs() < dt / 2.0 {
            b.add_source_with(s, at(0.5, 0.7), arterial).unwrap();
            b.add_source(s, at(0.2, 0.2)).unwrap();
        }
        if (t - 200.0).abs() < dt / 2.0 {
            b.set_gravity(s, DVec3::new(0.5, -1.0, 0.2)).unwrap();
        }
        if (t - 400.0).abs() < dt / 2.0 {
            b.set_gravity(s, DVec3::new(-0.3, -1.0, -0.6)).unwrap();
        }
        b.step(s, dt).unwrap();
        let ledger = b.ledger();
        assert!(ledger.imbalance() < 0.01, "t = {t}: {ledger:?}");
        events.extend(b.take_events());
        t += dt;
        steps += 1;
    }
    assert_eq!(count(&events, EventKind::Cut), 4);
    assert!(b.ledger().bled > 5.0, "{:?}", b.ledger());
    (b, steps)
}

#[test]
fn the_ledger_balances_over_ten_minutes_on_corpus_organs() {
    let mut organs = 0;
    for path in ["openhelp/Liver.stl", "sofa/share/mesh/liver-smooth.obj"] {
        let s = organ(path);
        let (b, steps) = ten_minutes(&s, 0.1);
        assert_eq!(steps, 6000);
        let ledger = b.ledger();
        assert!(ledger.imbalance() < 1e-9, "{path}: {ledger:?}");
        organs += 1;
    }
    assert_eq!(organs, 2);
}

#[test]
fn the_same_steps_give_bit_identical_bleeding() {
    let s = organ("openhelp/Liver.stl");
    let (a, _) = ten_minutes(&s, 0.25);
    let (b, _) = ten_minutes(&s, 0.25);
    assert_eq!(format!("{:?}", a.ledger()), format!("{:?}", b.ledger()));
    for id in 0..a.source_count() {
        assert_eq!(a.balls(id).unwrap(), b.balls(id).unwrap());
    }
}

#[test]
fn any_dt_bleeds_the_same_volume() {
    let s = organ("openhelp/Liver.stl");
    let (fine, _) = ten_minutes(&s, 0.05);
    let (coarse, _) = ten_minutes(&s, 0.5);
    let (f, c) = (fine.ledger().bled, coarse.ledger().bled);
    assert!((f - c).abs() < 1e-9 * f, "{f} vs {c}");
}
