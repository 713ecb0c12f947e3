//! Surface points: positions, normals, closest point, snapping, bad ids.

use super::*;

#[test]
fn point_position_and_normal_interpolate_over_the_face() {
    let mut rng = Rng(2);
    let s = surface(&common::grid(
        8,
        0.3,
        &mut rng,
        |_, _| false,
        |x, z| 0.3 * x + 0.1 * z,
    ));
    let plane_normal = DVec3::new(-0.3, 1.0, -0.1).normalize();
    for f in 0..s.face_count() {
        let bary = DVec3::new(0.2, 0.3, 0.5);
        let [a, b, c] = s.corners(f);
        let p = s.point_position(&SurfacePoint::Face { face: f, bary });
        assert!(p.distance(a * 0.2 + b * 0.3 + c * 0.5) < 1e-12);
        let n = s.point_normal(&SurfacePoint::Face { face: f, bary });
        assert!(
            n.dot(plane_normal).abs() > 1.0 - 1e-6,
            "a plane's vertex normals are its normal"
        );
    }
}

#[test]
fn closest_point_agrees_with_brute_force() {
    let mut rng = Rng(3);
    let s = surface(&common::blob(12, 0.15, &mut rng));
    for _ in 0..500 {
        let q = rng.direction() * rng.range(0.0, 2.0);
        let found = s.point_position(&s.closest_point(q)).distance(q);
        let brute = (0..s.face_count())
            .map(|f| {
                let [a, b, c] = s.corners(f);
                brute_force_triangle_distance(q, a, b, c)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            (found - brute).abs() < 1e-9,
            "query {q}: {found} vs {brute}"
        );
    }
}

/// Distance to a triangle by sampling-free case analysis: the plane projection
/// if it is inside, else the nearest of the three edges.
fn brute_force_triangle_distance(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let n = (b - a).cross(c - a).normalize();
    let q = p - n * (p - a).dot(n);
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|&(u, w)| (w - u).cross(q - u).dot(n) >= 0.0);
    if inside {
        return p.distance(q);
    }
    let segment = |u: DVec3, w: DVec3| {
        let t = ((p - u).dot(w - u) / (w - u).length_squared()).clamp(0.0, 1.0);
        p.distance(u + (w - u) * t)
    };
    segment(a, b).min(segment(b, c)).min(segment(c, a))
}

#[test]
fn closest_point_outside_the_mesh_lands_on_its_edge_or_vertex() {
    let s = unit_square();
    assert_eq!(s.closest_point(v(-1.0, 0.5, -1.0)), SurfacePoint::Vertex(0));
    match s.closest_point(v(0.5, 0.3, -2.0)) {
        SurfacePoint::Edge { edge, t } => {
            assert_eq!(s.edge(edge).vertices, [0, 1]);
            assert!((t - 0.5).abs() < 1e-12);
        }
        other => panic!("expected the edge 0–1, got {other:?}"),
    }
    assert!(matches!(
        s.closest_point(v(0.7, 1.0, 0.2)),
        SurfacePoint::Face { face: 0, .. }
    ));
    // Not finite: a defined answer, not a panic.
    assert!(s.contains(&s.closest_point(DVec3::NAN)));
}

#[test]
fn snap_moves_points_within_epsilon_onto_edges_and_vertices() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0)];
    let s = surface(&soup(&positions, &[[0, 1, 2]]));
    let near_edge = SurfacePoint::Face {
        face: 0,
        bary: DVec3::new(0.4, 0.6, 1e-12),
    };
    assert!(
        matches!(s.snap(near_edge), Some(SurfacePoint::Edge { t, .. }) if (t - 0.6).abs() < 1e-9)
    );
    let near_vertex = SurfacePoint::Face {
        face: 0,
        bary: DVec3::new(1e-12, 1.0, -1e-12),
    };
    assert_eq!(s.snap(near_vertex), Some(SurfacePoint::Vertex(1)));
    let edge_end = SurfacePoint::Edge {
        edge: 0,
        t: 1.0 - 1e-12,
    };
    assert_eq!(
        s.snap(edge_end),
        Some(SurfacePoint::Vertex(s.edge(0).vertices[1]))
    );
    assert_eq!(
        s.snap(SurfacePoint::Face {
            face: 5,
            bary: DVec3::X
        }),
        None
    );
}

#[test]
fn out_of_range_ids_give_empty_answers_not_panics() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0)];
    let s = surface(&soup(&positions, &[[0, 1, 2]]));
    let big = u32::MAX;
    assert_eq!(s.position(big), DVec3::ZERO);
    assert_eq!(s.face_normal(big), DVec3::ZERO);
    assert!(s.vertex_faces(big).is_empty() && s.vertex_edges(big).next().is_none());
    assert_eq!(s.edge(big).faces, [NO_FACE; 2]);
    let _ = s.point_position(&SurfacePoint::Edge { edge: big, t: 0.5 });
    let _ = s.point_normal(&SurfacePoint::Face {
        face: big,
        bary: DVec3::X,
    });
    assert!(!s.contains(&SurfacePoint::Vertex(3)));
}

#[test]
fn batched_queries_answer_exactly_as_one_at_a_time_in_the_order_asked() {
    let mut rng = Rng(9);
    let s = surface(&common::blob(12, 0.15, &mut rng));
    let points: Vec<DVec3> = (0..300)
        .map(|_| rng.direction() * rng.range(0.0, 2.0))
        .collect();
    let batched = s.closest_points(&points);
    let positions = s.closest_positions(&points);
    assert_eq!(batched.len(), points.len());
    assert_eq!(positions.len(), points.len());
    for ((p, answer), at) in points.iter().zip(&batched).zip(&positions) {
        assert_eq!(*answer, s.closest_point(*p));
        // The point as found, before the snap (which moves it by at most 1e-9 of a face).
        assert_eq!(*at, s.closest_position(*p));
        assert!(at.distance(s.point_position(answer)) <= 1e-9 * s.scale());
    }
    // Rays from outside toward the blob's centre hit it; some aimed away miss.
    let rays: Vec<(DVec3, DVec3)> = points
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let origin = p.normalize_or(DVec3::X) * 3.0;
            let towards = if i % 7 == 0 { origin } else { -origin };
            (origin, towards)
        })
        .collect();
    let hits = s.ray_casts(&rays, f64::INFINITY);
    let mut counted = (0, 0);
    for (&(o, d), hit) in rays.iter().zip(&hits) {
        assert_eq!(*hit, s.ray_cast(o, d, f64::INFINITY));
        if hit.is_some() {
            counted.0 += 1;
        } else {
            counted.1 += 1;
        }
    }
    assert!(
        counted.0 > 200 && counted.1 > 20,
        "hits and misses: {counted:?}"
    );
}
