//! Welding seams, dropping degenerate and duplicate faces, rejecting bad soups.

use super::*;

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
    let loose = Surface::new(
        &seam,
        &SurfaceOptions {
            weld_tolerance: 1e-3,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(loose.info().vertices, 4);
    let exact = Surface::new(
        &two_triangles_with_seam(1e-9),
        &SurfaceOptions {
            weld_tolerance: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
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
    let positions = [
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(0.0, 1.0, 0.0),
        v(2.0, 0.0, 0.0),
        v(1.0, 1e-12, 0.0),
    ];
    let triangles = [
        [0, 1, 2], // kept
        [0, 0, 2], // repeated vertex
        [0, 1, 3], // collinear
        [0, 4, 1], // collapses when 4 welds onto 1
    ];
    let s = surface(&soup(&positions, &triangles));
    assert_eq!(s.info().triangles, 1);
    assert_eq!(s.info().degenerate_triangles, 3);
    assert_eq!(
        s.info().vertices,
        3,
        "only vertices of kept triangles count"
    );
}

#[test]
fn duplicate_faces_are_dropped_so_the_edge_stays_manifold() {
    let positions = [
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(0.0, 0.0, 1.0),
        v(1.0, 0.0, 1.0),
    ];
    let s = surface(&soup(&positions, &[[0, 1, 2], [1, 3, 2], [2, 1, 0]]));
    assert_eq!(s.info().triangles, 2);
    assert_eq!(s.info().degenerate_triangles, 1);
    assert_eq!(s.info().non_manifold_edges, 0);
    assert_eq!(s.info().boundary_edges, 4);
}

/// A fan of `n` triangles around vertex 0 (its lowest vertex in every face).
fn fan(n: u32) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut positions = vec![v(0.0, 0.0, 0.0)];
    for i in 0..=n {
        let a = f64::from(i) * 0.1;
        positions.push(v(a.cos(), 0.0, a.sin()));
    }
    (positions, (1..=n).map(|i| [0, i, i + 1]).collect())
}

#[test]
fn duplicates_around_a_busy_vertex_are_dropped_and_the_first_copy_kept() {
    // Groups of 5 (compared face by face) and of 14 (sorted) around vertex 0.
    for n in [2u32, 11] {
        let (positions, mut triangles) = fan(n);
        triangles.insert(1, [0, 2, 1]); // face 0 again, other winding: dropped
        triangles.push([2, 0, 3]); // face 1 again, rotated: dropped
        triangles.push([1, 0, 2]); // face 0 a third time: dropped
        let s = surface(&soup(&positions, &triangles));
        assert_eq!(s.info().triangles, n, "fan of {n}");
        assert_eq!(s.info().degenerate_triangles, 3, "fan of {n}");
        assert_eq!(s.info().non_manifold_edges, 0, "fan of {n}");
        // The kept faces are the fan's, in order, with their own winding.
        let kept: Vec<[u32; 3]> = (0..n).map(|f| s.triangle(f)).collect();
        let first = kept.first().copied();
        assert_eq!(first.map(|t| s.position(t[1])), Some(v(1.0, 0.0, 0.0)));
        assert!(kept.iter().all(|t| t[0] == 0));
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
    let nan = soup(
        &[v(0.0, 0.0, 0.0), v(f64::NAN, 0.0, 0.0), v(0.0, 1.0, 0.0)],
        &[[0, 1, 2]],
    );
    assert!(Surface::new(&nan, &SurfaceOptions::default()).is_err());
    let odd = SurfaceOptions {
        weld_tolerance: f64::NAN,
        ..Default::default()
    };
    assert!(Surface::new(&soup(&positions, &[[0, 1, 2]]), &odd).is_ok());
}

#[test]
fn large_split_mesh_welds_quickly() {
    // 2×250² triangles, flat-shaded: a quadratic weld would take minutes.
    let mut rng = Rng(4);
    let split = common::split_vertices(&common::grid(
        250,
        0.3,
        &mut rng,
        |_, _| false,
        |x, z| x * z,
    ));
    let started = std::time::Instant::now();
    let s = surface(&split);
    assert_eq!(s.info().vertices, 251 * 251);
    assert!(started.elapsed().as_secs_f64() < 20.0);
}
