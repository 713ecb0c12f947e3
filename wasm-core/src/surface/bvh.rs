//! Bounding-volume hierarchy over faces, for closest-point queries in O(log n).

use super::triangle::closest_barycentric;
use glam::DVec3;

const LEAF_SIZE: usize = 4;

/// 32 bytes, aligned: two siblings share a cache line (traversal is bound by
/// memory, not arithmetic). Boxes are f32, rounded outward, so they still hold
/// every face they bound.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(32))]
pub(crate) struct Node {
    lo: [f32; 3],
    hi: [f32; 3],
    /// Leaf: first index into `order`; interior: index of the first child
    /// (the second child follows it).
    pub first: u32,
    /// Faces in a leaf; 0 marks an interior node.
    pub count: u32,
}

impl Node {
    pub(crate) const BLANK: Node = Node {
        lo: [0.0; 3],
        hi: [0.0; 3],
        first: 0,
        count: 0,
    };

    /// A node whose f32 box contains the f64 box `min`..`max`.
    pub(crate) fn new(min: DVec3, max: DVec3, first: u32, count: u32) -> Node {
        Node {
            lo: min.to_array().map(f32_below),
            hi: max.to_array().map(f32_above),
            first,
            count,
        }
    }

    pub(crate) fn min(&self) -> DVec3 {
        DVec3::from_array(self.lo.map(f64::from))
    }

    pub(crate) fn max(&self) -> DVec3 {
        DVec3::from_array(self.hi.map(f64::from))
    }
}

/// The largest f32 not above `x`.
fn f32_below(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x {
        f.next_down()
    } else {
        f
    }
}

/// The smallest f32 not below `x`.
fn f32_above(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) < x {
        f.next_up()
    } else {
        f
    }
}

#[derive(Debug, Clone, Default)]
pub(crate) struct Bvh {
    nodes: Vec<Node>,
    /// Face ids, grouped so that each leaf owns a contiguous run.
    order: Vec<u32>,
    /// The vertices of `order`'s faces, in its order: a leaf reads its corners
    /// from one run, not through a face id into the whole triangle array (one
    /// cache miss less per face; queries are bound by memory).
    corners: Vec<[u32; 3]>,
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

    /// The faces of a leaf, with their vertices.
    pub(crate) fn leaf(&self, node: &Node) -> impl Iterator<Item = (u32, [u32; 3])> + '_ {
        let run = node.first as usize..node.first as usize + node.count as usize;
        let faces = self.order.get(run.clone()).unwrap_or_default();
        let corners = self.corners.get(run).unwrap_or_default();
        faces.iter().copied().zip(corners.iter().copied())
    }

    fn with_corners(nodes: Vec<Node>, order: Vec<u32>, triangles: &[[u32; 3]]) -> Bvh {
        let corners = order
            .iter()
            .map(|&f| triangles.get(f as usize).copied().unwrap_or([0; 3]))
            .collect();
        Bvh {
            nodes,
            order,
            corners,
        }
    }

    /// Median split on the widest axis of the faces' centroids, top down over
    /// a compact working array (centroid + face, contiguous, so every level is
    /// one sequential pass); boxes are then filled bottom up from the leaves.
    pub(crate) fn build(positions: &[DVec3], triangles: &[[u32; 3]]) -> Bvh {
        let corners = |f: u32| -> [DVec3; 3] {
            let t = triangles.get(f as usize).copied().unwrap_or([0; 3]);
            t.map(|v| positions.get(v as usize).copied().unwrap_or(DVec3::ZERO))
        };
        if triangles.is_empty() {
            return Bvh::default();
        }
        // Centroids relative to the first corner of face 0, in f32: they only
        // steer the splits (any split is correct), and stay precise far from the origin.
        let origin = corners(0)[0];
        let mut items: Vec<([f32; 3], u32)> = (0..triangles.len() as u32)
            .map(|f| {
                let c = corners(f).iter().sum::<DVec3>() / 3.0 - origin;
                (c.as_vec3().to_array(), f)
            })
            .collect();
        let blank = Node::BLANK;
        let mut nodes = vec![blank];
        // Explicit stack: (node, start, end) ranges of `items` still to split.
        let mut stack = vec![(0usize, 0usize, triangles.len())];
        // Ranges and node ids below come from this loop itself, never from input.
        #[allow(clippy::indexing_slicing)]
        while let Some((node, start, end)) = stack.pop() {
            let count = end - start;
            if count <= LEAF_SIZE {
                nodes[node] = Node {
                    first: start as u32,
                    count: count as u32,
                    ..blank
                };
                continue;
            }
            let axis = widest_axis(&items[start..end]);
            let mid = start + count / 2;
            items[start..end]
                .select_nth_unstable_by(mid - start, |a, b| a.0[axis].total_cmp(&b.0[axis]));
            let first = nodes.len();
            nodes.push(blank);
            nodes.push(blank);
            nodes[node] = Node {
                first: first as u32,
                ..blank
            };
            stack.push((first, start, mid));
            stack.push((first + 1, mid, end));
        }
        let order: Vec<u32> = items.into_iter().map(|(_, f)| f).collect();
        // Children come after their parent: boxes fill from the last node back.
        let count = nodes.len();
        #[allow(clippy::indexing_slicing)]
        super::chunks::chunked(count, |range| {
            for i in range.map(|k| count - 1 - k) {
                let node = nodes[i];
                let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
                if node.count > 0 {
                    let start = node.first as usize;
                    for &f in &order[start..start + node.count as usize] {
                        for p in corners(f) {
                            min = super::lower(min, p);
                            max = super::upper(max, p);
                        }
                    }
                } else {
                    for child in [nodes[node.first as usize], nodes[node.first as usize + 1]] {
                        min = super::lower(min, child.min());
                        max = super::upper(max, child.max());
                    }
                }
                nodes[i] = Node::new(min, max, node.first, node.count);
            }
        });
        Bvh::with_corners(nodes, order, triangles)
    }

    /// Closest face to `p`; `None` only when there are no faces or `p` is not finite.
    /// Near child first; each box's squared distance is computed once, kept on the
    /// stack with it, and compared again when popped (the best may have shrunk).
    pub(crate) fn closest(&self, p: DVec3, positions: &[DVec3]) -> Option<Hit> {
        let root = self.nodes.first()?;
        if !p.is_finite() {
            return None;
        }
        let mut best = Hit {
            face: u32::MAX,
            bary: DVec3::ZERO,
            distance_squared: f64::INFINITY,
        };
        let reach = |index: usize| {
            self.nodes
                .get(index)
                .map_or(f64::INFINITY, |n| box_distance_squared(p, n.min(), n.max()))
        };
        let mut stack = super::ray::Stack::new();
        stack.push(0, box_distance_squared(p, root.min(), root.max()));
        while let Some((index, distance)) = stack.pop() {
            if distance >= best.distance_squared {
                continue;
            }
            let Some(node) = self.nodes.get(index) else {
                continue;
            };
            if node.count == 0 {
                let (a, b) = (node.first as usize, node.first as usize + 1);
                let (da, db) = (reach(a), reach(b));
                // The nearer is pushed last, popped first; the farther only if it can still win.
                let (near, far) = if da < db {
                    ((a, da), (b, db))
                } else {
                    ((b, db), (a, da))
                };
                if far.1 < best.distance_squared {
                    stack.push(far.0, far.1);
                }
                if near.1 < best.distance_squared {
                    stack.push(near.0, near.1);
                }
                continue;
            }
            for (face, t) in self.leaf(node) {
                let [a, b, c] =
                    t.map(|v| positions.get(v as usize).copied().unwrap_or(DVec3::ZERO));
                // No point of the face is nearer than its plane: most faces a query
                // reaches are rejected here, before the exact test.
                let n = (b - a).cross(c - a);
                let (height, nn) = (n.dot(p - a), n.length_squared());
                if nn > 0.0 && height * height >= best.distance_squared * nn {
                    continue;
                }
                let bary = closest_barycentric(p, a, b, c);
                let q = a * bary.x + b * bary.y + c * bary.z;
                let d = p.distance_squared(q);
                if d < best.distance_squared {
                    best = Hit {
                        face,
                        bary,
                        distance_squared: d,
                    };
                }
            }
        }
        (best.face != u32::MAX).then_some(best)
    }
}

/// The axis along which the centroids spread most (a function of its own: called
/// once per node, it is optimized early on a cold WASM load, see `chunks`).
#[inline(never)]
fn widest_axis(items: &[([f32; 3], u32)]) -> usize {
    let (mut min, mut max) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for (c, _) in items {
        for ((lo, hi), &x) in min.iter_mut().zip(max.iter_mut()).zip(c) {
            // Comparisons, not f32::min/max: those are libm calls in WASM.
            if x < *lo {
                *lo = x;
            }
            if x > *hi {
                *hi = x;
            }
        }
    }
    let [x, y, z] = [0, 1, 2].map(|k| super::corner(max, k) - super::corner(min, k));
    if x >= y && x >= z {
        0
    } else if y >= z {
        1
    } else {
        2
    }
}

fn box_distance_squared(p: DVec3, min: DVec3, max: DVec3) -> f64 {
    let d = super::upper(super::upper(min - p, DVec3::ZERO), p - max);
    d.length_squared()
}

impl Bvh {
    /// The nodes and face order, for `Surface::to_parts`.
    pub(crate) fn raw(&self) -> (&[Node], &[u32]) {
        (&self.nodes, &self.order)
    }

    /// A hierarchy from raw parts, checked so that every query ends: an interior
    /// node's children come after it (no cycles) and exist, a leaf's run lies in
    /// `order`, and `order` names faces below `faces`.
    pub(crate) fn from_raw(
        nodes: Vec<Node>,
        order: Vec<u32>,
        triangles: &[[u32; 3]],
    ) -> crate::error::Result<Bvh> {
        use crate::error::Error;
        let faces = triangles.len() as u32;
        if let Some(bad) = order.iter().find(|&&f| f >= faces) {
            return Err(Error::invalid(format!(
                "surface parts: the BVH names face {bad}, but there are {faces}"
            )));
        }
        if nodes.is_empty() != (faces == 0) {
            return Err(Error::invalid("surface parts: the BVH has no nodes"));
        }
        for (i, node) in nodes.iter().enumerate() {
            let first = node.first as usize;
            let fits = if node.count > 0 {
                first + node.count as usize <= order.len()
            } else {
                first > i && first + 1 < nodes.len()
            };
            if !fits || !node.min().is_finite() || !node.max().is_finite() {
                return Err(Error::invalid(format!(
                    "surface parts: BVH node {i} is malformed (links out of order or range, or a non-finite box)"
                )));
            }
        }
        Ok(Bvh::with_corners(nodes, order, triangles))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f32 boxes rounded outward still hold the f64 box: a face on the box's
    /// edge must never fall outside it (queries would miss it).
    #[test]
    fn f32_boxes_contain_the_f64_box() {
        let values = [
            0.1,
            -0.1,
            1e7 + 0.3,
            -1e7 - 0.3,
            1e-40,
            -1e-40,
            0.0,
            123.456_789,
        ];
        for &x in &values {
            assert!(f64::from(f32_below(x)) <= x, "{x} below");
            assert!(f64::from(f32_above(x)) >= x, "{x} above");
        }
        let (min, max) = (
            DVec3::new(0.1, -0.3, 1e7 + 0.3),
            DVec3::new(0.7, 2.0 / 3.0, 1e7 + 0.9),
        );
        let node = Node::new(min, max, 0, 1);
        assert!(node.min().cmple(min).all() && node.max().cmpge(max).all());
    }
}
