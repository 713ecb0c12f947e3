//! Defects 2–4: sizes a file or the options control are refused before they are
//! allocated, node graphs load in linear time, and shared accessors are not copied.

use super::assert_error;
use super::common::{soup, surface};
use super::gltf::{f32_bytes, glb, u32_bytes};
use bloodstream_core::error::ErrorKind;
use bloodstream_core::load::{load, no_files, LoadLimits};
use bloodstream_core::stream::{Bleeding, StreamLimits, StreamOptions};
use glam::DVec3;
use serde_json::json;

/// A GLB whose one mesh is a triangle strip of `n` vertices, used by `instances` nodes.
fn instanced_strip(n: u32, instances: usize) -> Vec<u8> {
    let positions: Vec<f32> = (0..n)
        .flat_map(|i| [(i / 2) as f32 * 1e-3, (i % 2) as f32 * 1e-3, 0.0])
        .collect();
    let bin = f32_bytes(&positions);
    let nodes: Vec<_> = (0..instances)
        .map(|i| json!({ "mesh": 0, "translation": [0.0, 0.0, i as f32 * 0.01] }))
        .collect();
    let doc = json!({
        "bufferViews": [{ "buffer": 0, "byteLength": bin.len() }],
        "accessors": [{ "bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3" }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "mode": 5 }] }],
        "nodes": nodes,
        "scenes": [{ "nodes": (0..instances).collect::<Vec<_>>() }]
    });
    glb(doc, &bin)
}

#[test]
fn instancing_past_max_triangles_is_refused_with_the_limit_named() {
    // 31 instances of a 200,000-vertex strip: 6.2 M triangles from a 2.4 MB file.
    let bytes = instanced_strip(200_000, 31);
    let result = load(&bytes, &no_files, &LoadLimits::default());
    assert_error(result, ErrorKind::Limit, "4194304 triangles (maxTriangles)");
    // The limit is an option: 2 instances fit under 400,000, 3 do not.
    let bytes = instanced_strip(200_000, 3);
    let limits = LoadLimits {
        max_triangles: 400_000,
    };
    assert_error(load(&bytes, &no_files, &limits), ErrorKind::Limit, "400000");
    let two = load(&instanced_strip(200_000, 2), &no_files, &limits).unwrap();
    assert_eq!(two.triangles.len(), 2 * 199_998);
}

#[test]
fn shared_position_accessor_is_copied_only_where_used() {
    // 400 one-triangle primitives, each indexing a different corner of one
    // 100,000-vertex accessor.
    let n = 100_000u32;
    let positions: Vec<f32> = (0..n)
        .flat_map(|i| {
            [
                i as f32 * 1e-5,
                (i % 7) as f32 * 1e-3,
                (i % 3) as f32 * 1e-3,
            ]
        })
        .collect();
    let mut bin = f32_bytes(&positions);
    let indices_at = bin.len();
    let indices: Vec<u32> = (0..400u32)
        .flat_map(|p| [p * 200, p * 200 + 1, p * 200 + 2])
        .collect();
    bin.extend(u32_bytes(&indices));
    let accessors: Vec<_> = std::iter::once(
        json!({ "bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3" }),
    )
    .chain((0..400).map(|p| {
        json!({ "bufferView": 1, "byteOffset": p * 12, "componentType": 5125, "count": 3, "type": "SCALAR" })
    }))
    .collect();
    let primitives: Vec<_> = (1..=400)
        .map(|a| json!({ "attributes": { "POSITION": 0 }, "indices": a }))
        .collect();
    let doc = json!({
        "bufferViews": [
            { "buffer": 0, "byteLength": indices_at },
            { "buffer": 0, "byteOffset": indices_at, "byteLength": 400 * 12 }
        ],
        "accessors": accessors,
        "meshes": [{ "primitives": primitives }],
        "nodes": [{ "mesh": 0 }],
        "scenes": [{ "nodes": [0] }]
    });
    let soup = load(&glb(doc, &bin), &no_files, &LoadLimits::default()).unwrap();
    assert_eq!(soup.triangles.len(), 400);
    assert_eq!(
        soup.positions.len(),
        1200,
        "only the used corners are copied"
    );
    assert_eq!(soup.positions[3].x, f64::from(200.0f32 * 1e-5));
}

#[test]
fn nodes_listing_each_other_200000_times_are_read_once() {
    // Loading is linear in the file: this finishes in well under a second (it took
    // minutes when every visit re-checked and re-pushed all children).
    let children = |c: u32| vec![c; 200_000];
    let doc = json!({
        "nodes": [{ "children": children(1) }, { "children": children(0) }],
        "scenes": [{ "nodes": [0, 1] }]
    });
    let result = load(&glb(doc, &[0; 4]), &no_files, &LoadLimits::default());
    assert_error(result, ErrorKind::Invalid, "no triangles");
}

fn plane() -> bloodstream_core::surface::Surface {
    // A 20 cm square tilted 45° about x.
    let p = |x: f64, z: f64| DVec3::new(x, -z, z);
    surface(&soup(
        &[p(-0.1, -0.1), p(0.1, -0.1), p(0.1, 0.1), p(-0.1, 0.1)],
        &[[0, 2, 1], [0, 3, 2]],
    ))
}

#[test]
fn a_step_that_would_lay_too_many_balls_is_refused_and_leaves_the_bleeding_usable() {
    let s = plane();
    let options = StreamOptions {
        ball_spacing: 1e-12,
        ..StreamOptions::with_ball_radius(0.002)
    };
    let mut b = Bleeding::new(options).unwrap();
    b.add_source(&s, DVec3::new(0.0, 0.1, -0.05)).unwrap();
    let before = b.ball_count();
    assert_error(
        b.step(&s, 1.0 / 60.0),
        ErrorKind::Limit,
        "maxBallsPerStep (100000)",
    );
    assert_eq!(b.ball_count(), before, "nothing was laid");
    b.step(&s, 0.0).unwrap();
    assert_eq!(b.take_new_balls(0).unwrap().len(), 1);
    b.clear();
    assert_eq!(b.ball_count(), 0);
}

#[test]
fn max_balls_caps_the_balls_held_and_new_sources() {
    let s = plane();
    let options = StreamOptions {
        limits: StreamLimits {
            max_balls: 300,
            ..StreamLimits::default()
        },
        ..StreamOptions::with_ball_radius(0.002)
    };
    let mut b = Bleeding::new(options).unwrap();
    b.add_source(&s, DVec3::new(0.0, 0.1, -0.05)).unwrap();
    let mut steps = 0;
    let error = loop {
        steps += 1;
        assert!(steps < 10_000, "the limit was never reached");
        if let Err(e) = b.step(&s, 1.0 / 60.0) {
            break e;
        }
    };
    assert_eq!(error.kind, ErrorKind::Limit);
    assert!(
        error.message.contains("maxBalls (300)"),
        "{}",
        error.message
    );
    assert!(b.ball_count() <= 300);
    let more = (0..400).find_map(|_| b.add_source(&s, DVec3::new(0.05, 0.0, 0.0)).err());
    assert_error(more.map_or(Ok(()), Err), ErrorKind::Limit, "maxBalls");
    assert!(b.ball_count() <= 300);
}

#[test]
fn taking_all_new_balls_at_once_gives_each_sources_own() {
    let s = plane();
    let starts = [DVec3::new(-0.05, 0.1, -0.08), DVec3::new(0.05, 0.1, -0.02)];
    let mut one_by_one = Bleeding::new(StreamOptions::default()).unwrap();
    for at in starts {
        one_by_one.add_source(&s, at).unwrap();
    }
    let mut all_at_once = one_by_one.clone();
    let mut compared = 0;
    for frame in 0..200 {
        one_by_one.step(&s, 1.0 / 60.0).unwrap();
        all_at_once.step(&s, 1.0 / 60.0).unwrap();
        if frame % 7 != 0 {
            continue;
        }
        let all: Vec<(u32, Vec<_>)> = all_at_once
            .take_all_new_balls()
            .into_iter()
            .map(|(id, balls)| (id, balls.to_vec()))
            .collect();
        let each: Vec<(u32, Vec<_>)> = (0..2)
            .map(|id| (id, one_by_one.take_new_balls(id).unwrap().to_vec()))
            .filter(|(_, balls)| !balls.is_empty())
            .collect();
        assert_eq!(all, each, "frame {frame}");
        compared += all.len();
    }
    assert!(compared > 10, "{compared} batches compared");
    let rest: usize = all_at_once
        .take_all_new_balls()
        .iter()
        .map(|(_, b)| b.len())
        .sum();
    let rest_each: usize = (0..2)
        .map(|id| one_by_one.take_new_balls(id).unwrap().len())
        .sum();
    assert_eq!(rest, rest_each);
    let again = all_at_once.take_all_new_balls();
    assert!(again.is_empty(), "nothing is sent twice");
}

#[test]
fn a_resting_wound_with_a_hair_of_room_left_does_not_stall_a_step() {
    // Found by the stream fuzz target (fuzz/regressions/stream-second-step-hangs.bin):
    // the second step never returned, waking the same wound 1 ulp apart.
    let s = surface(&soup(
        &[
            DVec3::new(0.0, 2.84375, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, -2.25, 1.0),
        ],
        &[[0, 1, 2]],
    ));
    let mut b = Bleeding::new(StreamOptions::default()).unwrap();
    b.add_source(&s, DVec3::new(0.0, 1.0, 1e-6)).unwrap();
    b.step(&s, 45.17578125).unwrap();
    b.step(&s, 96.0).unwrap();
    let ledger = b.ledger();
    assert!(ledger.imbalance() < 1e-9, "{ledger:?}");
    assert!(ledger.lost > 0.0, "it dripped off the edge: {ledger:?}");
}

#[test]
fn a_step_after_an_astronomically_long_simulated_time_ends() {
    // Found by the stream fuzz target (fuzz/regressions/stream-huge-time-bisection.bin):
    // after a step of 2.4e24 s, finding a wake-up time to a microsecond never ended
    // (f64 is coarser than that so far out).
    let s = surface(&soup(
        &[
            DVec3::new(0.0, 0.0359375, 0.0),
            DVec3::new(0.01, 0.035, 0.0),
            DVec3::new(0.0, 0.0346875, 0.01),
            DVec3::new(0.01, 0.034375, 0.01),
        ],
        &[[0, 1, 3], [0, 3, 2]],
    ));
    let mut b = Bleeding::new(StreamOptions::default()).unwrap();
    b.add_source(&s, DVec3::new(0.001, 0.04, 0.001)).unwrap();
    for dt in [69.27, 69.27, 2.4178516392292583e24, 69.27, 69.27] {
        // A front still moving makes the huge step too large to take: refused, not hung.
        if let Err(e) = b.step(&s, dt) {
            assert_eq!(e.kind, ErrorKind::Limit, "{}", e.message);
        }
        b.add_source(&s, DVec3::new(0.005, 0.04, 0.005)).unwrap();
    }
    b.step(&s, 1e30)
        .unwrap_or_else(|e| assert_eq!(e.kind, ErrorKind::Limit));
    let ledger = b.ledger();
    assert!(ledger.imbalance() < 1e-6, "{ledger:?}");
}
