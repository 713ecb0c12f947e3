//! The walk: an arbitrary small mesh (<= 64 vertices, <= 128 triangles: a
//! height-field grid at any scale, or a soup of any finite f32 coordinates with
//! indices usually in range, see `FuzzMesh`), any gravity (NaN, zero and
//! infinite included), any start (by closest point, or a vertex/edge/face id
//! that may be out of range, with any parameter) and walk options with a
//! max_steps cap of at most 4096 → `Surface::new` → `walk::trace`.
//! Also `stream::timed_trace` from the closest-point starts.
#![no_main]

use arbitrary::Arbitrary;
use bloodstream_core::speed::SpeedLaw;
use bloodstream_core::stream::timed_trace;
use bloodstream_core::surface::SurfacePoint;
use bloodstream_core::walk::{trace, WalkOptions};
use fuzz_common::{assert_finite, FuzzMesh, Id, Num, Vec3Num};
use libfuzzer_sys::fuzz_target;

#[derive(Debug, Arbitrary)]
enum Start {
    Closest(Vec3Num),
    Vertex(Id),
    Edge(Id, Num),
    Face(Id, Vec3Num),
}

#[derive(Debug, Arbitrary)]
struct Input {
    mesh: FuzzMesh,
    gravity: Vec3Num,
    start: Start,
    max_steps: u16,
    max_length: Option<Num>,
    max_time: Num,
}

fuzz_target!(|input: Input| {
    if fuzz_common::verbose() {
        eprintln!("{input:#?}");
    }
    let Some(surface) = input.mesh.surface() else {
        return;
    };
    let options = WalkOptions {
        gravity: input.gravity.0,
        max_steps: u32::from(input.max_steps) % 4097,
        max_length: input.max_length.map_or(f64::INFINITY, |n| n.0),
    };
    let start = match input.start {
        Start::Closest(p) => surface.closest_point(p.0),
        Start::Vertex(v) => SurfacePoint::Vertex(v.0),
        Start::Edge(edge, t) => SurfacePoint::Edge {
            edge: edge.0,
            t: t.0,
        },
        Start::Face(face, bary) => SurfacePoint::Face {
            face: face.0,
            bary: bary.0,
        },
    };
    let track = trace(&surface, start, &options);
    if fuzz_common::verbose() {
        eprintln!(
            "surface: {:?}\ntrack: {} segments, {} steps, {:?}",
            surface.info(),
            track.segments.len(),
            track.steps,
            track.stop
        );
    }
    // A start that is not on the surface (an id out of range, a NaN parameter)
    // stops at once as Boundary; its `start` is then whatever `point_position`
    // makes of the unchecked point, NaN included (regressions/walk-offsurface-start-nan.bin).
    if surface.contains(&start) {
        assert_finite("track start", track.start);
    }
    for s in &track.segments {
        assert_finite("segment start", s.from);
        assert_finite("segment end", s.to);
        assert!(
            s.slope.is_finite(),
            "segment slope {} is not finite",
            s.slope
        );
    }
    if let Start::Closest(at) = input.start {
        let max_time = if input.max_time.0 > 0.0 {
            input.max_time.0
        } else {
            f64::INFINITY
        };
        if let Ok(timed) = timed_trace(&surface, at.0, &options, &SpeedLaw::default(), max_time) {
            for p in &timed.points {
                assert_finite("timed point", *p);
            }
        }
    }
});
