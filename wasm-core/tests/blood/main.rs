//! The behaviour of blood: volume conserved in a ledger, rivulets as wide as their
//! flow, drips from overhangs and edges that fall and land, pools, turning.

#[path = "../common/mod.rs"]
mod common;
mod conservation;
mod drips;
mod meshes;
mod pools;
mod tools;
mod width;

use bloodstream_core::flow::{SourceFlow, ML_PER_MIN};
use bloodstream_core::stream::{Bleeding, Event, EventKind, StreamOptions};
use bloodstream_core::surface::Surface;

/// Steps `seconds` in frames of `dt`, checking the ledger balances after every one.
pub fn run_balanced(b: &mut Bleeding, s: &Surface, seconds: f64, dt: f64) -> Vec<Event> {
    let mut events = Vec::new();
    let steps = (seconds / dt).round() as usize;
    for k in 0..steps {
        b.step(s, dt).unwrap_or_else(|e| panic!("step {k}: {e}"));
        let ledger = b.ledger();
        assert!(ledger.imbalance() < 0.01, "step {k}: {ledger:?}");
        events.extend(b.take_events());
    }
    events
}

pub fn count(events: &[Event], kind: EventKind) -> usize {
    events.iter().filter(|e| e.kind == kind).count()
}

pub fn bleeding() -> Bleeding {
    Bleeding::new(StreamOptions::default()).expect("defaults are valid")
}

/// A steady bleed of `rate` mL/min that never clots.
pub fn steady(rate: f64) -> Bleeding {
    Bleeding::new(StreamOptions {
        flow: SourceFlow {
            rate: rate * ML_PER_MIN,
            clot_half_life: f64::INFINITY,
            ..SourceFlow::default()
        },
        ..StreamOptions::default()
    })
    .unwrap()
}
