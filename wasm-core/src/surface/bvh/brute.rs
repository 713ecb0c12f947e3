//! The BVH's answers against a scan of every face with the same exact tests:
//! the same distance (up to ties within rounding), the same point, the same ray hit; also
//! after a round trip through the flat parts.

use super::*;
use crate::surface::bounds;
use crate::surface::ray::intersect;
use crate::test_numbers::Lcg;

/// A bumpy lat-long sphere (slivers at the poles) far from the origin, plus
/// loose random triangles through it: overlapping boxes, thin and large faces.
fn mesh(offset: DVec3) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    sphere(offset, 24, 40)
}

/// `mesh` with `rings` × `segments` quads.
fn sphere(offset: DVec3, rings: u32, segments: u32) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut rng = Lcg(3);
    let mut positions = Vec::new();
    for i in 0..=rings {
        for j in 0..segments {
            let (t, f) = (
                std::f64::consts::PI * i as f64 / rings as f64,
                std::f64::consts::TAU * j as f64 / segments as f64,
            );
            let r = 1.0 + 0.05 * rng.unit();
            positions.push(offset + r * DVec3::new(t.sin() * f.cos(), t.cos(), t.sin() * f.sin()));
        }
    }
    let mut triangles = Vec::new();
    for i in 0..rings {
        for j in 0..segments {
            let v = |i: u32, j: u32| i * segments + j % segments;
            triangles.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
            triangles.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    for _ in 0..60 {
        let base = positions.len() as u32;
        let c = offset + rng.vec(1.2);
        for _ in 0..3 {
            positions.push(c + rng.vec(0.3));
        }
        triangles.push([base, base + 1, base + 2]);
    }
    (positions, triangles)
}

/// The squared distance from `p` to each face, and the least.
fn brute_closest(p: DVec3, positions: &[DVec3], triangles: &[[u32; 3]]) -> (f64, Vec<f64>) {
    let distance = |t: &[u32; 3]| {
        p.distance_squared(nearest_on_triangle(p, t.map(|v| positions[v as usize])).1)
    };
    let each: Vec<f64> = triangles.iter().map(distance).collect();
    (each.iter().copied().fold(f64::INFINITY, f64::min), each)
}

fn brute_ray(o: DVec3, d: DVec3, positions: &[DVec3], triangles: &[[u32; 3]]) -> Option<f64> {
    let hits = triangles.iter().filter_map(|t| {
        let [a, b, c] = t.map(|v| positions[v as usize]);
        intersect(o, d, a, b, c).map(|(t, _)| t)
    });
    hits.reduce(f64::min)
}

fn check(bvh: &Bvh, positions: &[DVec3], triangles: &[[u32; 3]], offset: DVec3) {
    let mut rng = Lcg(17);
    for i in 0..400 {
        // Near the surface, inside, outside and far away.
        let scale = [0.1, 1.0, 1.5, 30.0][i % 4];
        let p = offset + rng.vec(scale);
        let hit = bvh.closest(p, positions).expect("a face");
        let (best, each) = brute_closest(p, positions, triangles);
        // Its face's own distance, and the least to rounding at the coordinates' size
        // (faces tie within it where the nearest point is on an edge or a vertex they
        // share; 1e-14 is some 50 ulps of the largest coordinate).
        let found = p.distance_squared(hit.point);
        assert_eq!(found, each[hit.face as usize], "query {p}");
        let rounding = 1e-14 * (p.abs().max_element() + offset.abs().max_element() + 1.0);
        assert!(
            found.sqrt() - best.sqrt() <= rounding,
            "query {p}: face {} at {found} against {best}",
            hit.face
        );
        let corners = triangles[hit.face as usize].map(|v| positions[v as usize]);
        assert_eq!((hit.bary, hit.point), nearest_on_triangle(p, corners));

        let (o, d) = (offset + rng.vec(3.0), rng.vec(1.0));
        let found = bvh.ray(o, d, f64::INFINITY, positions);
        let expected = brute_ray(o, d, positions, triangles);
        assert_eq!(found.map(|(_, t, _)| t), expected, "ray {o} {d}");
        if let Some((face, t, _)) = found {
            let [a, b, c] = triangles[face as usize].map(|v| positions[v as usize]);
            assert_eq!(intersect(o, d, a, b, c).map(|h| h.0), Some(t));
        }
        // A limit short of the nearest hit finds nothing.
        if let Some(t) = expected {
            assert!(bvh.ray(o, d, t * 0.999, positions).is_none_or(|h| h.1 < t));
        }
    }
}

#[test]
fn closest_points_and_rays_match_a_scan_of_every_face() {
    for offset in [DVec3::ZERO, DVec3::new(1e5, -3e4, 7e3)] {
        let (positions, triangles) = mesh(offset);
        let bvh = Bvh::build(&positions, &triangles, bounds(&positions));
        check(&bvh, &positions, &triangles, offset);
    }
}

/// Hundreds of small faces inside one cell of the build's centroid grid, beside one
/// face as large as the model: ranges within a cell split by count, and every
/// answer is still the scan's.
#[test]
fn faces_sharing_one_grid_cell_match_a_scan() {
    let mut rng = Lcg(5);
    let mut positions = vec![
        DVec3::new(-20.0, -20.0, -20.0),
        DVec3::new(20.0, -20.0, 20.0),
        DVec3::new(0.0, 20.0, 0.0),
    ];
    let mut triangles = vec![[0, 1, 2]];
    // Cells are 40/1023 wide: centroids within ±0.002 of 0.3 share one.
    let knot = DVec3::splat(0.3);
    for _ in 0..600 {
        let base = positions.len() as u32;
        let c = knot + rng.vec(1e-3);
        for _ in 0..3 {
            positions.push(c + rng.vec(1e-3));
        }
        triangles.push([base, base + 1, base + 2]);
    }
    let bvh = Bvh::build(&positions, &triangles, bounds(&positions));
    check(&bvh, &positions, &triangles, knot);
}

#[test]
fn the_flat_parts_give_back_the_same_hierarchy() {
    let (positions, triangles) = mesh(DVec3::ZERO);
    let bvh = Bvh::build(&positions, &triangles, bounds(&positions));
    let (nodes, order) = bvh.raw();
    let mut back = Bvh::from_raw(nodes.clone(), order.to_vec(), &triangles).expect("valid parts");
    // Framed in runs, as an adoption steps.
    while !back.frame_leaves(&positions, 7) {}
    assert_eq!(back.raw().0.len(), nodes.len());
    check(&back, &positions, &triangles, DVec3::ZERO);
    for few in 1..=LEAF_SIZE {
        let bvh = Bvh::build(&positions, &triangles[..few], bounds(&positions));
        let (nodes, order) = bvh.raw();
        assert_eq!(nodes.len(), 1, "{few} faces are one leaf");
        let mut back =
            Bvh::from_raw(nodes, order.to_vec(), &triangles[..few]).expect("valid parts");
        assert!(back.frame_leaves(&positions, usize::MAX));
        let p = DVec3::new(0.3, 2.0, -0.1);
        assert_eq!(
            back.closest(p, &positions).map(|h| h.face),
            bvh.closest(p, &positions).map(|h| h.face)
        );
    }
}

/// Where `worth_a_thread`, a native build frames the later half of the leaves on
/// a second thread: the same leaves, boxes and answers as leaves framed a few at a
/// time in order (halves joined the wrong way round would swap leaves and boxes).
#[test]
fn leaves_framed_on_two_threads_are_the_leaves_framed_in_order() {
    let (positions, triangles) = sphere(DVec3::ZERO, 120, 150);
    let bvh = Bvh::build(&positions, &triangles, bounds(&positions));
    let (nodes, order) = bvh.raw();
    let mut in_order = Bvh::from_raw(nodes.clone(), order.to_vec(), &triangles).expect("valid");
    while !in_order.frame_leaves(&positions, 7) {}
    let faces = bvh.leaves.len() * LEAF_SIZE;
    assert!(crate::parallel::worth_a_thread(faces), "{faces} faces");
    // Debug prints every float's shortest exact form: equal text, equal bits. The
    // flat parts number leaves their own way: compared by where their run starts.
    let by_start = |b: &Bvh| {
        let mut leaves: Vec<(u32, Leaf)> =
            b.runs.iter().map(|r| r[0]).zip(b.leaves.clone()).collect();
        leaves.sort_by_key(|&(start, _)| start);
        format!("{leaves:?}")
    };
    assert_eq!(by_start(&in_order), by_start(&bvh));
    assert_eq!(format!("{:?}", in_order.raw().0), format!("{nodes:?}"));
    let mut rng = Lcg(11);
    for _ in 0..200 {
        let p = rng.vec(1.2);
        let [ours, theirs] = [&bvh, &in_order].map(|b| b.closest(p, &positions).map(|h| h.face));
        assert_eq!(ours, theirs, "closest to {p}");
    }
}

#[test]
fn flat_parts_that_are_not_a_tree_are_refused() {
    let (positions, triangles) = mesh(DVec3::ZERO);
    let (mut nodes, order) = {
        let bvh = Bvh::build(&positions, &triangles, bounds(&positions));
        let (nodes, order) = bvh.raw();
        (nodes, order.to_vec())
    };
    // The root's second child takes the first child's children as its own:
    // children still after their parents, but two nodes reached twice.
    let a = nodes[0].first as usize;
    assert!(
        nodes[a].count == 0 && nodes[a + 1].count == 0,
        "two interior children"
    );
    let shared = nodes[a].first.max(nodes[a + 1].first);
    nodes[a].first = shared;
    nodes[a + 1].first = shared;
    let error = Bvh::from_raw(nodes, order, &triangles).expect_err("not a tree");
    assert!(format!("{error}").contains("reached twice"), "{error}");
}
