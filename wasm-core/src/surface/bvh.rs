//! Bounding-volume hierarchy over faces, for closest-point queries in O(log n).

use super::triangle::nearest_on_triangle;
use glam::DVec3;

#[cfg(test)]
mod brute;
mod distance;
#[cfg(target_feature = "simd128")]
pub(crate) mod lanes;
mod leaf;
mod raw;

use leaf::Leaf;

/// Up to 16 faces a leaf. Without leaf frames, 8 was best (a closest point on the
/// bench sphere opened 54 pairs and tested 134 faces, against 72 and 98 with 4);
/// the frames reject most leaves in reach before their faces are read, so a
/// level less wins: against 8, closest points near the surface 1.1x, in the box
/// 1.4x, ray casts 1.25x (native), and half the leaves to frame at load. With
/// 32, ray casts lose (0.9x). (Measured on median splits; on the Morton tree,
/// leaves of 12 and 24 were no better either: README, Performance.)
const LEAF_SIZE: usize = 16;

/// A box and what it holds: a leaf's run of `order` (`count` > 0), or the
/// `Pair` of children at index `first` (`count` 0). Boxes are f32, rounded
/// outward, so they still hold every face they bound. Also the flat form of
/// `raw`, where `first` indexes nodes and the second child follows the first.
#[derive(Debug, Clone, Copy)]
#[repr(C)]
pub(crate) struct Node {
    lo: [f32; 3],
    hi: [f32; 3],
    /// Leaf: first index into `order`; interior: index of its children's pair
    /// (in `raw`: of the first child; the second follows it).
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

    /// No child (beside a root leaf): an empty box, never entered.
    const NONE: Node = Node {
        lo: [f32::INFINITY; 3],
        hi: [f32::NEG_INFINITY; 3],
        first: u32::MAX,
        count: 0,
    };

    pub(crate) fn min(&self) -> DVec3 {
        DVec3::from_array(self.lo.map(f64::from))
    }

    pub(crate) fn max(&self) -> DVec3 {
        DVec3::from_array(self.hi.map(f64::from))
    }
}

/// Both children of an interior node in one 64-byte node aligned to a cache
/// line: a visit reads one line and tests both boxes (traversal is bound by
/// memory, not arithmetic; siblings stored one node each from index 1 on took
/// two lines a pair).
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
pub(crate) struct Pair(pub [Node; 2]);

impl Pair {
    const BLANK: Pair = Pair([Node::NONE; 2]);
}

/// The box around both boxes of a pair.
pub(crate) fn around([a, b]: &[Node; 2]) -> (DVec3, DVec3) {
    (
        super::lower(a.min(), b.min()),
        super::upper(a.max(), b.max()),
    )
}

/// The root of every query: the pair at index 0 (a lower bound of 0 is safe).
pub(crate) const ROOT: (u32, u32) = (0, 0);

/// The largest f32 not above `x`.
pub(crate) fn f32_below(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x {
        f.next_down()
    } else {
        f
    }
}

/// The smallest f32 not below `x`.
pub(crate) fn f32_above(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) < x {
        f.next_up()
    } else {
        f
    }
}

#[derive(Debug, Clone, Default)]
pub(crate) struct Bvh {
    /// Pair 0 holds the root's children (or a root leaf beside `Node::NONE`);
    /// every other pair comes after the pair that links to it.
    pairs: Vec<Pair>,
    /// The leaves, by the id a leaf node's `first` holds in `pairs` (in `raw`
    /// and during the build it is the start of its run of `order`).
    leaves: Vec<Leaf>,
    /// Each leaf's run of `order` (start, count) alone, for ray casts (which do
    /// not test the frames): a dense array that mostly stays in cache, where
    /// `leaves` would cost a miss a leaf.
    runs: Vec<[u32; 2]>,
    /// The leaves' axis-aligned boxes, by id, measured as they are framed;
    /// once all are, the nodes' boxes are filled from them.
    bounds: Vec<(DVec3, DVec3)>,
    /// Face ids, grouped so that each leaf owns a contiguous run.
    order: Vec<u32>,
    /// The vertices of `order`'s faces, in its order: a leaf reads its corners
    /// from one run, not through a face id into the whole triangle array (one
    /// cache miss less per face; queries are bound by memory). `order` itself
    /// is read only for a face that wins.
    corners: Vec<[u32; 3]>,
}

/// Where leaves being framed go: their frames, and their boxes.
type Framed<'a> = (&'a mut Vec<Leaf>, &'a mut Vec<(DVec3, DVec3)>);

/// Frames the leaves of `runs` (their runs of `corners`) onto `out`, with their
/// boxes, 512 leaves a call (a function of its own: on a cold WASM load only its
/// first few calls run in baseline code, see `chunks`; runs of 4,096 cost ~90 ms,
/// of 512 ~5).
fn frame_runs(runs: &[[u32; 2]], corners: &[[u32; 3]], positions: &[DVec3], out: Framed) {
    let (framed, bounds) = out;
    framed.reserve(runs.len());
    bounds.reserve(runs.len());
    for part in runs.chunks(1 << 9) {
        frame_part(part, corners, positions, (&mut *framed, &mut *bounds));
    }
}

#[inline(never)]
fn frame_part(
    runs: &[[u32; 2]],
    corners: &[[u32; 3]],
    positions: &[DVec3],
    (framed, bounds): Framed,
) {
    let at = |v: u32| positions.get(v as usize).copied().unwrap_or(DVec3::ZERO);
    let mut faces = Vec::with_capacity(LEAF_SIZE);
    for &[start, count] in runs {
        let (first, n) = (start as usize, count as usize);
        let run = corners.get(first..first + n).unwrap_or_default();
        faces.clear();
        faces.extend(run.iter().map(|t| t.map(at)));
        // The box of its corners comes with it: measured in the frame's pass
        // over them, not in a pass of its own.
        let (leaf, bound) = Leaf::new(&faces);
        framed.push(leaf);
        bounds.push(bound);
    }
}

/// The nearest face a closest-point search has found so far, by `distance_below`.
struct Nearest {
    face: u32,
    distance_squared: f64,
    corners: [DVec3; 3],
}

/// The closest face, its barycentrics and the point there.
pub(crate) struct Hit {
    pub face: u32,
    pub bary: DVec3,
    pub point: DVec3,
}

impl Bvh {
    /// The pair of children at `index`.
    pub(crate) fn pair(&self, index: u32) -> Option<&[Node; 2]> {
        self.pairs.get(index as usize).map(|p| &p.0)
    }

    /// Leaf `id`'s frame.
    pub(crate) fn frame(&self, id: u32) -> Option<&Leaf> {
        self.leaves.get(id as usize)
    }

    /// Leaf `id` (`count` faces): where its run starts in `order`, and its faces' vertices.
    pub(crate) fn leaf_run(&self, id: u32, count: u32) -> Option<(usize, &[[u32; 3]])> {
        let start = self.runs.get(id as usize)?[0] as usize;
        Some((start, self.corners.get(start..start + count as usize)?))
    }

    /// The face at `order[index]` (`u32::MAX` past the end: never, `from_raw` checks runs).
    pub(crate) fn face(&self, index: usize) -> u32 {
        self.order.get(index).copied().unwrap_or(u32::MAX)
    }

    /// The hierarchy from its pairs (leaf nodes' `first`: the start of their run)
    /// and face order: corners gathered, leaves renamed by id. Not yet usable:
    /// `frame_leaves` must then run until it returns true (and fills the boxes).
    fn with_corners(mut pairs: Vec<Pair>, order: Vec<u32>, triangles: &[[u32; 3]]) -> Bvh {
        let corners: Vec<[u32; 3]> = super::chunks::gathered(
            order
                .iter()
                .map(|&f| triangles.get(f as usize).copied().unwrap_or([0; 3])),
        );
        let mut runs = Vec::with_capacity(order.len() / 4 + 1);
        for pair in &mut pairs {
            for node in pair.0.iter_mut().filter(|n| n.count > 0) {
                runs.push([node.first, node.count]);
                node.first = runs.len() as u32 - 1;
            }
        }
        Bvh {
            pairs,
            leaves: Vec::with_capacity(runs.len()),
            bounds: Vec::with_capacity(runs.len()),
            runs,
            order,
            corners,
        }
    }

    /// Has every leaf its frame (is the hierarchy ready for queries)?
    pub(crate) fn framed(&self) -> bool {
        self.leaves.len() >= self.runs.len()
    }

    /// Frames up to `most` more leaves; true once every leaf has its frame (an
    /// adoption steps through it).
    pub(crate) fn frame_leaves(&mut self, positions: &[DVec3], most: usize) -> bool {
        let done = self.leaves.len();
        let end = done.saturating_add(most).min(self.runs.len());
        let runs = self.runs.get(done..end).unwrap_or_default();
        let out = (&mut self.leaves, &mut self.bounds);
        frame_runs(runs, &self.corners, positions, out);
        if self.framed() {
            self.fill_boxes();
        }
        self.framed()
    }

    /// Frames every leaf: the later half on a second thread where that is worth it.
    fn frame_all_leaves(&mut self, positions: &[DVec3]) {
        let count = self.runs.len();
        let worth = crate::parallel::worth_a_thread(count * LEAF_SIZE);
        let split = if worth { count / 2 } else { count };
        let (first, second) = self
            .runs
            .split_at_checked(split)
            .unwrap_or((&self.runs, &[]));
        let (corners, here) = (&self.corners, (&mut self.leaves, &mut self.bounds));
        let (later, ()) = crate::parallel::both(
            worth,
            || {
                let mut later = (Vec::new(), Vec::new());
                frame_runs(second, corners, positions, (&mut later.0, &mut later.1));
                later
            },
            || frame_runs(first, corners, positions, here),
        );
        self.leaves.extend(later.0);
        self.bounds.extend(later.1);
        self.fill_boxes();
    }

    /// Every node's box, from the leaves' (`bounds`) up. Pairs come after the
    /// pair that links to them: they fill from the last back.
    fn fill_boxes(&mut self) {
        let bounds = std::mem::take(&mut self.bounds);
        for i in (0..self.pairs.len()).rev() {
            let Some(&Pair(nodes)) = self.pairs.get(i) else {
                continue;
            };
            let boxed = nodes.map(|node| {
                let bound = if node.count > 0 {
                    bounds.get(node.first as usize).copied()
                } else {
                    self.pair(node.first).map(around)
                };
                // No child (`Node::NONE`) keeps its empty box.
                bound.map_or(node, |(min, max)| {
                    Node::new(min, max, node.first, node.count)
                })
            });
            if let Some(pair) = self.pairs.get_mut(i) {
                pair.0 = boxed;
            }
        }
    }

    /// Faces sorted once along a Morton curve of their centroids, then split top
    /// down where a range's codes first differ (halving the grid cell they share,
    /// as an octree would); boxes are then filled bottom up from the leaves. The
    /// sort is a few sequential radix passes: splitting needs no more passes over
    /// the faces (a median split on the widest axis took one per level: centroids
    /// and splits 139 ms profiled on the bench sphere, against 63 now).
    /// `bounds`: the positions' box (the surface has it already).
    pub(crate) fn build(
        positions: &[DVec3],
        triangles: &[[u32; 3]],
        (low, high): (DVec3, DVec3),
    ) -> Bvh {
        if triangles.is_empty() {
            return Bvh::default();
        }
        // Centroids on a grid of 1,024 steps over the model's largest extent (the same
        // step on every axis, so that a halved cell is halved along a real axis).
        let extent = (high - low).max_element();
        let per_step = if extent > 0.0 {
            f64::from(GRID_STEPS - 1) / extent
        } else {
            0.0
        };
        // The corners' sum, scaled: the centroid's grid steps (a third folded in).
        let (scale, origin) = (per_step / 3.0, low * 3.0);
        let at = |v: u32| positions.get(v as usize).copied().unwrap_or(DVec3::ZERO);
        let items = triangles.iter().zip(0u32..).map(|(&[a, b, c], f)| {
            let steps = (at(a) + at(b) + at(c) - origin) * scale;
            (morton(steps.to_array().map(grid_step)), f)
        });
        let mut laps = super::phase::Laps::start();
        let mut items: Vec<Item> = super::chunks::gathered(items);
        super::radix::sort_by(&mut items, |(code, _)| u64::from(code), 3 * GRID_BITS);
        laps.lap("  bvh centroids + sort");
        let leaf = |start: usize, count: usize| Node {
            first: start as u32,
            count: count as u32,
            ..Node::NONE
        };
        let mut pairs = vec![Pair::BLANK];
        // Explicit stack: (pair, side, start, end): ranges of `items` still to
        // split, each to become child `side` of `pair`. Pushed second side
        // first, so that a pair's first child's pair follows it in memory.
        let mut stack = Vec::new();
        // Ranges and pair ids below come from this code itself, never from input.
        #[allow(clippy::indexing_slicing)]
        {
            let split = |start: usize, end: usize| start + split_point(&items[start..end]);
            let n = triangles.len();
            if n <= LEAF_SIZE {
                pairs[0].0[0] = leaf(0, n);
            } else {
                let mid = split(0, n);
                stack.push((0, 1, mid, n));
                stack.push((0, 0, 0, mid));
            }
            while let Some((pair, side, start, end)) = stack.pop() {
                let count = end - start;
                if count <= LEAF_SIZE {
                    pairs[pair].0[side] = leaf(start, count);
                    continue;
                }
                let next = pairs.len();
                pairs.push(Pair::BLANK);
                pairs[pair].0[side] = Node {
                    first: next as u32,
                    ..Node::NONE
                };
                let mid = split(start, end);
                stack.push((next, 1, mid, end));
                stack.push((next, 0, start, mid));
            }
        }
        laps.lap("  bvh splits");
        let order: Vec<u32> = super::chunks::gathered(items.into_iter().map(|(_, f)| f));
        let mut bvh = Bvh::with_corners(pairs, order, triangles);
        bvh.frame_all_leaves(positions);
        laps.lap("  bvh corners + leaf frames");
        bvh
    }

    /// Closest face to `p`; `None` only when there are no faces or `p` is not finite.
    /// Near child first; each box's squared distance is computed once, kept on the
    /// stack with it, and compared again when popped (the best may have shrunk). Faces
    /// are compared by `distance_below`; the winner's point is then the one
    /// `closest_barycentric` gives (the two agree to rounding: in a tie within it, either
    /// face may win).
    pub(crate) fn closest(&self, p: DVec3, positions: &[DVec3]) -> Option<Hit> {
        if self.pairs.is_empty() || !p.is_finite() {
            return None;
        }
        let mut best = Nearest {
            face: u32::MAX,
            distance_squared: f64::INFINITY,
            corners: [DVec3::ZERO; 3],
        };
        let mut stack = super::ray::Stack::new();
        stack.push(ROOT, 0.0);
        while let Some(((first, count), distance)) = stack.pop() {
            if distance >= best.distance_squared {
                continue;
            }
            if count == 0 {
                let Some(pair) = self.pair(first) else {
                    continue;
                };
                let [da, db] = distance::pair_distances(p, pair);
                let [a, b] = pair;
                // The nearer is pushed last, popped first; the farther only if it can still win.
                let (near, far) = if da < db {
                    ((a, da), (b, db))
                } else {
                    ((b, db), (a, da))
                };
                if far.1 < best.distance_squared {
                    stack.push((far.0.first, far.0.count), far.1);
                }
                if near.1 < best.distance_squared {
                    stack.push((near.0.first, near.0.count), near.1);
                }
                continue;
            }
            // Where its faces are comes from `runs` (mostly in cache), not from the frame:
            // their reads need not wait for the frame's.
            let (Some(frame), Some((start, faces))) =
                (self.frame(first), self.leaf_run(first, count))
            else {
                continue;
            };
            if frame.distance_squared_below(p) >= best.distance_squared {
                continue;
            }
            for (k, t) in faces.iter().enumerate() {
                let corners = t.map(|v| positions.get(v as usize).copied().unwrap_or(DVec3::ZERO));
                let Some(d) = distance_below(p, corners, best.distance_squared) else {
                    continue;
                };
                if d < best.distance_squared {
                    best = Nearest {
                        face: self.face(start + k),
                        distance_squared: d,
                        corners,
                    };
                }
            }
        }
        // The winner's point, once, as `closest_barycentric` gives it (exact zeros on an
        // edge or a vertex).
        (best.face != u32::MAX).then(|| {
            let (bary, point) = nearest_on_triangle(p, best.corners);
            Hit {
                face: best.face,
                bary,
                point,
            }
        })
    }
}

/// Bits per axis of the centroids' grid: a 30-bit code, three radix passes.
const GRID_BITS: u32 = 10;
const GRID_STEPS: u32 = 1 << GRID_BITS;

/// A face's centroid's Morton code on the build's grid, and the face.
type Item = (u32, u32);

/// The grid step of a centroid coordinate given in steps: `as` saturates below
/// 0; rounding may step just past the top.
fn grid_step(x: f64) -> u32 {
    (x as u32).min(GRID_STEPS - 1)
}

/// The grid cell `[x, y, z]` (each below `GRID_STEPS`) as a Morton code: the
/// axes' bits interleaved, x lowest.
fn morton([x, y, z]: [u32; 3]) -> u32 {
    let spread = |v: u32| SPREAD.get(v as usize).copied().unwrap_or(0);
    spread(x) | (spread(y) << 1) | (spread(z) << 2)
}

/// Each step's 10 bits spread three apart (a table: three loads a face, where
/// shifts and masks took some 30 instructions). Indexed below its length, at
/// compile time (`get_mut` is not const).
#[allow(clippy::indexing_slicing)]
const SPREAD: [u32; GRID_STEPS as usize] = {
    let mut table = [0u32; GRID_STEPS as usize];
    let mut v = 0;
    while v < GRID_STEPS as usize {
        let mut bit = 0;
        while bit < GRID_BITS {
            table[v] |= ((v as u32 >> bit) & 1) << (3 * bit);
            bit += 1;
        }
        v += 1;
    }
    table
};

/// Where a range of items sorted by code splits: at the first code with the
/// highest bit in which its first and last codes differ (the cell they share,
/// halved). A range within one cell splits at its middle. Splitting cells, not
/// counts, down to the leaves measured best on the bench sphere: against
/// middle splits below 32 faces, 5% fewer instructions in closest points and
/// 4% fewer in ray casts; against middle splits below 64, 13% and 11% fewer.
fn split_point(items: &[Item]) -> usize {
    let middle = items.len() / 2;
    let (Some(&(first, _)), Some(&(last, _))) = (items.first(), items.last()) else {
        return middle;
    };
    let differ = first ^ last;
    if differ == 0 {
        return middle;
    }
    let bit = 1u32 << (31 - differ.leading_zeros());
    items.partition_point(|&(code, _)| code & bit == 0)
}

/// The squared distance from `p` to face abc, or `None` when the face is surely not
/// nearer than `best` (squared).
///
/// No point of the face is nearer than its plane, nor than the line of a side `p` lies
/// beyond (in the plane; of the 47 faces a bench query reaches, the plane rejects 9 and
/// the sides 25): with n = (b − a) × (c − a), h = n·(p − a) and per side
/// w = n·(e × (p − start)) (< 0 beyond it), the squared distance is at least
/// (h² + w²/|e|²)/|n|², compared without divisions and with a margin (relative 1e-6,
/// plus (1e-10 of the side's length)²) so that near-ties at the scale of rounding are
/// left to the distance itself. That is h²/|n|² where `p` lies beyond no side (it
/// projects into the face), else the nearest point of the sides it lies beyond (the
/// face's nearest point is on one of them): from the same products, which
/// `closest_barycentric` would take again.
#[inline]
fn distance_below(p: DVec3, [a, b, c]: [DVec3; 3], best: f64) -> Option<f64> {
    let n = (b - a).cross(c - a);
    let (height, nn) = (n.dot(p - a), n.length_squared());
    if !(nn > 0.0 && nn.is_finite()) {
        // Degenerate (welding drops such faces): its nearest point, without bounds.
        return Some(p.distance_squared(nearest_on_triangle(p, [a, b, c]).1));
    }
    let h2 = height * height;
    if h2 >= best * nn {
        return None;
    }
    let sides = [(a, b), (b, c), (c, a)];
    // Every side's bound before any nearest point: most faces that reach the bounds
    // are rejected by one. |e|² of each side `p` lies beyond, 0 for the others.
    let mut beyond = [0.0; 3];
    for ((from, to), beyond) in sides.into_iter().zip(&mut beyond) {
        let e = to - from;
        let w = n.dot(e.cross(p - from));
        // NaN is not beyond (no bound from it).
        let is_beyond = w < 0.0;
        if !is_beyond {
            continue;
        }
        let ee = e.length_squared();
        if h2 * ee + w * w > (best * (1.0 + 1e-6) + 1e-20 * ee) * nn * ee {
            return None;
        }
        *beyond = ee;
    }
    let mut nearest: Option<f64> = None;
    for ((from, to), ee) in sides.into_iter().zip(beyond) {
        if ee > 0.0 {
            let e = to - from;
            let t = ((p - from).dot(e) / ee).clamp(0.0, 1.0);
            let d = p.distance_squared(from + e * t);
            // Not `f64::min`: a libm call in WASM.
            nearest = Some(nearest.map_or(d, |n| if d < n { d } else { n }));
        }
    }
    Some(nearest.unwrap_or(h2 / nn))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Morton codes interleave the axes' bits, x lowest: nearby cells get nearby
    /// codes, and a code's highest differing bit halves a shared cell.
    #[test]
    fn morton_codes_interleave_the_axes_bits() {
        assert_eq!(morton([1, 0, 0]), 0b001);
        assert_eq!(morton([0, 1, 0]), 0b010);
        assert_eq!(morton([0, 0, 1]), 0b100);
        assert_eq!(morton([0b11, 0b01, 0b10]), 0b101_011);
        let top = GRID_STEPS - 1;
        assert_eq!(morton([top, 0, 0]), 0x0924_9249);
        assert_eq!(morton([top; 3]), (1 << (3 * GRID_BITS)) - 1);
        // Every cell of the lower half in x (the top x bit clear) before any of the upper.
        let half = GRID_STEPS / 2;
        assert!(morton([half - 1, top, top]) & (1 << (3 * GRID_BITS - 3)) == 0);
        assert!(morton([half, 0, 0]) & (1 << (3 * GRID_BITS - 3)) != 0);
    }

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
