//! Invariants on random and awkward meshes: downhill, on the surface, terminating, no panics.

use super::*;

#[test]
fn random_blobs_tracks_descend_stay_on_the_surface_and_terminate() {
    let mut rng = Rng(20);
    for blob in 0..6 {
        let s = surface(&common::blob(10 + blob, 0.12, &mut rng));
        assert_eq!(s.info().boundary_edges, 0);
        for _ in 0..25 {
            let gravity = rng.direction() * rng.range(0.1, 20.0);
            let start = s.closest_point(rng.direction() * 1.5);
            let track = trace(
                &s,
                start,
                &WalkOptions {
                    gravity,
                    max_steps: 20_000,
                    ..Default::default()
                },
            );
            check_track(&s, &track, gravity);
            assert!(
                matches!(track.stop, Stop::Minimum | Stop::Flat),
                "closed blob: {:?}",
                track.stop
            );
        }
    }
}

#[test]
fn open_blob_tracks_may_drip_off_the_hole() {
    let mut rng = Rng(21);
    let mut open = common::blob(12, 0.1, &mut rng);
    open.triangles
        .retain(|t| t.iter().all(|&v| open.positions[v as usize].y > -0.6));
    let s = surface(&open);
    assert!(s.info().boundary_edges > 0);
    let mut dripped = 0;
    for _ in 0..40 {
        let track = trace(&s, s.closest_point(rng.direction() * 1.5), &options(DOWN));
        check_track(&s, &track, DOWN);
        dripped += (track.stop == Stop::Boundary) as u32;
    }
    assert!(
        dripped > 20,
        "outside droplets run down to the hole: {dripped}/40"
    );
}

#[test]
fn droplet_flowing_into_a_non_manifold_edge_stops_at_boundary() {
    let v = |x, y, z| DVec3::new(x, y, z);
    let positions = [
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(0.5, 1.0, 0.5),
        v(0.5, -1.0, 0.5),
        v(0.5, -0.5, -1.0),
    ];
    let s = surface(&soup(&positions, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]));
    let start = SurfacePoint::Face {
        face: 0,
        bary: DVec3::splat(1.0 / 3.0),
    };
    let track = trace(&s, start, &options(DOWN));
    check_track(&s, &track, DOWN);
    assert_eq!(track.stop, Stop::Boundary);
    assert!(
        matches!(track.segments.last().map(|seg| seg.end), Some(SurfacePoint::Edge { edge, .. }) if s.edge(edge).non_manifold())
    );
}

#[test]
fn a_start_off_the_surface_or_no_gravity_stops_at_once() {
    let s = surface(&paraboloid(10, 26));
    let bad = [
        SurfacePoint::Vertex(u32::MAX),
        SurfacePoint::Edge {
            edge: 1 << 30,
            t: 0.5,
        },
        SurfacePoint::Face {
            face: 0,
            bary: DVec3::NAN,
        },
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
fn random_soups_never_panic_and_every_walk_terminates_downhill() {
    let mut rng = Rng(28);
    for round in 0..40 {
        // Random points (some repeated, some a hair apart) and random triangles:
        // slivers, non-manifold fans, inconsistent winding, isolated pieces.
        let mut positions: Vec<DVec3> = (0..60)
            .map(|_| rng.direction() * rng.range(0.0, 1.0))
            .collect();
        for k in 0..20 {
            let p = positions[k * 2];
            positions.push(p + rng.direction() * [0.0, 1e-9, 1e-5][k % 3]);
        }
        let count = positions.len() as u32;
        let triangles: Vec<[u32; 3]> = (0..150)
            .map(|_| [0, 1, 2].map(|_| (rng.next_u64() % count as u64) as u32))
            .collect();
        let Ok(s) = Surface::new(&soup(&positions, &triangles), &Default::default()) else {
            continue;
        };
        for _ in 0..20 {
            let gravity = rng.direction();
            let start = s.closest_point(rng.direction() * 1.2);
            let track = trace(
                &s,
                start,
                &WalkOptions {
                    gravity,
                    max_steps: 10_000,
                    ..Default::default()
                },
            );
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
            p.x += 2.0 / 30.0 - 1e-6; // next to the following column
        }
        p.y = 0.3 * p.x + 0.2 * p.z;
    }
    let s = surface(&plane);
    for _ in 0..30 {
        let track = trace(
            &s,
            start_above(&s, rng.range(-0.9, 0.9), rng.range(-0.9, 0.9)),
            &options(DOWN),
        );
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Boundary, "from {}", track.start);
    }
}
