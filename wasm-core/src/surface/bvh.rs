//! Bounding-volume hierarchy over faces, for closest-point queries in O(log n).

use super::triangle::closest_barycentric;
use glam::DVec3;

const LEAF_SIZE: usize = 4;

#[derive(Debug, Clone, Copy)]
pub(crate) struct Node {
    pub min: DVec3,
    pub max: DVec3,
    /// Leaf: first index into `order`; interior: index of the first child
    /// (the second child follows it).
    pub first: u32,
    /// Faces in a leaf; 0 marks an interior node.
    pub count: u32,
}

#[derive(Debug, Clone, Default)]
pub(crate) struct Bvh {
    nodes: Vec<Node>,
    /// Face ids, grouped so that each leaf owns a contiguous run.
    order: Vec<u32>,
}

/// The closest face, its barycentrics and the squared distance.
pub(crate) struct Hit {
    pub face: u32,
    pub bary: DVec3,
    pub distance_squared: f64,
}

impl Bvh {
    pub(crate) fn node(&self, index: usize) -> Option<&Node> {
        self.nodes.get(index)
    }

    /// The faces of a leaf.
    pub(crate) fn leaf(&self, node: &Node) -> &[u32] {
        let start = node.first as usize;
        self.order
            .get(start..start + node.count as usize)
            .unwrap_or_default()
    }

    pub(crate) fn build(positions: &[DVec3], triangles: &[[u32; 3]]) -> Bvh {
        let corners = |f: u32| -> [DVec3; 3] {
            let t = triangles.get(f as usize).copied().unwrap_or([0; 3]);
            t.map(|v| positions.get(v as usize).copied().unwrap_or(DVec3::ZERO))
        };
        let centroids: Vec<DVec3> = (0..triangles.len() as u32)
            .map(|f| corners(f).iter().sum::<DVec3>() / 3.0)
            .collect();
        let mut bvh = Bvh {
            nodes: Vec::new(),
            order: (0..triangles.len() as u32).collect(),
        };
        if triangles.is_empty() {
            return bvh;
        }
        bvh.nodes.push(Node {
            min: DVec3::ZERO,
            max: DVec3::ZERO,
            first: 0,
            count: 0,
        });
        // Explicit stack: (node, start, end) ranges of `order` still to split.
        let mut stack = vec![(0usize, 0usize, triangles.len())];
        // Ranges and node ids below come from this loop itself, never from input.
        #[allow(clippy::indexing_slicing)]
        while let Some((node, start, end)) = stack.pop() {
            let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
            for &f in &bvh.order[start..end] {
                for p in corners(f) {
                    min = min.min(p);
                    max = max.max(p);
                }
            }
            let count = end - start;
            if count <= LEAF_SIZE {
                bvh.nodes[node] = Node {
                    min,
                    max,
                    first: start as u32,
                    count: count as u32,
                };
                continue;
            }
            // Median split along the widest axis of the box.
            let axis = (max - min).max_position();
            let mid = start + count / 2;
            bvh.order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
                let ca = centroids[a as usize][axis];
                let cb = centroids[b as usize][axis];
                ca.total_cmp(&cb)
            });
            let first = bvh.nodes.len();
            let blank = Node {
                min,
                max,
                first: 0,
                count: 0,
            };
            bvh.nodes.push(blank);
            bvh.nodes.push(blank);
            bvh.nodes[node] = Node {
                min,
                max,
                first: first as u32,
                count: 0,
            };
            stack.push((first, start, mid));
            stack.push((first + 1, mid, end));
        }
        bvh
    }

    /// Closest face to `p`; `None` only when there are no faces or `p` is not finite.
    pub(crate) fn closest(
        &self,
        p: DVec3,
        positions: &[DVec3],
        triangles: &[[u32; 3]],
    ) -> Option<Hit> {
        if self.nodes.is_empty() || !p.is_finite() {
            return None;
        }
        let mut best: Option<Hit> = None;
        let mut stack = vec![0usize];
        while let Some(index) = stack.pop() {
            let Some(node) = self.nodes.get(index) else {
                continue;
            };
            let limit = best.as_ref().map_or(f64::INFINITY, |h| h.distance_squared);
            if box_distance_squared(p, node.min, node.max) >= limit {
                continue;
            }
            if node.count == 0 {
                // Visit the nearer child first (pushed last).
                let (a, b) = (node.first as usize, node.first as usize + 1);
                let da = self
                    .nodes
                    .get(a)
                    .map_or(f64::INFINITY, |n| box_distance_squared(p, n.min, n.max));
                let db = self
                    .nodes
                    .get(b)
                    .map_or(f64::INFINITY, |n| box_distance_squared(p, n.min, n.max));
                if da < db {
                    stack.extend([b, a]);
                } else {
                    stack.extend([a, b]);
                }
                continue;
            }
            let start = node.first as usize;
            let end = start + node.count as usize;
            for &face in self.order.get(start..end).unwrap_or(&[]) {
                let Some(t) = triangles.get(face as usize) else {
                    continue;
                };
                let [a, b, c] =
                    t.map(|v| positions.get(v as usize).copied().unwrap_or(DVec3::ZERO));
                let bary = closest_barycentric(p, a, b, c);
                let q = a * bary.x + b * bary.y + c * bary.z;
                let d = p.distance_squared(q);
                if best.as_ref().is_none_or(|h| d < h.distance_squared) {
                    best = Some(Hit {
                        face,
                        bary,
                        distance_squared: d,
                    });
                }
            }
        }
        best
    }
}

fn box_distance_squared(p: DVec3, min: DVec3, max: DVec3) -> f64 {
    let d = (min - p).max(DVec3::ZERO).max(p - max);
    d.length_squared()
}
