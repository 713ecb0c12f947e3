//! The same surface seen differently (split vertices, moved, rewound, other gravity) gives the same track.

use super::*;

#[test]
fn flat_shaded_copy_gives_the_same_track() {
    let indexed = paraboloid(40, 16);
    let (a, b) = (
        surface(&indexed),
        surface(&common::split_vertices(&indexed)),
    );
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
    let rotation = DMat3::from_quat(DQuat::from_axis_angle(
        DVec3::new(1.0, 2.0, -0.5).normalize(),
        1.1,
    ));
    let (scale, shift) = (3.7, DVec3::new(1.0, -2.0, 0.5));
    let map = |p: DVec3| rotation * p * scale + shift;
    let moved = TriangleSoup {
        positions: original.positions.iter().map(|&p| map(p)).collect(),
        ..original.clone()
    };
    let (a, b) = (surface(&original), surface(&moved));
    let gravity = rotation * DOWN;
    for (x, z) in [(0.8, 0.1), (-0.5, 0.6)] {
        let ta = trace(&a, start_above(&a, x, z), &options(DOWN));
        let tb = trace(
            &b,
            b.closest_point(map(a.point_position(&start_above(&a, x, z)))),
            &options(gravity),
        );
        check_track(&b, &tb, gravity);
        assert_eq!(ta.stop, tb.stop);
        // f32 rounding of the moved mesh perturbs it by ~1e-7 of its size, and the
        // track by about as much (seen: 1.3e-7 near the apex): compare the paths.
        for p in points(&ta) {
            let d = distance_to_polyline(map(p), &points(&tb));
            assert!(
                d < 1e-5 * b.scale(),
                "moved point {p} is {d} off the moved track"
            );
        }
    }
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
fn gravity_along_any_axis_walks_the_rotated_way() {
    // The tilted plane seen with gravity along +x: the droplet runs towards +x.
    let plane = exact_heights(
        common::grid(16, 0.3, &mut Rng(27), |_, _| false, |_, _| 0.0),
        |x, z| 0.5 * x + 0.25 * z,
    );
    let s = surface(&plane);
    let track = trace(&s, start_above(&s, -0.5, 0.0), &options(DVec3::X * 9.81));
    check_track(&s, &track, DVec3::X);
    assert_eq!(track.stop, Stop::Boundary);
    assert!(end_of(&track).x > track.start.x + 0.5);
    assert!(height(DVec3::X, end_of(&track)) < height(DVec3::X, track.start));
}
