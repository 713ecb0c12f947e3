//! The walker's contract: steps, caps, cuts and starts.

use super::*;

#[test]
fn walker_keeps_returning_its_stop() {
    let s = surface(&paraboloid(20, 22));
    let mut walker = Walker::new(&s, start_above(&s, 0.5, 0.5), DOWN, 1000);
    let mut last = None;
    let stop = loop {
        match walker.next(&s) {
            Step::Move(segment) => last = Some(segment),
            Step::Stop(stop) => break stop,
        }
    };
    let last = last.expect("the walk moved before it stopped");
    assert_eq!(
        stop,
        Stop::Minimum,
        "a paraboloid's walk ends at its bottom"
    );
    for _ in 0..5 {
        assert_eq!(walker.next(&s), Step::Stop(stop));
        // It stays where its last move ended (hops after it undone).
        assert_eq!(walker.point(), last.end);
    }
    // Where it stopped is a real stop: a fresh walk from there has no move to make
    // (a walker that stopped early, or reported a point it never reached, moves on).
    let mut again = Walker::new(&s, walker.point(), DOWN, 1000);
    assert_eq!(again.next(&s), Step::Stop(stop));
    assert_eq!(again.steps(), 0);
}

#[test]
fn max_steps_caps_the_walk() {
    let s = surface(&paraboloid(40, 23));
    let track = trace(
        &s,
        start_above(&s, 0.8, 0.3),
        &WalkOptions {
            max_steps: 3,
            ..options(DOWN)
        },
    );
    assert_eq!((track.stop, track.steps), (Stop::MaxSteps, 3));
    assert!(track.segments.len() <= 3);
}

#[test]
fn max_length_cuts_the_last_segment_at_the_exact_length() {
    let s = surface(&paraboloid(40, 24));
    let start = start_above(&s, 0.8, 0.3);
    let full = trace(&s, start, &options(DOWN));
    for limit in [0.05, 0.3, 0.61] {
        let track = trace(
            &s,
            start,
            &WalkOptions {
                max_length: limit,
                ..options(DOWN)
            },
        );
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::MaxLength);
        let length: f64 = track.segments.iter().map(|seg| seg.length()).sum();
        assert!(
            (length - limit).abs() < 1e-12,
            "length {length} vs limit {limit}"
        );
        let end = end_of(&track);
        assert!(
            distance_to_polyline(end, &points(&full)) < 1e-12,
            "the cut point is on the full track"
        );
    }
    let none = trace(
        &s,
        start,
        &WalkOptions {
            max_length: 0.0,
            ..options(DOWN)
        },
    );
    assert_eq!((none.stop, none.segments.len()), (Stop::MaxLength, 0));
}

#[test]
fn starts_on_a_vertex_an_edge_or_a_face_all_walk_down() {
    let s = surface(&paraboloid(30, 25));
    let face = 100;
    let [v0, ..] = s.triangle(face);
    let edge = s.face_edges(face)[1];
    for start in [
        SurfacePoint::Vertex(v0),
        SurfacePoint::Edge { edge, t: 0.3 },
        SurfacePoint::Face {
            face,
            bary: DVec3::new(0.2, 0.2, 0.6),
        },
        SurfacePoint::Face {
            face,
            bary: DVec3::new(0.5, 0.5, 0.0),
        }, // on an edge
        SurfacePoint::Face {
            face,
            bary: DVec3::new(2.0, -1.0, 0.0),
        }, // clamped to a corner
    ] {
        let track = trace(&s, start, &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Minimum, "from {start:?}");
    }
}
