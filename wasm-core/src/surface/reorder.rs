//! Spatial order: faces renumbered along a Z-order (Morton) curve through their
//! centroids, vertices in order of first use by those faces (and so the edges,
//! which adjacency numbers by first appearance). The walk steps from a face to a
//! neighbour; in the order a file comes in (rows of a lat-long mesh, a scanner's
//! slices) that neighbour is often thousands of ids away, a cache miss a step.
//! Ids are the surface's own: everything built after this stage (adjacency, normals,
//! the BVH, the drawn mesh and what ships to a worker) uses the new numbers.

use super::radix;
use glam::DVec3;

/// Below this many faces the whole mesh stays in cache: the loaded order is kept
/// (and small meshes keep the ids their authors wrote).
pub(crate) const MIN_FACES: usize = 1 << 16;

/// Cells per axis of the curve (10 bits): about one face a cell on a million faces.
const BITS: u32 = 10;

/// The mesh renumbered in spatial order, or as it came when it is small.
/// `min`, `max`: the bounding box of `positions`.
pub(crate) fn spatial(
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    min: DVec3,
    max: DVec3,
) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    if triangles.len() < MIN_FACES {
        return (positions, triangles);
    }
    // Centroids times 3 (the corner sum), in cells of a box 3 times the model's.
    let cells = f64::from(1u32 << BITS);
    let size = max - min;
    let inverse = DVec3::select(
        size.cmpgt(DVec3::ZERO),
        DVec3::splat(cells) / (3.0 * size),
        DVec3::ZERO,
    );
    let corner = |v: u32| positions.get(v as usize).copied().unwrap_or(min);
    let mut keyed: Vec<(u64, u32)> = triangles
        .iter()
        .enumerate()
        .map(|(f, t)| {
            let [a, b, c] = t.map(corner);
            let q = (a + b + c - 3.0 * min) * inverse;
            (morton(q), f as u32)
        })
        .collect();
    // Stable: faces in one cell keep their loaded order.
    radix::sort_by_key(&mut keyed, 3 * BITS);
    let mut renumbered = vec![u32::MAX; positions.len()];
    let mut placed = Vec::with_capacity(positions.len());
    let mut faces = Vec::with_capacity(triangles.len());
    for &(_, f) in &keyed {
        let Some(t) = triangles.get(f as usize) else {
            continue;
        };
        faces.push(t.map(|v| match renumbered.get_mut(v as usize) {
            Some(id) if *id == u32::MAX => {
                *id = placed.len() as u32;
                placed.push(corner(v));
                *id
            }
            Some(id) => *id,
            None => v,
        }));
    }
    (placed, faces)
}

/// Position along the curve of a point given in cells (saturated to the grid).
fn morton(q: DVec3) -> u64 {
    let top = (1u32 << BITS) - 1;
    // `as` saturates (NaN gives 0): a point on the box's far side lands in the last cell.
    let spread = |x: f64| {
        let mut v = u64::from((x as u32).min(top));
        v = (v | v << 16) & 0x0300_00ff;
        v = (v | v << 8) & 0x0300_f00f;
        v = (v | v << 4) & 0x030c_30c3;
        (v | v << 2) & 0x0924_9249
    };
    spread(q.x) | spread(q.y) << 1 | spread(q.z) << 2
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An `n` × `n` grid of quads (two triangles each), its rows loaded in a
    /// scrambled order: neighbouring rows far apart in the file.
    fn grid(n: u32) -> (Vec<DVec3>, Vec<[u32; 3]>, DVec3) {
        let positions: Vec<DVec3> = (0..=n)
            .flat_map(|j| (0..=n).map(move |i| DVec3::new(f64::from(i), f64::from(j), 0.0)))
            .collect();
        let id = |i: u32, j: u32| j * (n + 1) + i;
        let mut triangles = Vec::new();
        for k in 0..n {
            let j = (k * 7) % n;
            for i in 0..n {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i, j + 1), id(i + 1, j + 1));
                triangles.push([a, b, c]);
                triangles.push([b, d, c]);
            }
        }
        (positions, triangles, DVec3::new(f64::from(n), f64::from(n), 0.0))
    }

    /// Mean distance between the centroids of consecutive faces.
    fn mean_jump(positions: &[DVec3], triangles: &[[u32; 3]]) -> f64 {
        let centroid = |t: &[u32; 3]| t.map(|v| positions[v as usize]).iter().sum::<DVec3>() / 3.0;
        let total: f64 = triangles
            .windows(2)
            .map(|w| centroid(&w[0]).distance(centroid(&w[1])))
            .sum();
        total / (triangles.len() - 1) as f64
    }

    fn corners(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<[[u64; 3]; 3]> {
        let mut all: Vec<[[u64; 3]; 3]> = triangles
            .iter()
            .map(|t| t.map(|v| positions[v as usize].to_array().map(f64::to_bits)))
            .collect();
        all.sort_unstable();
        all
    }

    #[test]
    fn keeps_every_face_with_its_corners_in_winding_order() {
        let (positions, triangles, max) = grid(200);
        let before = corners(&positions, &triangles);
        let (p, t) = spatial(positions.clone(), triangles, DVec3::ZERO, max);
        assert_eq!(p.len(), positions.len());
        assert_eq!(corners(&p, &t), before);
    }

    #[test]
    fn consecutive_faces_are_neighbours_and_vertices_come_in_first_use() {
        let (positions, triangles, max) = grid(200);
        let loaded = mean_jump(&positions, &triangles);
        let (p, t) = spatial(positions, triangles, DVec3::ZERO, max);
        let ordered = mean_jump(&p, &t);
        assert!(
            ordered < 2.0 && loaded > 20.0,
            "mean jump {ordered} (loaded {loaded})"
        );
        let mut next = 0;
        for &v in t.iter().flatten() {
            assert!(v <= next, "vertex {v} numbered before {next}");
            next = next.max(v + 1);
        }
    }

    #[test]
    fn small_meshes_keep_their_ids() {
        let (positions, triangles, max) = grid(100);
        assert!(triangles.len() < MIN_FACES);
        let (p, t) = spatial(positions.clone(), triangles.clone(), DVec3::ZERO, max);
        assert_eq!((p, t), (positions, triangles));
    }
}
