//! The walk on analytic surfaces: where the track goes, why it stops, and the
//! invariants every track keeps (downhill, on the surface, terminating).

mod common;

use bloodstream_core::load::TriangleSoup;
use bloodstream_core::surface::{Surface, SurfacePoint};
use bloodstream_core::walk::{trace, Carrier, Step, Stop, Track, WalkOptions, Walker};
use common::{check_track, end_of, height, soup, surface, Rng};
use glam::{DMat3, DQuat, DVec3, Vec3};

const DOWN: DVec3 = DVec3::NEG_Y;

fn options(gravity: DVec3) -> WalkOptions {
    WalkOptions { gravity, ..WalkOptions::default() }
}

/// Droplet dropped above (x, z): the closest surface point to a point high above.
fn start_above(s: &Surface, x: f64, z: f64) -> SurfacePoint {
    let hit = s.closest_point(DVec3::new(x, 10.0, z));
    s.closest_point(DVec3::new(x, s.point_position(&hit).y, z))
}

/// Rebuilds y = f(x, z) after snapping x and z to multiples of 2⁻¹², so that a
/// linear f is exact in f32 and the mesh is exactly what the test says it is.
fn exact_heights(mut s: TriangleSoup, f: impl Fn(f64, f64) -> f64) -> TriangleSoup {
    let q = |v: f32| (v as f64 * 4096.0).round() / 4096.0;
    for p in s.positions.iter_mut() {
        let (x, z) = (q(p.x), q(p.z));
        *p = Vec3::new(x as f32, f(x, z) as f32, z as f32);
    }
    s
}

fn paraboloid(n: u32, seed: u64) -> TriangleSoup {
    common::disc(n, 0.3, &mut Rng(seed), |x, z| 0.5 * (x * x + z * z))
}

fn points(track: &Track) -> Vec<DVec3> {
    std::iter::once(track.start).chain(track.segments.iter().map(|s| s.to)).collect()
}

#[test]
fn tilted_plane_track_is_straight_along_projected_gravity() {
    let (a, b) = (0.375, 0.25);
    let mut rng = Rng(10);
    let plane = exact_heights(common::grid(24, 0.35, &mut rng, |_, _| false, |_, _| 0.0), |x, z| a * x + b * z);
    let s = surface(&plane);
    let normal = DVec3::new(-a, 1.0, -b).normalize();
    let along = (DOWN - normal * DOWN.dot(normal)).normalize();
    let tan_dip = (a * a + b * b).sqrt();
    for (x, z) in [(0.6, 0.7), (0.1, 0.9), (-0.3, 0.2), (0.85, -0.4)] {
        let track = trace(&s, start_above(&s, x, z), &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Boundary);
        assert!(track.segments.len() > 5, "crosses many faces");
        for p in points(&track) {
            let off = (p - track.start) - along * (p - track.start).dot(along);
            assert!(off.length() < 1e-9 * s.scale(), "point {p} is {} off the line", off.length());
        }
        for seg in &track.segments {
            assert!((seg.slope - tan_dip).abs() < 1e-9, "slope {} vs tan(dip) {tan_dip}", seg.slope);
        }
        let end = end_of(&track);
        assert!(end.x.abs().max(end.z.abs()) > 1.0 - 1e-6, "ends on the plane's edge, at {end}");
    }
}

#[test]
fn paraboloid_track_runs_radially_to_the_bottom() {
    let n = 60;
    let s = surface(&paraboloid(n, 11));
    let cell = 2.0 / n as f64;
    for k in 0..8 {
        let angle = 0.35 + k as f64 * std::f64::consts::TAU / 8.0;
        let track = trace(&s, start_above(&s, 0.9 * angle.cos(), 0.9 * angle.sin()), &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Minimum);
        let start_angle = track.start.z.atan2(track.start.x);
        let mut worst: f64 = 0.0;
        for p in points(&track) {
            let r = p.x.hypot(p.z);
            if r > 0.25 {
                let turn = (p.z.atan2(p.x) - start_angle + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                worst = worst.max(turn.abs());
            }
        }
        assert!(worst < 0.05, "track from angle {angle:.2} turned {worst:.3} rad around the axis");
        let end = end_of(&track);
        assert!(end.x.hypot(end.z) < 2.0 * cell, "ends {} from the apex", end.x.hypot(end.z));
    }
}

#[test]
fn valley_droplet_reaches_the_crease_then_follows_it_downhill() {
    let n = 20;
    let mut rng = Rng(12);
    // y = 0.5|x| + 0.25 z: two flanks meeting at the crease x = 0, falling towards −z.
    let flanks = common::grid(n, 0.3, &mut rng, |i, _| i == n / 2, |_, _| 0.0);
    let s = surface(&exact_heights(flanks, |x, z| 0.5 * x.abs() + 0.25 * z));
    let track = trace(&s, start_above(&s, 0.6, 0.5), &options(DOWN));
    check_track(&s, &track, DOWN);
    let first_edge =
        track.segments.iter().position(|seg| matches!(seg.carrier, Carrier::Edge(_))).expect("flows along the crease");
    // On the flank: straight towards the crease along the flank's gradient (−0.5, −0.25).
    let reach = track.segments[first_edge].from;
    assert!(reach.x.abs() < 1e-9 && (reach.z - 0.2).abs() < 0.02, "reaches the crease at {reach}");
    for seg in &track.segments[first_edge..] {
        assert!(matches!(seg.carrier, Carrier::Edge(_)), "stays on the crease");
        assert!(seg.to.x.abs() < 1e-9 && seg.to.z < seg.from.z);
        assert!((seg.slope - 0.25).abs() < 1e-6, "edge slope {}", seg.slope);
    }
    assert!((end_of(&track).z + 1.0).abs() < 1e-9);
    assert_eq!(track.stop, Stop::Boundary, "runs off the end of the crease");
}

#[test]
fn droplet_on_a_ridge_enters_the_steeper_side() {
    let n = 20;
    let mut rng = Rng(13);
    let roof = common::grid(n, 0.3, &mut rng, |i, _| i == n / 2, |_, _| 0.0);
    let s = surface(&exact_heights(roof, |x, z| if x > 0.0 { -0.5 * x } else { 0.75 * x } + 0.125 * z));
    let ridge = (0..s.edge_count())
        .find(|&e| s.edge(e).vertices.iter().all(|&v| s.position(v).x == 0.0))
        .expect("ridge edge");
    let track = trace(&s, SurfacePoint::Edge { edge: ridge, t: 0.5 }, &options(DOWN));
    check_track(&s, &track, DOWN);
    assert!(matches!(track.segments[0].carrier, Carrier::Face(_)));
    assert!(track.segments[0].to.x < 0.0, "goes down the steeper (x < 0) side");
    assert_eq!(track.stop, Stop::Boundary);
}

#[test]
fn flat_bottomed_bowl_ends_flat_on_the_bottom() {
    let s = surface(&common::disc(40, 0.3, &mut Rng(14), |x, z| (x * x + z * z - 0.16).max(0.0)));
    for k in 0..6 {
        let angle = 0.2 + k as f64;
        let track = trace(&s, start_above(&s, 0.9 * angle.cos(), 0.9 * angle.sin()), &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Flat);
        let end = end_of(&track);
        assert!(end.y.abs() < 1e-9 && end.x.hypot(end.z) < 0.45, "ends on the bottom, at {end}");
    }
}

#[test]
fn terraces_walk_ends_flat_and_never_goes_up() {
    // Along x: flat steps of 4 cells between slopes of 4 cells; breaks on grid lines.
    let n = 40;
    let step = |x: f64| {
        let u = (x + 1.0) * n as f64 / 2.0; // grid units, 0..n
        let (block, within) = ((u / 8.0).floor(), u.rem_euclid(8.0));
        block * 0.2 + (within - 4.0).max(0.0) * 0.05
    };
    let mut rng = Rng(15);
    let mut terraces = common::grid(n, 0.0, &mut rng, |_, _| false, |x, _| step(x));
    for p in terraces.positions.iter_mut() {
        if p.z.abs() < 0.99 {
            p.z += rng.range(-0.01, 0.01) as f32; // irregular, still exact in height
        }
    }
    let s = surface(&terraces);
    for _ in 0..40 {
        let start = start_above(&s, rng.range(-0.95, 0.95), rng.range(-0.95, 0.95));
        let track = trace(&s, start, &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Flat, "from {}", track.start);
    }
}

#[test]
fn flat_shaded_copy_gives_the_same_track() {
    let indexed = paraboloid(40, 16);
    let (a, b) = (surface(&indexed), surface(&common::split_vertices(&indexed)));
    for (x, z) in [(0.8, 0.1), (-0.5, 0.6), (0.05, -0.9)] {
        let ta = trace(&a, start_above(&a, x, z), &options(DOWN));
        let tb = trace(&b, start_above(&b, x, z), &options(DOWN));
        assert_eq!(ta.stop, Stop::Minimum);
        assert_eq!(ta, tb, "welding makes the split copy the same surface");
    }
}

#[test]
fn rotated_scaled_copy_gives_the_transformed_track() {
    let original = paraboloid(40, 17);
    let rotation = DMat3::from_quat(DQuat::from_axis_angle(DVec3::new(1.0, 2.0, -0.5).normalize(), 1.1));
    let (scale, shift) = (3.7, DVec3::new(1.0, -2.0, 0.5));
    let map = |p: DVec3| rotation * p * scale + shift;
    let moved = TriangleSoup {
        positions: original.positions.iter().map(|p| map(p.as_dvec3()).as_vec3()).collect(),
        ..original.clone()
    };
    let (a, b) = (surface(&original), surface(&moved));
    let gravity = rotation * DOWN;
    for (x, z) in [(0.8, 0.1), (-0.5, 0.6)] {
        let ta = trace(&a, start_above(&a, x, z), &options(DOWN));
        let tb = trace(&b, b.closest_point(map(a.point_position(&start_above(&a, x, z)))), &options(gravity));
        check_track(&b, &tb, gravity);
        assert_eq!(ta.stop, tb.stop);
        // f32 rounding of the moved mesh perturbs it by ~1e-7: compare the paths.
        for p in points(&ta) {
            let d = distance_to_polyline(map(p), &points(&tb));
            assert!(d < 1e-4 * b.scale(), "moved point {p} is {d} off the moved track");
        }
    }
}

fn distance_to_polyline(p: DVec3, line: &[DVec3]) -> f64 {
    line.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-300)).clamp(0.0, 1.0);
            p.distance(a + (b - a) * t)
        })
        .fold(line.first().map_or(f64::INFINITY, |a| p.distance(*a)), f64::min)
}

#[test]
fn winding_does_not_change_the_track() {
    let original = paraboloid(30, 18);
    let mut rng = Rng(19);
    let mut flipped = original.clone();
    for t in flipped.triangles.iter_mut() {
        if rng.unit() < 0.5 {
            t.swap(1, 2);
        }
    }
    let (a, b) = (surface(&original), surface(&flipped));
    let ta = trace(&a, start_above(&a, 0.7, -0.4), &options(DOWN));
    let tb = trace(&b, start_above(&b, 0.7, -0.4), &options(DOWN));
    assert_eq!((ta.stop, ta.segments.len()), (tb.stop, tb.segments.len()));
    for (p, q) in points(&ta).iter().zip(points(&tb)) {
        assert!(p.distance(q) < 1e-9);
    }
}

#[test]
fn random_blobs_tracks_descend_stay_on_the_surface_and_terminate() {
    let mut rng = Rng(20);
    for blob in 0..6 {
        let s = surface(&common::blob(10 + blob, 0.12, &mut rng));
        assert_eq!(s.info().boundary_edges, 0);
        for _ in 0..25 {
            let gravity = rng.direction() * rng.range(0.1, 20.0);
            let start = s.closest_point(rng.direction() * 1.5);
            let track = trace(&s, start, &WalkOptions { gravity, max_steps: 20_000, ..Default::default() });
            check_track(&s, &track, gravity);
            assert!(matches!(track.stop, Stop::Minimum | Stop::Flat), "closed blob: {:?}", track.stop);
        }
    }
}

#[test]
fn open_blob_tracks_may_drip_off_the_hole() {
    let mut rng = Rng(21);
    let mut open = common::blob(12, 0.1, &mut rng);
    open.triangles.retain(|t| t.iter().all(|&v| open.positions[v as usize].y > -0.6));
    let s = surface(&open);
    assert!(s.info().boundary_edges > 0);
    let mut dripped = 0;
    for _ in 0..40 {
        let track = trace(&s, s.closest_point(rng.direction() * 1.5), &options(DOWN));
        check_track(&s, &track, DOWN);
        dripped += (track.stop == Stop::Boundary) as u32;
    }
    assert!(dripped > 20, "outside droplets run down to the hole: {dripped}/40");
}

#[test]
fn droplet_flowing_into_a_non_manifold_edge_stops_at_boundary() {
    let v = |x, y, z| DVec3::new(x, y, z);
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.5, 1.0, 0.5), v(0.5, -1.0, 0.5), v(0.5, -0.5, -1.0)];
    let s = surface(&soup(&positions, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]));
    let start = SurfacePoint::Face { face: 0, bary: DVec3::splat(1.0 / 3.0) };
    let track = trace(&s, start, &options(DOWN));
    check_track(&s, &track, DOWN);
    assert_eq!(track.stop, Stop::Boundary);
    assert!(matches!(track.segments.last().map(|seg| seg.end), Some(SurfacePoint::Edge { edge, .. }) if s.edge(edge).non_manifold));
}

#[test]
fn pit_vertex_is_a_minimum_and_every_way_in_ends_there() {
    let mut positions = vec![DVec3::ZERO];
    let mut triangles = Vec::new();
    for k in 0..7u32 {
        let a = k as f64 * std::f64::consts::TAU / 7.0;
        positions.push(DVec3::new(a.cos(), 0.5 + 0.1 * (k % 2) as f64, a.sin()));
        triangles.push([0, 1 + k, 1 + (k + 1) % 7]);
    }
    let s = surface(&soup(&positions, &triangles));
    let at_pit = trace(&s, SurfacePoint::Vertex(0), &options(DOWN));
    assert_eq!((at_pit.stop, at_pit.segments.len()), (Stop::Minimum, 0));
    for f in 0..7 {
        let track = trace(&s, SurfacePoint::Face { face: f, bary: DVec3::new(0.1, 0.5, 0.4) }, &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Minimum);
        assert_eq!(track.segments.last().map(|seg| seg.end), Some(SurfacePoint::Vertex(0)));
    }
}

#[test]
fn droplet_on_a_peak_vertex_goes_down_the_steepest_face() {
    // A pyramid whose apex leans towards +x: the +x face (slope 1/0.7) is the
    // steepest, its downhill direction runs inside its corner, straight to x = 1.
    let v = |x, y, z| DVec3::new(x, y, z);
    let positions = [v(0.3, 1.0, 0.0), v(1.0, 0.0, -1.0), v(1.0, 0.0, 1.0), v(-1.0, 0.0, 1.0), v(-1.0, 0.0, -1.0)];
    let s = surface(&soup(&positions, &[[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]]));
    let track = trace(&s, SurfacePoint::Vertex(0), &options(DOWN));
    check_track(&s, &track, DOWN);
    assert_eq!(track.segments.len(), 1);
    let first = track.segments[0];
    assert_eq!(first.carrier, Carrier::Face(0));
    assert!((first.slope - 1.0 / 0.7).abs() < 1e-6);
    assert!(first.to.distance(v(1.0, 0.0, 0.0)) < 1e-7, "straight down the face, to {}", first.to);
    assert_eq!(track.stop, Stop::Boundary);
}

#[test]
fn vertical_wall_has_a_finite_capped_slope() {
    let v = |x, y| DVec3::new(x, y, 0.0);
    let s = surface(&soup(&[v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)], &[[0, 1, 2], [0, 2, 3]]));
    let track = trace(&s, s.closest_point(v(0.3, 0.8)), &options(DOWN));
    check_track(&s, &track, DOWN);
    assert_eq!(track.stop, Stop::Boundary);
    assert!(track.segments.iter().all(|seg| seg.slope == 1e6));
    assert!((end_of(&track) - v(0.3, 0.0)).length() < 1e-9);
}

#[test]
fn walker_keeps_returning_its_stop() {
    let s = surface(&paraboloid(20, 22));
    let mut walker = Walker::new(&s, start_above(&s, 0.5, 0.5), DOWN, 1000);
    let mut moves = 0;
    let stop = loop {
        match walker.next(&s) {
            Step::Move(_) => moves += 1,
            Step::Stop(stop) => break stop,
        }
    };
    assert!(moves > 0);
    for _ in 0..5 {
        assert_eq!(walker.next(&s), Step::Stop(stop));
    }
    assert_eq!(s.point_position(&walker.point()), s.point_position(&walker.point()));
}

#[test]
fn max_steps_caps_the_walk() {
    let s = surface(&paraboloid(40, 23));
    let track = trace(&s, start_above(&s, 0.8, 0.3), &WalkOptions { max_steps: 3, ..options(DOWN) });
    assert_eq!((track.stop, track.steps), (Stop::MaxSteps, 3));
    assert!(track.segments.len() <= 3);
}

#[test]
fn max_length_cuts_the_last_segment_at_the_exact_length() {
    let s = surface(&paraboloid(40, 24));
    let start = start_above(&s, 0.8, 0.3);
    let full = trace(&s, start, &options(DOWN));
    for limit in [0.05, 0.3, 0.61] {
        let track = trace(&s, start, &WalkOptions { max_length: limit, ..options(DOWN) });
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::MaxLength);
        let length: f64 = track.segments.iter().map(|seg| seg.length()).sum();
        assert!((length - limit).abs() < 1e-12, "length {length} vs limit {limit}");
        let end = end_of(&track);
        assert!(distance_to_polyline(end, &points(&full)) < 1e-12, "the cut point is on the full track");
    }
    let none = trace(&s, start, &WalkOptions { max_length: 0.0, ..options(DOWN) });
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
        SurfacePoint::Face { face, bary: DVec3::new(0.2, 0.2, 0.6) },
        SurfacePoint::Face { face, bary: DVec3::new(0.5, 0.5, 0.0) }, // on an edge
        SurfacePoint::Face { face, bary: DVec3::new(2.0, -1.0, 0.0) }, // clamped to a corner
    ] {
        let track = trace(&s, start, &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Minimum, "from {start:?}");
    }
}

#[test]
fn a_start_off_the_surface_or_no_gravity_stops_at_once() {
    let s = surface(&paraboloid(10, 26));
    let bad = [
        SurfacePoint::Vertex(u32::MAX),
        SurfacePoint::Edge { edge: 1 << 30, t: 0.5 },
        SurfacePoint::Face { face: 0, bary: DVec3::NAN },
    ];
    for start in bad {
        let track = trace(&s, start, &options(DOWN));
        assert_eq!((track.stop, track.segments.len()), (Stop::Boundary, 0));
    }
    let start = start_above(&s, 0.5, 0.5);
    for gravity in [DVec3::ZERO, DVec3::NAN] {
        assert_eq!(trace(&s, start, &options(gravity)).stop, Stop::Flat);
    }
}

#[test]
fn gravity_along_any_axis_walks_the_rotated_way() {
    // The tilted plane seen with gravity along +x: the droplet runs towards +x.
    let plane = exact_heights(common::grid(16, 0.3, &mut Rng(27), |_, _| false, |_, _| 0.0), |x, z| 0.5 * x + 0.25 * z);
    let s = surface(&plane);
    let track = trace(&s, start_above(&s, -0.5, 0.0), &options(DVec3::X * 9.81));
    check_track(&s, &track, DVec3::X);
    assert_eq!(track.stop, Stop::Boundary);
    assert!(end_of(&track).x > track.start.x + 0.5);
    assert!(height(DVec3::X, end_of(&track)) < height(DVec3::X, track.start));
}

#[test]
fn random_soups_never_panic_and_every_walk_terminates_downhill() {
    let mut rng = Rng(28);
    for round in 0..40 {
        // Random points (some repeated, some a hair apart) and random triangles:
        // slivers, non-manifold fans, inconsistent winding, isolated pieces.
        let mut positions: Vec<DVec3> = (0..60).map(|_| rng.direction() * rng.range(0.0, 1.0)).collect();
        for k in 0..20 {
            let p = positions[k * 2];
            positions.push(p + rng.direction() * [0.0, 1e-9, 1e-5][k % 3]);
        }
        let count = positions.len() as u32;
        let triangles: Vec<[u32; 3]> = (0..150)
            .map(|_| [0, 1, 2].map(|_| (rng.next_u64() % count as u64) as u32))
            .collect();
        let Ok(s) = Surface::new(&soup(&positions, &triangles), &Default::default()) else { continue };
        for _ in 0..20 {
            let gravity = rng.direction();
            let start = s.closest_point(rng.direction() * 1.2);
            let track = trace(&s, start, &WalkOptions { gravity, max_steps: 10_000, ..Default::default() });
            check_track(&s, &track, gravity);
            assert!(track.steps < 10_000, "round {round}");
        }
    }
}

#[test]
fn sliver_triangles_do_not_trap_the_droplet() {
    // A tilted plane whose grid has columns squeezed to almost nothing: needle faces.
    let mut rng = Rng(29);
    let mut plane = common::grid(30, 0.0, &mut rng, |_, _| false, |_, _| 0.0);
    for p in plane.positions.iter_mut() {
        let column = ((p.x + 1.0) * 15.0).round() as i32;
        if column % 3 == 1 && column < 30 {
            p.x += (2.0 / 30.0 - 1e-6) as f32; // next to the following column
        }
        p.y = 0.3 * p.x + 0.2 * p.z;
    }
    let s = surface(&plane);
    for _ in 0..30 {
        let track = trace(&s, start_above(&s, rng.range(-0.9, 0.9), rng.range(-0.9, 0.9)), &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Boundary, "from {}", track.start);
    }
}
