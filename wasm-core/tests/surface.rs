//! Surface: welding, degenerate faces, adjacency counts, normals, closest point.

mod common;

use bloodstream_core::error::ErrorKind;
use bloodstream_core::load::{LoadStats, TriangleSoup};
use bloodstream_core::surface::{Surface, SurfaceOptions, SurfacePoint, NO_FACE};
use common::{soup, surface, Rng};
use glam::DVec3;

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// Two triangles sharing the edge (0,0,0)–(0,0,1), the second copy of it moved by `offset` in x.
fn two_triangles_with_seam(offset: f64) -> TriangleSoup {
    let positions = [
        v(0.0, 0.0, 0.0),
        v(0.0, 0.0, 1.0),
        v(-1.0, 0.0, 0.5),
        v(offset, 0.0, 0.0),
        v(offset, 0.0, 1.0),
        v(1.0, 0.0, 0.5),
    ];
    soup(&positions, &[[0, 1, 2], [3, 5, 4]])
}

#[test]
fn seam_vertices_closer_than_the_weld_tolerance_are_welded() {
    let s = surface(&two_triangles_with_seam(1e-9));
    assert_eq!(s.info().vertices, 4);
    assert_eq!(s.info().boundary_edges, 4);
    let shared = s.edge(s.face_edges(0)[0]);
    assert!(shared.faces[0] != NO_FACE && shared.faces[1] != NO_FACE);
}

#[test]
fn vertices_further_apart_than_the_weld_tolerance_stay_apart() {
    let s = surface(&two_triangles_with_seam(1e-3));
    assert_eq!(s.info().vertices, 6);
    assert_eq!(s.info().boundary_edges, 6);
}

#[test]
fn weld_tolerance_is_relative_to_the_model_size() {
    let seam = two_triangles_with_seam(1e-3);
    // 1e-3 apart over a diagonal of ~2.2 is ~4.5e-4 relative.
    let loose = Surface::new(&seam, &SurfaceOptions { weld_tolerance: 1e-3 }).unwrap();
    assert_eq!(loose.info().vertices, 4);
    let exact = Surface::new(&two_triangles_with_seam(1e-9), &SurfaceOptions { weld_tolerance: 0.0 }).unwrap();
    assert_eq!(exact.info().vertices, 6);
}

#[test]
fn flat_shaded_copy_welds_back_to_the_indexed_mesh() {
    let mut rng = Rng(1);
    let indexed = common::grid(30, 0.3, &mut rng, |_, _| false, |x, z| x * x - 0.5 * z);
    let a = surface(&indexed);
    let b = surface(&common::split_vertices(&indexed));
    assert_eq!(a.info(), b.info());
    assert_eq!(a.info().boundary_edges, 120);
    for f in 0..a.face_count() {
        assert_eq!(a.triangle(f), b.triangle(f));
    }
}

#[test]
fn zero_area_triangles_are_dropped_and_counted() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0), v(2.0, 0.0, 0.0), v(1.0, 1e-12, 0.0)];
    let triangles = [
        [0, 1, 2], // kept
        [0, 0, 2], // repeated vertex
        [0, 1, 3], // collinear
        [0, 4, 1], // collapses when 4 welds onto 1
    ];
    let s = surface(&soup(&positions, &triangles));
    assert_eq!(s.info().triangles, 1);
    assert_eq!(s.info().degenerate_triangles, 3);
    assert_eq!(s.info().vertices, 3, "only vertices of kept triangles count");
}

#[test]
fn duplicate_faces_are_dropped_so_the_edge_stays_manifold() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0), v(1.0, 0.0, 1.0)];
    let s = surface(&soup(&positions, &[[0, 1, 2], [1, 3, 2], [2, 1, 0]]));
    assert_eq!(s.info().triangles, 2);
    assert_eq!(s.info().degenerate_triangles, 1);
    assert_eq!(s.info().non_manifold_edges, 0);
    assert_eq!(s.info().boundary_edges, 4);
}

#[test]
fn three_faces_on_one_edge_make_it_non_manifold() {
    let positions = [v(0.0, 0.0, 0.0), v(0.0, 0.0, 1.0), v(1.0, 0.0, 0.5), v(-1.0, 0.0, 0.5), v(0.0, 1.0, 0.5)];
    let s = surface(&soup(&positions, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]));
    let info = s.info();
    assert_eq!((info.non_manifold_edges, info.boundary_edges), (1, 6));
    let spine = s.edge(s.face_edges(0)[0]);
    assert_eq!(spine.vertices, [0, 1]);
    assert!(spine.non_manifold);
    assert_eq!(spine.faces, [NO_FACE, NO_FACE], "the walk treats it as boundary");
    assert!(s.is_boundary_vertex(0));
}

#[test]
fn open_square_has_four_boundary_edges_and_one_shared() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 0.0, 1.0), v(0.0, 0.0, 1.0)];
    let s = surface(&soup(&positions, &[[0, 1, 2], [0, 2, 3]]));
    assert_eq!((s.info().boundary_edges, s.info().non_manifold_edges), (4, 0));
    assert_eq!(s.edge_count(), 5);
    let diagonal = s.edge(s.face_edges(0)[2]);
    assert_eq!(diagonal.vertices, [0, 2]);
    assert_eq!(diagonal.faces, [0, 1]);
    assert_eq!(s.vertex_faces(0), &[0, 1]);
    assert_eq!(s.vertex_faces(1), &[0]);
    assert_eq!(s.vertex_edges(0).len(), 3);
}

#[test]
fn closed_tetrahedron_has_no_boundary_and_consistent_adjacency() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0), v(0.0, 0.0, 1.0)];
    let s = surface(&soup(&positions, &[[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]));
    assert_eq!((s.info().boundary_edges, s.edge_count()), (0, 6));
    for f in 0..4 {
        let t = s.triangle(f);
        for (k, &e) in s.face_edges(f).iter().enumerate() {
            let mut want = [t[k], t[(k + 1) % 3]];
            want.sort();
            assert_eq!(s.edge(e).vertices, want, "face {f} edge {k} is v{k}–v{}", (k + 1) % 3);
            assert!(s.edge(e).faces.contains(&f));
        }
    }
    for vtx in 0..4 {
        assert_eq!(s.vertex_faces(vtx).len(), 3);
        assert_eq!(s.vertex_edges(vtx).len(), 3);
        assert!(!s.is_boundary_vertex(vtx));
        // Outward winding: the area-weighted normal points away from the centroid.
        let out = s.position(vtx) - DVec3::splat(0.25);
        assert!(s.vertex_normal(vtx).dot(out) > 0.0);
        assert!((s.vertex_normal(vtx).length() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn face_normal_is_unit_and_follows_the_winding() {
    let positions = [v(0.0, 0.0, 0.0), v(2.0, 0.0, 0.0), v(0.0, 0.0, -3.0)];
    let up = surface(&soup(&positions, &[[0, 1, 2]]));
    assert!((up.face_normal(0) - DVec3::Y).length() < 1e-12);
    let down = surface(&soup(&positions, &[[0, 2, 1]]));
    assert!((down.face_normal(0) + DVec3::Y).length() < 1e-12);
}

#[test]
fn point_position_and_normal_interpolate_over_the_face() {
    let mut rng = Rng(2);
    let s = surface(&common::grid(8, 0.3, &mut rng, |_, _| false, |x, z| 0.3 * x + 0.1 * z));
    let plane_normal = DVec3::new(-0.3, 1.0, -0.1).normalize();
    for f in 0..s.face_count() {
        let bary = DVec3::new(0.2, 0.3, 0.5);
        let [a, b, c] = s.corners(f);
        let p = s.point_position(&SurfacePoint::Face { face: f, bary });
        assert!(p.distance(a * 0.2 + b * 0.3 + c * 0.5) < 1e-12);
        let n = s.point_normal(&SurfacePoint::Face { face: f, bary });
        assert!(n.dot(plane_normal).abs() > 1.0 - 1e-6, "a plane's vertex normals are its normal");
    }
}

#[test]
fn every_triangle_degenerate_is_an_invalid_model() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(2.0, 0.0, 0.0)];
    for triangles in [vec![[0, 1, 2]], vec![[0, 0, 1], [1, 2, 2]], vec![]] {
        let err = Surface::new(&soup(&positions, &triangles), &SurfaceOptions::default()).err();
        assert_eq!(err.map(|e| e.kind), Some(ErrorKind::Invalid));
    }
}

#[test]
fn bad_indices_and_non_finite_positions_are_errors_not_panics() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)];
    let out_of_range = soup(&positions, &[[0, 1, 7]]);
    assert!(Surface::new(&out_of_range, &SurfaceOptions::default()).is_err());
    let nan = soup(&[v(0.0, 0.0, 0.0), v(f64::NAN, 0.0, 0.0), v(0.0, 1.0, 0.0)], &[[0, 1, 2]]);
    assert!(Surface::new(&nan, &SurfaceOptions::default()).is_err());
    let odd = SurfaceOptions { weld_tolerance: f64::NAN };
    assert!(Surface::new(&soup(&positions, &[[0, 1, 2]]), &odd).is_ok());
}

#[test]
fn info_reports_bbox_and_skipped_primitives() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 2.0, 0.0), v(9.0, 9.0, 9.0)];
    let mut s = soup(&positions, &[[0, 1, 2]]);
    s.stats = LoadStats { primitives: 3, skipped_primitives: 2 };
    let info = *surface(&s).info();
    assert_eq!(info.skipped_primitives, 2);
    assert_eq!(info.vertices, 3, "the unused vertex is not counted");
    assert_eq!(info.bbox.min, [0.0, 0.0, 0.0]);
    assert_eq!(info.bbox.max, [1.0, 2.0, 0.0]);
    let json = serde_json::to_string(&info).unwrap();
    assert!(json.contains("\"boundaryEdges\":3") && json.contains("\"degenerateTriangles\":0"));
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
        assert!((found - brute).abs() < 1e-9, "query {q}: {found} vs {brute}");
    }
}

/// Distance to a triangle by sampling-free case analysis: the plane projection
/// if it is inside, else the nearest of the three edges.
fn brute_force_triangle_distance(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let n = (b - a).cross(c - a).normalize();
    let q = p - n * (p - a).dot(n);
    let inside = [(a, b), (b, c), (c, a)].iter().all(|&(u, w)| (w - u).cross(q - u).dot(n) >= 0.0);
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
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 0.0, 1.0), v(0.0, 0.0, 1.0)];
    let s = surface(&soup(&positions, &[[0, 1, 2], [0, 2, 3]]));
    assert_eq!(s.closest_point(v(-1.0, 0.5, -1.0)), SurfacePoint::Vertex(0));
    match s.closest_point(v(0.5, 0.3, -2.0)) {
        SurfacePoint::Edge { edge, t } => {
            assert_eq!(s.edge(edge).vertices, [0, 1]);
            assert!((t - 0.5).abs() < 1e-12);
        }
        other => panic!("expected the edge 0–1, got {other:?}"),
    }
    assert!(matches!(s.closest_point(v(0.7, 1.0, 0.2)), SurfacePoint::Face { face: 0, .. }));
    // Not finite: a defined answer, not a panic.
    assert!(s.contains(&s.closest_point(DVec3::NAN)));
}

#[test]
fn snap_moves_points_within_epsilon_onto_edges_and_vertices() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0)];
    let s = surface(&soup(&positions, &[[0, 1, 2]]));
    let near_edge = SurfacePoint::Face { face: 0, bary: DVec3::new(0.4, 0.6, 1e-12) };
    assert!(matches!(s.snap(near_edge), Some(SurfacePoint::Edge { t, .. }) if (t - 0.6).abs() < 1e-9));
    let near_vertex = SurfacePoint::Face { face: 0, bary: DVec3::new(1e-12, 1.0, -1e-12) };
    assert_eq!(s.snap(near_vertex), Some(SurfacePoint::Vertex(1)));
    let edge_end = SurfacePoint::Edge { edge: 0, t: 1.0 - 1e-12 };
    assert_eq!(s.snap(edge_end), Some(SurfacePoint::Vertex(s.edge(0).vertices[1])));
    assert_eq!(s.snap(SurfacePoint::Face { face: 5, bary: DVec3::X }), None);
}

#[test]
fn out_of_range_ids_give_empty_answers_not_panics() {
    let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0)];
    let s = surface(&soup(&positions, &[[0, 1, 2]]));
    let big = u32::MAX;
    assert_eq!(s.position(big), DVec3::ZERO);
    assert_eq!(s.face_normal(big), DVec3::ZERO);
    assert!(s.vertex_faces(big).is_empty() && s.vertex_edges(big).is_empty());
    assert_eq!(s.edge(big).faces, [NO_FACE; 2]);
    let _ = s.point_position(&SurfacePoint::Edge { edge: big, t: 0.5 });
    let _ = s.point_normal(&SurfacePoint::Face { face: big, bary: DVec3::X });
    assert!(!s.contains(&SurfacePoint::Vertex(3)));
}

#[test]
fn large_split_mesh_welds_quickly() {
    // 2×250² triangles, flat-shaded: a quadratic weld would take minutes.
    let mut rng = Rng(4);
    let split = common::split_vertices(&common::grid(250, 0.3, &mut rng, |_, _| false, |x, z| x * z));
    let started = std::time::Instant::now();
    let s = surface(&split);
    assert_eq!(s.info().vertices, 251 * 251);
    assert!(started.elapsed().as_secs_f64() < 20.0);
}
