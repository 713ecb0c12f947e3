//! Edge–face adjacency, boundary and non-manifold counts, normals, info.

use super::*;

/// Three faces on the edge 0–1: two flat wings and a fin.
fn finned() -> Surface {
    let positions = [
        v(0.0, 0.0, 0.0),
        v(0.0, 0.0, 1.0),
        v(1.0, 0.0, 0.5),
        v(-1.0, 0.0, 0.5),
        v(0.0, 1.0, 0.5),
    ];
    surface(&soup(&positions, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]))
}

#[test]
fn three_faces_on_one_edge_make_it_non_manifold() {
    let s = finned();
    let info = s.info();
    assert_eq!((info.non_manifold_edges, info.boundary_edges), (1, 6));
    let spine = s.edge(s.face_edges(0)[0]);
    assert_eq!(spine.vertices, [0, 1]);
    assert!(spine.non_manifold());
    assert_eq!(
        spine.faces,
        [NO_FACE, NO_FACE],
        "the walk treats it as boundary"
    );
    assert!(s.is_boundary_vertex(0));
}

#[test]
fn open_square_has_four_boundary_edges_and_one_shared() {
    let s = unit_square();
    assert_eq!(
        (s.info().boundary_edges, s.info().non_manifold_edges),
        (4, 0)
    );
    assert_eq!(s.edge_count(), 5);
    let diagonal = s.edge(s.face_edges(0)[2]);
    assert_eq!(diagonal.vertices, [0, 2]);
    assert_eq!(diagonal.faces, [0, 1]);
    assert_eq!(s.vertex_faces(0), &[0, 1]);
    assert_eq!(s.vertex_faces(1), &[0]);
    assert_eq!(s.vertex_edges(0).count(), 3);
}

#[test]
fn closed_tetrahedron_has_no_boundary_and_consistent_adjacency() {
    let positions = [
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(0.0, 1.0, 0.0),
        v(0.0, 0.0, 1.0),
    ];
    let s = surface(&soup(
        &positions,
        &[[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
    ));
    assert_eq!((s.info().boundary_edges, s.edge_count()), (0, 6));
    for f in 0..4 {
        let t = s.triangle(f);
        for (k, &e) in s.face_edges(f).iter().enumerate() {
            let mut want = [t[k], t[(k + 1) % 3]];
            want.sort();
            assert_eq!(
                s.edge(e).vertices,
                want,
                "face {f} edge {k} is v{k}–v{}",
                (k + 1) % 3
            );
            assert!(s.edge(e).faces.contains(&f));
        }
    }
    for vtx in 0..4 {
        assert_eq!(s.vertex_faces(vtx).len(), 3);
        assert_eq!(s.vertex_edges(vtx).count(), 3);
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
fn info_reports_bbox_and_skipped_primitives() {
    let positions = [
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(0.0, 2.0, 0.0),
        v(9.0, 9.0, 9.0),
    ];
    let mut s = soup(&positions, &[[0, 1, 2]]);
    s.stats = LoadStats {
        primitives: 3,
        skipped_primitives: 2,
    };
    let info = surface(&s).info().clone();
    assert_eq!(info.skipped_primitives, 2);
    assert_eq!(info.vertices, 3, "the unused vertex is not counted");
    assert_eq!(info.bbox.min, [0.0, 0.0, 0.0]);
    assert_eq!(info.bbox.max, [1.0, 2.0, 0.0]);
    let json = serde_json::to_string(&info).unwrap();
    assert!(json.contains("\"boundaryEdges\":3") && json.contains("\"degenerateTriangles\":0"));
}

/// `vertex_edges` is worked out from the faces: it must list exactly the edges
/// that have the vertex as an end, in increasing id (the walk's tie-breaks
/// depend on the order), a non-manifold edge at least once.
#[test]
fn vertex_edges_are_the_edges_at_the_vertex_in_increasing_id() {
    let meshes = [
        finned(),
        surface(&common::grid(
            9,
            0.3,
            &mut Rng(4),
            |_, _| false,
            |x, z| x * z,
        )),
        surface(&common::blob(2, 0.1, &mut Rng(5))),
    ];
    let mut checked = 0;
    for s in &meshes {
        for vertex in 0..s.vertex_count() {
            let listed: Vec<u32> = s.vertex_edges(vertex).collect();
            // First listings only (a non-manifold edge comes again from its other faces).
            let mut distinct = Vec::new();
            for &e in &listed {
                if !distinct.contains(&e) {
                    distinct.push(e);
                }
            }
            let want: Vec<u32> = (0..s.edge_count())
                .filter(|&e| s.edge(e).vertices.contains(&vertex))
                .collect();
            assert_eq!(distinct, want, "vertex {vertex}");
            let repeated = listed.len() - distinct.len();
            let non_manifold = want.iter().filter(|&&e| s.edge(e).non_manifold()).count();
            assert!(
                repeated == 0 || non_manifold > 0,
                "vertex {vertex}: {listed:?}"
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked} vertices checked");
}
